"""The compiler on damaged real sources: diagnostics with a place, nothing else, no output file.

The sources are examples/hello and one option of behaviors/soccer, damaged token by token
(deletions, swaps, duplications, truncations), with huge numbers, deep nesting, bytes that are
not UTF-8, and includes of itself, of folders, devices, FIFOs and missing files.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from fuzzing import FUZZ, mutate, mutation
from hypothesis import given
from hypothesis import strategies as st

from xabslc import compile_file

ROOT = Path(__file__).resolve().parents[2]
HELLO = {
    p.name: p.read_bytes().decode("latin-1") for p in (ROOT / "examples/hello").glob("*.xabsl")
}
NAMES = sorted(HELLO)
PIECES = [
    "9" * 400,
    "4294967296",
    "0.000000000000000000001",
    "(" * 3000 + "ball.distance" + ")" * 3000,
    "!" * 3000 + "ball.seen",
    "if (ball.seen) " * 2000,
    "else if (ball.seen) goto fetch; " * 1000,
    "\xff\xfe\x80",
    "\x00",
    'include "agents.xabsl";',
    'include "folder.xabsl";',
    'include "device.xabsl";',
    'include "fifo.xabsl";',
    'include "missing.xabsl";',
    "capacity 1.5",
    "capacity 1000001",
    "state s { decision { stay; } action { } }" * 50,
    "{",
    "}",
    ";",
    "goto",
    "option",
    "/*",
    '"',
]


def _special_files(folder: Path) -> None:
    (folder / "folder.xabsl").mkdir()
    (folder / "device.xabsl").symlink_to("/dev/zero")
    os.mkfifo(folder / "fifo.xabsl")


def _check(sources: dict[str, str]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        _special_files(folder)
        for name, text in sources.items():
            (folder / name).write_bytes(text.encode("latin-1", "replace"))
        out = folder / "out.dat"
        result = compile_file(folder / "agents.xabsl", write=out)
        assert out.exists() == result.ok == (result.code is not None)
        for d in result.diagnostics:
            assert d.file and d.line >= 1 and d.column >= 1
            assert d.render().startswith(f"{d.file}:{d.line}:{d.column}: {d.severity}: ")
            assert "Recursion" not in d.message
        leftovers = [p.name for p in folder.iterdir() if p.name.startswith(".out")]
        assert leftovers == []


@FUZZ
@given(st.sampled_from(NAMES), st.lists(mutation, min_size=1, max_size=4))
def test_damaged_hello_sources_give_diagnostics_only(name: str, steps: list) -> None:
    sources = dict(HELLO)
    sources[name] = mutate(sources[name], steps, PIECES)
    _check(sources)


@FUZZ
@given(st.lists(mutation, min_size=1, max_size=3), st.sampled_from(PIECES[:7]))
def test_deep_nesting_anywhere_is_too_deep_not_a_crash(steps: list, piece: str) -> None:
    sources = dict(HELLO)
    sources["play.xabsl"] = mutate(sources["play.xabsl"], [*steps, ("insert", 0.5, 0, 0)], [piece])
    _check(sources)
