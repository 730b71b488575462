"""One camera frame's pose for the fast view's kernels (``perception.visibility.fast_view``)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.jit import kernel, wrap_angle


class Lens(NamedTuple):
    """``CameraIntrinsics`` as plain numbers (kernels cannot read the dataclass)."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: float
    height: float


class CameraPose(NamedTuple):
    px: float  # the robot's field position
    py: float
    c: float  # cos and sin of its heading
    s: float
    h: float  # camera height
    pan: float
    tilt: float
    roll: float
    axes: np.ndarray  # (3, 3) camera right, down, forward rows applied to field offsets
    rows: np.ndarray  # (3, 3) camera right, down, forward axes in the body frame


@kernel
def camera_pose(
    px: float, py: float, theta: float, h: float, pan: float, tilt: float, roll: float
) -> CameraPose:
    """The frame of a camera at height h, panned, tilted and rolled (as
    ``perception.camera.Camera``), on a robot at (px, py, theta).

    A field point (X, Y, Z) has camera coordinate ``axes[i] . (X - px, Y - py, Z - h)``.
    """
    cp, sp, ct, st = math.cos(pan), math.sin(pan), math.cos(tilt), math.sin(tilt)
    rows = np.array(  # of tuples: a nested list would be built element by element
        (
            (sp, -cp, 0.0),  # right
            (-st * cp, -st * sp, -ct),  # down: forward x right
            (ct * cp, ct * sp, -st),  # forward
        )
    )
    if roll != 0.0:
        cr, sr = math.cos(roll), math.sin(roll)
        for j in range(3):
            right, down = rows[0, j], rows[1, j]
            rows[0, j], rows[1, j] = cr * right - sr * down, sr * right + cr * down
    c, s = math.cos(theta), math.sin(theta)
    axes = np.empty((3, 3))
    for i in range(3):
        axes[i, 0] = rows[i, 0] * c - rows[i, 1] * s
        axes[i, 1] = rows[i, 0] * s + rows[i, 1] * c
        axes[i, 2] = rows[i, 2]
    return CameraPose(px, py, c, s, h, pan, tilt, roll, axes, rows)


@kernel
def bearing(x: float, y: float, pan: float) -> float:
    """Bearing of a body point from the camera's axis, in [-pi, pi)."""
    return wrap_angle(math.atan2(y, x) - pan)


@kernel
def to_body(ex: float, ey: float, c: float, s: float) -> tuple[float, float]:
    """A field-frame offset turned into the body frame of a robot heading (c, s)."""
    return c * ex + s * ey, -s * ex + c * ey
