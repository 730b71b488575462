"""Robots of each team from their jersey colour: bearing and distance from the lowest
jersey pixel seen (its ray meets the plane at the jersey's lower edge)."""

from __future__ import annotations

import math

from perception.image.colors import TEAM_CLASS
from perception.image.detect.context import VisionContext
from perception.percepts import RobotPercept

MIN_AREA = 4


def detect_robots(ctx: VisionContext) -> list[RobotPercept]:
    out = []
    z = ctx.look.jersey_bottom
    for team, cls in TEAM_CLASS.items():
        for blob in (b for b in ctx.blobs_of(cls) if b.area >= MIN_AREA):
            lines = blob.lines
            u = ctx.lines.pixels(lines, [0] * len(lines))[0]
            # the lowest part seen, at the middle of the blob's width
            v = max(ctx.lines.pixels(lines, blob.last)[1]) + 1.0
            uc = ((min(u) + 0.5) + (max(u) + 0.5)) / 2
            foot = ctx.camera.back_project_point(uc, v, z)
            if foot is None:
                continue
            # the jersey's front is one robot radius before its centre
            d = math.hypot(*foot) + ctx.look.radius
            out.append(RobotPercept(team, d, math.atan2(foot[1], foot[0])))
    return out
