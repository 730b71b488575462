"""Behaviour tests: a team of engines driven tick by tick from a TOML test file, and the
expectations on its activation trees, outputs and basic behaviours (``docs/testing.md``).

>>> result = run_test("behaviors/soccer/tests/test_kickoff.toml")
>>> result.ok, [str(f) for f in result.failures], result.coverage

The compiler is asked for the code and the declarations through ``runtime.declarations``.
"""

from runtime.testing.coverage import Coverage
from runtime.testing.runner import Failure, TestResult, find_test_files, holds, run_test
from runtime.testing.spec import TestFileError, TestSpec, read_spec

__all__ = [
    "Coverage",
    "Failure",
    "TestFileError",
    "TestResult",
    "TestSpec",
    "holds",
    "read_spec",
    "run_test",
    "find_test_files",
]
