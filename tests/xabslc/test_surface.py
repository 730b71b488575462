"""The compiler with careless or hostile input: one clear line each, never a traceback."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from xabslc import compile_file
from xabslc.cli import main
from xabslc.diagnostics import MAX_ERRORS
from xabslc.sources import MAX_SOURCE_BYTES

sys.path.insert(0, str(Path(__file__).parent))
from xabslc_cases import files, state_program, write  # noqa: E402


def test_a_folder_is_not_an_agents_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "is a folder" in err and "agents.xabsl" in err and "no such file" not in err


def test_docs_into_a_non_empty_folder_is_misuse(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    agents = write(tmp_path / "src", files())
    site = tmp_path / "site"
    site.mkdir()
    (site / "notes.txt").write_text("mine")
    assert main([str(agents), "--doc", str(site), "-q"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("xabslc: error: ") and "Traceback" not in err and "not empty" in err
    assert sorted(p.name for p in site.iterdir()) == ["notes.txt"]


def test_goto_naming_an_option_says_options_are_called(tmp_path: Path) -> None:
    result = compile_file(
        write(
            tmp_path,
            files(
                main_xabsl=state_program("counter = 1;", "decision { goto helper; }"),
                helper_xabsl="option helper { initial state h { decision { stay; } action { } } }",
            )
            | {
                "agents.xabsl": files()["agents.xabsl"].replace(
                    'include "main.xabsl";', 'include "helper.xabsl";\ninclude "main.xabsl";'
                )
            },
        )
    )
    (error,) = result.errors
    assert error.message == "no state `helper` in option `main`"
    assert error.hint is not None and "helper();" in error.hint and "action" in error.hint


def _including(tmp_path: Path, target: str) -> Path:
    agents = files()["agents.xabsl"].replace(
        'include "main.xabsl";', f'include "main.xabsl";\ninclude "{target}";'
    )
    return write(tmp_path, files() | {"agents.xabsl": agents})


@pytest.mark.parametrize("kind", ["device", "fifo", "folder", "missing", "too large"])
def test_includes_that_are_not_source_files_are_refused(tmp_path: Path, kind: str) -> None:
    name = "other.xabsl"
    agents = _including(tmp_path, name)
    path = tmp_path / name
    if kind == "device":
        path.symlink_to("/dev/zero")
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "too large":
        with open(path, "wb") as f:
            f.truncate(MAX_SOURCE_BYTES + 1)
    out = tmp_path / "out.dat"
    result = compile_file(agents, write=out)
    (error,) = result.errors
    assert error.message.startswith("cannot read included file `other.xabsl`")
    assert error.file == str(agents) and not out.exists()


def test_an_include_cycle_is_read_once(tmp_path: Path) -> None:
    agents = _including(tmp_path, "agents.xabsl")
    result = compile_file(agents)
    assert all("cannot read" not in d.message for d in result.diagnostics)


def test_compilation_stops_at_the_hundredth_error(tmp_path: Path) -> None:
    bad = "\n".join(f"counter = nothing{k};" for k in range(500))
    result = compile_file(write(tmp_path, files(main_xabsl=state_program(bad))))
    assert len(result.errors) == MAX_ERRORS


def test_a_huge_garbage_line_stops_at_its_first_illegal_character(tmp_path: Path) -> None:
    agents = tmp_path / "agents.xabsl"
    agents.write_bytes(b"\x00" * (4 * 2**20))
    (error,) = compile_file(agents).errors
    assert (error.line, error.column) == (1, 1) and "illegal character" in error.message


def test_many_symbols_and_enumeration_elements_compile(tmp_path: Path) -> None:
    count = 20_000
    symbols = "\n".join(f"  float input s{k};" for k in range(count))
    elements = ", ".join(f"v{k}" for k in range(count))
    io = files()["io.xabsl"].replace(
        "  const max.speed", f"{symbols}\n  enum big {{ {elements} }};\n  const max.speed"
    )
    result = compile_file(write(tmp_path, files(io_xabsl=io)))
    assert result.ok and result.model is not None
    assert len(result.model.enumerations["big"].values) == count
