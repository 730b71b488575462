"""Rendering a scene into the YUV image an ERS-7 camera would deliver.

Surfaces are painted far to near (so nearer robots hide what is behind them) with OpenCV
polygons in sub-pixel precision; then the optics blur the image and the sensor adds noise.
Lighting (brightness, contrast and a colour cast) is drawn once per match from its seed, so
one colour table has to cope with several matches' light.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from perception.camera import NEAR, Camera
from perception.colors import PALETTE, SURFACE_CLASS
from perception.scene import Scene, to_body

SHIFT = 4  # fractional bits of OpenCV's sub-pixel drawing
SCALE = 1 << SHIFT


@dataclass(frozen=True)
class Lighting:
    """Brightness gain and offset on Y and a colour cast on U and V."""

    gain: float = 1.0
    offset: float = 0.0
    u_shift: float = 0.0
    v_shift: float = 0.0

    @classmethod
    def for_match(cls, seed: int) -> Lighting:
        rng = np.random.default_rng([seed, 7])
        return cls(
            gain=float(rng.uniform(0.85, 1.12)),
            offset=float(rng.uniform(-8, 8)),
            u_shift=float(rng.uniform(-6, 6)),
            v_shift=float(rng.uniform(-6, 6)),
        )

    def apply(self, yuv: tuple[int, int, int]) -> tuple[int, int, int]:
        y, u, v = yuv
        y = min(255.0, max(0.0, self.gain * y + self.offset))
        return (
            round(y),
            round(min(255, max(0, u + self.u_shift))),
            round(min(255, max(0, v + self.v_shift))),
        )


@dataclass(frozen=True)
class SensorModel:
    noise_y: float = 3.0  # standard deviation of the sensor noise, grey levels
    noise_uv: float = 2.0
    blur_sigma: float = 0.6  # pixels, 0 for none


class Renderer:
    """``render(scene)`` gives an (H, W, 3) uint8 YUV image; ``labels(scene)`` the colour class
    each pixel shows before blur and noise (to build colour tables from)."""

    def __init__(
        self,
        lighting: Lighting | None = None,
        sensor: SensorModel | None = None,
        seed: int = 0,
        bank: int = 4,
    ) -> None:
        self.lighting = lighting or Lighting.for_match(seed)
        self.sensor = sensor or SensorModel()
        self.colors = {name: self.lighting.apply(yuv) for name, yuv in PALETTE.items()}
        self.rng = np.random.default_rng([seed, 11])
        self._bank_size = bank
        self._noise: tuple[np.ndarray, np.ndarray] | None = None
        self._shape: tuple[int, int] = (0, 0)

    def render(self, scene: Scene) -> np.ndarray:
        k = scene.camera.intrinsics
        image = np.empty((k.height, k.width, 3), dtype=np.uint8)
        self._paint(scene, image, self.colors, cv2.LINE_AA)
        if self.sensor.blur_sigma > 0:
            image = cv2.GaussianBlur(image, (3, 3), self.sensor.blur_sigma)
        if self.sensor.noise_y or self.sensor.noise_uv:
            plus, minus = self._noise_frame(k.height, k.width)
            cv2.add(image, plus, dst=image)
            cv2.subtract(image, minus, dst=image)
        return image

    def labels(self, scene: Scene) -> np.ndarray:
        k = scene.camera.intrinsics
        image = np.empty((k.height, k.width), dtype=np.uint8)
        classes = {name: int(c) for name, c in SURFACE_CLASS.items()}
        self._paint(scene, image, classes, cv2.LINE_8)
        return image

    # -- painting ---------------------------------------------------------------------------

    def _paint(self, scene: Scene, image: np.ndarray, colors: dict, line_type: int) -> None:
        cam = scene.camera
        image[:] = colors["carpet"]
        sky = _sky_polygon(cam)
        if sky is not None:
            cv2.fillPoly(image, [sky], colors["background"], line_type, SHIFT)
        lines = _ground_quads(scene)
        if lines:
            cv2.fillPoly(image, lines, colors["line"], line_type, SHIFT)
        f, lk = scene.field, scene.look
        centre = to_body(scene.pose, np.zeros(2))  # the field centre in the body frame
        posts = {
            m.name: xy for m, xy in zip(scene.features.landmarks, scene.landmark_xy, strict=True)
        }
        for obj in scene.objects():
            xy = np.array([obj.x, obj.y])
            if obj.kind == "ball":
                centre = (round(obj.u * SCALE), round(obj.v * SCALE))
                radius = max(1, round(obj.size * SCALE))
                cv2.circle(image, centre, radius, colors["ball"], -1, line_type, SHIFT)
            elif obj.kind == "goal":  # back wall, then the side walls (the mouth is open)
                color = obj.name.split("_")[0]
                left, right = posts[f"{color}_goal_left_post"], posts[f"{color}_goal_right_post"]
                back = _goal_back(left, right, f.goal_depth, centre)
                for a, b in ((back[0], back[1]), (left, back[0]), (right, back[1])):
                    wall = np.array(
                        [(*a, 0.0), (*b, 0.0), (*b, f.goal_height), (*a, f.goal_height)]
                    )
                    _fill(image, cam, wall, colors[color], line_type)
            elif obj.kind == "post":
                color = obj.name.split("_")[0]
                _fill(
                    image,
                    cam,
                    _upright(xy, f.post_radius, 0.0, f.goal_height),
                    colors[color],
                    line_type,
                )
            elif obj.kind == "beacon":
                mark = scene.field.landmark(obj.name)
                h, r = f.beacon_height, f.beacon_radius
                _fill(image, cam, _upright(xy, r, 0.0, h / 2), colors["pole"], line_type)
                _fill(
                    image,
                    cam,
                    _upright(xy, r, h / 2, 3 * h / 4),
                    colors[mark.second_color],
                    line_type,
                )
                _fill(image, cam, _upright(xy, r, 3 * h / 4, h), colors[mark.color], line_type)
            elif obj.kind == "robot":
                _fill(
                    image, cam, _upright(xy, lk.radius, 0.0, lk.height), colors["robot"], line_type
                )
                band = _upright(xy, lk.radius, lk.jersey_bottom, lk.jersey_top)
                _fill(image, cam, band, colors[obj.name], line_type)

    def _noise_frame(self, height: int, width: int) -> tuple[np.ndarray, np.ndarray]:
        """A random window of a precomputed noise bank: fresh-looking noise at the cost of a
        slice (drawing 100 000 normal numbers per frame would cost more than the vision)."""
        pad = 16
        if self._noise is None or self._shape != (height, width):
            sigma = np.array([self.sensor.noise_y, self.sensor.noise_uv, self.sensor.noise_uv])
            shape = (self._bank_size, height + pad, width + pad, 3)
            noise = np.rint(self.rng.standard_normal(shape) * sigma).clip(-127, 127)
            self._noise = (
                np.maximum(noise, 0).astype(np.uint8),
                np.maximum(-noise, 0).astype(np.uint8),
            )
            self._shape = (height, width)
        i = int(self.rng.integers(self._bank_size))
        du, dv = (int(x) for x in self.rng.integers(pad, size=2))
        plus, minus = self._noise
        return (
            plus[i, dv : dv + height, du : du + width],
            minus[i, dv : dv + height, du : du + width],
        )


def _goal_back(
    left: np.ndarray, right: np.ndarray, depth: float, centre: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Back corners of the goal with posts at ``left`` and ``right``: ``depth`` behind the
    goal line, away from the field's ``centre`` (all in the body frame)."""
    along = right - left
    normal = np.array([-along[1], along[0]]) / (np.hypot(*along) or 1.0)
    if np.dot(normal, centre - (left + right) / 2) > 0:
        normal = -normal
    return left + normal * depth, right + normal * depth


