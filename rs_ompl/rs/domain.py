"""The solver's supported domain, enforced by every entry point (see README, "Domain").

Inside it every path ends at its goal to within 1e-12 of the scale ``max(turning radius,
|start position|, |goal position|)`` and lengths are optimal; outside it an entry point
raises ``ValueError`` naming the argument, never a silent 0, inf or NaN.
"""

MAX_ABS_COORD = 1e12  # |x|, |y| of a pose, in the unit of the turning radius
MAX_ABS_YAW = 1e12  # |yaw| in radians (see rs_ompl.rs.angles)
MIN_RADIUS = 1e-9  # turning radius, same unit as the coordinates
MAX_RADIUS = 1e9
MAX_REACH = 1e10  # distance between start and goal positions, in turning radii
