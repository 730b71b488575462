"""The shipped team's behaviour tests (behaviors/soccer/tests/), one pytest case a file."""

from __future__ import annotations

from pathlib import Path

import pytest

from runtime.testing import find_test_files
from runtime.testing.pytest_plugin import assert_passes

TESTS = Path(__file__).resolve().parents[2] / "behaviors" / "soccer" / "tests"


def test_the_shipped_team_has_its_behaviour_tests() -> None:
    names = {p.stem for p in find_test_files([TESTS])}
    assert {"test_roles", "test_pass", "test_kickoff", "test_penalized"} <= names


@pytest.mark.parametrize("path", find_test_files([TESTS]), ids=lambda p: p.stem)
def test_soccer_behaviour(path: Path) -> None:
    assert_passes(path)
