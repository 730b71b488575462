"""Field line stripes along the line scan, compiled: where a scan crosses a white line.

Along a scan, a line is a run of rising brightness steps followed, at most ``MAX_GAP`` flat
steps later, by a run of falling ones, on green carpet, with a bright and grey (unsaturated)
middle. Its centre is the middle of the rise's and the fall's middles, then back-projected
onto the ground. Stripes whose rise meets its fall directly come first (in scan order), then
those with flat steps between them (in scan order).
"""

from __future__ import annotations

import numpy as np

from perception.camera import Camera
from perception.colors import ColorClass
from perception.colortable import ColorTable, cell_class
from perception.jit import kernel
from perception.scanlines import FlatScan

THRESHOLD = 10  # Y step that counts as a rise or fall
MAX_GAP = 30  # flat samples allowed on top of a (near, thick) line
MAX_CHROMA = 40  # |U - 128| + |V - 128| of a white line's middle
_GREEN = int(ColorClass.GREEN)


def stripe_points(
    image: np.ndarray, camera: Camera, table: ColorTable, scan: FlatScan
) -> tuple[np.ndarray, np.ndarray]:
    """Image points (N, 2) of the stripes along ``scan`` and their ground points (N, 2, body
    frame), those whose ray meets the ground only. One kernel call."""
    return _line_points(
        table.flat, image.reshape(-1), scan.pixel, scan.line, scan.lowest, scan.base,
        scan.along, image.shape[1], ray_map(camera), camera.height,
    )  # fmt: skip


def ray_map(camera: Camera) -> np.ndarray:
    """(3, 3): the (unnormalised) viewing ray of pixel (u, v) in the body frame is
    ``u * m[0] + v * m[1] + m[2]`` (an affine map: taken from three of the camera's rays)."""
    m = np.array([camera.ray_point(1.0, 0.0), camera.ray_point(0.0, 1.0),
                  camera.ray_point(0.0, 0.0)])  # fmt: skip
    m[:2] -= m[2]
    return m


@kernel
def _line_points(
    cells: np.ndarray,
    image: np.ndarray,
    pixel: np.ndarray,
    line: np.ndarray,
    lowest: np.ndarray,
    base: np.ndarray,
    along: np.ndarray,
    width: int,
    ray: np.ndarray,
    height: float,
) -> tuple[np.ndarray, np.ndarray]:
    first, last, rising = _edge_runs(image, pixel, line)
    on, centre = _stripes(cells, image, pixel, line, lowest, first, last, rising)
    n = on.size
    uv = np.empty((n, 2))
    for k in range(n):
        p = centre[k]
        if base.shape[0]:
            li = on[k]
            uv[k, 0] = base[li, 0] + p * along[li, 0]
            uv[k, 1] = base[li, 1] + p * along[li, 1]
        else:  # rolled scan lines: the pixel of the sample, moved on by the fraction
            at = int(p)
            uv[k, 0] = pixel[at] % width + 0.5
            uv[k, 1] = pixel[at] // width + (p - at)
    xy, valid = ground_points(uv, ray, height)
    return uv[valid], xy[valid]


@kernel
def _edge_runs(
    image: np.ndarray, pixel: np.ndarray, line: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Runs of rising or falling brightness steps along the scan (step ``i`` goes from sample
    ``i`` to ``i + 1``; steps from one line into the next are flat): each run's first and
    last step and whether it rises."""
    n = pixel.size
    first = np.empty(n, np.intp)
    last = np.empty(n, np.intp)
    rising = np.empty(n, np.bool_)
    runs = 0
    for i in range(n - 1):
        if line[i + 1] != line[i]:
            continue
        d = np.intp(image[3 * pixel[i + 1]]) - np.intp(image[3 * pixel[i]])
        if -THRESHOLD <= d <= THRESHOLD:
            continue
        up = d > 0
        if runs and last[runs - 1] == i - 1 and rising[runs - 1] == up:
            last[runs - 1] = i
        else:
            first[runs], last[runs], rising[runs] = i, i, up
            runs += 1
    return first[:runs], last[:runs], rising[:runs]


@kernel
def _stripes(
    cells: np.ndarray,
    image: np.ndarray,
    pixel: np.ndarray,
    line: np.ndarray,
    lowest: np.ndarray,
    first: np.ndarray,
    last: np.ndarray,
    rising: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Stripes from a rising run and the falling run after it: scan line and centre (a
    continuous position in the scan) of each, the directly met pairs first."""
    on = np.empty(first.size, np.intp)
    centre = np.empty(first.size)
    n = 0
    for direct in (True, False):
        for j in range(first.size - 1):
            gap = first[j + 1] - last[j]  # flat steps between them plus one
            if not rising[j] or rising[j + 1] or (gap == 1) != direct or gap > MAX_GAP + 1:
                continue
            p0, p3 = first[j], last[j + 1]
            c = (p0 + last[j] + first[j + 1] + p3 + 4) / 4
            li = line[p0]
            if line[p3] != li or c < lowest[li]:
                continue
            before = p0 - 1 if p0 and line[p0 - 1] == li else p0
            mid, out = 3 * pixel[int(c)], 3 * pixel[before]
            grey = (
                abs(np.intp(image[mid + 1]) - 128) + abs(np.intp(image[mid + 2]) - 128)
                <= MAX_CHROMA
            )
            bright = np.intp(image[mid]) >= np.intp(image[out]) + 2 * THRESHOLD
            if grey and bright and cell_class(cells, image, pixel[before]) == _GREEN:
                on[n], centre[n] = li, c
                n += 1
    return on[:n], centre[:n]


@kernel
def ground_points(uv: np.ndarray, ray: np.ndarray, height: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the rays of pixels (N, 2) meet the ground (N, 2), for a camera ``height`` above
    it with ray map ``ray`` (see ``ray_map``), and whether they do (rays nearly parallel to
    the ground do not)."""
    n = uv.shape[0]
    xy = np.zeros((n, 2))
    valid = np.zeros(n, np.bool_)
    for k in range(n):
        u, v = uv[k, 0], uv[k, 1]
        dx = u * ray[0, 0] + v * ray[1, 0] + ray[2, 0]
        dy = u * ray[0, 1] + v * ray[1, 1] + ray[2, 1]
        dz = u * ray[0, 2] + v * ray[1, 2] + ray[2, 2]
        if -dz > 1e-6 * (abs(dx) + abs(dy) + abs(dz)):
            t = -height / dz
            xy[k, 0], xy[k, 1] = dx * t, dy * t
            valid[k] = True
    return xy, valid
