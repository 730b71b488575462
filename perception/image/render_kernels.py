"""Compiled loops of the renderer: polygon geometry in OpenCV's fixed-point pixels, and the
optics and sensor (blur plus noise) over the painted image.

A frame's geometry is a few hundred corners in small arrays; one kernel call each for the
field lines and for the objects replaces dozens of numpy calls. Pixels are fixed point
with ``SHIFT`` fractional bits (OpenCV's sub-pixel drawing), clipped to +-``LIMIT`` and
truncated towards zero. Each formula keeps the operation order of the numpy code it
replaced, so the painted images stay pixel-identical.
"""

from __future__ import annotations

import math

import numpy as np

from perception.camera import NEAR, pinhole
from perception.jit import kernel

SHIFT = 4  # fractional bits of OpenCV's sub-pixel drawing
SCALE = 1 << SHIFT
LIMIT = 1 << 20  # keeps huge near polygons inside OpenCV's fixed-point range
PLANE = 2 * NEAR  # objects are clipped a little in front of the lens


@kernel
def _fixed(value: float) -> int:
    """A fixed-point coordinate clipped to OpenCV's range, truncated towards zero."""
    return int(min(max(value, -LIMIT), LIMIT))


@kernel
def stripe_quads(
    ends: np.ndarray,
    sides: np.ndarray,
    corners: np.ndarray,
    m: np.ndarray,
    offset: np.ndarray,
    k: np.ndarray,
    plane: float,
    out: np.ndarray,
) -> int:
    """Fixed-point pixel quads of the field-line stripes in view into ``out`` (M, 4, 2)
    int32; how many.

    ``ends`` (2M, 3), ``sides`` (M, 3) and ``corners`` (4M, 3) are ``FieldFeatures``'
    stripes; field points p go to camera coordinates ``p @ m + offset``; ``k`` holds
    ``fx, fy, cx, cy, width, height`` in pixels. A stripe with both ends behind ``plane``
    is dropped, one with an end behind it is cut there first (its corners then lie at
    least ``plane`` minus half the line width in front of the lens); a stripe whose image
    misses the image is dropped (anti-aliasing would bleed it in). Non-finite corners fail
    every comparison and are dropped.
    """
    fxs, fys, cxs, cys = k[0] * SCALE, k[1] * SCALE, k[2] * SCALE, k[3] * SCALE
    right, bottom = k[4] * SCALE, k[5] * SCALE
    n = len(sides)
    cam = np.empty((4, 3))
    pix = np.empty((4, 2))
    count = 0
    for i in range(n):
        a, b = ends[2 * i], ends[2 * i + 1]
        za = a[0] * m[0, 2] + a[1] * m[1, 2] + a[2] * m[2, 2] + offset[2]
        zb = b[0] * m[0, 2] + b[1] * m[1, 2] + b[2] * m[2, 2] + offset[2]
        if not (za > plane or zb > plane):
            continue
        if za < plane or zb < plane:  # one end behind the plane: move it onto the plane
            _cut_stripe(a, b, sides[i], m, offset, plane, cam)
        else:
            for j in range(4):
                p = corners[4 * i + j]
                for c in range(3):
                    cam[j, c] = p[0] * m[0, c] + p[1] * m[1, c] + p[2] * m[2, c] + offset[c]
        for j in range(4):
            x, y, z = cam[j, 0], cam[j, 1], cam[j, 2]
            pix[j, 0] = (x * fxs + z * cxs) / z
            pix[j, 1] = (y * fys + z * cys) / z
        u_lo = min(min(pix[0, 0], pix[1, 0]), min(pix[2, 0], pix[3, 0]))
        u_hi = max(max(pix[0, 0], pix[1, 0]), max(pix[2, 0], pix[3, 0]))
        v_lo = min(min(pix[0, 1], pix[1, 1]), min(pix[2, 1], pix[3, 1]))
        v_hi = max(max(pix[0, 1], pix[1, 1]), max(pix[2, 1], pix[3, 1]))
        if u_hi >= 0 and u_lo <= right and v_hi >= 0 and v_lo <= bottom:
            for j in range(4):
                out[count, j, 0] = _fixed(pix[j, 0])
                out[count, j, 1] = _fixed(pix[j, 1])
            count += 1
    return count


