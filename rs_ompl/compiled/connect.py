"""The compiled RRT-Connect iteration, OMPL's ``RRTConnect::solve`` loop (ompl 1.7.0) on two
trees of :mod:`rs_ompl.compiled.kernel` (a start tree and a goal tree).

One iteration: the goal tree gets its next goal state as a root when it is empty or has fewer
than twice as many vertices as goal roots (``pis_.getSampledGoalsCount() < tGoal_->size() /
2``); a uniform sample; the tree whose turn it is (start and goal trees alternate) grows
towards it (*grow*: its nearest vertex, ``range`` metres along the shortest Reeds-Shepp curve
when the sample is farther, the motion checked, the new vertex added: ``TRAPPED`` when the
motion is invalid, else ``ADVANCED``, or ``REACHED`` when the sample itself was added);
unless trapped, the other tree grows towards the pose just added until it is trapped or
reaches it (*connect*); reached, the trees meet there and the path is the start tree's chain
to that pose and the goal tree's from it.

As OMPL's: the start tree's motions are checked parent -> new vertex, the goal tree's new
vertex -> parent (the way the car drives them on the path). Not kept from OMPL: the distance
between the trees after each connect (a nearest query OMPL only logs) and the approximate
solution's rule (here: the start-tree vertex nearest a goal by the Reeds-Shepp distance, as
:mod:`rs_ompl.compiled.kernel` keeps for RRT*).

A grow step that meets a pose only FCL can settle returns ``WAIT`` having changed nothing
(the generator rewound when it sampled), and runs again from the same state once FCL has
answered; an iteration's connect steps are resumed the same way. ``FULL``: a tree has no room
for the next step's vertex (the caller grows both and runs again).
"""

from __future__ import annotations

import math

from ..rs.angles import wrap_angle
from ..rs.geometric import distance_one
from ..rs.sampling import curve_pose_kernel
from .footprint import INVALID, PENDING, SOLVE, word_check
from .index import insert, lower_bound, nearest_k, next_uniform
from .jitkey import kjit
from .kernel import (
    APPROX,
    APPROX_DIST,
    CHECKS,
    ITER,
    POSES,
    RADIUS,
    RANGE,
    SOLVES,
    STEP,
    N,
    add_start,
)

# ints of the search (``state``): the phase (EXTEND or CONNECT), the tree whose turn it is to
# be extended (0 start, 1 goal), goal roots added, an iteration waiting for FCL, the vertex
# just added by the extension, the meeting vertices (start tree, goal tree; -1 until met)
PHASE, TURN, GOALS_ADDED, RETRY, ADDED, MEET_START, MEET_GOAL = range(7)
EXTEND, CONNECT = 0, 1
# grow outcomes
TRAPPED, ADVANCED, REACHED, GROW_WAIT = 0, 1, 2, 3
# chunk outcomes
DONE, WAIT, SOLVED, FULL = 0, 1, 2, 3


@kjit
def _grow(t, p, obs, table, q, from_start):
    """Grow tree ``t`` towards pose ``q`` (see the module docstring); ``(outcome, vertex)``."""
    nearest_k(t.grid, t.cell_head, t.cell_next, t.poses, q, p[RADIUS], 1, t.nbh, t.nbh_d,
              t.cand, t.cand_lb, t.ints[SOLVES:SOLVES + 1])
    nv, d = t.nbh[0], t.nbh_d[0]
    reach = d <= p[RANGE]
    if reach:
        t.new[0], t.new[1], t.new[2] = q[0], q[1], q[2]
    else:
        # OMPL tests here that the steered pose is not the nearest vertex itself (for
        # constrained spaces); range metres along a shortest curve never return to its start
        x, y, h = curve_pose_kernel(t.poses[nv, 0], t.poses[nv, 1], t.poses[nv, 2], q[0],
                                    q[1], q[2], p[RADIUS], p[RANGE])
        t.new[0], t.new[1], t.new[2] = x, y, h
    t.ints[CHECKS] += 1
    if from_start:  # from a vertex (valid) to the new pose
        ok = word_check(obs, t.poses[nv], t.new, p[RADIUS], p[STEP], table,
                        t.ints[POSES:POSES + 1], t.work, SOLVE, True)
    else:  # the new pose (tested) to a vertex
        ok = word_check(obs, t.new, t.poses[nv], p[RADIUS], p[STEP], table,
                        t.ints[POSES:POSES + 1], t.work, SOLVE, False)
    if ok == PENDING:
        return GROW_WAIT, -1
    if ok == INVALID:
        return TRAPPED, -1
    v = t.ints[N]
    t.poses[v, 0], t.poses[v, 1], t.poses[v, 2] = t.new[0], t.new[1], t.new[2]
    t.parent[v] = nv
    insert(t.grid, t.cell_head, t.cell_next, t.poses, v)
    t.ints[N] = v + 1
    return (REACHED if reach else ADVANCED), v


