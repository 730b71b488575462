"""Compiled loops for perception's hot paths.

A camera frame is a few hundred small computations: as numpy or OpenCV calls each costs
microseconds of call overhead, as plain Python each line costs a tenth of one. The frame
budget (1 ms for render plus vision, a twentieth of that for the geometric mode) needs
them compiled. ``kernel`` compiles a function of numbers and arrays with numba on first
use and caches the machine code beside the source (``__pycache__``), so only the first
run after a change pays the compile time.

numba checks only a kernel's own source file, not the kernels it calls in other modules:
``perception.kernel_cache.drop_stale_kernels`` (run here, at import) drops the package's cached
kernels whenever any of its sources changes, or ``sim2d/geometry.py``, whose ``wrap_angle``
kernels call compiled (``wrap_angle`` here).

Kernels follow numpy's rules for floats (a division by zero gives inf or nan, not an
exception): guard divisions where the Python code would.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba
from numba import njit

from perception.kernel_cache import drop_stale_kernels
from sim2d import geometry

F = TypeVar("F", bound=Callable[..., Any])

_GEOMETRY = hashlib.sha256(Path(geometry.__file__).read_bytes()).hexdigest()
drop_stale_kernels(salt=f"numba {numba.__version__}; sim2d.geometry {_GEOMETRY}")


def kernel(fn: F) -> F:
    """``fn`` compiled in nopython mode, cached on disk."""
    # the dispatcher is called like fn itself
    return cast(F, njit(cache=True, nogil=True, error_model="numpy")(fn))


wrap_angle = kernel(geometry.wrap_angle)  # for kernels: the angle (radians) in [-pi, pi)
