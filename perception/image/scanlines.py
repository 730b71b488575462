"""Scan lines perpendicular to the horizon, and the segments found along them.

A scan line runs down the image across the horizon, one sample per pixel. Segments are
runs of samples of one value (``runs``: a colour class, say); edge runs are runs of steps
whose brightness (Y) rises or falls from one sample to the next against a fixed threshold
(``edge_runs``). ``flat_scan`` lays the lines of the field line scan end to end, the layout the
stripe kernel (``detect.stripes``) reads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property, lru_cache

import numpy as np

from perception.camera import Camera

RISING, FALLING = 1, -1  # ``edge_runs`` values
ROW_STEP = 6  # image rows between the extra scans along rows (for lines running down)


@dataclass(frozen=True)
class ScanLines:
    """Sample pixels of all scan lines: ``u``, ``v`` (L, S) ints, ``valid`` inside the image,
    ``horizon`` (L,) the first sample below the horizon. ``pixel`` (S, L) holds the flat
    image index ``v * width + u`` of each sample, sample-major (the order kernels read the
    image in; invalid samples read pixel 0). ``columns`` is set when the lines are image
    columns (no roll)."""

    u: np.ndarray
    v: np.ndarray
    valid: np.ndarray
    horizon: np.ndarray
    step: int
    pixel: np.ndarray
    columns: np.ndarray | None = None

    def pixels(self, line: list[int], sample: list[int]) -> tuple[list[int], list[int]]:
        """Pixel columns and rows of a few samples (plain ints: for the few samples a
        detector reads, cheaper than array indexing)."""
        if self.columns is not None:  # a column's samples are its rows
            cols = self._column_list
            return [cols[i] for i in line], list(sample)
        u, v = self.u, self.v
        return (
            [int(u[i, j]) for i, j in zip(line, sample, strict=True)],
            [int(v[i, j]) for i, j in zip(line, sample, strict=True)],
        )

    @cached_property
    def _column_list(self) -> list[int]:
        return [] if self.columns is None else self.columns.tolist()


def scan_lines(camera: Camera, step: int = 4) -> ScanLines:
    k = camera.intrinsics
    if step < 1:
        raise ValueError(f"scan line step={step}: must be at least one pixel")
    if camera.roll == 0:  # a level horizon: the scan lines are image columns
        tilt = camera.tilt
        hv = k.cy - k.fy * math.tan(tilt) if abs(tilt) < math.pi / 2 - 1e-9 else 0.0
        return _columns(k.width, k.height, step, int(min(max(math.ceil(hv), 0), k.height)))
    line = camera.horizon()
    if line is None:
        raise ValueError(f"camera roll={camera.roll}: no horizon to scan from")
    # a rolled horizon: lines along its normal, spaced along it, covering the whole image
    (u0, v0), (u1, v1) = line
    du, dv = u1 - u0, v1 - v0
    norm = math.hypot(du, dv)
    du, dv = du / norm, dv / norm
    nu, nv = -dv, du  # normal; make it point down the image
    if nv < 0:
        nu, nv = -nu, -nv
    diag = math.hypot(k.width, k.height)
    cu, cv = k.cx, k.cy
    # foot of the image centre on the horizon
    t = (cu - u0) * du + (cv - v0) * dv
    fu, fv = u0 + t * du, v0 + t * dv
    offsets = np.arange(-diag, diag, step)
    s = np.arange(-int(diag) - int(abs(t)), int(diag) + int(abs(t)))
    uu = np.rint(fu + offsets[:, None] * du + s[None, :] * nu).astype(int)
    vv = np.rint(fv + offsets[:, None] * dv + s[None, :] * nv).astype(int)
    valid = (uu >= 0) & (uu < k.width) & (vv >= 0) & (vv < k.height)
    keep = valid.any(axis=1)
    uu, vv, valid = uu[keep], vv[keep], valid[keep]
    horizon = np.full(len(uu), int(np.searchsorted(s, 0)))
    uu, vv = np.where(valid, uu, 0), np.where(valid, vv, 0)
    pixel = np.ascontiguousarray((vv * k.width + uu).T)
    return ScanLines(uu, vv, valid, horizon, step, pixel)


@lru_cache(maxsize=1024)
def _columns(width: int, height: int, step: int, start: int) -> ScanLines:
    """Image columns every ``step`` pixels, below the horizon from row ``start`` on (one
    object per horizon row: level cameras repeat them)."""
    u, v, valid, pixel, cols = _column_grid(width, height, step)
    return ScanLines(u, v, valid, np.full(len(cols), start), step, pixel, cols)


@lru_cache(maxsize=16)
def _column_grid(
    width: int, height: int, step: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    cols = np.arange(step // 2, width, step)
    u = np.broadcast_to(cols[:, None], (len(cols), height))
    v = np.broadcast_to(np.arange(height)[None, :], (len(cols), height))
    pixel = np.arange(height)[:, None] * width + cols[None, :]
    return u, v, np.ones(u.shape, bool), pixel, cols


@dataclass(frozen=True, eq=False)
class FlatScan:
    """Scan lines laid end to end, so that one pass covers them all.

    Line ``l`` holds samples ``start[l]`` .. ``start[l + 1] - 1`` (``start`` (L + 1,)); sample
    ``i`` reads image pixel ``pixel[i]`` (flat index ``v * width + u``). Straight lines (image
    columns and rows) also give it as ``first[l] + (i - start[l]) * stride[l]``, which kernels
    read faster than an index array (``first`` and ``stride`` are empty for rolled lines).
    ``lowest`` (L,) is each line's first position below the horizon. For straight lines, the
    image point of a (continuous) position ``p`` on line ``l`` is ``base[l] + p * along[l]``;
    rolled lines (``base`` empty) interpolate their pixels. ``row`` (L,) is the image row a
    line scans along, -1 for a column (straight lines only).
    """

    pixel: np.ndarray
    start: np.ndarray
    first: np.ndarray
    stride: np.ndarray
    lowest: np.ndarray
    base: np.ndarray
    along: np.ndarray
    row: np.ndarray | None = None


def flat_scan(lines: ScanLines, width: int, height: int, row_step: int = ROW_STEP) -> FlatScan:
    """The line scan: ``lines`` end to end, for image columns followed by image rows every
    ``row_step`` below the horizon (lines that run down the image cross no column often)."""
    if lines.columns is None:
        pixel = (lines.v * width + lines.u).ravel()
        n_lines, n = lines.u.shape
        return _flat(pixel, [n] * n_lines, lines.horizon + 1.0)
    c, top = lines.columns, int(lines.horizon[0])
    first_row = top + row_step // 2
    # one layout per phase of the rows (rows above the horizon are scanned but never count)
    scan = _column_scan(width, height, lines.step, int(c[0]), len(c), first_row % row_step,
                        row_step)  # fmt: skip
    return _below_horizon(scan, top, first_row)


@lru_cache(maxsize=64)
def _column_scan(
    width: int, height: int, step: int, first: int, n_cols: int, phase: int, row_step: int
) -> FlatScan:
    cols = first + step * np.arange(n_cols)
    rows = np.arange(phase, height, row_step)
    pixel = np.concatenate(
        [
            (np.arange(height)[None, :] * width + cols[:, None]).ravel(),
            (rows[:, None] * width + np.arange(width)[None, :]).ravel(),
        ]
    )
    row = np.concatenate([np.full(n_cols, -1), rows])
    base = np.concatenate(
        [
            np.column_stack([cols + 0.5, np.zeros(n_cols)]),
            np.column_stack([np.zeros(len(rows)), rows + 0.5]),
        ]
    )
    along = np.concatenate([np.tile([0.0, 1.0], (n_cols, 1)), np.tile([1.0, 0.0], (len(rows), 1))])
    lengths = [height] * n_cols + [width] * len(rows)
    line_first = np.concatenate([cols, rows * width])
    stride = np.concatenate([np.full(n_cols, width), np.ones(len(rows), np.intp)])
    return _flat(pixel, lengths, np.zeros(len(lengths)), base, along, row, line_first, stride)


@lru_cache(maxsize=1024)
def _below_horizon(scan: FlatScan, top: int, first_row: int) -> FlatScan:
    """A column scan with the first position below the horizon of each line: columns from
    the horizon's row ``top`` on, rows from ``first_row`` on wholly, rows above it not at all."""
    row = scan.row
    assert row is not None
    lowest = np.where(row >= first_row, -np.inf, np.inf)
    lowest[row < 0] = top + 1.0
    return replace(scan, lowest=lowest + scan.start[:-1])


