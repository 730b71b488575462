"""Rendering a scene into the YUV image an ERS-7 camera would deliver.

Surfaces are painted far to near (so nearer robots hide what is behind them) with OpenCV
polygons in sub-pixel precision; then the optics blur the image and the sensor adds noise.
Lighting (brightness, contrast and a colour cast) is drawn once per match from its seed, so
one colour table has to cope with several matches' light.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np

from perception.camera import NEAR, Camera, CameraIntrinsics
from perception.colors import PALETTE, SURFACE_CLASS
from perception.scene import Scene
from sim2d.field import FieldGeometry

SHIFT = 4  # fractional bits of OpenCV's sub-pixel drawing
SCALE = 1 << SHIFT
LIMIT = 1 << 20  # keeps huge near polygons inside OpenCV's fixed-point range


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
        self._noise: tuple[np.ndarray, np.ndarray] | None = None
        self._shape: tuple[int, int] = (0, 0)
        self._templates: dict = {}

    def render(self, scene: Scene) -> np.ndarray:
        k = scene.camera.intrinsics
        image = np.empty((k.height, k.width, 3), dtype=np.uint8)
        self._paint(scene, image, self.colors, cv2.LINE_AA)
        sigma = self.sensor.blur_sigma
        if sigma > 0:
            fast = abs(sigma - 0.8) < 1e-9  # sigma 0 tells OpenCV to use its fixed-point kernel
            image = cv2.GaussianBlur(image, (3, 3), 0 if fast else sigma)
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
        np.copyto(image, self._template(image.shape, colors["carpet"]))
        sky = _sky_polygon(cam)
        if sky is not None:
            cv2.fillConvexPoly(image, sky, colors["background"], line_type, SHIFT)
        lines = _ground_quads(scene)
        if len(lines):
            cv2.fillPoly(image, lines, colors["line"], line_type, SHIFT)
        objects = scene.objects()
        if not objects:
            return
        # every object as polygons (camera coordinates, in drawing order) or a circle
        f, lk = scene.field, scene.look
        walls = _goal_walls(f)
        body: list[tuple[float, float, float]] = []
        cam_polys: list[np.ndarray] = []
        items: list[tuple[str, int, object]] = []  # ("body", index, colour) / ("cam", ...)
        for obj in objects:
            kind, x, y = obj.kind, obj.x, obj.y
            if kind == "ball":
                items.append(("ball", 0, obj))
            elif kind == "goal":
                color = obj.name.split("_")[0]
                m, offset = scene.field_to_camera_map
                for wall in (walls[color].reshape(-1, 3).dot(m) + offset).reshape(-1, 4, 3):
                    items.append(("cam", len(cam_polys), colors[color]))
                    cam_polys.append(wall)
            elif kind == "post":
                color = obj.name.split("_")[0]
                items.append(("body", len(body), colors[color]))
                body += _upright(x, y, f.post_radius, 0.0, f.goal_height)
            elif kind == "beacon":
                mark = f.landmark(obj.name)
                h, r = f.beacon_height, f.beacon_radius
                for z0, z1, color in ((0.0, h / 2, "pole"), (h / 2, 0.75 * h, mark.second_color),
                                      (0.75 * h, h, mark.color)):  # fmt: skip
                    items.append(("body", len(body), colors[color]))
                    body += _upright(x, y, r, z0, z1)
            elif kind == "robot":
                items.append(("body", len(body), colors["robot"]))
                body += _upright(x, y, lk.radius, 0.0, lk.height)
                items.append(("body", len(body), colors[obj.name]))
                body += _upright(x, y, lk.radius, lk.jersey_bottom, lk.jersey_top)
        # every polygon's corners in camera coordinates, four per polygon, and their
        # fixed-point pixels (the intrinsics folded into one product)
        r = cam.rotation
        polys = [np.array(body).dot(r.T) - r[:, 2] * cam.height] if body else []
        corners = np.concatenate(polys + cam_polys) if polys or cam_polys else np.zeros((0, 3))
        n_body = len(body)
        h = corners.dot(_pixel_map(cam.intrinsics))
        depth = h[:, 2].tolist()  # the pixel map keeps the depth
        # (corners behind the lens get a floored depth here; their polygons are clipped below)
        pix = (h[:, :2] / np.maximum(h[:, 2:], 2 * NEAR)).clip(-LIMIT, LIMIT).astype(np.int32)
        for what, i, arg in items:
            if what == "ball":
                ball = arg
                centre = (round(ball.u * SCALE), round(ball.v * SCALE))  # type: ignore[attr-defined]
                radius = max(1, round(ball.size * SCALE))  # type: ignore[attr-defined]
                cv2.circle(image, centre, radius, colors["ball"], -1, line_type, SHIFT)
                continue
            j = i if what == "body" else n_body + 4 * i
            if min(depth[j : j + 4]) > 2 * NEAR:
                poly = pix[j : j + 4]
            else:
                poly = _to_pixels(cam, corners[j : j + 4])
                if poly is None:
                    continue
            cv2.fillConvexPoly(image, poly, arg, line_type, SHIFT)

    def _template(self, shape: tuple[int, ...], color: object) -> np.ndarray:
        key = (shape, color)
        if key not in self._templates:
            img = np.empty(shape, dtype=np.uint8)
            img[:] = color
            self._templates[key] = img
        return self._templates[key]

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
        du, dv = self.rng.integers(pad, size=2).tolist()
        plus, minus = self._noise
        return (
            plus[i, dv : dv + height, du : du + width],
            minus[i, dv : dv + height, du : du + width],
        )


@lru_cache(maxsize=4)
def _pixel_map(k: CameraIntrinsics) -> np.ndarray:
    """Camera coordinates (right, down, depth) times this: homogeneous fixed-point pixels."""
    return np.array(
        [[k.fx * SCALE, 0.0, 0.0], [0.0, k.fy * SCALE, 0.0], [k.cx * SCALE, k.cy * SCALE, 1.0]]
    )


@lru_cache(maxsize=4)
def _goal_walls(f: FieldGeometry) -> dict[str, np.ndarray]:
    """Field-frame quads of each goal: back wall, then the two side walls (the mouth open)."""
    out = {}
    for color in ("yellow", "skyblue"):
        gx = f.goal_x(color)
        bx = gx + math.copysign(f.goal_depth, gx)
        w, h = f.goal_width / 2, f.goal_height
        walls = [((bx, -w), (bx, w)), ((gx, -w), (bx, -w)), ((gx, w), (bx, w))]
        out[color] = np.array(
            [[(*a, 0.0), (*b, 0.0), (*b, h), (*a, h)] for a, b in walls], dtype=float
        )
    return out


def _upright(
    x: float, y: float, half: float, z0: float, z1: float
) -> list[tuple[float, float, float]]:
    """The silhouette of an upright cylinder as a vertical rectangle facing the camera."""
    d = math.hypot(x, y) or 1.0
    sx, sy = -y / d * half, x / d * half
    return [(x + sx, y + sy, z0), (x - sx, y - sy, z0), (x - sx, y - sy, z1), (x + sx, y + sy, z1)]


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


def _ground_quads(scene: Scene) -> np.ndarray:
    """Pixel polygons (N, 4, 2) int32 of the field lines as ground stripes of the line width;
    a stripe that reaches behind the camera is cut a little in front of the lens first, one
    wholly behind it is dropped, and so is one whose image misses the image.

    Robust by construction: a stripe is kept only with both ends at least ``plane`` deep
    (after the cut), and its corners lie at most half the line width from its ends, so every
    corner is at least ``2 * NEAR + line_width / 2`` in front of the lens (no division by a
    depth near 0); non-finite corners (a NaN pose) fail every comparison and are dropped;
    pixels are clipped to OpenCV's fixed-point range. All stripes are projected at once: a
    few array calls on some 300 corners cost less than picking the few in view first.
    """
    feats = scene.features
    m, offset = scene.field_to_camera_map
    k = scene.camera.intrinsics
    plane = 2 * NEAR + scene.field.line_width
    z = feats.stripe_ends_flat.dot(m[:, 2]) + offset[2]  # depth of a0, b0, a1, b1, ...
    za, zb = z[0::2], z[1::2]
    keep = np.maximum(za, zb) > plane
    cam = feats.stripe_corners.dot(m) + offset  # a new C-ordered array: reshape is a view
    cut = (keep & (np.minimum(za, zb) < plane)).nonzero()[0]
    if len(cut):  # stripes of the (few) cut lines from their cut centres
        quads = _cut_stripes(feats.stripe_ends[cut], feats.stripe_sides[cut], m, offset, plane)
        cam.reshape(-1, 4, 3)[cut] = quads
    h = cam.dot(_pixel_map(k)).reshape(-1, 4, 3)[keep]
    pix = h[..., :2] / h[..., 2:]
    # stripes beside the image go (anti-aliasing would bleed those just outside into it):
    # bounding boxes by pairwise extremes (cheaper than reductions over the corner axis)
    c0, c1, c2, c3 = pix[:, 0], pix[:, 1], pix[:, 2], pix[:, 3]
    hi = np.maximum(np.maximum(c0, c1), np.maximum(c2, c3))
    lo = np.minimum(np.minimum(c0, c1), np.minimum(c2, c3))
    inside = (hi >= 0) & (lo <= (k.width * SCALE, k.height * SCALE))
    return pix[inside[:, 0] & inside[:, 1]].clip(-LIMIT, LIMIT).astype(np.int32)


def _cut_stripes(
    ends: np.ndarray, sides: np.ndarray, m: np.ndarray, offset: np.ndarray, plane: float
) -> np.ndarray:
    """Camera-frame corners (S, 4, 3) of stripes (field ``ends`` (S, 2, 3), ``sides``
    (S, 3)) with the end behind ``plane`` moved onto it (plain floats: there are only a
    few, and one of each pair of ends lies in front of the plane)."""
    cam_ends = (ends.reshape(-1, 3).dot(m) + offset).tolist()
    cam_sides = sides.dot(m).tolist()
    flat: list[float] = []
    for i, (sx, sy, sz) in enumerate(cam_sides):
        (ax, ay, az), (bx, by, bz) = cam_ends[2 * i], cam_ends[2 * i + 1]
        t = min(max((plane - az) / (bz - az), 0.0), 1.0)
        cx, cy, cz = ax + t * (bx - ax), ay + t * (by - ay), az + t * (bz - az)
        if az < plane:
            ax, ay, az = cx, cy, cz
        elif bz < plane:
            bx, by, bz = cx, cy, cz
        flat += (ax + sx, ay + sy, az + sz, bx + sx, by + sy, bz + sz)
        flat += (bx - sx, by - sy, bz - sz, ax - sx, ay - sy, az - sz)
    return np.array(flat).reshape(-1, 4, 3)


def _sky_polygon(cam: Camera) -> np.ndarray | None:
    """Everything above the horizon as one polygon in fixed-point pixels."""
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
    far = 4 * (k.width + k.height)
    pts = [
        (u0 - du * far, v0 - dv * far),
        (u1 + du * far, v1 + dv * far),
        (u1 + (du + nu) * far, v1 + (dv + nv) * far),
        (u0 + (nu - du) * far, v0 + (nv - dv) * far),
    ]
    # fixed point, clipped, truncated towards zero (as ``astype`` would)
    return np.array(
        [[int(min(max(c * SCALE, -LIMIT), LIMIT)) for c in p] for p in pts], dtype=np.int32
    )
