"""Every conformance/reject case fails with an error at the expected file and line."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from conftest import conformance_cases, require_conformance

from xabslc import compile_file

CASES = conformance_cases("reject")

if CASES:

    @pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
    def test_reject_case(case: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
        work = tmp_path / case.name
        shutil.copytree(case, work)
        monkeypatch.chdir(work)
        result = compile_file("agents.xabsl", write="out.dat")
        _, where = (case / "expected.txt").read_text().split()
        file, line = where.rsplit(":", 1)
        assert not result.ok and result.code is None
        assert not (work / "out.dat").exists()
        found = {(Path(d.file).name, d.line) for d in result.errors}
        assert (file, int(line)) in found, "\n".join(d.render() for d in result.diagnostics)
        for d in result.errors:  # every error names its place and shows the source
            assert d.line >= 1 and d.column >= 1 and d.source is not None

else:

    def test_reject_cases() -> None:
        require_conformance()
