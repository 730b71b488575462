"""The geometric frame's steps around its kernel, in C (``percept_glue.c``), and what they get.

A geometric frame is one compiled kernel call (``frame.frame_percepts``, about 13 us) wrapped
in steps that read some thirty numbers off the ``SensorFrame`` and make a handful of percept
objects. Run by the Python interpreter those steps took 23 us a frame between image frames,
numba's dispatch 4 us more; the C module ``perception.geometric._percept_glue`` runs them
without bytecode: it reads the numbers with the C API, calls the kernel through the address
of its C entry point (``ENTRY``, which takes raw pointers) and makes the percepts by writing
their slots, without running their ``__init__``.

The C source knows no layout. ``prepare`` hands it, once a camera, everything it needs:
the entry point's address and the kernel's arrays; how to read a frame into the ``FRAME``
and ``ROBOT`` records (``fast_view.FRAME_SOURCES``: each field's place in its record and the
attributes it is read from); where the ``OBJECT`` and ``CROSSING`` records the kernel writes
keep each field; the percept classes, whose slots it finds by name; and each object row's
landmark and each crossing row's kind. ``perceive(frame, camera)`` then gives the frame's
``Percepts``; None when the kernel refuses the camera (the caller raises the camera's
error); or, when the robot records have no room for the frame's robots, how many there are.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import carray, cfunc, types  # type: ignore[attr-defined]

try:
    from perception.geometric import _percept_glue
except ImportError as missing:  # a broken install: setup.py builds it or fails
    raise ImportError(
        "perception.geometric._percept_glue was not built: the geometric mode needs a C "
        "compiler and Python's headers when the project is installed (pip install -e .)"
    ) from missing
from perception.geometric.errors import CROSSING, MEMORY, NOISE_SETTINGS, OBJECT
from perception.geometric.frame import frame_percepts
from perception.percepts import (
    BallPercept,
    LandmarkPercept,
    LineCrossing,
    LinePoints,
    Percepts,
    RobotPercept,
)
from perception.visibility.fast_view import (
    FRAME,
    FRAME_SOURCES,
    ROBOT,
    ROBOT_SOURCES,
    ROBOTS_SOURCE,
    TEAM_SOURCE,
    TIME_SOURCE,
    VIEW_SETTINGS,
)

Path = tuple[str | int, ...]

# ``frame_percepts``'s arguments in order; the C steps fill the frame's and the robots'
# records and read the outputs
ARGUMENTS = (
    "frame", "robots", "view_settings", "tables", "settings", "state", "memory", "objects",
    "crossings", "points",
)  # fmt: skip
ROLES = {
    name: ARGUMENTS.index(name) for name in ("frame", "robots", "objects", "crossings", "points")
}


_POINTERS = types.CPointer(types.voidptr)  # type: ignore[no-untyped-call]
_WORDS = types.CPointer(types.int64)  # type: ignore[no-untyped-call]


@cfunc(types.void(_POINTERS, _WORDS, _WORDS), cache=True, error_model="numpy")
def _entry(arrays: Any, counts: Any, written: Any) -> None:
    # ``arrays[i]``: the data of argument i of ``ARGUMENTS`` (``counts[i]`` records, floats
    # or, for the points, the room of each of its two rows); ``written``: the three counts
    n_obj, n_cross, n_pts = frame_percepts(
        carray(arrays[0], (counts[0],), FRAME),
        carray(arrays[1], (counts[1],), ROBOT),
        carray(arrays[2], (counts[2],), VIEW_SETTINGS),
        carray(arrays[3], (counts[3],), np.float64),
        carray(arrays[4], (counts[4],), NOISE_SETTINGS),
        carray(arrays[5], (counts[5],), np.uint64),
        carray(arrays[6], (counts[6],), MEMORY),
        carray(arrays[7], (counts[7],), OBJECT),
        carray(arrays[8], (counts[8],), CROSSING),
        carray(arrays[9], (2, counts[9]), np.float64),
    )
    out = carray(written, (3,))
    out[0], out[1], out[2] = n_obj, n_cross, n_pts


_ADDRESS = _entry.address
assert _ADDRESS is not None, "numba gave the entry point no address"
ENTRY: int = _ADDRESS  # the C function pointer


def reader(dtype: np.dtype, sources: dict[str, Path]) -> tuple[int, tuple[tuple[int, Path], ...]]:
    """How the C steps fill records of ``dtype``: their length in float64 numbers, and each
    field's place in them with the path it is read from."""
    fields = dtype.fields
    assert fields is not None, f"{dtype}: not a record"
    return dtype.itemsize // 8, tuple(
        (fields[name][1] // 8, path) for name, path in sources.items()
    )


def places(dtype: np.dtype) -> tuple[int, dict[str, int]]:
    """Where the C steps find each field of a ``dtype`` record: its length in float64
    numbers, and each field's place."""
    fields = dtype.fields
    assert fields is not None, f"{dtype}: not a record"
    return dtype.itemsize // 8, {name: field[1] // 8 for name, field in fields.items()}


LAYOUT = (
    ROLES,
    reader(FRAME, FRAME_SOURCES),
    ROBOTS_SOURCE,
    reader(ROBOT, ROBOT_SOURCES),
    TEAM_SOURCE,
    TIME_SOURCE,
    places(OBJECT),
    places(CROSSING),
)
PERCEPT_CLASSES = (BallPercept, LandmarkPercept, RobotPercept, LineCrossing, LinePoints, Percepts)

perceive = _percept_glue.perceive


def prepare(
    arrays: Sequence[np.ndarray],
    landmarks: Sequence[tuple[str, str] | None],
    first_robot: int,
    crossing_kinds: Sequence[str],
) -> object:
    """A camera for ``perceive``: the kernel's arrays (``ARGUMENTS``: the point rows one
    (2, n) array), the landmark (name, kind) of each object row before ``first_robot``
    (row 0, the ball, has None) and the kind of each crossing row."""
    if len(arrays) != len(ARGUMENTS):
        raise ValueError(f"arrays: {len(arrays)} given, the kernel takes {', '.join(ARGUMENTS)}")
    counted = tuple((a, a.shape[-1] if a.ndim == 2 else len(a)) for a in arrays)
    return _percept_glue.prepare(
        ENTRY, counted, LAYOUT, PERCEPT_CLASSES,
        (tuple(landmarks), first_robot, tuple(crossing_kinds)),
    )  # fmt: skip
