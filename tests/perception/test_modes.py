"""perception's front door: the modes' cameras by name, and the classes by their packages."""

import pytest

from perception import PERCEPTION_MODES, make_camera
from perception.geometric.fast_camera import GeometricPerception
from perception.image.pipeline import ImagePerception
from sim2d.config import MatchConfig


def test_each_mode_makes_its_camera():
    config = MatchConfig()
    cameras = {mode: make_camera(mode, config, seed=1) for mode in PERCEPTION_MODES}
    assert isinstance(cameras["geometric"], GeometricPerception)
    assert cameras["geometric"].lasting_errors  # errors that last are the default
    assert cameras["geometric-lasting"].lasting_errors
    assert not cameras["geometric-fresh"].lasting_errors
    assert isinstance(cameras["image"], ImagePerception)
    with pytest.raises(ValueError, match="perception mode 'pixels'"):
        make_camera("pixels", config, seed=1)


def test_the_cameras_are_found_by_their_packages():
    from perception.geometric import GeometricPerception as Geometric
    from perception.image import ImagePerception as Image

    assert Geometric is GeometricPerception and Image is ImagePerception
    with pytest.raises(ImportError, match="Camera"):
        from perception.geometric import Camera  # noqa: F401
