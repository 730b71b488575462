"""The fast camera mode: percepts straight from what the camera sees, plus fitted errors."""

from __future__ import annotations

import numpy as np

from perception.camera import CameraIntrinsics
from perception.geometric import glue
from perception.geometric.errors import (
    CROSSING,
    MAX_SPURIOUS,
    MEMORY,
    NOISE_SETTINGS,
    OBJECT,
    SPURIOUS_KINDS,
    random_state,
)
from perception.geometric.noise import KINDS, NoiseModel, default_model
from perception.image.scanlines import ROW_STEP
from perception.kernel_tools import pack
from perception.percepts import Percepts
from perception.visibility.fast_view import (
    FRAME,
    ROBOT,
    FastView,
    camera_error,
)
from perception.visibility.features import RobotLook
from perception.visibility.view_lines import ScanGrid
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry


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

    With ``lasting_errors`` (the default) a fitted slow share of each object's and each field
    line's error is kept from frame to frame and forgotten as the view changes
    (``NoiseModel.object_persistence`` and ``line_persistence``), as the image mode's errors
    last; ``lasting_errors=False`` draws every frame's errors afresh.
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
        lasting_errors: bool = True,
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
        noise = self.noise
        self._settings = np.array(
            [(
                float(noise.false_rates.get("crossing", 0.0)),  # crossing_rate
                len(view.crossing_kinds),  # spurious_code
                view.points.shape[1],  # point_room
                noise.line_point_shared,
                # slow shares of 0: no memory is kept
                noise.object_persistence.slow if lasting_errors else 0.0,
                noise.object_persistence.view_change,
                noise.line_persistence.slow if lasting_errors else 0.0,
                noise.line_persistence.view_change,
                1 + view.line_count,  # first_object_row
                *matrix.shape,
            )],
            dtype=NOISE_SETTINGS,
        )  # fmt: skip
        self._tables = pack(
            (*view.tables, object_kinds, matrix.reshape(len(matrix), -1), noise.bins[1:-1])
        )
        self._marks = [None] + [(name, kind) for kind, name in view.landmarks]
        self._crossing_kinds = (*view.crossing_kinds, *SPURIOUS_KINDS)
        self._crossings = np.empty(len(view.crossings) + MAX_SPURIOUS, CROSSING)
        self._points = np.empty((2, view.points.shape[1]))
        # the errors' memory: the frame's view, then the lines' and the object rows' slow
        # error parts, none drawn yet
        self._memory = np.full(1 + view.line_count, np.nan, MEMORY)
        self._frame = np.empty(1, FRAME)  # (the C steps write the frame's record here)
        self._grow(16)

    def _grow(self, n_robots: int) -> None:
        """Room in the records and the memory for frames of up to ``n_robots`` robots."""
        self._robots = np.empty(n_robots, ROBOT)  # (the C steps write them here)
        objects = self.view.first_robot + n_robots
        self._objects = np.empty(objects, OBJECT)
        more = 1 + self.view.line_count + objects - len(self._memory)
        self._memory = np.concatenate([self._memory, np.full(more, np.nan, MEMORY)])
        arrays = (
            self._frame, self._robots, self.view.settings, self._tables, self._settings,
            self._state, self._memory, self._objects, self._crossings, self._points,
        )  # fmt: skip
        self._camera = glue.prepare(
            arrays, self._marks, self.view.first_robot, self._crossing_kinds
        )

    def perceive(self, frame: SensorFrame) -> Percepts:
        """The percepts of one frame: ``glue.perceive`` reads the frame's records, runs the
        kernel ``frame.frame_percepts`` and makes the percepts of what it wrote (the
        ``BallPercept`` in ``percept_glue.c``'s ``add_object``)."""
        percepts = glue.perceive(frame, self._camera)
        if isinstance(percepts, Percepts):
            return percepts
        if percepts is None:
            camera_error(frame, self.intrinsics)
        self._grow(percepts)  # the number of robots to make room for
        return self.perceive(frame)
