"""What every detector reads: the camera, the scan lines with their classes, and blobs
(runs of one colour on neighbouring scan lines that touch, merged)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.camera import Camera
from perception.image.colors import ColorClass
from perception.image.colortable import ColorTable
from perception.image.detect.components import blob_table
from perception.image.scanlines import ScanLines
from perception.visibility.features import RobotLook
from sim2d.field import FieldGeometry


@dataclass
class VisionContext:
    camera: Camera
    image: np.ndarray  # (H, W, 3) YUV
    pixels: np.ndarray  # the image flat (H * W * 3,), as kernels read it
    lines: ScanLines
    classes: np.ndarray  # (L, S) colour classes along the scan lines
    table: ColorTable
    field: FieldGeometry
    look: RobotLook
    ray: tuple[float, ...]  # the camera's ray map (``stripes.ray_map``)
    _blobs: dict[int, list[Blob]] | None = None

    def blobs_of(self, cls: int) -> list[Blob]:
        """Blobs of one object colour class, largest first (all classes found in one pass)."""
        if self._blobs is None:
            self._blobs = blobs_by_class(self.classes, OBJECT_CLASSES)
        return self._blobs.get(int(cls), [])


@dataclass(slots=True)
class Blob:
    """Samples of one colour connected across neighbouring scan lines: how many, and on each
    scan line it covers (ascending) its first and last sample. (Not frozen: a frame makes
    several, and a frozen dataclass is made three times slower.)"""

    area: int
    lines: list[int]
    first: list[int]
    last: list[int]

    @staticmethod
    def union(blobs: list[Blob]) -> Blob:
        """One blob of the samples of several (on a shared line: from the first one's first
        sample to the last one's last)."""
        if len(blobs) == 1:
            return blobs[0]
        ends: dict[int, tuple[int, int]] = {}
        for b in blobs:
            for line, first, last in zip(b.lines, b.first, b.last, strict=True):
                lo, hi = ends.get(line, (first, last))
                ends[line] = (min(lo, first), max(hi, last))
        lines = sorted(ends)
        return Blob(
            sum(b.area for b in blobs),
            lines,
            [ends[line][0] for line in lines],
            [ends[line][1] for line in lines],
        )


OBJECT_CLASSES = (
    ColorClass.ORANGE,
    ColorClass.YELLOW,
    ColorClass.SKYBLUE,
    ColorClass.RED,
    ColorClass.BLUE,
)


def _wanted(classes: tuple[int, ...]) -> np.ndarray:
    mask = np.zeros(256, dtype=np.bool_)
    mask[list(classes)] = True
    return mask


_OBJECT_MASK = _wanted(OBJECT_CLASSES)


def blobs_by_class(classes: np.ndarray, wanted: tuple[int, ...]) -> dict[int, list[Blob]]:
    """Blobs of each wanted class, largest first: samples of any wanted class connected
    across neighbouring scan lines, split by class (so touching parts of two colours stay
    apart). One kernel call (``components.blob_table``)."""
    mask = _OBJECT_MASK if wanted == OBJECT_CLASSES else _wanted(wanted)
    blobs, extents = blob_table(classes, mask)
    line, first, last = extents.T.tolist()
    out: dict[int, list[Blob]] = {}
    a = 0
    for cls, area, z in blobs.tolist():
        out.setdefault(cls, []).append(Blob(area, line[a:z], first[a:z], last[a:z]))
        a = z
    return out