def _upright(xy: np.ndarray, half: float, z0: float, z1: float) -> np.ndarray:
    """The silhouette of an upright cylinder as a vertical rectangle facing the camera."""
    d = math.hypot(xy[0], xy[1]) or 1.0
    sx, sy = -xy[1] / d * half, xy[0] / d * half
    return np.array(
        [
            (xy[0] + sx, xy[1] + sy, z0),
            (xy[0] - sx, xy[1] - sy, z0),
            (xy[0] - sx, xy[1] - sy, z1),
            (xy[0] + sx, xy[1] + sy, z1),
        ]
    )


def _fill(image: np.ndarray, cam: Camera, body: np.ndarray, color, line_type: int) -> None:  # type: ignore[no-untyped-def]
    poly = _to_pixels(cam, cam.to_camera(body))
    if poly is not None:
        cv2.fillConvexPoly(image, poly, color, line_type, SHIFT)


def _to_pixels(cam: Camera, c: np.ndarray) -> np.ndarray | None:
    """Camera-frame polygon (n, 3), clipped at the near plane, to fixed-point pixels."""
    if (c[:, 2] <= NEAR).any():
        c = _clip_near(c)
        if len(c) < 3:
            return None
    k = cam.intrinsics
    u = (k.cx + k.fx * c[:, 0] / c[:, 2]) * SCALE
    v = (k.cy + k.fy * c[:, 1] / c[:, 2]) * SCALE
    limit = 1 << 20  # keep huge near polygons inside OpenCV's fixed-point range
    return np.stack([u, v], axis=1).clip(-limit, limit).astype(np.int32)


