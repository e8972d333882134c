"""ompl 1.7.0 crashes at interpreter exit unless the compat shim runs first (DESIGN.md)."""

import subprocess
import sys
from pathlib import Path

SCRIPT = """
import rs_ompl
from rs_ompl.ompl_plugin.compat import ob, og
from rs_ompl.planning import plan
space = ob.ReedsSheppStateSpace(1.0)
a, b = ob.State(space), ob.State(space)
b().setX(-4.0); b().setY(3.0); b().setYaw(1.0)
result = plan("scenes/three-point-turn.json", "rrtconnect", 1.0, seed=5)
assert result.solved, result.reason
print(space.distance(a(), b()))
"""


def test_fresh_interpreter_exits_cleanly():
    root = Path(__file__).resolve().parent.parent
    proc = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                          timeout=300, cwd=root)
    assert proc.returncode == 0, proc.stderr
    assert abs(float(proc.stdout.strip()) - 5.8039197) < 1e-6
