"""Small helpers of the geometric mode's kernels, in place of numba's generic versions.

numba's row assignment from a tuple (``a[i] = (x, y)``) and its ``np.searchsorted``
compile general machinery (shape checks with formatted error messages, NaN
and kind handling): seconds of compile time each, for a few numbers a frame.

Also for compile time: numba compiles a kernel once for each constant integer or bool it is
called with (``f(a, 0)`` and ``f(a, n)`` are two compilations), so counters handed to
kernels start as ``np.int64(0)``, not as the literal 0.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from perception.jit import kernel


@kernel
def set_row(a: np.ndarray, i: int | np.integer, values: tuple[float, ...]) -> None:
    """``a[i] = values`` for a tuple of floats."""
    for j in range(len(values)):
        a[i, j] = values[j]


@kernel
def bisect_left(a: np.ndarray, x: float) -> int:
    """Python's ``bisect.bisect_left`` of sorted ``a``: how many values are below x."""
    lo, hi = 0, len(a)
    while lo < hi:
        mid = (lo + hi) // 2
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@kernel
def bisect_right(a: np.ndarray, x: float) -> int:
    """Python's ``bisect.bisect_right`` of sorted ``a``: how many values are at most x."""
    lo, hi = 0, len(a)
    while lo < hi:
        mid = (lo + hi) // 2
        if x < a[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


def pack(tables: Sequence[npt.ArrayLike]) -> np.ndarray:
    """Float tables in one flat array, for one kernel argument in place of many (each
    argument costs numba's dispatch a fraction of a microsecond). A header of offset, rows
    and columns per table comes first; ``unpack(flat, i)`` gives table i back (a 1-d table
    comes back as one row)."""
    arrays = tuple(np.asarray(t, dtype=float) for t in tables)
    shapes = [t.shape if t.ndim == 2 else (1, t.size) for t in arrays]
    header: list[int] = []
    at = 3 * len(arrays)
    for rows, cols in shapes:
        header += (at, rows, cols)
        at += rows * cols
    return np.concatenate([np.array(header, dtype=float), *(t.ravel() for t in arrays)])


@kernel
def unpack(flat: np.ndarray, i: int | np.integer) -> np.ndarray:
    """Table i of ``pack``'s array, as a (rows, columns) view."""
    at, rows, cols = int(flat[3 * i]), int(flat[3 * i + 1]), int(flat[3 * i + 2])
    return flat[at : at + rows * cols].reshape((rows, cols))
