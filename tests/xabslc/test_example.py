"""The example behaviour compiles cleanly and uses the cooperative states."""

from __future__ import annotations

from pathlib import Path

from xabslc import compile_file

HELLO = Path(__file__).resolve().parents[2] / "examples" / "hello" / "agents.xabsl"


def test_hello_compiles_without_warnings(tmp_path: Path) -> None:
    out = tmp_path / "hello.dat"
    result = compile_file(HELLO, write=out)
    assert result.ok and result.diagnostics == []
    lines = out.read_bytes().decode().split("\r\n")
    assert "fetch c 1" in lines and "line_up s 0" in lines
    assert lines[0] == "// Intermediate code for the agents of Hello XABSL"
