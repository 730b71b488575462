"""The fast camera mode: percepts straight from the projected scene plus fitted errors."""

from __future__ import annotations

import dataclasses

import numpy as np

from perception.camera import CameraIntrinsics
from perception.geometric.errors import (
    MAX_SPURIOUS,
    MEMORY_COLUMNS,
    SPURIOUS_KINDS,
    VIEW_HEADING,
    VIEW_TILT,
    VIEW_X,
    VIEW_Y,
    add_noise,
    random_state,
)
from perception.geometric.noise import KINDS, NoiseModel, default_model
from perception.image.scanlines import ROW_STEP
from perception.jit import kernel
from perception.kernel_tools import pack, put_rows, unpack
from perception.percepts import (
    BallPercept,
    LandmarkPercept,
    LineCrossing,
    LinePoints,
    Percepts,
    RobotPercept,
)
from perception.visibility.fast_view import (
    COLUMNS,
    CROSSINGS,
    FIRST_ROBOT_NUMBER,
    GOAL_POSTS,
    LANDMARKS,
    NUMBERS,
    PAN,
    PX,
    PY,
    SEGMENTS,
    THETA,
    TILT,
    FastView,
    camera_error,
    look,
)
from perception.visibility.scene import RobotLook
from perception.visibility.view_lines import ScanGrid
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry

try:  # the frame's steps around the kernel in C, when built (perception/geometric/percept_glue.c)
    from perception.geometric import _percept_glue
except ImportError:  # no C compiler at install: the same steps in Python, slower
    _percept_glue = None

# the percept classes the C steps make, each with its fields in the order they give them
PERCEPT_FIELDS = tuple(
    (c, c.__slots__ if c is LinePoints else tuple(f.name for f in dataclasses.fields(c)))
    for c in (BallPercept, LandmarkPercept, RobotPercept, LineCrossing, LinePoints, Percepts)
)


