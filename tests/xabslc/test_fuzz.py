"""Mutated programs give clean diagnostics or compile, and never crash the compiler."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from xabslc import compile_file

sys.path.insert(0, str(Path(__file__).parent))
from xabslc_cases import files, write  # noqa: E402

SOURCES = files()
NAMES = sorted(SOURCES)
PIECES = [
    ";",
    "{",
    "}",
    "(",
    ")",
    "=",
    "==",
    "-",
    "!",
    "?",
    ":",
    "&&",
    "else",
    "if",
    "goto",
    "stay",
    "state",
    "initial",
    "target",
    "/**",
    "*/",
    "/*",
    "//",
    "\n",
    '"',
    "[",
    "@",
    ".",
    "#",
    "option",
    "enum",
    "input",
    "internal",
    "capacity",
    "synchronized 2",
    "conflict",
    "1e5",
    "9" * 400,
    "state_time-1",
    "main",
    "walk",
    "counter",
    "red",
    'include "io.xabsl";',
    "\x00",
    "\xff",
    "-",
    "0.",
    "behavior",
]

mutation = st.tuples(
    st.sampled_from(["delete", "insert", "replace"]),
    st.floats(0, 1),
    st.integers(1, 12),
    st.sampled_from(PIECES),
)


def mutate(text: str, steps: list[tuple[str, float, int, str]]) -> str:
    for op, where, size, piece in steps:
        at = int(where * len(text))
        if op == "delete":
            text = text[:at] + text[at + size :]
        elif op == "insert":
            text = text[:at] + piece + text[at:]
        else:
            text = text[:at] + piece + text[at + size :]
    return text


@settings(
    max_examples=200,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(st.sampled_from(NAMES), st.lists(mutation, min_size=1, max_size=4))
@example("agents.xabsl", [("insert", 0.5, 1, "\x00")])  # a NUL byte in an include path
def test_mutated_programs_never_crash(name: str, steps) -> None:
    sources = dict(SOURCES)
    sources[name] = mutate(sources[name], steps)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.dat"
        result = compile_file(write(Path(tmp), sources), write=out)
        assert (result.code is None) == (not result.ok)
        assert out.exists() == result.ok
        for d in result.diagnostics:
            assert d.line >= 1 and d.column >= 1 and d.file
            assert d.render().startswith(f"{d.file}:{d.line}:{d.column}: {d.severity}: ")
