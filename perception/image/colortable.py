"""The colour table: a look-up from YUV to colour class, 64 x 64 x 64 cells (2 bits dropped
per channel), saved as a small binary file and built from labelled images.

File layout (little endian): magic ``b"XCT1"``, three uint8 cell counts per channel (64),
uint32 payload length, uint32 CRC-32 of the payload, then the zlib-compressed cells.
"""

from __future__ import annotations

import struct
import sys
import zlib
from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

import numpy as np

from perception.image.colors import PALETTE, SURFACE_CLASS, ColorClass
from perception.jit import kernel

MAGIC = b"XCT1"
BITS = 6
CELLS = 1 << BITS
_HEADER = struct.Struct("<4s3BII")
_DROP = 8 - BITS  # bits dropped per channel


@kernel
def cell_class(cells: np.ndarray, image: np.ndarray, pixel: int) -> int:
    """The class of flat pixel ``pixel`` of a flat YUV image (``cells`` flat): for kernels."""
    p = 3 * pixel
    y, u, v = (
        np.intp(image[p]) >> _DROP,
        np.intp(image[p + 1]) >> _DROP,
        np.intp(image[p + 2]) >> _DROP,
    )
    cls: int = cells[(y << (2 * BITS)) | (u << BITS) | v]  # (numba cannot compile cast)
    return cls