def _flat(
    pixel: np.ndarray,
    lengths: list[int],
    lowest: np.ndarray,
    base: np.ndarray | None = None,
    along: np.ndarray | None = None,
    row: np.ndarray | None = None,
    first: np.ndarray | None = None,
    stride: np.ndarray | None = None,
) -> FlatScan:
    """A ``FlatScan`` from its samples' pixels and the lines' lengths; ``lowest``, ``base``
    and ``along`` per line in positions along the line (made flat here)."""
    start = np.concatenate([[0], np.cumsum(lengths)]).astype(np.intp)
    if base is None or along is None:
        base = along = np.zeros((0, 2))
    else:
        base = base - start[:-1, None] * along
    none = np.zeros(0, np.intp)
    return FlatScan(
        pixel.astype(np.intp), start, none if first is None else first.astype(np.intp),
        none if stride is None else stride.astype(np.intp), lowest + start[:-1], base, along,
        row,
    )  # fmt: skip


@dataclass(frozen=True)
class Segments:
    """Runs along scan lines: scan line index, first sample, end sample (exclusive), value."""

    line: np.ndarray
    start: np.ndarray
    end: np.ndarray
    value: np.ndarray

    def __len__(self) -> int:
        return len(self.line)


def runs(values: np.ndarray) -> Segments:
    """Run-length segments of each row of ``values`` (L, S)."""
    n_lines, n = values.shape
    change = np.ones((n_lines, n), dtype=bool)
    change[:, 1:] = values[:, 1:] != values[:, :-1]
    line, start = np.nonzero(change)
    end = np.empty_like(start)
    end[:-1] = start[1:]
    if len(end):
        end[-1] = n
    last = np.ones(len(line), dtype=bool)
    last[:-1] = line[1:] != line[:-1]
    end[last] = n
    return Segments(line, start, end, values[line, start])


