"""The geometric frame's C steps (perception/geometric/percept_glue.c): what they are handed
(perception/geometric/glue.py) and what they make of it."""

import dataclasses
import math
import sys
import tracemalloc

import numpy as np
import pytest

from perception.fitting.evaluate import random_frame
from perception.geometric import _percept_glue, glue
from perception.geometric.fast_camera import GeometricPerception
from perception.percepts import BallPercept, LandmarkPercept, Percepts
from sim2d.controller import Pose2D, RobotId, RobotTruth, SensorFrame


def crowded(frame: SensorFrame, n: int, rng: np.random.Generator) -> SensorFrame:
    """``frame`` with ``n`` more robots around, some penalized."""
    extra = tuple(
        RobotTruth(
            RobotId("blue" if i % 2 else "red", 1 + i % 4),
            Pose2D(float(rng.uniform(-2.5, 2.5)), float(rng.uniform(-1.7, 1.7)), 0.0),
            penalized=i % 5 == 4,
        )
        for i in range(n)
    )
    return dataclasses.replace(frame, robots=frame.robots + extra)


def test_frames_with_more_robots_than_room_give_a_perceiver_made_for_them():
    rng = np.random.default_rng(11)
    frames = [crowded(random_frame(rng), n, rng) for n in (2, 13, 30, 5)]  # beyond 16 robots
    growing, made_for_them = GeometricPerception(seed=4), GeometricPerception(seed=4)
    made_for_them._grow(40)
    assert [growing.perceive(f) for f in frames] == [made_for_them.perceive(f) for f in frames]
    assert sum(len(p.robots) for p in map(growing.perceive, frames)) > 0


def test_percepts_made_in_c_are_ordinary_objects():
    rng, geo = np.random.default_rng(5), GeometricPerception(seed=2)
    frames = [random_frame(rng) for _ in range(50)]
    seen = ((geo.perceive(f), f) for f in frames)
    p, frame = next((p, f) for p, f in seen if p.ball and p.landmarks)
    assert isinstance(p, Percepts) and isinstance(p.ball, BallPercept)
    assert isinstance(p.landmarks[0], LandmarkPercept)
    assert repr(p.ball).startswith("BallPercept(distance=")
    moved = dataclasses.replace(p.ball, distance=9.0)
    assert moved.distance == 9.0 and moved.bearing == p.ball.bearing
    p.ball.distance = 1.0  # slots stay writable
    assert p.ball.distance == 1.0 and p.time == frame.time


def test_frames_keep_no_memory_and_no_references():
    rng = np.random.default_rng(8)
    frames = [random_frame(rng) for _ in range(50)]
    geo = GeometricPerception(seed=1)
    name = geo._marks[1][0]
    for frame in frames:
        geo.perceive(frame)
    refs = sys.getrefcount(name)
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for _ in range(40):
        for frame in frames:
            geo.perceive(frame)
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename"))
    assert grown < 50_000  # 2000 frames: a leak of one object a frame would show
    assert sys.getrefcount(name) == refs


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda f: dataclasses.replace(f, pose=Pose2D("far", 0.0, 0.0)), "frame.pose.x"),
        (lambda f: dataclasses.replace(f, ball=(1.0,)), "frame.ball"),
        (lambda f: dataclasses.replace(f, ball=None), "frame.ball"),
        (lambda f: dataclasses.replace(f, robots=5), "frame.robots"),
        (
            lambda f: dataclasses.replace(
                f, robots=(*f.robots[:1], RobotTruth(RobotId("red", 2), Pose2D(), None))
            ),
            r"frame.robots\[1\].penalized",
        ),
    ],
)
def test_a_bad_frame_value_is_named(change, field):
    frame = change(random_frame(np.random.default_rng(1)))
    with pytest.raises(TypeError, match=field):
        GeometricPerception().perceive(frame)


def test_a_ball_at_nan_is_not_seen_and_breaks_nothing():
    frame = random_frame(np.random.default_rng(2))
    lost = dataclasses.replace(frame, ball=(math.nan, 0.0))
    geo = GeometricPerception(seed=3)
    assert geo.perceive(lost).ball is None
    assert geo.perceive(frame).time == frame.time


def test_prepare_refuses_what_it_cannot_use():
    geo = GeometricPerception()
    arrays = (
        geo._frame, geo._robots, geo.view.settings, geo._tables, geo._settings, geo._state,
        geo._memory, geo._objects, geo._crossings, geo._points,
    )  # fmt: skip
    names = (tuple(geo._marks), geo.view.first_robot, geo._crossing_kinds)
    counted = tuple((a, a.shape[-1] if a.ndim == 2 else len(a)) for a in arrays)
    classes, layout = glue.PERCEPT_CLASSES, glue.LAYOUT

    def prepare(entry=glue.ENTRY, arrays=counted, layout=layout, classes=classes, names=names):
        return _percept_glue.prepare(entry, arrays, layout, classes, names)

    assert prepare() is not None

    @dataclasses.dataclass
    class NoSlots:
        distance: float
        bearing: float
        distance_from_size: float
        distance_from_geometry: float

    @dataclasses.dataclass(slots=True)
    class OneMore:  # a slot the C steps would leave unset
        distance: float
        bearing: float
        distance_from_size: float
        distance_from_geometry: float
        colour: str

    class Borrowed:  # another class's slots, which may lie beyond this one's instances
        __slots__ = ()
        distance = Percepts.__dict__["time"]
        bearing = distance_from_size = distance_from_geometry = distance

    objects, fields = layout[6]
    no_bearing = (objects, {k: v for k, v in fields.items() if k != "bearing"})
    bad = [
        (dict(entry=0), ValueError, "entry"),
        (dict(arrays=(("frame", 1), *counted[1:])), TypeError, "bytes-like"),
        (dict(arrays=counted[:-1]), ValueError, "role points"),
        (dict(layout=layout[:7]), TypeError, "layout"),
        (dict(layout=(*layout[:6], no_bearing, layout[7])), TypeError, "no field bearing"),
        (dict(layout=(layout[0], (9, ((0, "pose.x"),)), *layout[2:])), TypeError, "no path"),
        (dict(classes=(NoSlots, *classes[1:])), TypeError, "not a slot"),
        (dict(classes=(OneMore, *classes[1:])), TypeError, "5 slots"),
        (dict(classes=(Borrowed, *classes[1:])), TypeError, "not a slot"),
        (dict(classes=classes[:5]), TypeError, "six percept classes"),
        (dict(names=(names[0][:3], *names[1:])), TypeError, "landmarks"),
    ]
    for change, error, match in bad:
        with pytest.raises(error, match=match):
            prepare(**change)
    with pytest.raises(ValueError):
        _percept_glue.perceive(random_frame(np.random.default_rng(0)), "not a camera")
    no_room = (*counted[:7], (geo._objects[:0], 0), *counted[8:])
    short = prepare(arrays=no_room)
    frames = [random_frame(np.random.default_rng(i)) for i in range(20)]
    with pytest.raises(RuntimeError, match="past its output"):  # the kernel writes nothing
        for frame in frames:
            _percept_glue.perceive(frame, short)


def test_a_prepared_camera_keeps_its_own_landmark_names():
    rng = np.random.default_rng(6)
    frames = [random_frame(rng) for _ in range(40)]
    geo, same = GeometricPerception(seed=5), GeometricPerception(seed=5)
    reference = [same.perceive(f) for f in frames]
    geo._marks.clear()  # the C steps copied them when the camera was prepared
    assert [geo.perceive(f) for f in frames] == reference
