"""Every constant of the tight-end stage, in one place (metres, radians, seconds, shares of the
time limit). The stage itself: :mod:`rs_ompl.planning.tight_end` and
:mod:`rs_ompl.planning.manoeuvres`."""

from __future__ import annotations

import math
from dataclasses import dataclass

# The tight-end stage may use at most this share of the time limit, and checks its manoeuvres
# at this resolution (metres of body motion between checked footprints, padding half of it):
# the ways out of the tightest slots pass closer to the walls than the planner's padding.
# TPCAP Case 7 (0.49 m of slack in its slot), RRT* 10 s seed 1: 2 cm (1 cm padding) gives 21
# cusps (19 with the finest grid below), 1 cm (5 mm padding) gives 17, the lattice reference's
# fewest at 5 mm (docs/reports/2026-12-17-parking-grade-10s.md, "The stage at 5 mm").
STAGE_SHARE = 0.6
# Before the stage, the planner tries alone for this share of the time limit; the stage runs
# only when that finds no exact solution (easy scenes never pay for it).
PROBE_SHARE = 0.1
STAGE_RESOLUTION = 0.01
# The room test of the stage also asks that at least StageSettings.min_free_extensions of the
# planner's extensions towards this many fixed random states be free (manoeuvres.free_extensions)
EXTENSION_TARGETS = 64
EXTENSION_SEED = 20261213
# A probe's tree with fewer vertices than this share of its iterations is stuck (see left_root)
MIN_GROWTH = 0.01


# The six motion primitives of a manoeuvre tree: (steer, gear).
PRIMITIVES = tuple((steer, gear) for gear in (1, -1) for steer in "LSR")
# An end with room by the primitives but not by the planner's extensions (a car nose-in in a
# bay can reverse straight out, but Reeds-Shepp curves begin with an arc) is searched first
# with moves as long as the planner's range (none shorter than LONG_MOVE_MIN of it: else the
# search by length spends itself on wiggles in the bay), for at most this many expanded poses:
# they hand the planner the extensions it cannot sample. Trapped ends (no free primitive)
# skip this.
LONG_MOVE_NODES = 60
LONG_MOVE_MIN = 1.0 / 3.0


@dataclass(frozen=True)
class StageSettings:
    """Knobs of the stage (metres, seconds).

    ``reach``: the room test length (the planner's range); ``room_needed``: free primitives
    (of six) for a pose to have room; ``max_room``: stop after this many poses with room;
    ``max_nodes``: poses expanded at most; ``time_limit``: seconds for both ends together;
    ``max_move``: the longest move; ``room_slack``: after the first pose with room, only
    poses at most this much longer to reach are expanded; ``min_move``: shorter free moves
    are not added; ``cell`` and ``yaw_cell``: the grid (metres, radians) under which two
    poses count as the same (``cells``: the grids :func:`grow_refining` tries in turn);
    ``shot_reach``: exact shots are tried only between poses at most this far apart
    (Reeds-Shepp length); ``max_shots``: shots checked at most; ``min_free_extensions``: with
    extension targets (:class:`Checks`), a pose has room only if at least this many of the
    planner's extensions towards them are free (:func:`free_extensions`).
    """

    reach: float
    room_needed: int = 1
    max_room: int = 6
    max_nodes: int = 3000
    time_limit: float = 2.0
    min_move: float = 0.02
    cell: float = 0.05
    cells: tuple[tuple[float, float], ...] = ((0.1, math.radians(3.0)),
                                              (0.05, math.radians(1.5)),
                                              (0.04, math.radians(1.0)),
                                              (0.02, math.radians(0.5)))
    yaw_cell: float = math.radians(1.0)
    shot_reach: float = 15.0
    max_shots: int = 300
    max_move: float = 0.5
    room_slack: float = 0.25
    min_free_extensions: int = 1
