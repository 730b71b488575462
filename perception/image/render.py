"""Rendering a scene into the YUV image an ERS-7 camera would deliver.

Surfaces are painted far to near (so nearer robots hide what is behind them) with OpenCV
polygons in sub-pixel precision; then the optics blur the image and the sensor adds noise.
The polygons' geometry and the blur plus noise are compiled loops (``render_kernels``):
a frame costs a few kernel calls and one OpenCV fill per polygon.
Lighting (brightness, contrast and a colour cast) is drawn once per match from its seed, so
one colour table has to cope with several matches' light.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import cast

import cv2
import numpy as np

from perception.camera import NEAR, Camera
from perception.image.colors import PALETTE, SURFACE_CLASS
from perception.image.render_kernels import (
    LIMIT,
    SCALE,
    SHIFT,
    blur_and_noise,
    object_polygons,
    sky_quad,
    stripe_quads,
)
from perception.visibility.features import RobotLook
from perception.visibility.scene import Scene
from sim2d.field import FieldGeometry

__all__ = ["LIMIT", "Lighting", "Renderer", "SensorModel"]

NOISE_PAD = 16  # the noise bank is this much larger than the image: windows start anywhere in it
PICKS = 256  # noise windows drawn at once
Color = tuple[int, int, int] | int  # a YUV colour, or a class number in a label image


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
        y: float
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
    blur_sigma: float = 0.8  # pixels, 0 for none (0.8 is OpenCV's 3 x 3 kernel: its fast path)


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
        self._noise: np.ndarray | None = None
        self._shape: tuple[int, int] = (0, 0)
        self._picks: list[int] = []
        self._templates: dict[tuple[tuple[int, ...], Color], np.ndarray] = {}
        self._buffers: dict[str, np.ndarray] = {}
        self._shapes: (
            tuple[FieldGeometry, RobotLook, np.ndarray, dict[str, tuple[Part, ...]]] | None
        ) = None

    def render(self, scene: Scene) -> np.ndarray:
        k = scene.camera.intrinsics
        shape = (k.height, k.width, 3)
        painted = self._buffer("canvas", shape, np.uint8)
        self._paint(scene, painted, self.colors, cv2.LINE_AA)
        sigma = self.sensor.blur_sigma
        fast = sigma > 0 and abs(sigma - 0.8) < 1e-9  # OpenCV's fixed-point 3 x 3 kernel
        if sigma > 0 and not fast:
            painted = cv2.GaussianBlur(painted, (3, 3), sigma)
        noise, dv, du = self._noise_window(k.height, k.width)
        image = np.empty(shape, dtype=np.uint8)
        rows = self._buffer("rows", (k.height, k.width * 3), np.int16)
        blur_and_noise(painted, noise, dv, du, fast, rows, image)
        return image

    def labels(self, scene: Scene) -> np.ndarray:
        k = scene.camera.intrinsics
        image = np.empty((k.height, k.width), dtype=np.uint8)
        classes = {name: int(c) for name, c in SURFACE_CLASS.items()}
        self._paint(scene, image, classes, cv2.LINE_8)
        return image

    # -- painting ---------------------------------------------------------------------------

    def _paint(
        self, scene: Scene, image: np.ndarray, colors: Mapping[str, Color], line_type: int
    ) -> None:
        cam = scene.camera
        np.copyto(image, self._template(image.shape, colors["carpet"]))
        sky = _sky_polygon(cam, self._buffer("sky", (4, 2), np.int32))
        if sky is not None:
            cv2.fillConvexPoly(image, sky, colors["background"], line_type, SHIFT)
        quads = self._buffer("quads", (len(scene.features.stripe_sides), 4, 2), np.int32)
        lines = _ground_quads(scene, quads)
        if len(lines):
            # (OpenCV takes the (N, 4, 2) array as its sequence of quads)
            polygons = cast(Sequence[np.ndarray], lines)
            cv2.fillPoly(image, polygons, colors["line"], line_type, SHIFT)
        objects = scene.objects()
        if not objects:
            return
        # every object as polygons in drawing order, by their index in the kernel's list
        # (the six goal walls, then upright cylinders), or the ball's circle (-1)
        walls, parts = self._object_shapes(scene.field, scene.look)
        uprights: list[float] = []
        items: list[tuple[int, Color]] = []
        ball = None
        for obj in objects:
            if obj.kind == "ball":
                ball = obj
                items.append((-1, colors["ball"]))
                continue
            for wall, half, z0, z1, color in parts[obj.name if obj.kind != "robot" else "robot"]:
                if wall < 0:
                    wall = len(walls) + len(uprights) // 5
                    uprights += (obj.x, obj.y, half, z0, z1)
                items.append((wall, colors[color or obj.name]))
        m, offset = scene.field_to_camera_map
        n = len(walls) + len(uprights) // 5
        pts, spans = self._buffer("pts", (5 * n, 2), np.int32), self._buffer("spans", (n, 2))
        upright = np.array(uprights).reshape(-1, 5)
        k = cam.intrinsics.vector
        object_polygons(walls, upright, m, offset, cam.rotation, cam.height, k, pts, spans)
        where = spans.tolist()
        for j, fill in items:
            if j < 0:
                centre = (round(ball.u * SCALE), round(ball.v * SCALE))  # type: ignore[union-attr]
                radius = max(1, round(ball.size * SCALE))  # type: ignore[union-attr]
                cv2.circle(image, centre, radius, fill, -1, line_type, SHIFT)
            elif where[j][1]:
                at, count = where[j]
                cv2.fillConvexPoly(image, pts[at : at + count], fill, line_type, SHIFT)

    def _object_shapes(
        self, f: FieldGeometry, lk: RobotLook
    ) -> tuple[np.ndarray, dict[str, tuple[Part, ...]]]:
        """``_goal_walls`` and ``_object_parts`` of the field and look last painted (an
        identity check: hashing a ``FieldGeometry`` for the caches costs microseconds)."""
        last = self._shapes
        if last is None or last[0] is not f or last[1] is not lk:
            last = self._shapes = (f, lk, _goal_walls(f), _object_parts(f, lk))
        return last[2], last[3]

    def _buffer(self, name: str, shape: tuple[int, ...], dtype: type = np.int64) -> np.ndarray:
        """A scratch array of ``shape`` kept between frames (no fresh memory pages per
        frame): the first rows of one at least that long."""
        buf = self._buffers.get(name)
        if buf is None or buf.shape[1:] != shape[1:] or len(buf) < shape[0]:
            buf = self._buffers[name] = np.empty(shape, dtype)
        return buf[: shape[0]]

    def _template(self, shape: tuple[int, ...], color: Color) -> np.ndarray:
        key = (shape, color)
        if key not in self._templates:
            img = np.empty(shape, dtype=np.uint8)
            img[:] = color
            self._templates[key] = img
        return self._templates[key]

    def _noise_window(self, height: int, width: int) -> tuple[np.ndarray, int, int]:
        """A random window of a precomputed noise bank (int16, rows by columns times
        channels) and its first row and column: fresh-looking noise at the cost of a slice
        (drawing 100 000 normal numbers per frame would cost more than the vision).

        Windows are drawn ``PICKS`` frames at a time: the same numbers as one by one (the
        bank is drawn before them and nothing else draws from this generator), at a
        fraction of the calls.
        """
        if self._noise is None or self._shape != (height, width):
            bank = self._bank_size
            shape = (bank, height + NOISE_PAD, width + NOISE_PAD, 3)
            if self.sensor.noise_y or self.sensor.noise_uv:
                sigma = np.array([self.sensor.noise_y, self.sensor.noise_uv, self.sensor.noise_uv])
                noise = np.rint(self.rng.standard_normal(shape) * sigma).clip(-127, 127)
            else:
                noise = np.zeros((1, *shape[1:]))
            self._noise = noise.astype(np.int16).reshape(len(noise), shape[1], -1)
            self._shape = (height, width)
            self._picks = []
        if len(self._noise) == 1:  # no noise: a window of zeros
            return self._noise[0], 0, 0
        if not self._picks:
            limits = np.tile([self._bank_size, NOISE_PAD, NOISE_PAD], PICKS)
            self._picks = self.rng.integers(limits).tolist()[::-1]
        picks = self._picks
        i, du, dv = picks.pop(), picks.pop(), picks.pop()
        return self._noise[i], dv, du


WALL_ORDER = ("yellow", "skyblue")


@lru_cache(maxsize=4)
def _goal_walls(f: FieldGeometry) -> np.ndarray:
    """Field-frame quads (6, 4, 3) of the goals in ``WALL_ORDER``: back wall, then the two
    side walls (the mouth open)."""
    quads = []
    for color in WALL_ORDER:
        gx = f.goal_x(color)
        bx = gx + math.copysign(f.goal_depth, gx)
        w, h = f.goal_width / 2, f.goal_height
        walls = [((bx, -w), (bx, w)), ((gx, -w), (bx, -w)), ((gx, w), (bx, w))]
        quads += [[(*a, 0.0), (*b, 0.0), (*b, h), (*a, h)] for a, b in walls]
    return np.array(quads, dtype=float)


Part = tuple[int, float, float, float, str | None]


@lru_cache(maxsize=4)
def _object_parts(f: FieldGeometry, lk: RobotLook) -> dict[str, tuple[Part, ...]]:
    """How each landmark (by name) and a robot (``"robot"``) are painted: goal walls by
    their index in ``_goal_walls``, or (index -1) upright cylinders of a half width from
    height z0 to z1 at the object's place; each in its colour (None: the robot's team)."""
    parts: dict[str, tuple[Part, ...]] = {
        "robot": (
            (-1, lk.radius, 0.0, lk.height, "robot"),
            (-1, lk.radius, lk.jersey_bottom, lk.jersey_top, None),
        )
    }
    h, r = f.beacon_height, f.beacon_radius
    for mark in f.landmarks:
        color = mark.name.split("_")[0]
        if mark.kind == "goal":
            g = 3 * WALL_ORDER.index(color)
            parts[mark.name] = tuple((g + w, 0.0, 0.0, 0.0, color) for w in range(3))
        elif mark.kind == "post":
            parts[mark.name] = ((-1, f.post_radius, 0.0, f.goal_height, color),)
        else:  # a beacon: pole, lower colour, upper colour
            parts[mark.name] = (
                (-1, r, 0.0, h / 2, "pole"),
                (-1, r, h / 2, 0.75 * h, mark.second_color),
                (-1, r, 0.75 * h, h, mark.color),
            )
    return parts


def _ground_quads(scene: Scene, out: np.ndarray | None = None) -> np.ndarray:
    """Pixel polygons (N, 4, 2) int32 of the field lines as ground stripes of the line width
    (the first N of ``out`` (M, 4, 2), M the number of stripes, when given)
    (``render_kernels.stripe_quads``: stripes behind the camera cut or dropped, those beside
    the image dropped).

    Robust by construction: a stripe is cut at ``2 * NEAR + line_width`` so that every
    corner stays at least ``2 * NEAR`` in front of the lens (no division by a depth near 0);
    non-finite corners (a NaN pose) fail every comparison and are dropped; pixels are
    clipped to OpenCV's fixed-point range.
    """
    feats = scene.features
    m, offset = scene.field_to_camera_map
    if out is None:
        out = np.empty((len(feats.stripe_sides), 4, 2), np.int32)
    k, plane = scene.camera.intrinsics.vector, 2 * NEAR + scene.field.line_width
    n = stripe_quads(
        feats.stripe_ends_flat, feats.stripe_sides, feats.stripe_corners, m, offset, k, plane, out
    )
    return out[:n]


def _sky_polygon(cam: Camera, out: np.ndarray) -> np.ndarray | None:
    """Everything above the horizon as one polygon in fixed-point pixels (into ``out``)."""
    line = cam.horizon()
    if line is None:
        return None
    k = cam.intrinsics
    (u0, v0), (u1, v1) = line
    du, dv = u1 - u0, v1 - v0
    norm = math.hypot(du, dv)
    du, dv = du / norm, dv / norm
    nu, nv = dv, -du  # normal to the left of left-to-right: up the image without roll
    # the sky is where viewing rays point up
    if cam.ray_point((u0 + u1) / 2 + nu * 10, (v0 + v1) / 2 + nv * 10)[2] < 0:
        nu, nv = -nu, -nv
    sky_quad(u0, v0, u1, v1, du, dv, nu, nv, 4 * (k.width + k.height), out)
    return out
