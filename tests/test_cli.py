"""The rs-ompl command line: output, JSON, plot, and clear errors with a non-zero exit."""

import json
import subprocess
import sys

import pytest

from rs_ompl.cli import main


def test_path_text(capsys):
    assert main(["path", "0", "0", "0", "-4", "3", "1"]) == 0
    out = capsys.readouterr().out
    assert "L- S- R- L+" in out and "5.803920" in out and "cusps:      1" in out


def test_path_json_and_plot(tmp_path, capsys):
    png = tmp_path / "p.png"
    assert main(["path", "0", "0", "0", "0.97", "-1.4", "1.2", "--radius", "1", "--json",
                 "--plot", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["word"] == "R+ L+ R-"
    assert data["turning_radius"] == 1.0
    assert png.stat().st_size > 1000


@pytest.mark.parametrize("argv", [["path", "0", "0", "0", "1", "1", "nan"],
                                  ["path", "0", "0", "0", "1", "1", "1", "--radius", "0"]])
def test_bad_input_exit_code(argv, capsys):
    assert main(argv) == 2
    assert "error" in capsys.readouterr().err


def test_console_script_runs():
    proc = subprocess.run([sys.executable, "-m", "rs_ompl.cli", "path", "0", "0", "0", "x"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "invalid float value" in proc.stderr
