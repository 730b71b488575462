"""The geometric kernel as a C function, for ``perception.geometric._percept_glue`` to call.

numba's dispatcher checks the type of every argument on each call: 4 us of a frame between
image frames, when its tables are out of the caches. ``ADDRESS`` is a C entry point of
``perception.geometric.fast_camera._percepts`` that takes raw pointers instead: the frame's
numbers, the packed tables, the random state, the errors' memory and the output array, each with its
length, and an array of three counts it writes back. It is compiled (or loaded from numba's
cache) when this module is imported: ``perception.geometric.fast_camera`` imports it with its first
camera.
"""

from __future__ import annotations

from numba import carray, cfunc, types

from perception.geometric.errors import MEMORY_COLUMNS
from perception.geometric.fast_camera import _percepts

_F64, _I64 = types.CPointer(types.float64), types.int64
SIGNATURE = types.void(
    _F64, _I64, _F64, _I64, types.CPointer(types.uint64), _F64, _I64, _F64, _I64,
    types.CPointer(_I64),
)  # fmt: skip
RANDOM_WORDS = 4  # ``view_noise.random_state``


@cfunc(SIGNATURE, cache=True, error_model="numpy")
def _entry(frame, n_frame, tables, n_tables, state, memory, n_memory, out, n_out, counts):
    # (argument types: SIGNATURE)
    n_obj, n_cross, n_pts = _percepts(
        carray(frame, (n_frame,)),
        carray(tables, (n_tables,)),
        carray(state, (RANDOM_WORDS,)),
        carray(memory, (n_memory // MEMORY_COLUMNS, MEMORY_COLUMNS)),
        carray(out, (n_out,)),
    )
    written = carray(counts, (3,))
    written[0], written[1], written[2] = n_obj, n_cross, n_pts


ADDRESS: int = _entry.address  # the C function pointer
