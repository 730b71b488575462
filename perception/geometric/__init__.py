"""The geometric mode: percepts straight from what the camera sees (``perception.visibility``)
with the errors of a model fitted to the image mode (``noise``, drawn by ``errors``), in one
kernel call a frame (``frame``) between C steps (``glue``); ``fast_camera.GeometricPerception``
is the camera (``from perception.geometric import GeometricPerception``)."""

from __future__ import annotations

from typing import Any


def __getattr__(name: str) -> Any:
    """``GeometricPerception``, imported when first asked for (the noise model's users need
    not compile the camera's kernels)."""
    if name == "GeometricPerception":
        from perception.geometric.fast_camera import GeometricPerception

        return GeometricPerception
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
