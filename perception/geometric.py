"""The fast camera mode: percepts straight from the projected scene plus fitted errors."""

from __future__ import annotations

import numpy as np

from perception.camera import CameraIntrinsics
from perception.fast_view import KERNELS, FastView, look
from perception.jit import kernel
from perception.kernel_cache import forget_stale
from perception.noise import KINDS, NoiseModel, default_model
from perception.percepts import (
    BallPercept,
    LandmarkPercept,
    LineCrossing,
    Percepts,
    RobotPercept,
    line_points,
)
from perception.scanlines import ROW_STEP
from perception.scene import RobotLook
from perception.view_lines import ScanGrid
from perception.view_noise import MAX_SPURIOUS, SPURIOUS_KINDS, add_noise, random_state
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry

forget_stale("geometric", (*KERNELS, "view_noise", "geometric"))


class GeometricPerception:
    """``perceive(frame)`` gives the image mode's percept types without rendering pixels.

    Features are visible exactly when the image mode could see them (same camera, clipping
    and occlusion, line points where the same scan lines cross lines thick enough to find;
    ``perception.fast_view`` works that out); misses and errors are drawn from ``noise`` (by
    default the model fitted from the image mode, ``perception/noise_model.json``;
    ``perception.view_noise`` draws them). ``seed`` makes runs repeat. ``scan_step`` and
    ``row_step`` space the scan columns and rows (the image mode scans every 4th column and
    every 6th row); sparser scans give fewer line points in less time.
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
    ) -> None:
        self.field = field or FieldGeometry()
        self.noise = noise or default_model()
        self.intrinsics = intrinsics or CameraIntrinsics()
        self.look = look or RobotLook()
        if isinstance(scan_step, bool) or not isinstance(scan_step, int) or scan_step < 1:
            raise ValueError(f"scan_step={scan_step!r}: need a whole number of pixels >= 1")
        self.columns = np.arange(scan_step // 2, self.intrinsics.width, scan_step) + 0.5
        grid = ScanGrid(tuple(self.columns.tolist()), row_step, self.noise.line_min_width_px)
        self.view = view = FastView(self.field, self.intrinsics, self.look, grid)
        self._state = random_state(seed)
        self._matrix = np.ascontiguousarray(self.noise.matrix, dtype=float)
        self._edges = np.asarray(self.noise.bins[1:-1], dtype=float)
        self._crossing_rate = float(self.noise.false_rates.get("crossing", 0.0))
        # noise kinds of the object rows before the robots: the ball, then the landmarks
        self._object_kinds = np.array(
            [KINDS.index("ball")] + [KINDS.index(kind) for kind, _ in view.landmarks]
        )
        self._crossing_kinds = (*view.crossing_kinds, *SPURIOUS_KINDS)
        self._crossings = np.empty((len(view.crossings) + MAX_SPURIOUS, 3))
        self._points = np.empty_like(view.points)
        self._objects = np.empty((0, 5))
        self._noise = (
            self._object_kinds, self._matrix, self._edges, self._crossing_rate,
            len(view.crossing_kinds), self._state,
        )  # fmt: skip

    def perceive(self, frame: SensorFrame) -> Percepts:
        view = self.view
        args = view.frame_args(frame)
        if len(self._objects) < len(view.objects):
            self._objects = np.empty_like(view.objects)
        n_obj, n_cross, n_pts = _percepts(
            *self._noise, self._objects, self._crossings, self._points,
            *args, *view.tables, view.objects, view.crossings, view.points,
        )  # fmt: skip
        ball, landmarks, robots = None, [], []
        first_robot = view.first_robot
        for row, d, b, cut, foot in self._objects[:n_obj].tolist():
            if row == 0:
                ball = BallPercept(d, b, None if cut else d, d)
            elif row < first_robot:
                kind, name = view.landmarks[int(row) - 1]
                landmarks.append(LandmarkPercept(name, kind, d, b, foot > 0))
            else:
                team = frame.robots[int(row) - first_robot].id.team
                robots.append(RobotPercept(team, d, b))
        kinds = self._crossing_kinds
        crossings = [
            LineCrossing(x, y, kinds[int(i)]) for x, y, i in self._crossings[:n_cross].tolist()
        ]
        points = line_points(*self._points[:, :n_pts].tolist()) if n_pts else []
        # every field given: no default factories to call
        return Percepts(frame.time, ball, landmarks, points, crossings, robots, [])


@kernel
def _percepts(
    object_kinds: np.ndarray, matrix: np.ndarray, edges: np.ndarray, crossing_rate: float,
    spurious_code: int, state: np.ndarray, objects_out: np.ndarray,
    crossings_out: np.ndarray, points_out: np.ndarray, *view: object,
) -> tuple[int, int, int]:  # fmt: skip
    """``fast_view.look(*view)``, then ``view_noise.add_noise`` on what it saw (the last
    three of ``view``): one kernel call a frame."""
    n_obj, n_cross, n_pts = look(*view)
    return add_noise(
        n_obj, view[-3], object_kinds, n_cross, view[-2], n_pts, view[-1], matrix, edges,
        crossing_rate, spurious_code, state, objects_out, crossings_out, points_out,
    )  # fmt: skip
