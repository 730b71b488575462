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
from perception.image.colors import ColorClass
from perception.image.colortable import ColorTable, cell_class
from perception.image.scanlines import FlatScan
from perception.jit import kernel

THRESHOLD = 10  # Y step that counts as a rise or fall
MAX_GAP = 30  # flat samples allowed on top of a (near, thick) line
MAX_CHROMA = 40  # |U - 128| + |V - 128| of a white line's middle
_GREEN = int(ColorClass.GREEN)
# a FlatScan as kernels take it: its pixel, start, first and stride arrays
ScanArrays = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def stripe_points(
    image: np.ndarray, width: int, ray: tuple[float, ...], height: float, table: ColorTable,
    scan: FlatScan,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Image points (N, 2) of the stripes along ``scan`` in a flat YUV ``image`` ``width``
    pixels wide, and their ground points (N, 2, body frame) for a camera ``height`` above
    the ground with ray map ``ray``, those whose ray meets the ground only. One kernel
    call."""
    return _stripe_points(
        table.flat, image, scan.pixel, scan.start, scan.first, scan.stride, scan.lowest,
        scan.base, scan.along, width, ray, height,
    )  # fmt: skip


def ray_map(camera: Camera) -> tuple[float, ...]:
    """``(a, b, c)`` of three (x, y, z), flat: the (unnormalised) viewing ray of pixel
    (u, v) in the body frame is ``u * a + v * b + c`` (an affine map, taken from three of
    the camera's rays; a tuple, which a kernel takes faster than a small array)."""
    ox, oy, oz = camera.ray_point(0.0, 0.0)
    ux, uy, uz = camera.ray_point(1.0, 0.0)
    vx, vy, vz = camera.ray_point(0.0, 1.0)
    return (ux - ox, uy - oy, uz - oz, vx - ox, vy - oy, vz - oz, ox, oy, oz)


@kernel
def _stripe_points(
    cells: np.ndarray,
    image: np.ndarray,
    pixel: np.ndarray,
    start: np.ndarray,
    first: np.ndarray,
    stride: np.ndarray,
    lowest: np.ndarray,
    base: np.ndarray,
    along: np.ndarray,
    width: int,
    ray: tuple[float, ...],
    height: float,
) -> tuple[np.ndarray, np.ndarray]:
    """``stripe_points`` on the arrays of its scan."""
    scan = (pixel, start, first, stride)
    on, centre = _stripes(cells, image, scan, lowest, _edge_runs(image, scan))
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
def _pixel(scan: ScanArrays, li: int, i: int) -> int:
    """The flat image index of sample ``i`` (on line ``li``) of a scan ``(pixel, start,
    first, stride)`` (the arrays of a ``FlatScan``)."""
    pixel, start, first, stride = scan
    if stride.size:  # (typed locals: numba cannot compile typing.cast)
        on_line: int = first[li] + (i - start[li]) * stride[li]
        return on_line
    listed: int = pixel[i]
    return listed


@kernel
def _brightness(image: np.ndarray, scan: ScanArrays) -> np.ndarray:
    """Y of every sample of the scan (see ``_pixel``). Neighbouring straight lines of one
    shape that run down the image (columns) are read together, an image row at a time:
    reading the image a column at a time is much slower."""
    pixel, start, first, stride = scan
    y = np.empty(start[-1], np.int16)
    if not stride.size:  # rolled lines: by index
        for i in range(y.size):
            y[i] = image[3 * pixel[i]]
        return y
    a = 0
    while a < stride.size:
        n, step = start[a + 1] - start[a], stride[a]
        b = a + 1  # lines a .. b - 1 have the same length and stride
        while step != 1 and b < stride.size and stride[b] == step and start[b + 1] - start[b] == n:
            b += 1
        if b == a + 1:
            p = 3 * first[a]
            for i in range(start[a], start[a + 1]):
                y[i] = image[p]
                p += 3 * step
        else:
            for i in range(n):
                at = 3 * i * step
                for li in range(a, b):
                    y[start[li] + i] = image[3 * first[li] + at]
        a = b
    return y


@kernel
def _edge_runs(image: np.ndarray, scan: ScanArrays) -> tuple[np.ndarray, ...]:
    """Runs of rising or falling brightness steps along each line of the scan (step ``i``
    goes from sample ``i`` to ``i + 1``; steps from one line into the next do not count):
    each run's line, first and last step and whether it rises. The steps that are not flat
    are listed first, without branches (whether a step is flat is noise to a branch
    predictor)."""
    y = _brightness(image, scan)
    start = scan[1]
    steps = np.empty(y.size, np.intp)
    k = 0
    for i in range(y.size - 1):
        steps[k] = i
        k += abs(y[i + 1] - y[i]) > THRESHOLD
    line = np.empty(k, np.intp)
    run_first = np.empty(k, np.intp)
    run_last = np.empty(k, np.intp)
    rising = np.empty(k, np.bool_)
    runs = 0
    li = 0
    for j in range(k):
        i = steps[j]
        while start[li + 1] <= i:
            li += 1
        if i == start[li + 1] - 1:
            continue  # from one line into the next
        up = y[i + 1] > y[i]
        if runs and run_last[runs - 1] == i - 1 and rising[runs - 1] == up:
            run_last[runs - 1] = i
        else:
            line[runs], run_first[runs], run_last[runs], rising[runs] = li, i, i, up
            runs += 1
    return line[:runs], run_first[:runs], run_last[:runs], rising[:runs]


@kernel
def _stripes(
    cells: np.ndarray,
    image: np.ndarray,
    scan: ScanArrays,
    lowest: np.ndarray,
    runs: tuple[np.ndarray, ...],
) -> tuple[np.ndarray, np.ndarray]:
    """Stripes from a rising run and the falling run after it (``runs`` of ``_edge_runs``):
    scan line and centre (a continuous position in the scan) of each, the directly met
    pairs first."""
    line, run_first, run_last, rising = runs
    start = scan[1]
    on = np.empty(line.size, np.intp)
    centre = np.empty(line.size)
    n = 0
    for direct in (True, False):
        for j in range(line.size - 1):
            gap = run_first[j + 1] - run_last[j]  # flat steps between them plus one
            if not rising[j] or rising[j + 1] or (gap == 1) != direct or gap > MAX_GAP + 1:
                continue
            li, p0 = line[j], run_first[j]
            c = (p0 + run_last[j] + run_first[j + 1] + run_last[j + 1] + 4) / 4
            if line[j + 1] != li or c < lowest[li]:
                continue
            mid = 3 * _pixel(scan, li, int(c))
            before = _pixel(scan, li, max(p0 - 1, start[li]))
            grey = abs(np.intp(image[mid + 1]) - 128) + abs(np.intp(image[mid + 2]) - 128)
            bright = np.intp(image[mid]) >= np.intp(image[3 * before]) + 2 * THRESHOLD
            if grey <= MAX_CHROMA and bright and cell_class(cells, image, before) == _GREEN:
                on[n], centre[n] = li, c
                n += 1
    return on[:n], centre[:n]


@kernel
def ground_points(
    uv: np.ndarray, ray: tuple[float, ...], height: float
) -> tuple[np.ndarray, np.ndarray]:
    """Where the rays of pixels (N, 2) meet the ground (N, 2), and whether they do (see
    ``ground_point``)."""
    n = uv.shape[0]
    xy = np.zeros((n, 2))
    valid = np.zeros(n, np.bool_)
    for k in range(n):
        valid[k], xy[k, 0], xy[k, 1] = ground_point(ray, height, uv[k, 0], uv[k, 1])
    return xy, valid


@kernel
def ground_point(
    ray: tuple[float, ...], height: float, u: float, v: float
) -> tuple[bool, float, float]:
    """Whether the ray of pixel (u, v) meets the ground, for a camera ``height`` above it
    with ray map ``ray`` (see ``ray_map``), and where (x, y; 0, 0 when not): rays nearly
    parallel to the ground do not (``Camera.back_project``'s rule)."""
    dx = u * ray[0] + v * ray[3] + ray[6]
    dy = u * ray[1] + v * ray[4] + ray[7]
    dz = u * ray[2] + v * ray[5] + ray[8]
    if -dz > 1e-6 * (abs(dx) + abs(dy) + abs(dz)):
        t = -height / dz
        return True, dx * t, dy * t
    return False, 0.0, 0.0