class GeometricPerception:
    """``perceive(frame)`` gives the image mode's percept types without rendering pixels.

    Features are visible exactly when the image mode could see them (same camera, clipping
    and occlusion, line points where the same scan lines cross lines thick enough to find;
    ``perception.visibility.fast_view`` works that out); misses and errors are drawn from
    ``noise`` (by default the model fitted from the image mode,
    ``perception/geometric/noise_model.json``;
    ``perception.geometric.errors`` draws them). ``seed`` makes runs repeat. ``scan_step`` and
    ``row_step`` space the scan columns and rows (the image mode scans every 4th column and
    every 6th row); sparser scans give fewer line points in less time.

    With ``lasting_errors`` a fitted slow share of each object's and each field line's error
    is kept from frame to frame and forgotten as the view changes
    (``NoiseModel.object_persistence`` and ``line_persistence``), as the image mode's errors
    last. It is off by default: the world models are tuned on errors drawn afresh, and their
    team ball does worse with lasting ones (see the README).
    """

    def __init__(
        self,
        field: FieldGeometry | None = None,
        noise: NoiseModel | None = None,
        seed: int = 0,
        scan_step: int = 4,
        intrinsics: CameraIntrinsics | None = None,
        look: RobotLook | None = None,
        row_step: int = ROW_STEP,
        lasting_errors: bool = False,
    ) -> None:
        self.field = field or FieldGeometry()
        self.noise = noise or default_model()
        self.intrinsics = intrinsics or CameraIntrinsics()
        self.look = look or RobotLook()
        self.lasting_errors = lasting_errors
        if isinstance(scan_step, bool) or not isinstance(scan_step, int) or scan_step < 1:
            raise ValueError(f"scan_step={scan_step!r}: need a whole number of pixels >= 1")
        self.columns = np.arange(scan_step // 2, self.intrinsics.width, scan_step) + 0.5
        grid = ScanGrid(tuple(self.columns.tolist()), row_step, self.noise.line_min_width_px)
        self.view = view = FastView(self.field, self.intrinsics, self.look, grid)
        self._state = random_state(seed)
        # noise kinds of the object rows before the robots: the ball, then the landmarks
        object_kinds = [KINDS.index("ball")] + [KINDS.index(kind) for kind, _ in view.landmarks]
        matrix = np.asarray(self.noise.matrix, dtype=float)
        settings = (
            float(self.noise.false_rates.get("crossing", 0.0)),  # CROSSING_RATE
            len(view.crossing_kinds),  # SPURIOUS_CODE
            view.points.shape[1],  # POINT_ROOM
            self.noise.line_point_shared,  # LINE_SHARED
            # RECALL: view_noise.OBJECT_SLOW ... (slow shares of 0: no memory is kept)
            self.noise.object_persistence.slow if lasting_errors else 0.0,
            self.noise.object_persistence.view_change,
            self.noise.line_persistence.slow if lasting_errors else 0.0,
            self.noise.line_persistence.view_change,
            1 + view.line_count,  # FIRST_OBJECT_ROW
            *matrix.shape,  # MATRIX_SHAPE
        )
        self._tables = pack(
            (*view.tables, object_kinds, matrix.reshape(len(matrix), -1),
             self.noise.bins[1:-1], settings)
        )  # fmt: skip
        self._frame_numbers, self._first_robot = view.frame_numbers, view.first_robot
        self._marks = [None] + [(name, kind) for kind, name in view.landmarks]
        self._crossing_kinds = (*view.crossing_kinds, *SPURIOUS_KINDS)
        self._fixed_room = 3 * (len(view.crossings) + MAX_SPURIOUS) + 2 * view.points.shape[1]
        # the errors' memory (``view_noise.VIEW_X`` ...): the frame's view, then the lines'
        # and the object rows' slow error parts, none drawn yet
        self._memory = np.full((1 + view.line_count, MEMORY_COLUMNS), np.nan)
        self._grow(16)

    def _prepared_camera(self) -> object:
        """``_percept_glue.perceive``'s camera: the kernel's entry point, its arrays and what
        the percepts are made of (see perception/geometric/percept_glue.c), checked once."""
        from perception.geometric.glue import ADDRESS  # (compiled on its first import)

        context = (self._marks, self._first_robot, self._crossing_kinds, *PERCEPT_FIELDS)
        arrays = (self._numbers, self._tables, self._state, self._memory, self._out)
        return _percept_glue.prepare(ADDRESS, *arrays, context)

    def _grow(self, n_robots: int) -> None:
        """Room in the output array and the memory for frames of up to ``n_robots`` robots."""
        self._numbers_room = FIRST_ROBOT_NUMBER + 3 * n_robots  # of ``FastView.frame_numbers``
        self._numbers = np.empty(self._numbers_room)  # (the C steps write them here)
        objects = self.view.first_robot + n_robots
        self._out = np.empty(5 * objects + self._fixed_room)
        more = 1 + self.view.line_count + objects - len(self._memory)
        self._memory = np.concatenate([self._memory, np.full((more, MEMORY_COLUMNS), np.nan)])
        self._glue_camera = None if _percept_glue is None else self._prepared_camera()

    def perceive(self, frame: SensorFrame) -> Percepts:
        camera = self._glue_camera
        if camera is None:
            return self.perceive_in_python(frame)
        percepts = _percept_glue.perceive(frame, camera)
        if type(percepts) is Percepts:
            return percepts
        if percepts is None:
            camera_error(frame, self.intrinsics)
        self._grow(percepts)  # the number of robots to make room for
        return self.perceive(frame)

    def perceive_in_python(self, frame: SensorFrame) -> Percepts:
        """``perceive``'s steps in Python: the reference for ``perception.geometric._percept_glue``,
        and what runs when it was not built (between image frames, 1.7 times the time)."""
        numbers = self._frame_numbers(frame)
        if len(numbers) > self._numbers_room:
            self._grow((len(numbers) - FIRST_ROBOT_NUMBER) // 3)
        n_obj, n_cross, n_pts = _percepts(
            numbers, self._tables, self._state, self._memory, self._out
        )
        if n_obj == -1:
            camera_error(frame, self.intrinsics)
        if n_obj < 0:
            raise RuntimeError("perception.geometric.fast_camera: the output array is too short")
        at_cross = 5 * n_obj
        at_pts = at_cross + 3 * n_cross
        vals = self._out[: at_pts + 2 * n_pts].tolist()
        ball, landmarks, robots = None, [], []
        marks, first_robot = self._marks, self._first_robot
        for i in range(0, at_cross, 5):
            row, d, b, cut, foot = vals[i : i + 5]
            if row == 0:
                ball = BallPercept(d, b, None if cut else d, d)
            elif row < first_robot:
                name, kind = marks[int(row)]
                landmarks.append(LandmarkPercept(name, kind, d, b, foot > 0))
            else:
                team = frame.robots[int(row) - first_robot].id.team
                robots.append(RobotPercept(team, d, b))
        crossings = []
        if n_cross:  # (most frames have none)
            kinds = self._crossing_kinds
            crossings = [
                LineCrossing(vals[i], vals[i + 1], kinds[int(vals[i + 2])])
                for i in range(at_cross, at_pts, 3)
            ]
        at_ys = at_pts + n_pts
        points = LinePoints(vals[at_pts:at_ys], vals[at_ys:]) if n_pts else []
        # every field given: no default factories to call
        return Percepts(frame.time, ball, landmarks, points, crossings, robots, [])


# ``_percepts``'s tables after the view's (``fast_view.NUMBERS`` and on)
OBJECT_KINDS, MATRIX, EDGES, SETTINGS = range(6, 10)
# ``SETTINGS``: the model's rate of spurious crossings, the crossing row of the first
# spurious kind, room for line points, the share of line points' errors common to a line,
# how errors last (``view_noise.add_noise``'s five ``recall`` numbers), the noise matrix's
# shape
CROSSING_RATE, SPURIOUS_CODE, POINT_ROOM, LINE_SHARED, RECALL = range(5)
MATRIX_SHAPE = RECALL + 5


@kernel
def _percepts(
    frame: np.ndarray, tables: np.ndarray, state: np.ndarray, memory: np.ndarray,
    out: np.ndarray,
) -> tuple[int, int, int]:  # fmt: skip
    """``fast_view.look`` of a frame (``fast_view.FrameNumbers``), then
    ``view_noise.add_noise`` on what it saw: one kernel call a frame (-1 objects: a camera
    ``fast_view.camera_ok`` refuses). ``tables`` packs (``kernel_tools.pack``) the
    view's tables and the noise model's; ``memory`` keeps the slow parts of the errors
    (``view_noise.recalled``), its row 0 the frame's view. Writes into ``out`` the objects
    (row, distance, bearing, cut, foot in image), the crossings (x, y, kind row), the line
    points' x, then their y; returns their counts (-2 objects: ``out`` is too short for
    them)."""
    t = np.int64(0)  # table numbers t + i are no literals: one compiled unpack for all
    settings = unpack(tables, t + SETTINGS)[0]
    s = MATRIX_SHAPE
    matrix = unpack(tables, t + MATRIX).reshape(
        (int(settings[s]), int(settings[s + 1]), int(settings[s + 2]))
    )
    landmarks, crossings = unpack(tables, t + LANDMARKS), unpack(tables, t + CROSSINGS)
    objects = np.empty((1 + len(landmarks) + (len(frame) - FIRST_ROBOT_NUMBER) // 3, 5))
    seen_crossings = np.empty((len(crossings), 3))
    points = np.empty((3, int(settings[POINT_ROOM])))
    goal_posts, segments = unpack(tables, t + GOAL_POSTS), unpack(tables, t + SEGMENTS)
    n_obj, n_cross, n_pts = look(
        frame, unpack(tables, t + NUMBERS)[0], landmarks, goal_posts, crossings, segments,
        unpack(tables, t + COLUMNS)[0], objects, seen_crossings, points,
    )  # fmt: skip
    if n_obj < 0:
        return n_obj, n_cross, n_pts
    view = memory[0]
    view[VIEW_X], view[VIEW_Y] = frame[PX], frame[PY]
    view[VIEW_HEADING], view[VIEW_TILT] = frame[THETA] + frame[PAN], frame[TILT]
    objects_out = np.empty((n_obj, 5))
    crossings_out = np.empty((n_cross + MAX_SPURIOUS, 3))
    points_out = np.empty((2, n_pts))
    m_obj, m_cross, m_pts = add_noise(
        n_obj, objects, unpack(tables, t + OBJECT_KINDS)[0], n_cross, seen_crossings, n_pts,
        points, matrix, unpack(tables, t + EDGES)[0], settings[CROSSING_RATE],
        int(settings[SPURIOUS_CODE]), settings[LINE_SHARED], settings[RECALL : RECALL + 5],
        state, memory, objects_out, crossings_out, points_out,
    )  # fmt: skip
    if 5 * m_obj + 3 * m_cross + 2 * m_pts > len(out):
        return -2, 0, 0  # (the callers size ``out`` for this never to happen)
    at = put_rows(out, t, objects_out, m_obj, t + 5)
    at = put_rows(out, at, crossings_out, m_cross, t + 3)
    put_rows(out, at, points_out, t + 2, m_pts)
    return m_obj, m_cross, m_pts
