"""Self-localisation: constraint-based (MCI) and a particle filter baseline."""

from world.localization.box import PoseBox
from world.localization.mci import ConstraintLocalizer, MciConfig
from world.localization.noise import SensorNoise
from world.localization.particles import ParticleConfig, ParticleLocalizer

__all__ = [
    "ConstraintLocalizer",
    "MciConfig",
    "ParticleConfig",
    "ParticleLocalizer",
    "PoseBox",
    "SensorNoise",
]
