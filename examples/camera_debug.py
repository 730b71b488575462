"""Render what a robot's camera sees, run the vision on it and save an annotated picture.

    .venv/bin/python examples/camera_debug.py [OUT.png] [--seed S]

The picture (default ``out/camera_debug.png``) shows on the left the YUV camera image with
the horizon (magenta), the scan lines (grey), the line points (red), crossings, the ball,
goals, posts, beacons and robots the vision found; on the right the colour classes of the
segments along the scan lines. The percepts are printed next to the truth.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from perception.camera import Camera  # noqa: E402
from perception.image.debug import save_debug_image  # noqa: E402
from perception.image.pipeline import ImagePerception  # noqa: E402
from perception.visibility.scene import Scene  # noqa: E402
from sim2d.controller import HeadState, Pose2D, RobotId, RobotTruth, SensorFrame  # noqa: E402


def situation() -> SensorFrame:
    """A red robot in its own half looking at the yellow goal, a ball and three robots."""
    me = RobotTruth(RobotId("red", 2), Pose2D(0.9, 0.5, -0.15))
    others = (
        RobotTruth(RobotId("blue", 1), Pose2D(2.9, -0.2, math.pi)),
        RobotTruth(RobotId("blue", 3), Pose2D(1.9, 0.9, 2.5)),
        RobotTruth(RobotId("red", 4), Pose2D(2.3, -1.2, 0.4)),
    )
    head = HeadState(pan=0.05, tilt=0.12, camera_height=0.22)
    return SensorFrame(0.0, me.pose, head, (1.6, 0.1), (me, *others))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out", nargs="?", type=Path, default=Path("out") / "camera_debug.png")
    parser.add_argument("--seed", type=int, default=1, help="the match's lighting and noise")
    args = parser.parse_args(argv)
    frame = situation()
    perception = ImagePerception(seed=args.seed)
    percepts = perception.perceive(frame)
    assert perception.last is not None
    path = save_debug_image(args.out, perception.last, Camera.from_head(frame.head))
    scene = Scene(frame)
    print(f"wrote {path}")
    if percepts.ball is not None:
        truth = scene.ball_view()
        b = percepts.ball
        print(f"ball      {b.distance:5.2f} m {math.degrees(b.bearing):6.1f} deg", end="")
        if truth is not None:
            print(f"   truth {truth.distance:5.2f} m {math.degrees(truth.bearing):6.1f} deg")
    truths = {v.name: v for v in scene.landmark_views()}
    for m in percepts.landmarks:
        t = truths.get(m.name)
        print(f"{m.name:24s} {m.distance:5.2f} m {math.degrees(m.bearing):6.1f} deg", end="")
        print(
            "" if t is None else f"   truth {t.distance:5.2f} m {math.degrees(t.bearing):6.1f} deg"
        )
    for r in percepts.robots:
        print(f"robot {r.team:4s}  {r.distance:5.2f} m {math.degrees(r.bearing):6.1f} deg")
    print(f"{len(percepts.line_points)} line points, crossings: "
          + ", ".join(f"{c.kind} ({c.x:.2f}, {c.y:.2f})" for c in percepts.crossings))  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
