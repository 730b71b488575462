"""The geometric mode's errors: the fitted noise model applied to a fast view, in one kernel.

Each seen feature is kept with the detection rate of its kind and true distance bin, its
distance scaled by ``1 + bias + sigma N(0, 1)`` and its bearing turned by ``bearing_sigma
N(0, 1)`` (``perception.geometric.noise``); a line point's N(0, 1) is part one draw for its
whole line in this frame, part its own (the model's ``line_point_shared``); spurious
crossings come at the model's rate (Poisson) on line points kept. Random numbers come from a
small generator whose state is an array of the perceiving object (xoshiro256**): kernels
cannot take numpy's generators cheaply, and numba's own generator is one for the whole
process, not one per seeded camera. Normal numbers come from Marsaglia and Tsang's
ziggurat: one random word and a table look-up almost always, where the polar method needs
two words, a logarithm and a square root.
"""

from __future__ import annotations

import math

import numpy as np

from perception.geometric.noise import KINDS
from perception.jit import kernel, wrap_angle

# noise model kinds: rows of ``NoiseModel.matrix``
ROBOT_KIND, CROSSING_KIND, LINE_POINT_KIND = (
    KINDS.index(k) for k in ("robot", "crossing", "line_point")
)
DETECT, BIAS, SIGMA, BEARING_SIGMA = range(4)
# ``memory``: record 0 holds the frame's view (camera x, y, heading = theta + pan, tilt);
# each later one a feature's slow error parts (distance, bearing; N(0, 1) each) and the view
# they were drawn in
MEMORY = np.dtype(
    [(name, np.float64) for name in ("x", "y", "heading", "tilt", "slow_distance", "slow_bearing")]
)
# ``add_noise``'s settings: the model's rate of spurious crossings, the crossing row of the
# first spurious kind, room for line points, the share of line points' errors common to a
# line; how errors last: the objects' slow share of error variance and the view change over
# which it is forgotten, the same for the lines' shared errors, the memory record of object
# row 0; the shape of the noise model's matrix
NOISE_SETTINGS = np.dtype(
    [
        (name, np.float64)
        for name in (
            "crossing_rate",
            "spurious_code",
            "point_room",
            "line_shared",
            "object_slow",
            "object_change",
            "line_slow",
            "line_change",
            "first_object_row",
            "matrix_kinds",
            "matrix_bins",
            "matrix_columns",
        )  # fmt: skip
    ]
)
# what ``add_noise`` writes: the objects (their row, as ``fast_view.FastView`` numbers them)
# and the crossings (their row among the field's crossings, or a spurious kind's); the C
# steps read them by these names
OBJECT = np.dtype(
    [(name, np.float64) for name in ("row", "distance", "bearing", "cut", "foot_in_image")]
)
CROSSING = np.dtype([(name, np.float64) for name in ("x", "y", "kind")])
MAX_SPURIOUS = 20  # spurious crossings in one frame at the most
SPURIOUS_KINDS = ("L", "T", "X")


def random_state(seed: int) -> np.ndarray:
    """A generator state for ``seed`` (four words, never all zero)."""
    return np.random.default_rng(seed).integers(1, 2**63, size=4, dtype=np.uint64)


@kernel
def random_word(state: np.ndarray) -> np.uint64:
    """64 random bits, advancing ``state`` (xoshiro256**: Blackman and Vigna)."""
    s0, s1, s2, s3 = state[0], state[1], state[2], state[3]
    word: np.uint64 = s1 * np.uint64(5)
    word = ((word << np.uint64(7)) | (word >> np.uint64(57))) * np.uint64(9)
    t = s1 << np.uint64(17)
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = (s3 << np.uint64(45)) | (s3 >> np.uint64(19))
    state[0], state[1], state[2], state[3] = s0, s1, s2, s3
    return word


@kernel
def uniform(state: np.ndarray) -> float:
    """A number in [0, 1), advancing ``state``."""
    return (random_word(state) >> np.uint64(11)) * (1.0 / 9007199254740992.0)  # 53 bits


# The ziggurat: 256 layers of equal area V under the half-normal density f(x) = exp(-x^2/2)
# (unnormalised). Layer i >= 1 spans x in [0, x_i] between heights f(x_i) and f(x_i+1); layer
# 0 is the strip [0, R] below f(R) plus the tail beyond R, as wide as V / f(R).
ZIGGURAT_TAIL = 3.6541528853610088  # R = x_1
ZIGGURAT_AREA = 4.92867323399e-3  # V


def ziggurat_table() -> np.ndarray:
    """Rows x_0 .. x_256 (x_256 = 0) and f(x_0) .. f(x_256)."""
    x = np.zeros(257)
    r, v = ZIGGURAT_TAIL, ZIGGURAT_AREA
    x[0], x[1] = v / math.exp(-0.5 * r * r), r
    for i in range(1, 255):
        x[i + 1] = math.sqrt(-2.0 * math.log(math.exp(-0.5 * x[i] * x[i]) + v / x[i]))
    return np.stack((x, np.exp(-0.5 * x * x)))


