"""The geometric frame's C steps (perception/geometric/percept_glue.c) against the Python ones."""

import dataclasses
import math
import sys
import tracemalloc

import numpy as np
import pytest

from perception.fitting.evaluate import random_frame
from perception.geometric.fast_camera import PERCEPT_FIELDS, GeometricPerception
from perception.geometric.glue import ADDRESS
from perception.percepts import BallPercept, LandmarkPercept, Percepts
from sim2d.controller import Pose2D, RobotId, RobotTruth, SensorFrame

glue = pytest.importorskip(
    "perception.geometric._percept_glue",
    reason="perception.geometric._percept_glue was not built (no C compiler)",
)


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


@pytest.mark.parametrize("lasting", [False, True])
def test_c_steps_give_the_python_steps_percepts_and_random_stream(lasting):
    rng = np.random.default_rng(11)
    frames = [random_frame(rng) for _ in range(400)]
    frames += [crowded(random_frame(rng), n, rng) for n in (2, 13, 30, 5)]  # beyond 16 robots
    c_steps = GeometricPerception(seed=4, lasting_errors=lasting)
    python_steps = GeometricPerception(seed=4, lasting_errors=lasting)
    for frame in frames:
        made, reference = c_steps.perceive(frame), python_steps.perceive_in_python(frame)
        assert made == reference
        assert type(made.line_points) is type(reference.line_points)
        assert [type(m) for m in made.landmarks] == [type(m) for m in reference.landmarks]
    assert np.array_equal(c_steps._state, python_steps._state)
    assert np.array_equal(c_steps._memory, python_steps._memory, equal_nan=True)
    assert sum(len(p.robots) for p in map(c_steps.perceive, frames[-4:])) > 0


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


def test_nan_numbers_reach_the_kernel_as_in_python():
    frame = random_frame(np.random.default_rng(2))
    frame = dataclasses.replace(frame, ball=(math.nan, 0.0))
    a, b = GeometricPerception(seed=3), GeometricPerception(seed=3)
    assert a.perceive(frame) == b.perceive_in_python(frame)


def test_prepare_refuses_what_it_cannot_use():
    geo = GeometricPerception()
    arrays = (geo._numbers, geo._tables, geo._state, geo._memory, geo._out)
    context = (geo._marks, geo._first_robot, geo._crossing_kinds)

    def fields(cls):
        return cls, tuple(f.name for f in dataclasses.fields(cls))

    percept_classes = PERCEPT_FIELDS
    assert glue.prepare(ADDRESS, *arrays, (*context, *percept_classes)) is not None

    @dataclasses.dataclass
    class NoSlots:
        distance: float
        bearing: float
        distance_from_size: float
        distance_from_geometry: float

    class Borrowed:  # another class's slots, which may lie beyond this one's instances
        __slots__ = ()
        distance = Percepts.__dict__["time"]
        bearing = distance_from_size = distance_from_geometry = distance

    bad = [
        ((0, *arrays, (*context, *percept_classes)), ValueError, "address"),
        ((ADDRESS, "numbers", *arrays[1:], (*context, *percept_classes)), TypeError, "bytes-like"),
        ((ADDRESS, *arrays[:2], np.zeros(3, np.uint64), *arrays[3:], (*context, *percept_classes)),
         ValueError, "state"),
        ((ADDRESS, np.zeros(4, np.int32), *arrays[1:], (*context, *percept_classes)),
         TypeError, "numbers"),
        ((ADDRESS, *arrays, context), TypeError, "context"),
        ((ADDRESS, *arrays, (*context, fields(NoSlots), *percept_classes[1:])), TypeError,
         "not a slot"),
        ((ADDRESS, *arrays, (geo._marks[:3], *context[1:], *percept_classes)), TypeError,
         "landmarks"),
        ((ADDRESS, *arrays, (*context, (BallPercept, ("distance",)), *percept_classes[1:])),
         TypeError, "field names"),
        ((ADDRESS, *arrays, (*context, (Borrowed, PERCEPT_FIELDS[0][1]), *percept_classes[1:])),
         TypeError, "not a slot"),
    ]  # fmt: skip
    for args, error, match in bad:
        with pytest.raises(error, match=match):
            glue.prepare(*args)
    with pytest.raises(ValueError):
        glue.perceive(random_frame(np.random.default_rng(0)), "not a camera")
    short = glue.prepare(ADDRESS, *arrays[:4], np.empty(4), (*context, *percept_classes))
    frames = [random_frame(np.random.default_rng(i)) for i in range(20)]
    with pytest.raises(RuntimeError, match="past its output"):  # the kernel writes nothing
        for frame in frames:
            glue.perceive(frame, short)


def test_a_prepared_camera_keeps_its_own_landmark_names():
    rng = np.random.default_rng(6)
    frames = [random_frame(rng) for _ in range(40)]
    geo, same = GeometricPerception(seed=5), GeometricPerception(seed=5)
    reference = [same.perceive(f) for f in frames]
    geo._marks.clear()  # the C steps copied them when the camera was prepared
    assert [geo.perceive(f) for f in frames] == reference
