"""A scripted 4-a-side match: how to plug controllers into the simulator.

Run: ``.venv/bin/python examples/scripted_match.py [--video match.gif]``

Red plays with the built-in chase-the-ball script; blue's field players use the small
controller below, which shows the robot interface: each cognition tick it receives an
``Observation`` and returns a ``Command`` (walk, head, kick, sound, message, overlay).
Like every scripted controller it cheats by reading ``observation.sensors`` (the ground
truth meant for sensor models); real behaviour goes through perception and world models.
"""

from __future__ import annotations

import argparse
import dataclasses
import math

from sim2d import ChaseBall, Command, Kick, Match, MatchConfig, Observation
from sim2d.config import RulesConfig
from sim2d.geometry import bearing_from
from sim2d.log import parse_log
from sim2d.render import render_log


class Striker:
    """Turns to the ball, walks at it and kicks when it is in front; tells teammates where."""

    def step(self, observation: Observation) -> Command:
        me, (bx, by) = observation.sensors.pose, observation.sensors.ball
        bearing = bearing_from((me.x, me.y, me.theta), bx, by)
        distance = math.hypot(bx - me.x, by - me.y)
        command = Command(head_pan=max(-1.5, min(1.5, bearing)), head_tilt=0.3)
        if observation.game.state in ("READY", "PLAYING") and not observation.game.penalized:
            command.walk = (0.3 if abs(bearing) < 0.5 else 0.0, 0.0, 2.0 * bearing)
            if distance < 0.25 and abs(bearing) < 0.3:
                command.kick = Kick("forward", strength=0.8)
        command.message = f"ball {bx:.2f} {by:.2f}".encode()
        command.overlay = {"ball": [bx, by], "text": f"{distance:.1f} m"}
        return command


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--seconds", type=float, default=120.0, help="length of each half")
    parser.add_argument("--video", help="write an .mp4 or .gif of the match")
    args = parser.parse_args()

    config = MatchConfig(
        rules=dataclasses.replace(RulesConfig(), half_duration=args.seconds, halves=1)
    )
    controllers = {f"red{n}": ChaseBall() for n in range(1, 5)}
    controllers["blue1"] = ChaseBall()  # the goalie keeps its script
    controllers.update({f"blue{n}": Striker() for n in range(2, 5)})

    result = Match(config, seed=args.seed, controllers=controllers).run()
    print(f"score: {result.score}  ({result.time:.0f} s simulated, {result.ticks} ticks)")
    for event in result.events:
        if event["kind"] in ("goal", "penalty"):
            print(
                f"  {event['time']:6.1f} s  {event['kind']}: {event.get('team') or event['robot']}"
            )
    print(f"match log: {result.log.count} lines, sha256 {result.log.sha256()[:16]}...")
    if args.video:
        frames = render_log(parse_log(result.log.text()), args.video, every=2, scale=60)
        print(f"{frames} frames written to {args.video}")


if __name__ == "__main__":
    main()
