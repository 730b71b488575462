"""Every conformance/compile case compiles to exactly the bytes of its expected.dat."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from conftest import conformance_cases, require_conformance

from xabslc import compile_file

CASES = conformance_cases("compile")


def _compile_in_copy(case: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    work = tmp_path / case.name
    shutil.copytree(case, work)
    monkeypatch.chdir(work)
    return compile_file("agents.xabsl", write="out.dat"), work


if CASES:

    @pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
    def test_compile_case(case: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
        result, work = _compile_in_copy(case, tmp_path, monkeypatch)
        assert result.ok, "\n".join(d.render() for d in result.errors)
        expected = (case / "expected.dat").read_bytes()
        assert (work / "out.dat").read_bytes() == expected
        assert result.code is not None and result.code.encode("latin-1") == expected

else:

    def test_compile_cases() -> None:
        require_conformance()


def test_missing_leading_else_is_only_a_warning(tmp_path: Path, monkeypatch) -> None:
    case = next((c for c in CASES if c.name.startswith("33-")), None)
    if case is None:
        require_conformance()
        pytest.skip("case 33 is absent")
    result, _ = _compile_in_copy(case, tmp_path, monkeypatch)
    assert result.ok
    assert any("else" in d.message for d in result.warnings)


def test_cases_are_not_compiled_in_place() -> None:
    for case in CASES:
        assert not (case / "out.dat").exists(), os.fspath(case)
