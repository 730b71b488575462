"""Shared pieces of the fuzz tests: bounded, seeded Hypothesis settings and token mutations.

Every fuzz test runs a fixed number of examples with ``derandomize=True`` (the same inputs on
every run, no example database), so the suite stays deterministic and bounded in time.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Callable
from pathlib import Path

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

FUZZ = settings(
    max_examples=60,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

_TOKEN = re.compile(r"\s+|\w[\w.@]*|\S")

# how a token stream is damaged: (operation, where as a fraction, a second place, a piece)
OPERATIONS = ("delete", "swap", "duplicate", "truncate", "replace", "insert")
mutation = st.tuples(
    st.sampled_from(OPERATIONS), st.floats(0, 1), st.floats(0, 1), st.integers(0, 1_000)
)


def tokens(text: str) -> list[str]:
    """``text`` split into words, single symbols and runs of white space (lossless)."""
    return _TOKEN.findall(text)


def mutate(text: str, steps: list[tuple[str, float, float, int]], pieces: list[str]) -> str:
    """``text`` with token-level damage: deletions, swaps, duplications, truncations, and
    replacements or insertions drawn from ``pieces``."""
    parts = tokens(text)
    for op, where, other, pick in steps:
        if not parts:
            break
        i = min(int(where * len(parts)), len(parts) - 1)
        j = min(int(other * len(parts)), len(parts) - 1)
        piece = pieces[pick % len(pieces)]
        if op == "delete":
            del parts[i]
        elif op == "swap":
            parts[i], parts[j] = parts[j], parts[i]
        elif op == "duplicate":
            parts[i:i] = parts[i : j + 1][:50] or [parts[i]]
        elif op == "truncate":
            del parts[i:]
        elif op == "replace":
            parts[i] = piece
        else:
            parts.insert(i, piece)
    return "".join(parts)


def read_damaged(
    text: str, read: Callable[[Path], object], error: type[Exception], name: str = "m.jsonl"
) -> None:
    """Write ``text`` into a file ``name`` of a fresh folder and ``read`` it: the reader gives
    its result, or raises ``error`` with a message that starts with the file's path."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        path.write_text(text, encoding="utf-8")
        try:
            read(path)
        except error as raised:
            assert str(raised).startswith(str(path)), raised
