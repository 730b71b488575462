"""Placing text labels beside points so that no two labels overlap.

Greedy and deterministic: labels are placed in the order given, each at the first of a ring of
candidate spots around its point (right, left, above, below, the diagonals, then the same
farther out) whose box lies inside the picture and meets no box placed before it and no
obstacle box. A label for which no spot is free goes to the first candidate inside the picture
(it may then overlap, which only happens in crowds larger than the rings can hold).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

RINGS = 4  # rings of candidate spots, each farther out
GAP = 3  # pixels between a point and its label, and between labels


@dataclass(frozen=True)
class Box:
    left: float
    top: float
    right: float
    bottom: float

    def inside(self, other: Box) -> bool:
        return (
            other.left <= self.left
            and self.right <= other.right
            and other.top <= self.top
            and self.bottom <= other.bottom
        )

    def meets(self, other: Box) -> bool:
        return not (
            self.right + GAP <= other.left
            or other.right + GAP <= self.left
            or self.bottom + GAP <= other.top
            or other.bottom + GAP <= self.top
        )


def place_labels(
    anchors: Sequence[tuple[float, float]],
    sizes: Sequence[tuple[float, float]],
    obstacles: Sequence[Box] = (),
    clearance: float = 8.0,
    picture: Box | None = None,
) -> list[Box]:
    """Boxes (pixels, y down) for labels of ``sizes`` (width, height) beside ``anchors``,
    at least ``clearance`` pixels from their anchor and, when given, inside ``picture``."""
    placed: list[Box] = []
    for (x, y), (w, h) in zip(anchors, sizes, strict=True):
        fallback: Box | None = None
        chosen: Box | None = None
        for box in _candidates(x, y, w, h, clearance):
            if picture is not None and not box.inside(picture):
                continue
            fallback = fallback or box
            if not any(box.meets(b) for b in placed) and not any(box.meets(b) for b in obstacles):
                chosen = box
                break
        placed.append(chosen or fallback or Box(x, y, x + w, y + h))
    return placed


def _candidates(x: float, y: float, w: float, h: float, clearance: float) -> list[Box]:
    found = []
    for ring in range(RINGS):
        reach = clearance + ring * (h + GAP)
        for dx, dy in ((1, 0), (-1, 0), (0, -1), (0, 1), (1, -1), (-1, -1), (1, 1), (-1, 1)):
            left = x + reach if dx > 0 else x - reach - w if dx < 0 else x - w / 2
            top = y + reach if dy > 0 else y - reach - h if dy < 0 else y - h / 2
            found.append(Box(left, top, left + w, top + h))
    return found
