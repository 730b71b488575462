"""The perception modes' cameras, made by ``perception.make_camera``."""

from perception import PERCEPTION_MODES, make_camera
from perception import CameraModel as Camera

__all__ = ["PERCEPTION_MODES", "Camera", "make_camera"]
