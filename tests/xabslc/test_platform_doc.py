"""docs/platform.md, the soccer platform's interface, is up to date with its declarations and
the doc site shows the same as its platform page."""

from __future__ import annotations

import io
from contextlib import redirect_stdout
from pathlib import Path

import pytest

from xabslc import compile_file
from xabslc.docs.site import build
from xabslc.platform_doc import main

ROOT = Path(__file__).resolve().parents[2]
AGENTS = "behaviors/soccer/agents.xabsl"


def _generated() -> str:
    out = io.StringIO()
    with redirect_stdout(out):
        assert main([AGENTS]) == 0
    return out.getvalue()


def test_docs_platform_md_is_up_to_date(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    written = (ROOT / "docs" / "platform.md").read_text(encoding="utf-8")
    assert written == _generated(), (
        "docs/platform.md is stale: run "
        f"`python -m xabslc.platform_doc {AGENTS} > docs/platform.md`"
    )


def test_the_page_lists_every_platform_symbol_and_basic_behaviour_with_units() -> None:
    program = compile_file(ROOT / AGENTS).model
    assert program is not None
    page = (ROOT / "docs" / "platform.md").read_text(encoding="utf-8")
    for symbol in program.symbols:
        assert f"| `{symbol.name}`" in page
    for behavior in program.behaviors.values():
        assert f"#### `{behavior.name}`" in page
    assert "| `ball.distance` | input | decimal | `[0..8000]` | `mm` |" in page
    assert "| `speed` | decimal | `[0..3]` | `m/s` |" in page


def test_the_doc_site_has_the_platform_page() -> None:
    program = compile_file(ROOT / AGENTS).model
    assert program is not None
    files = build(program, None)
    page = files["platform.html"].decode()
    assert "kick_to" in page and "m/s" in page and "ball.time_since_seen" in page
    assert 'href="platform.html"' in files["index.html"].decode()


def test_a_team_without_platform_files_has_no_platform_page() -> None:
    program = compile_file(ROOT / "examples" / "hello" / "agents.xabsl").model
    assert program is not None
    files = build(program, None)
    assert "platform.html" not in files
    assert "platform.html" not in files["index.html"].decode()
