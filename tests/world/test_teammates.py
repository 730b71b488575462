"""Teammates from messages and acoustic detections; agreement gives own-pose constraints."""

from __future__ import annotations

import math

from perception.percepts import AcousticDetection
from sim2d.controller import Pose2D
from world.messages import TeammateMessage
from world.teammates import TeammateTracker


def test_communicated_pose_is_a_teammate_until_it_is_too_old() -> None:
    tracker = TeammateTracker(1)
    tracker.receive([TeammateMessage(2, 1.0, 0.0, 0.0)], time=0.0)
    mates, groups = tracker.update(Pose2D(), 0.1, [], time=1.0)
    assert [m.number for m in mates] == [2] and mates[0].source == "message" and not groups
    mates, _ = tracker.update(Pose2D(), 0.1, [], time=5.0)
    assert mates == []


def test_agreeing_acoustic_detection_fuses_and_constrains_own_pose() -> None:
    tracker = TeammateTracker(1)
    tracker.receive([TeammateMessage(2, 2.0, 0.0, 0.0, position_sigma=0.1)], time=0.0)
    heard = [AcousticDetection(2, bearing=0.0, distance=2.05, score=0.9)]
    mates, groups = tracker.update(Pose2D(), 0.1, heard, time=0.1)
    assert mates[0].source == "both" and len(groups) == 1
    box = (-1.0, 1.0, -1.0, 1.0, -0.5, 0.5)
    for c in groups[0]:
        box = c.apply(box)
    assert box is not None and box[1] - box[0] < 2.0


def test_disagreeing_detection_is_not_used_for_the_own_pose() -> None:
    tracker = TeammateTracker(1)
    tracker.receive([TeammateMessage(2, 2.0, 0.0, 0.0, position_sigma=0.1)], time=0.0)
    heard = [AcousticDetection(2, bearing=math.pi / 2, distance=2.0, score=0.9)]
    mates, groups = tracker.update(Pose2D(), 0.1, heard, time=0.1)
    assert mates[0].source == "message" and groups == []


def test_acoustic_only_teammate_and_weak_detections() -> None:
    tracker = TeammateTracker(1)
    heard = [AcousticDetection(3, 0.5, 1.0, score=0.9), AcousticDetection(4, 0.0, 1.0, score=0.01)]
    mates, _ = tracker.update(Pose2D(1.0, 0.0, 0.0), 0.1, heard, time=0.0)
    assert [(m.number, m.source) for m in mates] == [(3, "acoustic")]
    assert math.dist(mates[0].position, (1.0 + math.cos(0.5), math.sin(0.5))) < 1e-9
