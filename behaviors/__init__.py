"""behaviors package."""

from xabsl_soccer.extras import require

# matches need the simulator and the cameras: one message naming the extra that brings both
require("vision", "the soccer behaviours (matches, the viewer)", "numpy", "pymunk", "numba")
