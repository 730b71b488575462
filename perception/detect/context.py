"""What every detector reads: the camera, the scan lines with their samples and classes,
and blobs (runs of one colour on neighbouring scan lines that touch, merged)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import cv2
import numpy as np

from perception.camera import Camera
from perception.colors import ColorClass
from perception.colortable import ColorTable
from perception.scanlines import ScanLines
from perception.scene import RobotLook
from sim2d.field import FieldGeometry


@dataclass
class VisionContext:
    camera: Camera
    image: np.ndarray  # (H, W, 3) YUV
    lines: ScanLines
    samples: np.ndarray  # (L, S, 3) YUV along the scan lines
    classes: np.ndarray  # (L, S) colour classes along the scan lines
    table: ColorTable
    field: FieldGeometry
    look: RobotLook
    packed: np.ndarray  # (H, W) uint32 ``Y | U << 8 | V << 16`` of the image
    _blobs: dict[int, list[Blob]] | None = None

    def blobs_of(self, cls: int) -> list[Blob]:
        """Blobs of one object colour class, largest first (all classes found in one pass)."""
        if self._blobs is None:
            self._blobs = blobs_by_class(self.classes, OBJECT_CLASSES)
        return self._blobs.get(int(cls), [])

    def pixel(self, line: np.ndarray, sample: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Image coordinates (pixel centres) of scan line samples."""
        return self.lines.u[line, sample] + 0.5, self.lines.v[line, sample] + 0.5

    def row_classes(self, v: int, u0: int, u1: int) -> np.ndarray:
        """Colour classes of image row ``v`` from column u0 to u1 (clipped to the image)."""
        k = self.camera.intrinsics
        v = min(max(v, 0), k.height - 1)
        u0, u1 = max(u0, 0), min(u1, k.width)
        return self.table.classify_packed(self.packed[v, u0:u1])


@dataclass
class Blob:
    """Samples of one colour connected across neighbouring scan lines."""

    line: np.ndarray  # scan line index per sample
    sample: np.ndarray  # sample index per sample
    ordered: bool = False  # samples already sorted by line, then sample
    _runs: tuple[np.ndarray, np.ndarray, np.ndarray] | None = field(
        default=None, repr=False, compare=False
    )

    @property
    def area(self) -> int:
        return len(self.line)

    def per_line(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Scan lines of the blob with its first and last sample on each (computed once:
        several detectors ask)."""
        if self._runs is None:
            self._runs = self._per_line()
        return self._runs

    def _per_line(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        line, sample = self.line, self.sample
        if not self.ordered:
            order = np.lexsort((sample, line))
            line, sample = line.take(order), sample.take(order)
        if len(line) <= 48:  # a small blob: plain Python beats the array calls
            lines, firsts, lasts = [], [], []
            previous = -1
            for li, si in zip(line.tolist(), sample.tolist(), strict=True):
                if li != previous:
                    lines.append(li)
                    firsts.append(si)
                    lasts.append(si)
                    previous = li
                else:
                    lasts[-1] = si
            return np.array(lines), np.array(firsts), np.array(lasts)
        change = (line[1:] != line[:-1]).nonzero()[0]
        starts = np.concatenate(([0], change + 1))
        ends = np.concatenate((change, [len(line) - 1]))
        return line.take(starts), sample.take(starts), sample.take(ends)


OBJECT_CLASSES = (
    ColorClass.ORANGE,
    ColorClass.YELLOW,
    ColorClass.SKYBLUE,
    ColorClass.RED,
    ColorClass.BLUE,
)


@lru_cache(maxsize=8)
def _class_lut(wanted: tuple[int, ...]) -> np.ndarray:
    lut = np.zeros(256, dtype=np.uint8)
    lut[list(wanted)] = 1
    return lut


def blobs_by_class(classes: np.ndarray, wanted: tuple[int, ...]) -> dict[int, list[Blob]]:
    """Blobs of each wanted class: one connected-components pass over the samples of any
    wanted class, split by class (so touching parts of two colours stay apart)."""
    classes = np.ascontiguousarray(classes)
    mask = cv2.LUT(classes, _class_lut(tuple(wanted)))
    out: dict[int, list[Blob]] = {}
    if not cv2.countNonZero(mask):
        return out
    n, labels = cv2.connectedComponents(mask, connectivity=8)
    # row-major: by scan line, then sample (a 0/1 mask seen as bool: numpy's fast path)
    idx = mask.view(bool).ravel().nonzero()[0]
    key = (labels.ravel().take(idx) << 8) | classes.ravel().take(idx)  # label, then class
    order = key.argsort(kind="stable")
    idx, key = idx.take(order), key.take(order)
    line, sample = np.divmod(idx, classes.shape[1])
    cut = (key[1:] != key[:-1]).nonzero()[0] + 1
    bounds = [0, *cut.tolist(), len(key)]
    kinds = (key.take(bounds[:-1]) & 255).tolist()
    for a, b, cls in zip(bounds[:-1], bounds[1:], kinds, strict=True):
        out.setdefault(cls, []).append(Blob(line[a:b], sample[a:b], True))
    for found in out.values():
        found.sort(key=lambda blob: -blob.area)
    return out


def blobs(mask: np.ndarray, min_area: int = 1) -> list[Blob]:
    """Connected parts of a (L, S) mask, largest first."""
    if not mask.any():
        return []
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.view(np.uint8), connectivity=8)
    line, sample = np.nonzero(labels)
    lab = labels[line, sample]
    order = np.argsort(lab, kind="stable")
    line, sample, lab = line[order], sample[order], lab[order]
    bounds = np.searchsorted(lab, np.arange(1, n + 1))
    out = [
        Blob(line[bounds[i - 1] : bounds[i]], sample[bounds[i - 1] : bounds[i]])
        for i in range(1, n)
        if stats[i, cv2.CC_STAT_AREA] >= min_area
    ]
    out.sort(key=lambda b: -b.area)
    return out