ZIGGURAT = ziggurat_table()


@kernel
def normal(state: np.ndarray) -> float:
    """An N(0, 1) number. Of one random word, bits 0-7 choose the layer, bit 8 the sign
    and bits 11-63 the point across the layer; that point is under the density at once
    unless it lies past the next layer's edge (1% of draws)."""
    x_edge, height = ZIGGURAT[0], ZIGGURAT[1]
    while True:
        word = random_word(state)
        i = int(word & np.uint64(255))
        sign = float(int((word >> np.uint64(8)) & np.uint64(1)) * 2 - 1)
        x: float = (word >> np.uint64(11)) * (1.0 / 9007199254740992.0) * x_edge[i]
        if x < x_edge[i + 1]:
            return sign * x
        if i == 0:  # the tail beyond R (Marsaglia): exponential proposals
            r = ZIGGURAT_TAIL
            while True:
                a = -math.log(1.0 - uniform(state)) / r
                if -2.0 * math.log(1.0 - uniform(state)) > a * a:
                    return sign * (r + a)
        y = height[i] + uniform(state) * (height[i + 1] - height[i])
        if y < math.exp(-0.5 * x * x):
            return sign * x


@kernel
def distance_bin(edges: np.ndarray, dist: float) -> int:
    """The noise model's bin of a distance (``bisect_left`` of the inner edges)."""
    b = 0
    while b < len(edges) and edges[b] < dist:
        b += 1
    return b


@kernel
def turn(angle: float) -> tuple[float, float]:
    """cos and sin of ``angle``. Bearing errors are small turns: below 0.2 rad the series to
    the tenth power agrees with the library to rounding (1e-15), at a third of its cost."""
    if abs(angle) >= 0.2:
        return math.cos(angle), math.sin(angle)
    a2 = angle * angle
    c = 1.0 - a2 / 2 * (1.0 - a2 / 12 * (1.0 - a2 / 30 * (1.0 - a2 / 56 * (1.0 - a2 / 90))))
    s = angle * (1.0 - a2 / 6 * (1.0 - a2 / 20 * (1.0 - a2 / 42 * (1.0 - a2 / 72))))
    return c, s


@kernel
def recalled(memory: np.ndarray, row: int, change: float, state: np.ndarray) -> tuple[float, float]:
    """The slow parts (distance, bearing; N(0, 1) each) of the error of ``memory`` row
    ``row``, moved on from the view they were last drawn in to the frame's (row 0):
    correlated by exp(-c / change), c the camera's turn and tilt (rad) plus its walk (m)
    between the two views; drawn afresh the first time."""
    view = memory[0]
    last = memory[row]
    c = (
        abs(wrap_angle(view.heading - last.heading))
        + abs(view.tilt - last.tilt)
        + math.hypot(view.x - last.x, view.y - last.y)
    )
    zd, zb = normal(state), normal(state)
    if change > 0.0 and not math.isnan(c):  # (nan: never drawn)
        rho = math.exp(-c / change)
        fresh = math.sqrt(1.0 - rho * rho)
        zd, zb = rho * last.slow_distance + fresh * zd, rho * last.slow_bearing + fresh * zb
    last.x, last.y, last.heading, last.tilt = view.x, view.y, view.heading, view.tilt
    last.slow_distance, last.slow_bearing = zd, zb
    return zd, zb


@kernel
def measured(
    x: float, y: float, errors: np.ndarray, edges: np.ndarray, state: np.ndarray,
    memory: np.ndarray, row: int, slow: float, change: float,
) -> tuple[bool, float, float]:  # fmt: skip
    """Whether a feature at body (x, y) whose kind has ``errors`` (the noise model's rows of
    its kind) is detected, and its noisy distance and bearing (in [-pi, pi)). A ``slow``
    share of the errors' variance is the feature's memory row (``recalled``)."""
    dist = math.hypot(x, y)
    e = errors[distance_bin(edges, dist)]
    if uniform(state) >= e[DETECT]:
        return False, 0.0, 0.0
    z0, z1 = normal(state), normal(state)
    if slow > 0.0:
        zd, zb = recalled(memory, row, change, state)
        keep, own = math.sqrt(slow), math.sqrt(1.0 - slow)
        z0, z1 = keep * zd + own * z0, keep * zb + own * z1
    b = math.atan2(y, x) + e[BEARING_SIGMA] * z1
    b = wrap_angle(b)
    return True, max(dist * (1 + e[BIAS] + e[SIGMA] * z0), 0.0), b


