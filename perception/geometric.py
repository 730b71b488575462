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
from perception.scene import RobotLook, Scene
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
        self.columns = np.arange(scan_step / 2, self.intrinsics.width, scan_step, dtype=float)

    def perceive(self, frame: SensorFrame) -> Percepts:
        scene = Scene(frame, self.field, Camera.from_head(frame.head, self.intrinsics), self.look)
        return self.from_scene(scene, frame.time)

    def from_scene(self, scene: Scene, time: float = 0.0) -> Percepts:
        t = scene.table()
        box, width, height = t["box"], scene.camera.intrinsics.width, scene.camera.intrinsics.height
        seen = t["show"] & ~t["hidden"]
        # goals, posts and beacons need both sides in the image (the image mode finds their
        # edges); their distance is reliable when their foot is in the image
        n_l = len(scene.features.landmarks)
        marks = slice(1, 1 + n_l)
        seen[marks] &= (box[marks, 0] >= 0) & (box[marks, 2] <= width)
        rows = np.nonzero(seen)[0]
        kinds, names = scene.kinds(), scene.names()
        cross_xy, cross_rows = scene.crossing_table(occlude=False)
        scan_rows = scene.scan_rows(ROW_STEP)
        lines = scene.line_points(self.columns, self.noise.line_min_width_px, False, scan_rows)
        if scene.robot_xy.size and (len(cross_xy) or len(lines)):  # one occlusion test for both
            n_c = len(cross_xy)
            free = ~scene.occluded(np.concatenate([cross_xy, lines]), 0.0)
            cross_xy, cross_rows, lines = (
                cross_xy[free[:n_c]],
                cross_rows[free[:n_c]],
                lines[free[n_c:]],
            )
        n_o, n_c = len(rows), len(cross_rows)
        xy = np.concatenate([t["xy"][rows], cross_xy, lines])
        codes = np.concatenate(
            [
                [_CODE[kinds[i]] for i in rows],
                np.full(n_c, _CODE["crossing"]),
                np.full(len(lines), _CODE["line_point"]),
            ]
        ).astype(int)
        d, b, seen = self._draw(xy, codes)
        foot_cut = box[:, 3] > height
        out = Percepts(time=time)
        ck = scene.features.crossing_kinds
        cut = t["cut"]
        for j in np.nonzero(seen[:n_o])[0]:
            i, kind = rows[j], kinds[rows[j]]
            dj, bj = float(d[j]), float(b[j])
            if kind == "ball":
                out.ball = BallPercept(dj, bj, None if cut[i] else dj, dj)
            elif kind == "robot":
                out.robots.append(RobotPercept(names[i], dj, bj))
            else:
                reliable = not bool(foot_cut[i])
                out.landmarks.append(LandmarkPercept(names[i], kind, dj, bj, reliable))
        px, py = d * np.cos(b), d * np.sin(b)
        out.crossings = [
            LineCrossing(float(px[j]), float(py[j]), ck[cross_rows[j - n_o]])
            for j in range(n_o, n_o + n_c)
            if seen[j]
        ]
        keep = np.nonzero(seen[n_o + n_c :])[0] + n_o + n_c
        out.line_points = line_points(px[keep].tolist(), py[keep].tolist())
        return out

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
