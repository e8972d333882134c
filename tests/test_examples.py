"""The three examples of Section V of the paper (our steering notation; see docs/solver.md)."""

import math

import pytest

import rs_ompl


def _assert_exact_end(path, goal):
    x, y, h = path.end
    assert math.hypot(x - goal[0], y - goal[1]) <= 1e-9 * max(1.0, math.hypot(*goal[:2]))
    assert abs(math.remainder(h - goal[2], 2 * math.pi)) <= 1e-9


def test_example_1_lsrl_family():
    goal = (-4.0, 3.0, 1.0)
    path, stats = rs_ompl.shortest_path((0, 0, 0), goal, explain=True)
    assert path.word == "L- S- R- L+"
    assert path.paper_word == "R- S- L- L+"
    expected = (0.8577, 3.0885, math.pi / 2, 0.28691)
    assert [s.length for s in path.segments] == pytest.approx(expected, abs=1e-3)
    assert path.length == pytest.approx(5.8039, abs=1e-3)
    assert stats.case == "beta = pi/2"
    assert stats.transform == "-(lr(w))"
    # The switching vector printed in the paper: theta0 = 2.4285, psi_s = -0.34582.
    assert stats.theta0 == pytest.approx(2.4285, abs=1e-3)
    assert stats.psi_s == pytest.approx(-0.34582, abs=1e-4)
    _assert_exact_end(path, goal)


def test_example_2_lrl_family():
    goal = (0.97, -1.4, 1.2)
    path, stats = rs_ompl.shortest_path((0, 0, 0), goal, explain=True)
    assert path.word == "R+ L+ R-"
    assert path.paper_word == "R+ L+ L-"
    assert [s.length for s in path.segments] == pytest.approx((0.91905, 1.0757, 1.0434), abs=1e-3)
    assert path.length == pytest.approx(3.0381, abs=1e-3)
    assert stats.case == "beta in (0, pi/2)"
    assert stats.transform == "lr(w)"
    _assert_exact_end(path, goal)


def test_example_3_kappa_zero():
    # The printed lengths do not reach the printed goal; check the length and the exact end.
    goal = (-0.4, -0.4, -3.0)
    path, stats = rs_ompl.shortest_path((0, 0, 0), goal, explain=True)
    assert path.length == pytest.approx(3.0, abs=1e-12)
    assert stats.case == "kappa = 0"
    assert all(s.steer != "S" for s in path.segments)
    _assert_exact_end(path, goal)


def test_cusps_and_dict():
    path = rs_ompl.shortest_path((0, 0, 0), (-4.0, 3.0, 1.0))
    assert path.cusps == 1
    d = path.to_dict()
    assert d["word"] == path.word and len(d["segments"]) == 4
    assert d["length"] == pytest.approx(path.length)
