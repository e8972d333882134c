"""Issue 18 item 1: SIGTERM and SIGHUP end a plan or a sweep like Ctrl-C: the conventional
status (143, 129), one line, workers ended, finished runs kept. Few trials here (each is a
subprocess); benchmarks/robustness_check.py sends 100 at random moments and times them."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rs_ompl.bench.runs import processes_naming
from rs_ompl.cli import main

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


def _default_signals() -> None:
    # the command leaves a signal its parent ignored ignored (as nohup asks for SIGHUP): a
    # suite started under nohup must not decide these tests
    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, signal.SIG_DFL)


def start(args, cwd) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "rs_ompl.cli", *args], cwd=cwd, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_default_signals)


def test_sigterm_during_plan(tmp_path):
    proc = start(["plan", "parallel-parking", "--planner", "rrtstar", "--time", "600"], tmp_path)
    head = [proc.stderr.readline(), proc.stderr.readline()]
    assert head[0].startswith("prepared: ") and head[1].startswith("planning"), head
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=120)  # a hang guard, not a timing assertion
    assert proc.returncode == 143, err
    assert err.strip() == "rs-ompl: interrupted (SIGTERM)"


@pytest.mark.parametrize("signum, code", [(signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_signal_in_a_sweep_ends_the_workers_and_keeps_finished_runs(tmp_path, signum, code):
    scene = tmp_path / f"sig-{signum}-scene.json"  # a unique path: the workers' command line
    shutil.copy(ROOT / "scenes" / "three-point-turn.json", scene)
    runs = tmp_path / "out" / "runs"
    proc = start(["bench", "planners", "--scenes", str(scene), "--planners", "rrtconnect",
                  "--spaces", "geometric", "--seeds", "20", "--time", "0.5", "--jobs", "2",
                  "--no-report", "--out", str(tmp_path / "out")], tmp_path)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None and not (
            runs.is_dir() and len(list(runs.glob("[!.]*.json"))) >= 1):
        time.sleep(0.05)
    # finished records only: a record being written is a hidden temporary file, renamed
    kept_before = {f.name for f in runs.glob("[!.]*.json")}
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=120)
    time.sleep(0.2)
    assert proc.returncode == code, err
    assert "Traceback" not in err and "finished runs are kept" in err.splitlines()[-1]
    assert processes_naming(str(scene)) == []
    kept = {f.name for f in runs.glob("[!.]*.json")}
    assert kept_before <= kept and kept
    assert all(not json.loads((runs / k).read_text()).get("error") for k in kept)
    assert not list(runs.glob(".*"))  # no temporary record left


@pytest.mark.parametrize("value", ["1e6", "1e300"])
def test_time_limits_above_a_day_are_refused_up_front(value, capsys):
    assert main(["plan", "three-point-turn", "--time", value]) == 2
    assert "at most 86400 s" in capsys.readouterr().err
    assert main(["bench", "planners", "--time", value, "--out", "x"]) == 2
