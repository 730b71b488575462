"""Every run case of ../shared replays tick for tick like the original engine."""

from __future__ import annotations

import pytest
from conftest import conformance_cases, require_conformance

from runtime.replay import compare_case

CASES = conformance_cases("run")


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_run_case_matches_golden_trace(case):
    problems = compare_case(case)
    assert not problems, "\n".join(problems)


@pytest.mark.skipif(bool(CASES), reason="the run cases are present")
def test_run_cases_present():
    require_conformance()
