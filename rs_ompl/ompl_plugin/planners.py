"""Names of the OMPL geometric planners rs_ompl offers (no ompl import: the CLI lists them)."""

PLANNERS = {
    "rrtstar": "RRTstar",
    "prmstar": "PRMstar",
    "rrtconnect": "RRTConnect",
    "bitstar": "BITstar",
    "informedrrtstar": "InformedRRTstar",
    "abitstar": "ABITstar",
    "lazyprmstar": "LazyPRMstar",
    "fmt": "FMT",
}
# The planners of rs_ompl.compiled (their whole loop compiled; ob.Planner subclasses), on our
# space ("geometric") only: they plan on our metric and curves.
COMPILED_PLANNERS = {"rs-rrtstar": "RSRRTstar", "rs-prmstar": "RSPRMstar",
                     "rs-rrtconnect": "RSRRTConnect"}
PLANNERS.update(COMPILED_PLANNERS)
# plan()'s and the command line's planner when none is named: the compiled RRT* on our space
# (its whole loop compiled: 12-92x the iterations per second of OMPL's RRT* there, and at
# 10 s no run fewer solved; docs/reports/2026-12-17-parking-grade-10s.md, "Eighth session"),
# OMPL's RRT* on OMPL's space, where the compiled planners do not plan.
DEFAULT_PLANNER = "rs-rrtstar"
DEFAULT_OMPL_SPACE_PLANNER = "rrtstar"
# plan(space=...): ours; OMPL's ReedsSheppStateSpace and its own curve with our batched motion
# check; OMPL's space with the motion validator OMPL installs for it (ReedsSheppMotionValidator).
SPACES = ("geometric", "ompl-batched", "ompl")
# Default motion-check resolution: the largest distance (metres) any point of the vehicle body
# moves between two checked footprints.
RESOLUTION = 0.1
# OMPL's RNG seed is a 64-bit unsigned integer in the 1.7.0 wheels; seeds are positive (OMPL
# turns 0 into 1).
MAX_SEED = 2**64 - 1
# Longest planning time limit (seconds) plan() and the command line accept: one day. OMPL
# and Python's waits overflow near 1e9 s ("timeout is too large"); a sweep waits 5x a run's.
MAX_TIME_LIMIT = 86400.0
# The parking default of plan(cost=...): a metre backward costs PARKING_REVERSE metres forward,
# a gear change PARKING_CUSP metres (chosen by measurement: docs/planning.md, "Default
# weights"). Plain numbers here, so the command line shows them without loading the solver.
PARKING_REVERSE = 1.0
PARKING_CUSP = 3.0


def offered(planner: str, space: str) -> bool:
    """Whether ``planner`` plans on ``space`` (the compiled planners on ``"geometric"`` only)."""
    return planner in PLANNERS and space in SPACES and (
        planner not in COMPILED_PLANNERS or space == "geometric")


def default_planner(space: str) -> str:
    """The planner plan() uses on ``space`` when none is named: :data:`DEFAULT_PLANNER` on our
    space, :data:`DEFAULT_OMPL_SPACE_PLANNER` on the others."""
    return DEFAULT_PLANNER if space == "geometric" else DEFAULT_OMPL_SPACE_PLANNER

