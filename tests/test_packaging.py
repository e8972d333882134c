"""Packaging: a built wheel (not an editable install) ships every package and the bundled
scenes, and finds the scenes through importlib.resources."""

import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_package_list_names_every_package():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "rs_ompl").rglob(
        "__init__.py")}
    assert set(config["packages"]) == found | {"rs_ompl.scenes"}
    assert config["package-dir"] == {"rs_ompl.scenes": "scenes"}


def test_wheel_ships_the_scenes_and_finds_them(tmp_path):
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q",
                            "-w", str(tmp_path / "dist")], capture_output=True, text=True,
                           timeout=600)
    assert built.returncode == 0, built.stderr[-2000:]
    wheel = next((tmp_path / "dist").glob("rs_ompl-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    scenes = sorted(p.name for p in (ROOT / "scenes").iterdir() if p.is_file())
    assert {f"rs_ompl/scenes/{name}" for name in scenes} <= names
    assert "rs_ompl/world/bundled.py" in names and "rs_ompl/cli.py" in names
    site = tmp_path / "site"
    installed = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                                "--target", str(site), str(wheel)], capture_output=True,
                               text=True, timeout=600)
    assert installed.returncode == 0, installed.stderr[-2000:]
    probe = ("import rs_ompl\nfrom rs_ompl.world.bundled import bundled_scenes, scenes_dir\n"
             "print(rs_ompl.__file__)\nprint(scenes_dir())\nprint(len(bundled_scenes()))")
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path, env={"PYTHONPATH": str(site),
                                                          "PATH": "/usr/bin:/bin"})
    module, folder, count = proc.stdout.split()
    assert module.startswith(str(site)) and folder == str(site / "rs_ompl" / "scenes")
    assert int(count) == len([s for s in scenes if s.endswith(".json")])
