"""The language server's diagnostics, driven through the protocol: on open, change and save,
for the edited file and the files that read what it declares, as the command line gives them."""

from __future__ import annotations

import sys
from pathlib import Path

from xabslc import compile_file
from xabslc.lsp.client import Client, uri

sys.path.insert(0, str(Path(__file__).parent))
import lsp_team  # noqa: E402
from lsp_team import position  # noqa: E402

team, server = lsp_team.team, lsp_team.server  # the fixtures


def test_an_open_file_without_errors_gets_an_empty_list(server: Client, team: Path) -> None:
    striker = team / "options" / "striker.xabsl"
    server.open(striker, striker.read_text())
    assert server.diagnostics(striker) == []


def test_an_edit_gets_the_compilers_message_range_code_and_hint(server: Client, team: Path) -> None:
    striker = team / "options" / "striker.xabsl"
    text = striker.read_text()
    server.open(striker, text)
    server.diagnostics(striker)
    broken = text.replace("goto kick;", "goto kik;")
    server.change(striker, broken)
    (d,) = server.diagnostics(striker)
    line, character = position(broken, "goto kik;", within=5)
    assert d["range"] == {
        "start": {"line": line, "character": character},
        "end": {"line": line, "character": character + 3},
    }
    assert d["message"] == "no state `kik` in option `striker`\nhint: did you mean `kick`?"
    assert d["severity"] == 1 and d["code"] == "XABSL0206" and d["source"] == "xabslc"
    server.change(striker, text)
    assert server.diagnostics(striker) == []


def test_the_messages_are_those_of_the_command_line(server: Client, team: Path) -> None:
    supporter = team / "options" / "supporter.xabsl"
    text = supporter.read_text()
    broken = text.replace("ball.distance < 600", "ball.distanse < 600").replace(
        "goto receive;", "goto recieve;"
    )
    server.open(supporter, text)
    server.diagnostics(supporter)
    server.change(supporter, broken)
    found = server.diagnostics(supporter)
    supporter.write_text(broken)
    try:
        expected = compile_file(team / "agents.xabsl").diagnostics
    finally:
        supporter.write_text(text)
    assert [d["message"].split("\nhint: ")[0] for d in found] == [d.message for d in expected]
    assert [d["range"]["start"]["line"] + 1 for d in found] == [d.line for d in expected]
    server.change(supporter, text)
    assert server.diagnostics(supporter) == []


def test_an_edit_of_the_symbols_reports_in_the_files_that_use_them(
    server: Client, team: Path
) -> None:
    symbols = team / "symbols" / "soccer_symbols.xabsl"
    text = symbols.read_text()
    server.open(symbols, text)
    server.published()
    server.change(symbols, text.replace("ball.opponent_near;", "ball.opponent_close;"))
    striker = team / "options" / "striker.xabsl"
    (d,) = server.diagnostics(striker)
    assert d["message"].startswith("no matching symbol `ball.opponent_near`")
    server.change(symbols, text)
    assert server.diagnostics(striker) == []


def test_a_save_with_its_text_is_checked_too(server: Client, team: Path) -> None:
    goalie = team / "options" / "goalie.xabsl"
    text = goalie.read_text()
    server.open(goalie, text)
    server.diagnostics(goalie)
    broken = text.replace("state", "stat", 1)
    server.save(goalie, broken)
    (first, *_) = server.diagnostics(goalie)
    assert first["code"] == "XABSL0006" and first["message"].startswith("unexpected")
    server.save(goalie, text)
    assert server.diagnostics(goalie) == []


def test_a_file_no_agents_file_includes_gets_its_syntax_errors(
    server: Client, team: Path, tmp_path: Path
) -> None:
    loose = tmp_path / "loose.xabsl"
    server.open(loose, "option loose {\n  state a {\n    action { x = ; }\n  }\n}\n")
    (d,) = server.diagnostics(loose)
    assert d["message"] == "unexpected `;`" and d["range"]["start"] == {"line": 2, "character": 17}


def test_quick_fixes_write_what_the_hint_suggests(server: Client, team: Path) -> None:
    defender = team / "options" / "defender.xabsl"
    text = defender.read_text()
    server.open(defender, text)
    server.diagnostics(defender)
    broken = text.replace("ball.distance", "ball.distanse", 1)
    server.change(defender, broken)
    (d,) = server.diagnostics(defender)
    actions = server.request(
        "textDocument/codeAction",
        {
            "textDocument": {"uri": uri(defender)},
            "range": d["range"],
            "context": {"diagnostics": [d]},
        },
    )
    (action,) = actions
    assert action["title"] == "Change to `ball.distance`" and action["kind"] == "quickfix"
    (edit,) = action["edit"]["changes"][uri(defender)]
    assert edit == {"range": d["range"], "newText": "ball.distance"}
    server.change(defender, text)
    assert server.diagnostics(defender) == []


def test_a_closed_file_changed_on_disk_is_checked_when_the_editor_says(
    server: Client, team: Path
) -> None:
    head = team / "options" / "head_control.xabsl"
    text = head.read_text()
    server.settle()
    head.write_text(text.replace("state", "stat", 1))
    try:
        change = {"uri": uri(head), "type": 2}  # changed
        server.notify("workspace/didChangeWatchedFiles", {"changes": [change]})
        (first, *_) = server.diagnostics(head)
        assert first["code"] == "XABSL0006"
    finally:
        head.write_text(text)
    server.notify("workspace/didChangeWatchedFiles", {"changes": [change]})
    assert server.diagnostics(head) == []
