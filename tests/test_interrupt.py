"""Ctrl-C: `rs-ompl plan` exits 130 without a traceback (also with PRM*, whose callbacks
otherwise surface as AttributeError ... freeState)."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def start(args: list[str]) -> subprocess.Popen:
    """A child with the default SIGINT disposition (a background shell may ignore it)."""
    return subprocess.Popen([sys.executable, "-m", "rs_ompl.cli", *args], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def wait_for(stream, text: str) -> str:
    seen = ""
    while text not in seen:
        line = stream.readline()
        if not line:
            break
        seen += line
    return seen


@pytest.mark.parametrize("planner", ["prmstar", "rrtstar"])
def test_ctrl_c_during_plan(planner):
    proc = start(["plan", "parallel-parking", "--planner", planner, "--time", "600"])
    head = wait_for(proc.stderr, "planning parallel-parking")
    time.sleep(1.5)  # let it reach the planner's loop (the outcome is checked, not the timing)
    proc.send_signal(signal.SIGINT)
    try:  # a hang guard, not a timing assertion: the budget is 600 s
        out, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    err = head + err
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "rs-ompl: interrupted" in err