def _clip_near(c: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman clipping of a polygon against the plane depth = NEAR * 2."""
    plane = 2 * NEAR
    out = []
    n = len(c)
    for i in range(n):
        a, b = c[i], c[(i + 1) % n]
        a_in, b_in = a[2] >= plane, b[2] >= plane
        if a_in:
            out.append(a)
        if a_in != b_in:
            t = (plane - a[2]) / (b[2] - a[2])
            out.append(a + t * (b - a))
    return np.array(out) if out else np.zeros((0, 3))


def _ground_quads(scene: Scene) -> list[np.ndarray]:
    """Pixel polygons of the field lines as ground stripes of the line width."""
    segs = scene.segments  # (M, 2, 2) body frame
    along = segs[:, 1] - segs[:, 0]
    normal = np.stack([-along[:, 1], along[:, 0]], axis=1)
    normal *= (scene.field.line_width / 2) / np.linalg.norm(normal, axis=1, keepdims=True)
    # extend each stripe by half a line width so that corners close
    ext = along / np.linalg.norm(along, axis=1, keepdims=True) * (scene.field.line_width / 2)
    a, b = segs[:, 0] - ext, segs[:, 1] + ext
    quads = np.stack([a + normal, b + normal, b - normal, a - normal], axis=1)  # (M, 4, 2)
    cam = scene.camera
    c = cam.to_camera(np.concatenate([quads, np.zeros((*quads.shape[:2], 1))], axis=2))
    depth = c[..., 2]
    k = cam.intrinsics
    polys = []
    front = (depth > 2 * NEAR).all(axis=1)
    if front.any():
        cf = c[front]
        u = (k.cx + k.fx * cf[..., 0] / cf[..., 2]) * SCALE
        v = (k.cy + k.fy * cf[..., 1] / cf[..., 2]) * SCALE
        pix = np.stack([u, v], axis=2)
        lo, hi = pix.min(axis=1), pix.max(axis=1)
        inside = (hi[:, 0] >= 0) & (lo[:, 0] <= k.width * SCALE)
        inside &= (hi[:, 1] >= 0) & (lo[:, 1] <= k.height * SCALE)
        polys += list(pix[inside].clip(-(1 << 20), 1 << 20).astype(np.int32))
    for i in np.nonzero(~front & (depth > 2 * NEAR).any(axis=1))[0]:
        poly = _to_pixels(cam, c[i])
        if poly is not None:
            polys.append(poly)
    return polys


def _sky_polygon(cam: Camera) -> np.ndarray | None:
    """Everything above the horizon as one polygon in fixed-point pixels."""
    line = cam.horizon()
    k = cam.intrinsics
    if line is None:
        return None
    (u0, v0), (u1, v1) = line
    du, dv = u1 - u0, v1 - v0
    norm = math.hypot(du, dv)
    nu, nv = dv / norm, -du / norm  # left normal of the left-to-right direction
    # the sky is on the side where viewing rays point up
    probe = cam.ray(np.array([[(u0 + u1) / 2 + nu * 10, (v0 + v1) / 2 + nv * 10]]))[0]
    if probe[2] < 0:
        nu, nv = -nu, -nv
    far = 4 * (k.width + k.height)
    ext = (du / norm * far, dv / norm * far)
    pts = [
        (u0 - ext[0], v0 - ext[1]),
        (u1 + ext[0], v1 + ext[1]),
        (u1 + ext[0] + nu * far, v1 + ext[1] + nv * far),
        (u0 - ext[0] + nu * far, v0 - ext[1] + nv * far),
    ]
    return (np.array(pts) * SCALE).clip(-(1 << 20), 1 << 20).astype(np.int32)
