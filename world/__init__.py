"""World models: what one robot believes (GermanTeam 2008 ball, team ball, localisation)."""

from world.ball import BallEstimate, BallModel, BallModelConfig
from world.frames import PoseUncertainty, to_field
from world.localization import (
    ConstraintLocalizer,
    MciConfig,
    ParticleConfig,
    ParticleLocalizer,
    PoseBox,
    SensorNoise,
)
from world.messages import BallMessage, TeammateMessage
from world.odometry import odometry_delta
from world.state import WorldModel, WorldModelConfig, WorldState, best_ball
from world.team_ball import TeamBall, TeamBallConfig, TeamBallModel
from world.teammates import Teammate, TeammateConfig, TeammateTracker
from world.validate import clean_percepts

__all__ = [
    "BallModelConfig",
    "BallEstimate",
    "BallMessage",
    "BallModel",
    "ConstraintLocalizer",
    "MciConfig",
    "ParticleConfig",
    "ParticleLocalizer",
    "PoseBox",
    "PoseUncertainty",
    "SensorNoise",
    "TeamBall",
    "TeamBallConfig",
    "TeamBallModel",
    "Teammate",
    "TeammateConfig",
    "TeammateMessage",
    "TeammateTracker",
    "WorldModel",
    "WorldModelConfig",
    "WorldState",
    "clean_percepts",
    "odometry_delta",
    "best_ball",
    "to_field",
]
