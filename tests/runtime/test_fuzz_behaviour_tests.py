"""Behaviour test files, damaged token by token: a TestFileError naming the file and line, or a
test that runs to a result; nothing else, and every run bounded.

The files are the shipped team's tests, written beside a copy of the team so that their
``agents`` path still finds it after the damage.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from fuzzing import FUZZ, mutate, mutation
from hypothesis import given
from hypothesis import strategies as st

from runtime.testing.runner import run_test
from runtime.testing.spec import TestFileError

TEAM = Path(__file__).resolve().parents[2] / "behaviors" / "soccer"
SOURCES = {p.name: p.read_text(encoding="utf-8") for p in sorted((TEAM / "tests").glob("*.toml"))}
PIECES = ['"', "[[step]]", "[[step.expect]]", "=", "1e400", "-1", "nan", "{", "]", '"99 s"', "\n"]


@FUZZ
@given(st.sampled_from(sorted(SOURCES)), st.lists(mutation, min_size=1, max_size=4))
def test_a_damaged_test_file_is_refused_with_its_place_or_runs(name: str, steps: list) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        team = Path(tmp) / "soccer"
        shutil.copytree(TEAM, team, ignore=shutil.ignore_patterns("tests"))
        (team / "tests").mkdir()
        path = team / "tests" / name
        path.write_text(mutate(SOURCES[name], steps, PIECES), encoding="utf-8")
        try:
            result = run_test(path)
        except TestFileError as error:
            assert str(error).startswith(f"{path}:")
        else:
            assert result is not None
