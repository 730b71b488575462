"""A pinhole camera on the robot's head: projection, clipping, horizon and back-projection.

Frames: the body frame has x forward, y left, z up with its origin on the ground below the
robot's centre. The camera sits at ``(0, 0, height)``; pan turns it to the left about z, tilt
turns it down, roll turns the image clockwise about the optical axis. Image coordinates are
continuous pixels: u to the right, v down, ``(0, 0)`` the top-left corner of the first pixel.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np

from perception.jit import kernel
from sim2d.controller import HeadState

ERS7_WIDTH = 208
ERS7_HEIGHT = 160
ERS7_HFOV = math.radians(56.9)
ERS7_VFOV = math.radians(45.2)


class CameraError(ValueError):
    """An impossible camera parameter; the message names the field and its value."""


@dataclass(frozen=True)
class CameraIntrinsics:
    width: int = ERS7_WIDTH
    height: int = ERS7_HEIGHT
    hfov: float = ERS7_HFOV  # radians
    vfov: float = ERS7_VFOV
    # focal lengths and image centre in pixels, computed once (read many times per frame)
    fx: float = field(init=False, repr=False, compare=False)
    fy: float = field(init=False, repr=False, compare=False)
    cx: float = field(init=False, repr=False, compare=False)
    cy: float = field(init=False, repr=False, compare=False)
    # fx, fy, cx, cy, width, height: the intrinsics as compiled kernels take them
    vector: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < 8 or value > 4096:
                raise CameraError(f"camera {name}={value!r}: expected an integer in 8..4096 px")
        for name in ("hfov", "vfov"):
            value = getattr(self, name)
            if not (isinstance(value, float | int) and 0.01 < value < math.pi - 0.01):
                raise CameraError(
                    f"camera {name}={value!r} rad: a field of view must lie in (0, pi)"
                )
        object.__setattr__(self, "fx", self.width / 2 / math.tan(self.hfov / 2))
        object.__setattr__(self, "fy", self.height / 2 / math.tan(self.vfov / 2))
        object.__setattr__(self, "cx", self.width / 2)
        object.__setattr__(self, "cy", self.height / 2)
        vector = np.array([self.fx, self.fy, self.cx, self.cy, self.width, self.height], float)
        vector.flags.writeable = False
        object.__setattr__(self, "vector", vector)


ERS7 = CameraIntrinsics()
MAX_CAMERA_HEIGHT = 3.0
NEAR = 0.01  # metres in front of the lens; points nearer are clipped


@kernel
def pinhole(focal: float, centre: float, offset: float, depth: float) -> float:
    """The pinhole projection along one image axis: the image coordinate (pixels) of a point
    ``offset`` right of (or below) the optical axis at ``depth`` in front of the lens, for a
    focal length and image centre in pixels (``CameraIntrinsics.fx`` and ``cx``, or ``fy``
    and ``cy``). Compiled for kernels; ``_pinhole``, the same function uncompiled, for
    arrays and single points here."""
    return centre + focal * offset / depth


_pinhole: Callable[..., Any] = getattr(pinhole, "py_func", pinhole)


@dataclass(frozen=True)
class Camera:
    """The camera of one image: intrinsics plus the head pose (``HeadState`` values)."""

    height: float
    pan: float = 0.0
    tilt: float = 0.0
    roll: float = 0.0
    intrinsics: CameraIntrinsics = field(default_factory=lambda: ERS7)

    def __post_init__(self) -> None:
        h = self.height
        if not (isinstance(h, REAL) and math.isfinite(h) and 0.0 < h <= MAX_CAMERA_HEIGHT):
            raise CameraError(
                f"camera_height={h!r} m: must be above the ground and at most {MAX_CAMERA_HEIGHT}"
            )
        _check_angle("pan", self.pan, math.pi)
        _check_angle("tilt", self.tilt, math.pi / 2)
        _check_angle("roll", self.roll, math.pi / 2)
        rows = _rotation_rows(self.pan, self.tilt, self.roll)
        object.__setattr__(self, "_rows", rows)
        object.__setattr__(self, "_rotation", np.array(rows))

    @classmethod
    def from_head(cls, head: HeadState, intrinsics: CameraIntrinsics | None = None) -> Camera:
        """The camera of a ``sim2d.controller.HeadState`` (pan, tilt, camera height)."""
        return cls(
            height=head.camera_height, pan=head.pan, tilt=head.tilt, intrinsics=intrinsics or ERS7
        )

    @property
    def rotation(self) -> np.ndarray:
        """Rows: the camera's right, down and forward axes in body coordinates."""
        # set in __post_init__ outside the dataclass fields, so unknown to mypy
        return cast(np.ndarray, self._rotation)  # type: ignore[attr-defined]

    @property
    def position(self) -> np.ndarray:
        return np.array([0.0, 0.0, self.height])

    # -- projection ---------------------------------------------------------------------------

    def to_camera(self, points: np.ndarray) -> np.ndarray:
        """Body points (..., 3) to camera coordinates (right, down, depth)."""
        p = np.asarray(points, dtype=float)
        camera: np.ndarray = (p - self.position) @ self.rotation.T
        return camera

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Body points (N, 3) to pixels (N, 2) and a mask of points in front of the camera."""
        c = self.to_camera(np.atleast_2d(points))
        front = c[:, 2] > NEAR
        z = np.where(front, c[:, 2], 1.0)
        k = self.intrinsics
        uv = np.stack([_pinhole(k.fx, k.cx, c[:, 0], z), _pinhole(k.fy, k.cy, c[:, 1], z)], axis=1)
        return uv, front

    def project_point(self, point: tuple[float, float, float]) -> tuple[float, float] | None:
        """One body point to a pixel (plain floats, no arrays: cheap for single points)."""
        (r0, r1, r2), (d0, d1, d2), (f0, f1, f2) = self._rows  # type: ignore[attr-defined]
        x, y, z = point[0], point[1], point[2] - self.height
        depth = f0 * x + f1 * y + f2 * z
        if depth <= NEAR:
            return None
        k = self.intrinsics
        return (
            _pinhole(k.fx, k.cx, r0 * x + r1 * y + r2 * z, depth),
            _pinhole(k.fy, k.cy, d0 * x + d1 * y + d2 * z, depth),
        )

    def ray_point(self, u: float, v: float) -> tuple[float, float, float]:
        """Viewing direction (not normalised) of one pixel in body coordinates."""
        k = self.intrinsics
        a, b = (u - k.cx) / k.fx, (v - k.cy) / k.fy
        (r0, r1, r2), (d0, d1, d2), (f0, f1, f2) = self._rows  # type: ignore[attr-defined]
        return (a * r0 + b * d0 + f0, a * r1 + b * d1 + f1, a * r2 + b * d2 + f2)

    def project_segment(
        self, a: tuple[float, float, float], b: tuple[float, float, float]
    ) -> tuple[tuple[float, float], tuple[float, float]] | None:
        """The image of segment ab clipped to the near plane and the image, or None."""
        ca, cb = self.to_camera(np.array([a, b], dtype=float))
        if ca[2] <= NEAR and cb[2] <= NEAR:
            return None
        if ca[2] <= NEAR or cb[2] <= NEAR:  # cut at the near plane
            t = (NEAR - ca[2]) / (cb[2] - ca[2])
            cut = ca + t * (cb - ca)
            ca, cb = (cut, cb) if ca[2] <= NEAR else (ca, cut)
        k = self.intrinsics
        pa = (float(_pinhole(k.fx, k.cx, ca[0], ca[2])), float(_pinhole(k.fy, k.cy, ca[1], ca[2])))
        pb = (float(_pinhole(k.fx, k.cx, cb[0], cb[2])), float(_pinhole(k.fy, k.cy, cb[1], cb[2])))
        return clip_segment(pa, pb, k.width, k.height)

    # -- horizon and back-projection ----------------------------------------------------------

    def horizon(self) -> tuple[tuple[float, float], tuple[float, float]] | None:
        """Two image points on the horizon (the image of the ground's far edge), left then right.

        The line is returned even when it lies outside the image; None when the camera looks
        straight down or up so that the horizon is at infinity. Computed once per camera (the
        renderer and the vision both ask).
        """
        line = self.__dict__.get("_horizon", self)
        if line is self:
            line = self._horizon_line()
            object.__setattr__(self, "_horizon", line)
        return cast("tuple[tuple[float, float], tuple[float, float]] | None", line)

    def _horizon_line(self) -> tuple[tuple[float, float], tuple[float, float]] | None:
        # ground directions at infinity: d = (cos a, sin a, 0); in camera coordinates r @ d.
        # The horizon is the line through the vanishing points of two ground directions.
        # (plain floats: a handful of products cost less than array calls)
        rows = self._rows  # type: ignore[attr-defined]
        cp, sp = math.cos(self.pan), math.sin(self.pan)
        cf = [row[0] * cp + row[1] * sp for row in rows]  # forward
        cs = [row[1] * cp - row[0] * sp for row in rows]  # side (left)
        k = self.intrinsics
        if cf[2] <= 1e-9:
            return None
        uf = (_pinhole(k.fx, k.cx, cf[0], cf[2]), _pinhole(k.fy, k.cy, cf[1], cf[2]))
        # direction of the horizon in the image: image of the side direction at the same depth
        du = k.fx * (cs[0] * cf[2] - cf[0] * cs[2])
        dv = k.fy * (cs[1] * cf[2] - cf[1] * cs[2])
        norm = math.hypot(du, dv)
        if norm < 1e-12:
            return None
        du, dv = du / norm, dv / norm
        if du > 0:  # the side (left) direction maps to the image's left: keep left to right
            du, dv = -du, -dv
        half = k.width
        return (uf[0] + du * half, uf[1] + dv * half), (uf[0] - du * half, uf[1] - dv * half)

    def horizon_v(self, u: float) -> float | None:
        """Row of the horizon at column u (None when the horizon is vertical or at infinity)."""
        line = self.horizon()
        if line is None:
            return None
        (u0, v0), (u1, v1) = line
        if abs(u1 - u0) < 1e-9:
            return None
        return v0 + (u - u0) * (v1 - v0) / (u1 - u0)

    def ray(self, uv: np.ndarray) -> np.ndarray:
        """Viewing directions in body coordinates (N, 3), unit length, for pixels (N, 2)."""
        uv = np.atleast_2d(np.asarray(uv, dtype=float))
        k = self.intrinsics
        c = np.stack([(uv[:, 0] - k.cx) / k.fx, (uv[:, 1] - k.cy) / k.fy, np.ones(len(uv))], axis=1)
        d = c @ self.rotation
        rays: np.ndarray = d / np.linalg.norm(d, axis=1, keepdims=True)
        return rays

    def back_project(self, uv: np.ndarray, z: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Pixels (N, 2) to points on the plane at height z (N, 2 body x, y) and a validity mask.

        A pixel is valid when its ray goes down to the plane (z below the camera) or up to it
        (z above); rays nearly parallel to the plane are invalid.
        """
        uv = np.asarray(uv, dtype=float).reshape(-1, 2)
        # the ray a * right + b * down + forward, not normalised (only ratios matter), as
        # one affine map of the pixel: d = u * A[0] + v * A[1] + offset
        a, offset = self._ray_map
        d = uv.dot(a) + offset  # (N, 3)
        dz = d[:, 2]
        drop = z - self.height
        # t = drop / dz must be positive and dz not tiny: the sign of drop times dz above
        # 1e-6 |d|_1 says both at once
        toward = dz * math.copysign(1.0, drop) if drop else np.zeros(len(d))
        valid = toward > 1e-6 * np.abs(d).sum(axis=1)
        t = np.divide(drop, dz, out=np.zeros(len(d)), where=valid)
        return d[:, :2] * t[:, None], valid

    @property
    def _ray_map(self) -> tuple[np.ndarray, np.ndarray]:
        cached = self.__dict__.get("_ray_map_cache")
        if cached is None:
            k = self.intrinsics
            r, dn, f = self._rows  # type: ignore[attr-defined]
            a = np.array([[x / k.fx for x in r], [x / k.fy for x in dn]])
            cu, cv = k.cx / k.fx, k.cy / k.fy
            offset = np.array([f[i] - cu * r[i] - cv * dn[i] for i in range(3)])
            cached = (a, offset)
            object.__setattr__(self, "_ray_map_cache", cached)
        return cached

    def back_project_point(self, u: float, v: float, z: float = 0.0) -> tuple[float, float] | None:
        dx, dy, dz = self.ray_point(u, v)
        norm = math.sqrt(dx * dx + dy * dy + dz * dz)
        if abs(dz) <= 1e-6 * norm:
            return None
        t = (z - self.height) / dz
        if t <= 0:
            return None
        return (dx * t, dy * t)


Row = tuple[float, float, float]
REAL = (float, int)


def _check_angle(name: str, value: float, limit: float) -> None:
    if not (isinstance(value, REAL) and math.isfinite(value)):
        raise CameraError(f"camera {name}={value!r}: not a finite number of radians")
    if abs(value) > limit + 1e-9:
        raise CameraError(f"camera {name}={value!r} rad: outside +-{limit:.4f} rad")


def _rotation_rows(pan: float, tilt: float, roll: float) -> tuple[Row, Row, Row]:
    """The camera's right, down and forward axes in body coordinates (plain floats)."""
    cp, sp, ct, st = math.cos(pan), math.sin(pan), math.cos(tilt), math.sin(tilt)
    right = (sp, -cp, 0.0)
    down = (-st * cp, -st * sp, -ct)  # forward x right
    forward = (ct * cp, ct * sp, -st)
    if roll:
        cr, sr = math.cos(roll), math.sin(roll)
        right, down = (
            cast(Row, tuple(cr * r - sr * d for r, d in zip(right, down, strict=True))),
            cast(Row, tuple(sr * r + cr * d for r, d in zip(right, down, strict=True))),
        )
    return right, down, forward


def clip_segment(
    a: tuple[float, float], b: tuple[float, float], width: float, height: float
) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """Liang-Barsky clipping of segment ab to the rectangle [0, width] x [0, height]."""
    t0, t1 = 0.0, 1.0
    du, dv = b[0] - a[0], b[1] - a[1]
    for p, q in ((-du, a[0]), (du, width - a[0]), (-dv, a[1]), (dv, height - a[1])):
        if p == 0:
            if q < 0:
                return None
            continue
        t = q / p
        if p < 0:
            if t > t1:
                return None
            t0 = max(t0, t)
        else:
            if t < t0:
                return None
            t1 = min(t1, t)
    return (a[0] + t0 * du, a[1] + t0 * dv), (a[0] + t1 * du, a[1] + t1 * dv)
