"""Exit codes and one-line errors of rs-ompl (README: 0 solved, 1 not solved, 2 bad input,
130 interrupted): bad numbers, bad output destinations, options that do not apply."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rs_ompl.cli import main

ROOT = Path(__file__).resolve().parent.parent
QUICK = ["plan", "three-point-turn", "--planner", "rrtconnect", "--time", "60", "--seed", "4"]


def test_negative_numbers_are_values(capsys):
    assert main(["path", "0", "0", "0", "-1e-3", "0", "0"]) == 0
    assert "length:     0.001000 m" in capsys.readouterr().out
    assert main(["path", "-.5", "-2E+1", "-1", "-4", "3", "1", "--radius", "2.5"]) == 0


@pytest.mark.parametrize(("argv", "option"), [
    (["plan", "three-point-turn", "--time", "inf"], "--time"),
    (["plan", "three-point-turn", "--time", "nan"], "--time"),
    (["plan", "three-point-turn", "--time", "-1"], "--time"),
    (["plan", "three-point-turn", "--resolution", "0"], "--resolution"),
    (["plan", "three-point-turn", "--seed", str(2**64)], "--seed"),
    (["plan", "three-point-turn", "--seed", "0"], "--seed"),
    (["plan", "three-point-turn", "--step", "-1e-3"], "--step"),
    (["bench", "planners", "--time", "nan"], "--time"),
    (["bench", "planners", "--seeds", "0"], "--seeds"),
    (["bench", "planners", "--jobs", "0"], "--jobs"),
])
def test_bad_numbers_exit_2(argv, option, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"argument {option}" in err and "Traceback" not in err


@pytest.mark.parametrize("where", ["missing", "folder", "readonly"])
def test_bad_output_destination_before_planning(where, tmp_path, capsys):
    target = {"missing": tmp_path / "no" / "p.png", "folder": tmp_path,
              "readonly": Path("/proc/p.png")}[where]
    for option in ("--plot", "--json", "--gif"):
        assert main(["plan", "three-point-turn", option, str(target)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("rs-ompl: error: " + option), err  # before planning
    assert main(["path", "0", "0", "0", "1", "1", "1", "--plot", str(target)]) == 2
    assert "--plot" in capsys.readouterr().err


def test_full_disk_after_solving(capsys):
    assert main([*QUICK, "--json", "/dev/full"]) == 2
    err = capsys.readouterr().err
    assert "rs-ompl: error: --json /dev/full: cannot write" in err


def test_step_that_would_allocate_too_much(tmp_path, capsys):
    assert main([*QUICK, "--step", "1e-9", "--json", str(tmp_path / "o.json")]) == 2
    assert "--step 1e-09" in capsys.readouterr().err
    assert not (tmp_path / "o.json").exists()


def test_max_steer_does_not_apply_to_json_scenes(capsys):
    assert main(["plan", "three-point-turn", "--max-steer", "0.6"]) == 2
    assert "--max-steer" in capsys.readouterr().err


def test_unsolved_result_json_is_strict():
    from rs_ompl.planning import PlanResult

    result = PlanResult("s", "rrtstar", "geometric", False, False, "no", math.inf, 0,
                        np.zeros((0, 3)), (), 1.0, 3.0,
                        stats={"best_cost": math.inf, "progress": [[0.1, math.nan, 3]]})
    text = result.to_json()
    assert "Infinity" not in text and "NaN" not in text
    data = json.loads(text, parse_constant=lambda c: pytest.fail(f"non-strict {c}"))
    assert data["length"] is None and data["stats"]["progress"] == [[0.1, None, 3]]


def test_version_and_help_with_defaults(capsys):
    assert main(["--version"]) == 0 and "rs-ompl 0.1.0" in capsys.readouterr().out
    assert main(["plan", "--help"]) == 0
    out = capsys.readouterr().out
    assert "(default: rs-rrtstar" in out and "(default: 5.0)" in out and "``" not in out
    assert "(default: None)" not in out and "(default: False)" not in out
    assert main(["--help"]) == 0
    assert "``" not in capsys.readouterr().out


def test_plotting_leaves_pyplot_alone(tmp_path):
    """viz draws on its own Figure: no pyplot import, no backend switch (notebooks)."""
    png = str(tmp_path / "p.png")
    script = ("import sys\nfrom rs_ompl.cli import main\n"
              f"main(['path', '0', '0', '0', '-4', '3', '1', '--plot', {png!r}])\n"
              "print('matplotlib.pyplot' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert proc.stdout.strip().splitlines()[-1] == "False", proc.stderr
    assert (tmp_path / "p.png").stat().st_size > 1000


def test_missing_matplotlib_is_a_clear_error_before_planning(capsys, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib -> ImportError
    assert main(["plan", "three-point-turn", "--plot", str(tmp_path / "p.png")]) == 2
    err = capsys.readouterr().err
    assert "pip install 'rs_ompl[plot]'" in err and "planning" not in err
    assert main(["bench", "planners", "--scenes", "three-point-turn", "--out",
                 str(tmp_path / "b")]) == 2
    assert "--no-report" in capsys.readouterr().err


def test_closed_output_pipe_ends_quietly():
    proc = subprocess.Popen([sys.executable, "-m", "rs_ompl.cli", "scenes"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # before it writes: every write meets a closed pipe
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141, err
    assert "Traceback" not in err and "Exception ignored" not in err