@kernel
def _cut_stripe(
    a: np.ndarray,
    b: np.ndarray,
    side: np.ndarray,
    m: np.ndarray,
    offset: np.ndarray,
    plane: float,
    cam: np.ndarray,
) -> None:
    """Camera-frame corners (4, 3) into ``cam`` of the stripe from field end ``a`` to ``b``
    with the end behind ``plane`` moved onto it (the other end lies in front of it)."""
    ca, cb, s = np.empty(3), np.empty(3), np.empty(3)
    for c in range(3):
        ca[c] = a[0] * m[0, c] + a[1] * m[1, c] + a[2] * m[2, c] + offset[c]
        cb[c] = b[0] * m[0, c] + b[1] * m[1, c] + b[2] * m[2, c] + offset[c]
        s[c] = side[0] * m[0, c] + side[1] * m[1, c] + side[2] * m[2, c]
    t = min(max((plane - ca[2]) / (cb[2] - ca[2]), 0.0), 1.0)
    behind_a, behind_b = ca[2] < plane, cb[2] < plane
    for c in range(3):
        cut = ca[c] + t * (cb[c] - ca[c])
        if behind_a:
            ca[c] = cut
        elif behind_b:
            cb[c] = cut
    for c in range(3):
        cam[0, c] = ca[c] + s[c]
        cam[1, c] = cb[c] + s[c]
        cam[2, c] = cb[c] - s[c]
        cam[3, c] = ca[c] - s[c]


@kernel
def object_polygons(
    walls: np.ndarray,
    uprights: np.ndarray,
    m: np.ndarray,
    offset: np.ndarray,
    rows: np.ndarray,
    height: float,
    k: np.ndarray,
    pts: np.ndarray,
    spans: np.ndarray,
) -> None:
    """Fixed-point pixel polygons of goal walls and upright cylinders, in that order.

    ``walls`` (W, 4, 3) are quads in the field frame (field points p go to camera
    coordinates ``p @ m + offset``); ``uprights`` (U, 5) are cylinders ``x, y, half width,
    z0, z1`` in the body frame, each drawn as the vertical rectangle facing the camera
    (``rows``: the camera's right, down and forward axes in body coordinates, ``height``:
    its height); ``k`` holds ``fx, fy, cx, cy``. Writes the corners into ``pts`` (at least
    5 per polygon: a quad clipped at a plane keeps at most 5) int32 and each polygon's
    first corner and corner count into ``spans`` (count 0: wholly behind the lens).
    """
    n_w, n = len(walls), len(walls) + len(uprights)
    quad = np.empty((4, 3))
    body = np.empty((4, 3))
    at = 0
    for i in range(n):
        if i < n_w:
            wall = walls[i]
            for j in range(4):
                p = wall[j]
                for c in range(3):
                    quad[j, c] = p[0] * m[0, c] + p[1] * m[1, c] + p[2] * m[2, c] + offset[c]
        else:
            spec = uprights[i - n_w]
            x, y, half, z0, z1 = spec[0], spec[1], spec[2], spec[3], spec[4]
            d = math.hypot(x, y)
            if d == 0.0:
                d = 1.0
            sx, sy = -y / d * half, x / d * half
            body[0, 0], body[0, 1], body[0, 2] = x + sx, y + sy, z0
            body[1, 0], body[1, 1], body[1, 2] = x - sx, y - sy, z0
            body[2, 0], body[2, 1], body[2, 2] = x - sx, y - sy, z1
            body[3, 0], body[3, 1], body[3, 2] = x + sx, y + sy, z1
            for j in range(4):
                p = body[j]
                for c in range(3):
                    r = rows[c]
                    quad[j, c] = p[0] * r[0] + p[1] * r[1] + p[2] * r[2] - r[2] * height
        count = _polygon_pixels(quad, k, pts[at:])
        spans[i, 0], spans[i, 1] = at, count
        at += count


@kernel
def _polygon_pixels(quad: np.ndarray, k: np.ndarray, out: np.ndarray) -> int:
    """A camera-frame quad (4, 3) as fixed-point pixels into ``out``; the corner count.

    Wholly in front of ``PLANE``: the homogeneous projection. Otherwise a quad reaching
    behind the lens (depth at most ``NEAR``) is clipped at ``PLANE`` first (none left: 0).
    """
    fx, fy, cx, cy = k[0], k[1], k[2], k[3]
    nearest = min(min(quad[0, 2], quad[1, 2]), min(quad[2, 2], quad[3, 2]))
    if nearest > PLANE:
        fxs, fys, cxs, cys = fx * SCALE, fy * SCALE, cx * SCALE, cy * SCALE
        for j in range(4):
            x, y, z = quad[j, 0], quad[j, 1], quad[j, 2]
            out[j, 0] = _fixed((x * fxs + z * cxs) / z)
            out[j, 1] = _fixed((y * fys + z * cys) / z)
        return 4
    poly = _clip_near(quad) if nearest <= NEAR else quad
    n = len(poly)
    if n < 3:
        return 0
    for j in range(n):
        x, y, z = poly[j, 0], poly[j, 1], poly[j, 2]
        out[j, 0] = _fixed(pinhole(fx, cx, x, z) * SCALE)
        out[j, 1] = _fixed(pinhole(fy, cy, y, z) * SCALE)
    return n


