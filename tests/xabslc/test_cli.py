"""The command line: exit codes, output files, text and JSON diagnostics."""

from __future__ import annotations

import json
import subprocess
import sys
import types
from pathlib import Path

import pytest

from xabslc.cli import main

sys.path.insert(0, str(Path(__file__).parent))
from xabslc_cases import files, state_program, write  # noqa: E402


def test_success_writes_the_file(tmp_path: Path) -> None:
    agents = write(tmp_path, files())
    out = tmp_path / "out.dat"
    assert main([str(agents), "-i", str(out)]) == 0
    data = out.read_bytes()
    assert data.startswith(b"// Intermediate code for the agents of Test program\r\n\r\n")
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".out")] == []


def test_errors_exit_1_and_write_nothing(tmp_path: Path, capsys) -> None:
    agents = write(tmp_path, files(main_xabsl=state_program("head.pan = ball.distanse;")))
    out = tmp_path / "out.dat"
    assert main([str(agents), "-i", str(out)]) == 1
    assert not out.exists()
    err = capsys.readouterr().err
    assert "main.xabsl:5:18: error: no matching symbol `ball.distanse`" in err
    assert "hint: did you mean `ball.distance`?" in err
    assert err.rstrip().endswith("1 error")


def test_json_diagnostics(tmp_path: Path, capsys) -> None:
    agents = write(tmp_path, files(main_xabsl=state_program("led.on = 1;")))
    assert main([str(agents), "--diagnostics", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["errors"] == 1
    (d,) = doc["diagnostics"]
    assert d["severity"] == "error" and d["line"] == 5 and d["file"].endswith("main.xabsl")
    assert d["source"].strip() == "led.on = 1;"


@pytest.mark.parametrize("argv", [[], ["missing.xabsl"], ["a.xabsl", "--bogus"]])
def test_misuse_exits_2(argv: list[str], tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a.xabsl").write_text("")
    with pytest.raises(SystemExit) as done:
        sys.exit(main(argv))
    assert done.value.code == 2


def test_module_entry_point_and_help(tmp_path: Path) -> None:
    agents = write(tmp_path, files())
    run = subprocess.run(
        [sys.executable, "-m", "xabslc", agents.name, "-i", "x.dat"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "x.dat").exists()
    helped = subprocess.run(
        [sys.executable, "-m", "xabslc", "--help"], capture_output=True, text=True
    )
    assert helped.returncode == 0 and "-i FILE" in helped.stdout


def test_doc_option_calls_the_docs_generator(tmp_path: Path, monkeypatch) -> None:
    calls = []
    fake = types.ModuleType("xabslc.docs")
    fake.write_site = lambda model, folder: calls.append((model, folder))
    monkeypatch.setitem(sys.modules, "xabslc.docs", fake)
    agents = write(tmp_path, files())
    assert main([str(agents), "--doc", str(tmp_path / "site")]) == 0
    ((model, folder),) = calls
    assert folder == tmp_path / "site" and "main" in model.options


def test_doc_option_without_generator_exits_2(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.setitem(sys.modules, "xabslc.docs", None)  # makes the import fail
    agents = write(tmp_path, files())
    assert main([str(agents), "--doc", str(tmp_path / "site")]) == 2
    assert "documentation generator unavailable" in capsys.readouterr().err


def test_version(capsys) -> None:
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0 and capsys.readouterr().out.startswith("xabslc ")
