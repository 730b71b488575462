"""The image mode: render the camera's pixels (``render``), then find the percepts in them
as the 2008 robots did (``pipeline.ImagePerception``: colour table, scan lines, ``detect``;
``from perception.image import ImagePerception, Lighting``)."""

from __future__ import annotations

from typing import Any


def __getattr__(name: str) -> Any:
    """``ImagePerception`` and ``Lighting``, imported when first asked for."""
    if name == "ImagePerception":
        from perception.image.pipeline import ImagePerception

        return ImagePerception
    if name == "Lighting":
        from perception.image.render import Lighting

        return Lighting
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
