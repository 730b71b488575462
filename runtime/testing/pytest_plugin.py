"""A pytest plugin collecting behaviour test files (``test_*.toml``) as test items.

Use it in a project's ``conftest.py``::

    pytest_plugins = ["runtime.testing.pytest_plugin"]

or ``pytest -p runtime.testing.pytest_plugin``. A failure shows the expectation, its file,
line and tick and the activation trees of that tick; a bad test file shows its one error line.
Suites that parametrize their own tests call ``assert_passes(path)`` instead.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from runtime.testing.runner import run_test
from runtime.testing.spec import TestFileError


class BehaviourTestFailed(AssertionError):
    """The failures of one behaviour test file, each with its trees."""


def assert_passes(path: Path | str) -> None:
    """Run the behaviour test at ``path``; raise ``BehaviourTestFailed`` naming each failure."""
    result = run_test(path)
    if not result.ok:
        raise BehaviourTestFailed("\n".join(str(f) for f in result.failures))


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.File | None:
    if file_path.suffix == ".toml" and file_path.name.startswith("test_"):
        return BehaviourTestFile.from_parent(parent, path=file_path)
    return None


class BehaviourTestFile(pytest.File):
    def collect(self) -> Iterator[pytest.Item]:
        yield BehaviourTest.from_parent(self, name=self.path.stem)


class BehaviourTest(pytest.Item):
    def runtest(self) -> None:
        assert_passes(self.path)

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> Any:
        if isinstance(excinfo.value, BehaviourTestFailed | TestFileError):
            return str(excinfo.value)
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[Path, int, str]:
        return self.path, 0, f"behaviour test {self.name}"
