"""The fast camera mode: percepts straight from the projected scene plus fitted errors."""

from __future__ import annotations

import math
from bisect import bisect_left

import numpy as np

from perception.camera import CameraIntrinsics
from perception.fast_view import FastView
from perception.noise import KINDS, NoiseModel, default_model
from perception.percepts import (
    BallPercept,
    LandmarkPercept,
    LineCrossing,
    LinePoint,
    Percepts,
    RobotPercept,
    line_points,
)
from perception.scanlines import ROW_STEP
from perception.scene import RobotLook
from perception.view_lines import ScanGrid
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry


class GeometricPerception:
    """``perceive(frame)`` gives the image mode's percept types without rendering pixels.

    Features are visible exactly when the image mode could see them (same camera, clipping
    and occlusion, line points where the same scan lines cross lines thick enough to find;
    ``perception.fast_view`` works that out); misses and errors are drawn from ``noise`` (by
    default the model fitted from the image mode, ``perception/noise_model.json``). ``seed``
    makes runs repeat. ``scan_step`` and ``row_step`` space the scan columns and rows (the
    image mode scans every 4th column and every 6th row); sparser scans give fewer line points
    in less time.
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
        self.rng = np.random.default_rng(seed)
        self.intrinsics = intrinsics or CameraIntrinsics()
        self.look = look or RobotLook()
        self.columns = np.arange(scan_step // 2, self.intrinsics.width, scan_step) + 0.5
        grid = ScanGrid(tuple(self.columns.tolist()), row_step, self.noise.line_min_width_px)
        self.view = FastView(self.field, self.intrinsics, self.look, grid)
        self._edges = list(self.noise.bins[1:-1])
        self._rows = {kind: self.noise.matrix[i].tolist() for i, kind in enumerate(KINDS)}
        self._line_rows = self.noise.matrix[KINDS.index("line_point")]
        self._draws = _Draws(self.rng)

    def perceive(self, frame: SensorFrame) -> Percepts:
        seen = self.view.view(frame)
        out = Percepts(time=frame.time)
        for o in seen.objects:
            hit = self._draw(o.kind, o.x, o.y)
            if hit is None:
                continue
            d, b = hit
            if o.kind == "ball":
                out.ball = BallPercept(d, b, None if o.cut else d, d)
            elif o.kind == "robot":
                out.robots.append(RobotPercept(o.name, d, b))
            else:
                out.landmarks.append(LandmarkPercept(o.name, o.kind, d, b, o.foot_in_image))
        for x, y, kind in seen.crossings:
            hit = self._draw("crossing", x, y)
            if hit is not None:
                d, b = hit
                out.crossings.append(LineCrossing(d * math.cos(b), d * math.sin(b), kind))
        if seen.line_x:
            out.line_points = self._line_points(seen.line_x, seen.line_y)
        self._spurious_crossings(out)
        return out

    def _draw(self, kind: str, x: float, y: float) -> tuple[float, float] | None:
        """A detected feature's noisy distance and bearing, or None when it is missed."""
        dist = math.hypot(x, y)
        detect, bias, sigma, bearing_sigma = self._rows[kind][bisect_left(self._edges, dist)]
        u, z0, z1 = self._draws.take3()
        if u >= detect:
            return None
        b = math.atan2(y, x) + bearing_sigma * z1
        b = (b + math.pi) % (2 * math.pi) - math.pi
        return max(dist * (1 + bias + sigma * z0), 0.0), b

    def _line_points(self, xs: list[float], ys: list[float]) -> list[LinePoint]:
        """Detected line points with their errors, all at once: a frame has about a hundred.

        A distance error scales the point, a bearing error turns it about the camera's foot:
        with the point as the complex number x + iy, both are one product.
        """
        p = np.array(xs) + 1j * np.array(ys)
        row = self._line_rows[np.searchsorted(self._edges, np.abs(p))]  # (n, 4)
        u, z0, z1 = self._draws.arrays(len(xs))
        scale = np.maximum(1.0 + row[:, 1] + row[:, 2] * z0, 0.0)
        p = (p * (scale * np.exp(1j * row[:, 3] * z1)))[u < row[:, 0]]
        return line_points(p.real.tolist(), p.imag.tolist())

    def _spurious_crossings(self, out: Percepts) -> None:
        """The image mode also reports crossings that are none (lines meeting by chance):
        as many per frame as the fit measured (Poisson), on line points seen."""
        rate = self.noise.false_rates.get("crossing", 0.0)
        if rate <= 0 or not out.line_points:
            return
        # the Poisson count by inversion of one uniform number
        u, _, _ = self._draws.take3()
        count, p = 0, math.exp(-rate)
        total = p
        while u > total and count < 20:
            count += 1
            p *= rate / count
            total += p
        points = out.line_points
        for _ in range(count):
            at = points[min(int(self._draws.take3()[0] * len(points)), len(points) - 1)]
            kind = ("L", "T", "X")[min(int(self._draws.take3()[0] * 3), 2)]
            out.crossings.append(LineCrossing(at.x, at.y, kind))


class _Draws:
    """Uniform and normal random numbers drawn in blocks: one generator call per block
    instead of several per frame (each call costs more than the numbers)."""

    def __init__(self, rng: np.random.Generator, block: int = 4096) -> None:
        self.rng, self.block = rng, block
        self._fill(block)

    def _fill(self, n: int) -> None:
        self._u = self.rng.random(n)
        self._z = self.rng.standard_normal((2, n))
        self._ul, self._z0l, self._z1l = self._u.tolist(), *self._z.tolist()
        self._at = 0

    def take3(self) -> tuple[float, float, float]:
        """One uniform and two normal numbers."""
        if self._at >= len(self._ul):
            self._fill(self.block)
        i = self._at
        self._at = i + 1
        return self._ul[i], self._z0l[i], self._z1l[i]

    def arrays(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``n`` uniform and twice ``n`` normal numbers as arrays."""
        if self._at + n > len(self._ul):
            self._fill(max(self.block, n))
        i = self._at
        self._at = i + n
        return self._u[i : i + n], self._z[0, i : i + n], self._z[1, i : i + n]
