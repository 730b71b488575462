"""sim2d: a deterministic top-down soccer simulator for 4-a-side matches (2008 Four-Legged League).

``Match(config, seed, controllers).run()`` plays a match; see the README section "Simulating
matches (sim2d)". Names are loaded on first use so that ``import sim2d.field`` stays light for
perception and world models.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from xabsl_soccer.extras import require

require("sim", "sim2d (the 2D simulator)", "numpy", "pymunk")

_EXPORTS = {
    "MatchConfig": "sim2d.config",
    "RobotConfig": "sim2d.config",
    "BallConfig": "sim2d.config",
    "RadioConfig": "sim2d.config",
    "RulesConfig": "sim2d.config",
    "TimingConfig": "sim2d.config",
    "ConfigError": "sim2d.config",
    "FieldGeometry": "sim2d.field",
    "Match": "sim2d.match",
    "MatchResult": "sim2d.match",
    "CommandError": "sim2d.commands",
    "MatchLog": "sim2d.log",
    "LoggedMatch": "sim2d.log",
    "LogError": "sim2d.log",
    "read_log": "sim2d.log",
    "ChaseBall": "sim2d.scripted",
    "StandStill": "sim2d.scripted",
    "Command": "sim2d.controller",
    "Controller": "sim2d.controller",
    "Kick": "sim2d.controller",
    "Observation": "sim2d.controller",
    "RobotId": "sim2d.controller",
    "Pose2D": "sim2d.controller",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'sim2d' has no attribute {name!r}")
    return getattr(import_module(module), name)
