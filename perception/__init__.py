"""perception package."""

from xabsl_soccer.extras import require

require("vision", "perception", "numpy", "numba")