def edge_runs(y: np.ndarray, threshold: int) -> Segments:
    """The runs of steps from one sample to the next whose brightness rises (value
    ``RISING``) or falls (``FALLING``) by more than ``threshold``, in scan order (``y`` (L, S)
    brightness). Flat runs are left out: most steps of a camera image are flat, so
    working on the few others costs much less than run-length coding everything."""
    n_lines, n = y.shape
    d = np.zeros((n_lines, n), dtype=np.int16)  # the extra last step is flat: a line break
    np.subtract(y[:, 1:], y[:, :-1], out=d[:, :-1], dtype=np.int16)  # also for uint8 input
    flat = d.ravel()
    idx = np.flatnonzero(np.abs(flat) > threshold)
    value = np.sign(flat.take(idx))
    if not len(idx):
        return Segments(idx, idx, idx, value)
    # a run goes on where the next non-flat step follows directly with the same sign
    new = np.empty(len(idx), dtype=bool)
    new[0] = True
    new[1:] = (idx[1:] - idx[:-1] != 1) | (value[1:] != value[:-1])
    first = np.flatnonzero(new)
    last = np.concatenate((first[1:] - 1, [len(idx) - 1]))
    start = idx.take(first)
    line, sample = np.divmod(start, n)
    return Segments(line, sample, idx.take(last) - line * n + 1, value.take(first))
