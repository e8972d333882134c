"""Ctrl-C: `rs-ompl plan` exits 130 without a traceback (also with PRM*, whose callbacks
otherwise surface as AttributeError ... freeState, and with the compiled planners)."""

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


# rs-rrtstar (the default) and rs-prmstar: the signal arrives inside the compiled loop, whose
# chunks end to read the condition
@pytest.mark.parametrize("planner", ["prmstar", "rrtstar", "rs-rrtstar", "rs-prmstar"])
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


def test_command_line_entry_imports_no_heavy_module():
    """The console script imports rs_ompl.cli before main() can catch Ctrl-C: that import must
    not load numba, ompl or fcl (so an interrupt lands inside main's handling)."""
    proc = subprocess.run(
        [sys.executable, "-c", "import sys, rs_ompl.cli\nprint(sorted(m for m in "
         "('numba', 'ompl.base', 'fcl', 'rs_ompl.rs') if m in sys.modules))"],
        capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


def test_ctrl_c_while_the_command_loads_its_modules():
    """A KeyboardInterrupt raised while a command imports the math layer (where a real Ctrl-C
    at start-up lands): one line, status 130, no traceback."""
    script = ("import builtins, sys\nimport rs_ompl.cli as cli\nreal = builtins.__import__\n"
              "def slow(name, *args, **kwargs):\n"
              "    if name.startswith('numba'):\n        raise KeyboardInterrupt\n"
              "    return real(name, *args, **kwargs)\n"
              "builtins.__import__ = slow\n"
              "sys.argv = ['rs-ompl', 'path', '0', '0', '0', '1', '1', '0']\n"
              "cli.run()\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)
    assert proc.returncode == 130, proc.stderr
    assert proc.stderr.strip() == "rs-ompl: interrupted"
