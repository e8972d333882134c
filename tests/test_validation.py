"""Bad input gets a clear error naming the argument, never a crash or a silent NaN."""

import math

import numpy as np
import pytest

import rs_ompl

GOOD = (1.0, 2.0, 0.5)


@pytest.mark.parametrize("fn", [rs_ompl.distance, rs_ompl.shortest_path, rs_ompl.solve_stats])
@pytest.mark.parametrize(
    ("start", "goal", "radius", "exc", "word"),
    [
        ((0, 0, math.nan), GOOD, 1.0, ValueError, "start.yaw"),
        ((0, math.inf, 0), GOOD, 1.0, ValueError, "start.y"),
        (GOOD, (-math.inf, 0, 0), 1.0, ValueError, "goal.x"),
        ((0, 0), GOOD, 1.0, ValueError, "start"),
        (GOOD, (0, 0, 0, 0), 1.0, ValueError, "goal"),
        ("abc", GOOD, 1.0, TypeError, "start"),
        (GOOD, None, 1.0, TypeError, "goal"),
        ((0, "1", 0), GOOD, 1.0, TypeError, "start.y"),
        (GOOD, GOOD, 0.0, ValueError, "turning_radius"),
        (GOOD, GOOD, -1.0, ValueError, "turning_radius"),
        (GOOD, GOOD, math.nan, ValueError, "turning_radius"),
        (GOOD, GOOD, math.inf, ValueError, "turning_radius"),
        (GOOD, GOOD, "1", TypeError, "turning_radius"),
    ],
)
def test_scalar_errors(fn, start, goal, radius, exc, word):
    with pytest.raises(exc, match=word):
        fn(start, goal, radius)


def test_batch_errors():
    ok = np.zeros((4, 3))
    with pytest.raises(ValueError, match="starts"):
        rs_ompl.distances(np.zeros((4, 2)), ok)
    with pytest.raises(ValueError, match="goals"):
        rs_ompl.distances(ok, np.array([[0, 0, np.nan]] * 4))
    with pytest.raises(TypeError, match="goals"):
        rs_ompl.distances(ok, [["a", "b", "c"]])
    with pytest.raises(ValueError, match="broadcast"):
        rs_ompl.distances(np.zeros((3, 3)), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="turning_radius"):
        rs_ompl.distances(ok, ok, -2.0)


def test_any_yaw_accepted_and_normalised():
    path = rs_ompl.shortest_path((0, 0, 1e6), (1, 1, -7 * math.pi + 0.25))
    assert -math.pi < path.start[2] <= math.pi
    assert -math.pi < path.goal[2] <= math.pi
    assert -math.pi < path.end[2] <= math.pi
    assert path.sample(0.1)[:, 2].max() <= math.pi


def test_broadcasting_shapes():
    goals = np.array([[1, 2, 0.3], [3, -1, 2.0]])
    single = rs_ompl.distances((0, 0, 0), goals)
    assert single.shape == (2,)
    assert rs_ompl.distances(goals, (0, 0, 0)) == pytest.approx(single, rel=1e-12)
    assert rs_ompl.distances((0, 0, 0), (1, 2, 0.3)).shape == ()


def test_sample_and_pose_at_errors():
    path = rs_ompl.shortest_path((0, 0, 0), GOOD)
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="step"):
            path.sample(bad)
    with pytest.raises(ValueError, match="s must be finite"):
        path.pose_at(math.nan)
