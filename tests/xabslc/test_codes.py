"""Stable diagnostic codes: one table, shown in every form, each explained by a real example."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import conformance_cases  # type: ignore[import-not-found]

from xabslc import compile_file
from xabslc.cli import main
from xabslc.codes import BASE, BY_CODE, CODES, Code, code_of, explain


def compile_files(folder: Path, files: dict[str, str]) -> list[tuple[str | None, str, str]]:
    for name, text in files.items():
        (folder / name).write_text(text, encoding="latin-1")
    result = compile_file(folder / "agents.xabsl")
    return [(d.code, d.severity, d.message) for d in result.diagnostics]


def test_the_base_example_compiles_without_any_diagnostic(tmp_path: Path) -> None:
    assert compile_files(tmp_path, BASE) == []


def test_codes_are_unique_and_well_formed() -> None:
    assert len(BY_CODE) == len(CODES)
    assert all(re.fullmatch(r"XABSL\d{4}", c.code) for c in CODES)
    templates = [t for c in CODES for t in c.messages]
    assert len(templates) == len(set(templates))


@pytest.mark.parametrize("entry", CODES, ids=[c.code for c in CODES])
def test_the_example_produces_its_code_and_the_fix_removes_it(entry: Code, tmp_path: Path) -> None:
    fault, fixed = tmp_path / "fault", tmp_path / "fixed"
    fault.mkdir()
    fixed.mkdir()
    found = compile_files(fault, entry.fault_files())
    assert (entry.code, entry.severity) in [(code, severity) for code, severity, _ in found], found
    assert compile_files(fixed, entry.fixed_files()) == []


@pytest.mark.parametrize("entry", CODES, ids=[c.code for c in CODES])
def test_explain_prints_the_explanation_and_both_examples(
    entry: Code, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as done:
        main(["--explain", entry.code.lower()])
    assert done.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{entry.code} ({entry.severity}): {entry.title}")
    assert "Example (" in out and "Fixed" in out
    assert out.strip() == explain(entry.code).strip()


def test_explain_of_an_unknown_code_is_misuse(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as done:
        main(["--explain", "XABSL9999"])
    assert done.value.code == 2
    assert "no code XABSL9999" in capsys.readouterr().err


def test_the_code_is_shown_in_text_and_json(tmp_path: Path) -> None:
    files = {**BASE, "main.xabsl": BASE["main.xabsl"].replace("goto near;", "goto neer;")}
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    run = subprocess.run(
        [sys.executable, "-m", "xabslc", "agents.xabsl"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 1
    assert "main.xabsl:5:14: error: no state `neer` in option `main` [XABSL0206]" in run.stderr
    as_json = subprocess.run(
        [sys.executable, "-m", "xabslc", "agents.xabsl", "--diagnostics", "json"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert '"code": "XABSL0206"' in as_json.stdout


def test_a_message_outside_the_table_has_no_code() -> None:
    assert code_of("something the compiler never says") is None
    assert code_of("no matching symbol `a`") == "XABSL0301"
    assert code_of("no matching symbol: no output or internal symbol `a`") == "XABSL0302"


REJECT = conformance_cases("reject")


@pytest.mark.skipif(not REJECT, reason="the conformance cases of ../shared are absent")
def test_every_diagnostic_of_the_reject_cases_has_a_code() -> None:
    for case in REJECT:
        result = compile_file(case / "agents.xabsl")
        for d in result.diagnostics:
            assert d.code is not None, f"{case.name}: {d.message}"


def test_the_diagnostics_guide_lists_every_code_with_its_title() -> None:
    guide = (Path(__file__).resolve().parents[2] / "docs" / "diagnostics.md").read_text()
    for entry in CODES:
        assert f"| {entry.code} | {entry.severity} | {entry.title} |" in guide, entry.code
