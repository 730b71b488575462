"""What one robot senses: ``sim2d.controller.SensorFrame`` in, ``percepts.Percepts`` out.

Three camera modes give the same percepts; ``make_camera(mode, config, seed)`` makes one:

- ``geometric`` (the default of matches): ``geometric.fast_camera.GeometricPerception``, the
  percepts straight from what the camera sees (``visibility``) with errors drawn from a
  model fitted to the image mode, all in one kernel call (``geometric/frame.py``); its
  percepts, the ``BallPercept`` first, are made of what that wrote in
  ``geometric/percept_glue.c`` (``add_object``). Its errors last while the view changes
  little, as the image mode's do; ``geometric-lasting`` is another name of it.
- ``geometric-fresh``: the same with errors drawn afresh every frame
  (``lasting_errors=False``).
- ``image``: ``image.pipeline.ImagePerception`` renders the pixels and finds the percepts in
  them with the 2008 robots' vision (``image.detect``; the ball in ``image.detect.ball``).

``acoustic`` hears teammates' whistles; ``fitting`` measures the modes against ground truth
and fits the geometric mode's noise model.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

from xabsl_soccer.extras import require

require("vision", "perception", "numpy", "numba")

if TYPE_CHECKING:
    from perception.percepts import Percepts
    from sim2d.config import MatchConfig
    from sim2d.controller import SensorFrame

# the last is another name of the first
PERCEPTION_MODES = ("geometric", "geometric-fresh", "image", "geometric-lasting")


class CameraModel(Protocol):
    """What every mode's camera does: one frame's percepts."""

    def perceive(self, frame: SensorFrame) -> Percepts: ...


def make_camera(mode: str, config: MatchConfig, seed: int, match_seed: int = 0) -> CameraModel:
    """The camera of a perception mode (one of ``PERCEPTION_MODES``) for a match's field.

    ``seed`` is the robot's own noise; the lighting is the match's (``match_seed``)."""
    if mode in ("geometric", "geometric-fresh", "geometric-lasting"):
        from perception.geometric.fast_camera import GeometricPerception

        lasting = mode != "geometric-fresh"
        return GeometricPerception(config.field, seed=seed, scan_step=16, lasting_errors=lasting)
    if mode == "image":
        from perception.image.pipeline import ImagePerception
        from perception.image.render import Lighting

        return ImagePerception(
            config.field, seed=seed, lighting=Lighting.for_match(match_seed), scan_step=8
        )
    raise ValueError(f"perception mode {mode!r}: expected one of {', '.join(PERCEPTION_MODES)}")
