"""The fast camera mode: percepts straight from the projected scene plus fitted errors."""

from __future__ import annotations

import math

import numpy as np

from perception.camera import Camera, CameraIntrinsics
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
from perception.scene import LANDMARK_KINDS, RobotLook, Scene, scan_planes
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry

_CODE = {kind: i for i, kind in enumerate(KINDS)}


class GeometricPerception:
    """``perceive(frame)`` gives the image mode's percept types without rendering pixels.

    Features are visible exactly when the image mode could see them (same camera, clipping
    and occlusion, line points where the same scan lines cross lines thick enough to find);
    misses and errors are drawn from ``noise`` (by default the model fitted from the image
    mode, ``perception/noise_model.json``). ``seed`` makes runs repeat.
    """

    def __init__(
        self,
        field: FieldGeometry | None = None,
        noise: NoiseModel | None = None,
        seed: int = 0,
        scan_step: int = 4,
        intrinsics: CameraIntrinsics | None = None,
        look: RobotLook | None = None,
    ) -> None:
        self.field = field or FieldGeometry()
        self.noise = noise or default_model()
        self.rng = np.random.default_rng(seed)
        self.intrinsics = intrinsics or CameraIntrinsics()
        self.look = look or RobotLook()
        self.columns = np.arange(scan_step // 2, self.intrinsics.width, scan_step) + 0.5
        self._planes = scan_planes(self.intrinsics, self.columns, None)

    def perceive(self, frame: SensorFrame) -> Percepts:
        scene = Scene(frame, self.field, Camera.from_head(frame.head, self.intrinsics), self.look)
        return self.from_scene(scene, frame.time)

    def from_scene(self, scene: Scene, time: float = 0.0) -> Percepts:
        k = scene.camera.intrinsics
        # goals, posts and beacons need both sides in the image (the image mode finds their
        # edges); their distance is reliable when their foot is in the image
        views = [
            v
            for v in scene.objects()
            if not v.occluded
            and (v.kind not in LANDMARK_KINDS or (v.box[0] >= 0 and v.box[2] <= k.width))
        ]
        cross_xy, cross_rows = scene.crossing_table(occlude=False)
        scan_rows = scene.scan_rows(ROW_STEP)
        lines = scene.line_points(
            self.columns, self.noise.line_min_width_px, False, scan_rows, self._planes
        )
        n_c = len(cross_xy)
        if scene.robot_xy.size and (n_c or len(lines)):  # one occlusion test for both
            free = ~scene.occluded(np.concatenate([cross_xy, lines]), 0.0)
            cross_xy, cross_rows, lines = (
                cross_xy[free[:n_c]],
                cross_rows[free[:n_c]],
                lines[free[n_c:]],
            )
            n_c = len(cross_xy)
        n_o = len(views)
        obj_xy = np.array([(v.x, v.y) for v in views]).reshape(-1, 2)
        xy = np.concatenate([obj_xy, cross_xy, lines])
        codes = np.empty(len(xy), dtype=int)
        codes[:n_o] = [_CODE[v.kind] for v in views]
        codes[n_o : n_o + n_c] = _CODE["crossing"]
        codes[n_o + n_c :] = _CODE["line_point"]
        d, b, seen = self._draw(xy, codes)
        out = Percepts(time=time)
        dl, bl, sl = d[:n_o].tolist(), b[:n_o].tolist(), seen[:n_o].tolist()
        for v, dj, bj, sj in zip(views, dl, bl, sl, strict=True):
            if not sj:
                continue
            if v.kind == "ball":
                out.ball = BallPercept(dj, bj, None if v.cut else dj, dj)
            elif v.kind == "robot":
                out.robots.append(RobotPercept(v.name, dj, bj))
            else:
                out.landmarks.append(LandmarkPercept(v.name, v.kind, dj, bj, v.box[3] <= k.height))
        px, py = d * np.cos(b), d * np.sin(b)
        ck = scene.features.crossing_kinds
        out.crossings = [
            LineCrossing(float(px[j]), float(py[j]), ck[cross_rows[j - n_o]])
            for j in range(n_o, n_o + n_c)
            if seen[j]
        ]
        keep = np.nonzero(seen[n_o + n_c :])[0] + n_o + n_c
        out.line_points = line_points(px[keep].tolist(), py[keep].tolist())
        self._spurious_crossings(out)
        return out

    def _spurious_crossings(self, out: Percepts) -> None:
        """The image mode also reports crossings that are none (lines meeting by chance):
        as many per frame as the fit measured, on line points seen."""
        rate = self.noise.false_rates.get("crossing", 0.0)
        if rate <= 0 or not out.line_points:
            return
        for _ in range(int(self.rng.poisson(rate))):
            p = out.line_points[int(self.rng.integers(len(out.line_points)))]
            out.crossings.append(LineCrossing(p.x, p.y, str(self.rng.choice(("L", "T", "X")))))

    def _draw(self, xy: np.ndarray, codes: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Noisy distances, bearings and a detected mask for body points of percept kinds."""
        n = len(xy)
        dist = np.hypot(xy[:, 0], xy[:, 1])
        row = self.noise.matrix[codes, self.noise.bin_of(dist)]  # (N, 4)
        r = self.rng.random(n)
        z = self.rng.standard_normal((2, n))
        d = np.maximum(dist * (1 + row[:, 1] + row[:, 2] * z[0]), 0.0)
        b = np.arctan2(xy[:, 1], xy[:, 0]) + row[:, 3] * z[1]
        b = (b + math.pi) % (2 * math.pi) - math.pi
        return d, b, r < row[:, 0]