@kernel
def add_noise(
    n_obj: int, objects: np.ndarray, object_kinds: np.ndarray, n_cross: int,
    crossings: np.ndarray, n_pts: int, points: np.ndarray, matrix: np.ndarray,
    edges: np.ndarray, settings: np.ndarray, state: np.ndarray, memory: np.ndarray,
    objects_out: np.ndarray, crossings_out: np.ndarray, points_out: np.ndarray,
) -> tuple[int, int, int]:  # fmt: skip
    """The percepts of a fast view's arrays (``FastView.look_at``: ``objects`` are its
    ``SIGHTING`` records, of which those hidden or not found by their edges are not seen)
    with the model's errors.

    ``object_kinds`` gives the noise kind of each object row (rows past its end are robots;
    floats: it travels in a float table). ``settings`` is a ``NOISE_SETTINGS`` record;
    ``memory`` (``MEMORY`` records) holds the lines' slow errors from record 1, then the
    objects'. Writes ``OBJECT`` and ``CROSSING`` records (a spurious crossing of
    ``SPURIOUS_KINDS[i]`` has the kind ``spurious_code + i``) and line points (``points``
    columns: x, y and the line each is on) as x, y columns. Returns the three counts.
    """
    s = settings[0]
    m_obj = np.int64(0)  # (not a literal: see perception.kernel_tools)
    for i in range(n_obj):
        sighting = objects[i]
        if sighting.hidden or not sighting.edges_seen:
            continue  # the image mode cannot find it
        row = int(sighting.row)
        kind = int(object_kinds[row]) if row < len(object_kinds) else ROBOT_KIND
        seen, d, b = measured(
            sighting.x, sighting.y, matrix[kind], edges, state, memory,
            int(s.first_object_row) + row, s.object_slow, s.object_change,
        )  # fmt: skip
        if seen:
            o = objects_out[m_obj]
            o.row, o.distance, o.bearing = sighting.row, d, b
            o.cut, o.foot_in_image = sighting.cut, sighting.foot_in_image
            m_obj += 1
    m_cross: int | np.integer = np.int64(0)
    for i in range(n_cross):
        x, y = crossings[i, 0], crossings[i, 1]
        seen, d, b = measured(x, y, matrix[CROSSING_KIND], edges, state, memory, 0, 0.0, 0.0)
        if seen:
            c = crossings_out[m_cross]
            c.x, c.y, c.kind = d * math.cos(b), d * math.sin(b), crossings[i, 2]
            m_cross += 1
    m_pts = _line_points(
        n_pts, points, matrix[LINE_POINT_KIND], edges, s.line_shared, s.line_slow, s.line_change,
        state, memory, points_out,
    )  # fmt: skip
    if s.crossing_rate > 0 and m_pts:
        m_cross = _spurious(
            s.crossing_rate, int(s.spurious_code), m_pts, points_out, state, crossings_out,
            m_cross,
        )  # fmt: skip
    return m_obj, m_cross, m_pts  # type: ignore[return-value]  # numba boxes int64 counts as int


@kernel
def _line_points(
    n: int, points: np.ndarray, rows: np.ndarray, edges: np.ndarray, shared: float,
    slow: float, change: float, state: np.ndarray, memory: np.ndarray, out: np.ndarray,
) -> int:  # fmt: skip
    """The detected line points with their errors: a distance error scales the point, a
    bearing error turns it about the camera's foot. ``points`` rows are x, y and the line
    each is on; a ``shared`` share of the distance error's variance is the line's, and of
    that a ``slow`` share is the line's memory row (1 + line: ``recalled``). (Bins by
    squared distance: a hundred square roots less.)"""
    squared_edges = edges * edges
    common, own = math.sqrt(shared), math.sqrt(1.0 - shared)
    lines = 0
    for i in range(n):
        lines = max(lines, int(points[2, i]) + 1)
    line_z = np.empty(lines)  # each line's draw, made when its first point is kept
    line_z[:] = np.nan
    m = 0
    for i in range(n):
        x, y = points[0, i], points[1, i]
        b = distance_bin(squared_edges, x * x + y * y)
        if uniform(state) >= rows[b, DETECT]:
            continue
        line = int(points[2, i])
        if math.isnan(line_z[line]):
            line_z[line] = normal(state)
            if slow > 0.0:
                zd = recalled(memory, 1 + line, change, state)[0]
                line_z[line] = math.sqrt(slow) * zd + math.sqrt(1.0 - slow) * line_z[line]
        z = common * line_z[line] + own * normal(state)
        scale = max(1.0 + rows[b, BIAS] + rows[b, SIGMA] * z, 0.0)
        c, s = turn(rows[b, BEARING_SIGMA] * normal(state))
        c, s = scale * c, scale * s
        out[0, m], out[1, m] = c * x - s * y, s * x + c * y
        m += 1
    return m


@kernel
def _spurious(
    rate: float, code: int, n_pts: int, points: np.ndarray, state: np.ndarray, out: np.ndarray,
    m: int | np.integer,
) -> int | np.integer:  # fmt: skip
    """Append to the crossings ``out[:m]`` those the image mode reports where lines meet by
    chance: a Poisson number of them (at most ``MAX_SPURIOUS``), on line points kept."""
    u = uniform(state)
    count, p = 0, math.exp(-rate)
    total = p
    while u > total and count < MAX_SPURIOUS:
        count += 1
        p *= rate / count
        total += p
    for _ in range(count):
        at = min(int(uniform(state) * n_pts), n_pts - 1)
        kind = min(int(uniform(state) * 3), 2)
        c = out[m]
        c.x, c.y, c.kind = points[0, at], points[1, at], float(code + kind)
        m += 1
    return m