@kernel
def classes_at(cells: np.ndarray, image: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """Classes (C, R) of the pixels of a flat YUV image whose flat indices are ``pixels``
    (R, C): transposed, because scan lines are given sample-major (row r holds sample r of
    every line), and reading the image a row at a time is twice as fast as a column at a
    time."""
    rows, cols = pixels.shape
    out = np.empty((cols, rows), np.uint8)
    for r in range(rows):
        for c in range(cols):
            out[c, r] = cell_class(cells, image, pixels[r, c])
    return out


class ColorTableError(ValueError):
    """A colour table file that cannot be read; the message names the file and the fault."""


class ColorTable:
    def __init__(self, cells: np.ndarray) -> None:
        cells = np.asarray(cells)
        if cells.shape != (CELLS, CELLS, CELLS):
            raise ColorTableError(f"colour table shape={cells.shape}: expected {(CELLS,) * 3}")
        if cells.max(initial=0) > max(ColorClass):
            raise ColorTableError(f"colour table holds class {int(cells.max())}: unknown class")
        self.cells = np.ascontiguousarray(cells, dtype=np.uint8)
        self.flat = self.cells.reshape(-1)  # what kernels read (``cell_class``)

    def classify(self, yuv: np.ndarray) -> np.ndarray:
        """Colour classes (uint8) of an array of YUV pixels (..., 3) of uint8."""
        yuv = np.asarray(yuv, dtype=np.uint8)
        n = yuv.size // 3
        flat = np.ascontiguousarray(yuv).reshape(-1)
        classes: np.ndarray = classes_at(self.flat, flat, np.arange(n).reshape(n, 1))[0]
        return classes.reshape(yuv.shape[:-1])

    # -- files ------------------------------------------------------------------------------

    def save(self, path: str | Path) -> None:
        payload = zlib.compress(self.cells.tobytes(), 6)
        header = _HEADER.pack(MAGIC, CELLS, CELLS, CELLS, len(payload), zlib.crc32(payload))
        Path(path).write_bytes(header + payload)

    @classmethod
    def load(cls, path: str | Path) -> ColorTable:
        path = Path(path)
        try:
            data = path.read_bytes()
        except OSError as exc:
            raise ColorTableError(f"{path}: cannot read colour table ({exc.strerror})") from exc
        if not data:
            raise ColorTableError(f"{path}: colour table file is empty")
        if len(data) < _HEADER.size or data[:4] != MAGIC:
            raise ColorTableError(f"{path}: not a colour table (expected magic {MAGIC!r})")
        _, ny, nu, nv, size, crc = _HEADER.unpack_from(data)
        if (ny, nu, nv) != (CELLS,) * 3:
            raise ColorTableError(f"{path}: {ny}x{nu}x{nv} cells, expected {CELLS} per channel")
        payload = data[_HEADER.size :]
        if len(payload) != size:
            raise ColorTableError(
                f"{path}: corrupt colour table, payload of {len(payload)} bytes, header says {size}"
            )
        if zlib.crc32(payload) != crc:
            raise ColorTableError(f"{path}: corrupt colour table (checksum mismatch)")
        try:
            raw = zlib.decompress(payload)
        except zlib.error as exc:
            raise ColorTableError(f"{path}: corrupt colour table ({exc})") from exc
        if len(raw) != CELLS**3:
            raise ColorTableError(f"{path}: corrupt colour table, {len(raw)} cells")
        return cls(np.frombuffer(raw, dtype=np.uint8).reshape((CELLS,) * 3))


def build(samples: Iterable[tuple[np.ndarray, np.ndarray]], fill_radius: int = 3) -> ColorTable:
    """A table from labelled images: pairs of a YUV image (H, W, 3) and its class image (H, W).

    Each cell takes the class most pixels falling into it carry (NONE labels vote too);
    empty cells then take the class of the nearest filled cell within ``fill_radius`` cells,
    so that colours between the samples still classify.
    """
    votes = np.zeros((len(ColorClass), CELLS**3), dtype=np.int64)
    for yuv, labels in samples:
        q = (np.asarray(yuv).reshape(-1, 3) >> (8 - BITS)).astype(np.intp)
        idx = (q[:, 0] << (2 * BITS)) | (q[:, 1] << BITS) | q[:, 2]
        lab = np.asarray(labels).reshape(-1).astype(np.intp)
        if len(lab) != len(idx):
            raise ValueError(f"labels of {len(lab)} pixels for an image of {len(idx)} pixels")
        np.add.at(votes, (lab, idx), 1)
    filled = votes.sum(axis=0) > 0
    cells = votes.argmax(axis=0).astype(np.uint8)
    return ColorTable(_grow(cells.reshape((CELLS,) * 3), filled.reshape((CELLS,) * 3), fill_radius))


def _grow(cells: np.ndarray, filled: np.ndarray, radius: int) -> np.ndarray:
    """Fill empty cells from filled neighbours, one cell layer per step."""
    cells, filled = cells.copy(), filled.copy()
    for _ in range(radius):
        if filled.all():
            break
        best = np.zeros_like(cells)
        got = np.zeros_like(filled)
        for axis in range(3):
            for step in (1, -1):
                src_f = np.roll(filled, step, axis=axis)
                src_c = np.roll(cells, step, axis=axis)
                take = src_f & ~filled & ~got
                best[take] = src_c[take]
                got |= take
        cells[got] = best[got]
        filled |= got
    cells[~filled] = ColorClass.NONE
    return cells


def synthetic_samples(seed: int = 0, n: int = 4000) -> tuple[np.ndarray, np.ndarray]:
    """Palette colours under the renderer's range of lighting, noise and edge blending:
    what a table for the simulated camera has to cover (YUV (N, 1, 3), labels (N, 1))."""
    from perception.image.render import Lighting

    rng = np.random.default_rng(seed)
    names = list(PALETTE)
    pixels, labels = [], []
    for m in range(24):  # a spread of matches' lighting
        light = Lighting.for_match(seed * 1000 + m)
        colors = np.array([light.apply(PALETTE[name]) for name in names], dtype=float)
        base = rng.integers(len(names), size=n)
        yuv = colors[base] + rng.normal(0, [4.0, 3.0, 3.0], (n, 3))
        pixels.append(yuv)
        labels.append(np.array([SURFACE_CLASS[names[i]] for i in base]))
    yuv = np.clip(np.concatenate(pixels), 0, 255).astype(np.uint8)[:, None, :]
    return yuv, np.concatenate(labels)[:, None]


@lru_cache(maxsize=1)
def default_table() -> ColorTable:
    """The table for the renderer's colours, built deterministically at first use."""
    return build([synthetic_samples()], fill_radius=4)


def main(argv: list[str] | None = None) -> int:
    """``python -m perception.image.colortable build OUT [LABELLED.npz ...]`` builds a table from
    labelled images (each .npz holds ``yuv`` (N, H, W, 3) or (H, W, 3) and ``labels`` of the
    same height and width; without files: the renderer's own colours); ``show FILE`` prints
    how many cells each class has."""
    import argparse

    parser = argparse.ArgumentParser(
        prog="python -m perception.image.colortable", description=main.__doc__
    )
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("build", help="build a table from labelled images")
    b.add_argument("out", type=Path)
    b.add_argument("images", nargs="*", type=Path)
    b.add_argument("--fill-radius", type=int, default=3)
    s = sub.add_parser("show", help="cells per colour class of a table file")
    s.add_argument("table", type=Path)
    args = parser.parse_args(argv)
    try:
        if args.command == "show":
            table = ColorTable.load(args.table)
            counts = np.bincount(table.cells.ravel(), minlength=len(ColorClass))
            for cls in ColorClass:
                print(f"{cls.name.lower():8s} {counts[cls]:7d} cells")
            return 0
        samples = [_labelled(path) for path in args.images] or [synthetic_samples()]
        build(samples, args.fill_radius).save(args.out)
        print(f"colour table from {len(samples)} labelled set(s) written to {args.out}")
        return 0
    except (ColorTableError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _labelled(path: Path) -> tuple[np.ndarray, np.ndarray]:
    try:
        with np.load(path) as data:
            yuv, labels = data["yuv"], data["labels"]
    except (OSError, KeyError, ValueError) as exc:
        raise ValueError(
            f"{path}: not a labelled image file with 'yuv' and 'labels' ({exc})"
        ) from exc
    if yuv.dtype != np.uint8 or yuv.shape[-1] != 3 or yuv.shape[:-1] != labels.shape:
        raise ValueError(
            f"{path}: yuv shape={yuv.shape} dtype={yuv.dtype} and labels shape={labels.shape}"
            " do not match (expected uint8 (..., H, W, 3) and (..., H, W))"
        )
    return yuv, labels


if __name__ == "__main__":
    sys.exit(main())
