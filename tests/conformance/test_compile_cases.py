"""Every conformance/compile case compiles to exactly the bytes of its expected.dat."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from conftest import conformance_cases, require_conformance

from xabslc import CompileResult, compile_file

CASES = conformance_cases("compile")


def _compile_copy(case: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> CompileResult:
    """Compile a copy of the case (never inside ../shared), from the case's folder."""
    work = tmp_path / case.name
    shutil.copytree(case, work)
    monkeypatch.chdir(work)
    return compile_file("agents.xabsl", write="out.dat")


if CASES:

    @pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
    def test_compile_case(case: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
        result = _compile_copy(case, tmp_path, monkeypatch)
        assert result.ok, "\n".join(d.render() for d in result.errors)
        expected = (case / "expected.dat").read_bytes()
        assert (tmp_path / case.name / "out.dat").read_bytes() == expected
        assert result.code is not None and result.code.encode("latin-1") == expected
        if case.name.startswith("33-"):  # the missing leading else is only a warning
            assert any("`else`" in d.message for d in result.warnings)

else:

    def test_compile_cases() -> None:
        require_conformance()
