"""Colour classes and the nominal YUV colour of each thing the renderer paints."""

from __future__ import annotations

from enum import IntEnum


class ColorClass(IntEnum):
    NONE = 0
    GREEN = 1
    WHITE = 2
    ORANGE = 3
    YELLOW = 4
    SKYBLUE = 5
    RED = 6
    BLUE = 7
    GREY = 8  # robot bodies, beacon poles


# nominal (Y, U, V) of each painted surface under neutral light
PALETTE: dict[str, tuple[int, int, int]] = {
    "carpet": (100, 95, 86),
    "line": (230, 128, 128),
    "ball": (146, 45, 205),
    "yellow": (195, 35, 153),
    "skyblue": (144, 177, 68),
    "red": (82, 104, 212),
    "blue": (59, 196, 107),
    "robot": (55, 128, 128),
    "pole": (55, 128, 128),
    "background": (150, 140, 118),
}

# which class each painted surface belongs to (the ground truth a colour table learns)
SURFACE_CLASS: dict[str, ColorClass] = {
    "carpet": ColorClass.GREEN,
    "line": ColorClass.WHITE,
    "ball": ColorClass.ORANGE,
    "yellow": ColorClass.YELLOW,
    "skyblue": ColorClass.SKYBLUE,
    "red": ColorClass.RED,
    "blue": ColorClass.BLUE,
    "robot": ColorClass.GREY,
    "pole": ColorClass.GREY,
    "background": ColorClass.NONE,
}

TEAM_CLASS = {"red": ColorClass.RED, "blue": ColorClass.BLUE}
