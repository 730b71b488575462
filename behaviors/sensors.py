"""The camera models of the two perception modes."""

from __future__ import annotations

from typing import Protocol

from perception.percepts import Percepts
from sim2d.config import MatchConfig
from sim2d.controller import SensorFrame

# the last is another name of the first (the fast camera with errors that last)
PERCEPTION_MODES = ("geometric", "geometric-fresh", "image", "geometric-lasting")


class Camera(Protocol):
    def perceive(self, frame: SensorFrame) -> Percepts: ...


def make_camera(mode: str, config: MatchConfig, seed: int, match_seed: int = 0) -> Camera:
    """The camera model of a perception mode: ``geometric`` (fast, with errors that last from
    frame to frame as the image mode's do), ``geometric-fresh`` (fast, errors drawn afresh
    every frame) or ``image`` (pixels); ``geometric-lasting`` is another name of ``geometric``.

    ``seed`` is the robot's own noise; the lighting is the match's (``match_seed``)."""
    if mode in ("geometric", "geometric-fresh", "geometric-lasting"):
        from perception.geometric import GeometricPerception

        lasting = mode != "geometric-fresh"
        return GeometricPerception(config.field, seed=seed, scan_step=16, lasting_errors=lasting)
    if mode == "image":
        from perception.image import Lighting
        from perception.pipeline import ImagePerception

        return ImagePerception(
            config.field, seed=seed, lighting=Lighting.for_match(match_seed), scan_step=8
        )
    raise ValueError(f"perception mode {mode!r}: expected one of {', '.join(PERCEPTION_MODES)}")