@kernel
def _clip_near(poly: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman clipping of a polygon (n, 3) against the plane depth = PLANE."""
    n = len(poly)
    out = np.empty((n + 1, 3))
    count = 0
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        a_in, b_in = a[2] >= PLANE, b[2] >= PLANE
        if a_in:
            for c in range(3):
                out[count, c] = a[c]
            count += 1
        if a_in != b_in:
            t = (PLANE - a[2]) / (b[2] - a[2])
            for c in range(3):
                out[count, c] = a[c] + t * (b[c] - a[c])
            count += 1
    return out[:count]


@kernel
def sky_quad(
    u0: float,
    v0: float,
    u1: float,
    v1: float,
    du: float,
    dv: float,
    nu: float,
    nv: float,
    far: float,
    out: np.ndarray,
) -> None:
    """Fixed-point pixels into ``out`` (4, 2) int32 of the quad over the horizon through
    (u0, v0) and (u1, v1) (unit direction ``du, dv``), reaching ``far`` pixels along it
    and towards the sky (unit normal ``nu, nv``)."""
    out[0, 0], out[0, 1] = _fixed((u0 - du * far) * SCALE), _fixed((v0 - dv * far) * SCALE)
    out[1, 0], out[1, 1] = _fixed((u1 + du * far) * SCALE), _fixed((v1 + dv * far) * SCALE)
    out[2, 0] = _fixed((u1 + (du + nu) * far) * SCALE)
    out[2, 1] = _fixed((v1 + (dv + nv) * far) * SCALE)
    out[3, 0] = _fixed((u0 + (nu - du) * far) * SCALE)
    out[3, 1] = _fixed((v0 + (nv - dv) * far) * SCALE)


@kernel
def blur_and_noise(
    painted: np.ndarray,
    noise: np.ndarray,
    dv: int,
    du: int,
    blur: bool,
    rows: np.ndarray,
    image: np.ndarray,
) -> None:
    """The camera's optics and sensor over a painted (H, W, C) uint8 image, into ``image``
    (the same shape; ``rows``: (H, W * C) int16 scratch).

    With ``blur``, OpenCV's 3 x 3 Gaussian (the fixed-point kernel it uses for sigma 0.8:
    weights 1 2 1 across and down, sums of 16 rounded half up, borders reflected without
    repeating the edge pixel); then ``noise`` (H', W' * C) int16 from row ``dv`` and
    column ``du`` is added with saturation. Integer arithmetic in int16 throughout (sums
    stay below 4100), which the compiler vectorises.
    """
    h, w, ch = painted.shape
    wc = w * ch
    src = painted.reshape(h, wc)
    out = image.reshape(h, wc)
    two, eight, four = np.int16(2), np.int16(8), np.int16(4)
    zero, full = np.int16(0), np.int16(255)
    for y in range(h):  # across: the edge pixel's neighbour stands in for the one beyond
        line, across = src[y], rows[y]
        if not blur:
            for x in range(wc):
                across[x] = line[x]
            continue
        left, mid, right = line[: wc - 2 * ch], line[ch : wc - ch], line[2 * ch :]
        inner = across[ch : wc - ch]
        for x in range(wc - 2 * ch):
            inner[x] = np.int16(left[x]) + two * np.int16(mid[x]) + np.int16(right[x])
        for c in range(ch):
            across[c] = two * (np.int16(line[c]) + np.int16(line[ch + c]))
            last = wc - ch + c
            across[last] = two * (np.int16(line[last]) + np.int16(line[last - ch]))
    for y in range(h):  # down, rounded, plus noise, saturated
        here, grain, dst = rows[y], noise[dv + y, du * ch : du * ch + wc], out[y]
        if blur:
            above = rows[y - 1] if y > 0 else rows[1]
            below = rows[y + 1] if y < h - 1 else rows[h - 2]
            for x in range(wc):
                total = np.int16(np.int16(above[x] + two * here[x]) + np.int16(below[x] + eight))
                v = np.int16(np.int16(total >> four) + grain[x])
                v = v if v > zero else zero
                dst[x] = v if v < full else full
        else:
            for x in range(wc):
                v = np.int16(here[x] + grain[x])
                v = v if v > zero else zero
                dst[x] = v if v < full else full