@kjit
def _note_approximate(t, p, goals, v):
    """Keep start-tree vertex ``v`` as the approximate solution when it is nearer a goal."""
    best = t.reals[APPROX_DIST]
    for g in range(goals.shape[0]):
        if lower_bound(t.poses[v], goals[g], p[RADIUS]) < best:
            t.ints[SOLVES] += 1
            d = distance_one(t.poses[v, 0], t.poses[v, 1], t.poses[v, 2], goals[g, 0],
                             goals[g, 1], goals[g, 2], p[RADIUS], True)
            if d < best:
                best = d
                t.ints[APPROX] = v
    t.reals[APPROX_DIST] = best


@kjit
def _add_goal_root(tb, goals, state):
    """OMPL's rule for the goal tree's next root (module docstring)."""
    n = tb.ints[N]
    if state[GOALS_ADDED] < goals.shape[0] and (n == 0 or state[GOALS_ADDED] < n // 2):
        g = state[GOALS_ADDED]
        add_start(tb, goals[g, 0], goals[g, 1], goals[g, 2])
        state[GOALS_ADDED] = g + 1


@kjit
def _step(ta, tb, state, target, p, obs, bounds, goals, table):
    """One grow step of the search (an extension, or a connect step); a grow outcome, or
    ``SOLVED`` as ``-1``."""
    if state[PHASE] == EXTEND:
        if state[RETRY] == 0:
            _add_goal_root(tb, goals, state)
        rng = ta.rng[0]
        target[0] = bounds[0] + (bounds[1] - bounds[0]) * next_uniform(ta.rng)
        target[1] = bounds[2] + (bounds[3] - bounds[2]) * next_uniform(ta.rng)
        target[2] = wrap_angle(-math.pi + 2.0 * math.pi * next_uniform(ta.rng))
        start_turn = state[TURN] == 0
        g, v = _grow(ta if start_turn else tb, p, obs, table, target, start_turn)
        if g == GROW_WAIT:
            ta.rng[0] = rng
            return g
        ta.ints[ITER] += 1
        state[TURN] = 1 - state[TURN]
        if g != TRAPPED:
            if start_turn:
                _note_approximate(ta, p, goals, v)
            grown = ta if start_turn else tb
            target[0], target[1], target[2] = grown.poses[v, 0], grown.poses[v, 1], \
                grown.poses[v, 2]
            state[ADDED] = v
            state[PHASE] = CONNECT
        return g
    start_turn = state[TURN] == 0  # the other tree: its turn is next
    g, v = _grow(ta if start_turn else tb, p, obs, table, target, start_turn)
    if g == GROW_WAIT:
        return g
    if start_turn and v >= 0:
        _note_approximate(ta, p, goals, v)
    if g == REACHED:
        state[MEET_START] = v if start_turn else state[ADDED]
        state[MEET_GOAL] = state[ADDED] if start_turn else v
        return -1
    if g == TRAPPED:
        state[PHASE] = EXTEND
    return g


@kjit
def run_connect(ta, tb, state, target, p, obs, bounds, goals, table, iterations):
    """Up to ``iterations`` RRT-Connect iterations (each with its whole connect);
    ``(outcome, done)``: ``DONE``, ``SOLVED``, ``WAIT`` (FCL must answer the poses in
    ``table.pending``; nothing changed since the last completed step) or ``FULL``."""
    done = 0
    cap = min(ta.poses.shape[0], tb.poses.shape[0])
    while True:
        if state[PHASE] == EXTEND and done >= iterations:
            return DONE, done
        if ta.ints[N] + 2 > cap or tb.ints[N] + 2 > cap:
            return FULL, done
        if state[RETRY] == 0:
            table.n[0] = 0
        table.n[1] = 0
        extending = state[PHASE] == EXTEND
        g = _step(ta, tb, state, target, p, obs, bounds, goals, table)
        if g == GROW_WAIT:
            state[RETRY] = 1
            return WAIT, done
        state[RETRY] = 0
        if extending:
            done += 1
        if g == -1:
            return SOLVED, done
