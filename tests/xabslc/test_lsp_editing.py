"""Completion and rename, driven through the protocol on a copy of the soccer team."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from xabslc.lsp.client import Client, ServerError, uri

sys.path.insert(0, str(Path(__file__).parent))
import lsp_team  # noqa: E402
from lsp_team import position  # noqa: E402

team, server = lsp_team.team, lsp_team.server  # the fixtures


def complete_after(
    client: Client, path: Path, text: str, where: str, typed: str
) -> dict[str, dict[str, Any]]:
    """The completion items right after ``typed`` put in place of ``where`` in the document."""
    edited = text.replace(where, typed, 1)
    client.change(path, edited)
    client.diagnostics(path)
    line, character = position(edited, typed, within=len(typed))
    result = client.at("textDocument/completion", path, line, character)
    return {item["label"]: item for item in result["items"]}


@pytest.fixture
def striker(server: Client, team: Path) -> Iterator[tuple[Path, str]]:
    path = team / "options" / "striker.xabsl"
    text = path.read_text()
    server.open(path, text)
    server.diagnostics(path)
    yield path, text
    server.change(path, text)
    server.diagnostics(path)


def test_goto_completes_the_states_of_the_option(server: Client, striker: tuple[Path, str]) -> None:
    path, text = striker
    items = complete_after(server, path, text, "goto kick;", "goto k")
    assert list(items) == ["approach", "kick", "pass"]


def test_a_call_completes_the_parameters_of_the_callee(
    server: Client, striker: tuple[Path, str]
) -> None:
    path, text = striker
    items = complete_after(server, path, text, "kick_to(x = opponent_goal.x, ", "kick_to(")
    assert set(items) == {"x", "y", "speed"}
    assert items["speed"]["insertText"] == "speed = "
    assert items["speed"]["detail"] == "float"


def test_an_enumerated_argument_completes_its_values(
    server: Client, striker: tuple[Path, str]
) -> None:
    path, text = striker
    items = complete_after(server, path, text, "pass_play(role = passer);", "pass_play(role = ")
    assert list(items)[:2] == ["passer", "receiver"] or {"passer", "receiver"} <= set(items)
    assert items["passer"]["detail"] == "enum pass_role"


def test_a_comparison_with_an_enumerated_symbol_completes_its_values(
    server: Client, striker: tuple[Path, str]
) -> None:
    path, text = striker
    items = complete_after(server, path, text, "if (pass.receiver_available", "if (game.state == ")
    assert {"init", "ready", "set", "playing", "finished"} <= set(items)
    assert "ball.distance" not in items  # only values of the enumeration fit


def test_elsewhere_symbols_prefixes_calls_with_parameters_and_keywords(
    server: Client, striker: tuple[Path, str]
) -> None:
    path, text = striker
    items = complete_after(server, path, text, "pass.intent = true;", "pass.intent = true; ")
    assert items["ball.distance"]["detail"] == 'float input [0..8000] "mm" (soccer_symbols)'
    assert items["ball."]["kind"] == 9  # a module: the names beginning with `ball.`
    assert items["walk_to"]["insertText"] == "walk_to(x = ${1}, y = ${2}, rotation = ${3});"
    assert items["walk_to"]["insertTextFormat"] == 2  # a snippet
    assert items["pass_play"]["detail"] == "option(enum pass_role role)"
    assert items["kick.distance"]["detail"] == 'const = 260 "mm"'
    assert {"goto", "stay", "state_time", "action_done"} <= set(items)
    assert "soccer_symbols" in items  # the namespaces


def test_at_completes_the_option_parameters(server: Client, team: Path) -> None:
    path = team / "options" / "pass_play.xabsl"
    text = path.read_text()
    server.open(path, text)
    server.diagnostics(path)
    items = complete_after(
        server, path, text, "align_for_pass(role = @role);", "align_for_pass(role = @"
    )
    assert list(items) == ["@role"]
    server.change(path, text)
    server.diagnostics(path)


def rename(client: Client, path: Path, needle: str, within: int, new: str) -> dict[str, Any]:
    line, character = position(path.read_text(), needle, within)
    edit: dict[str, Any] = client.at("textDocument/rename", path, line, character, newName=new)
    return edit


def apply(edit: dict[str, Any]) -> dict[str, str]:
    """The renamed texts of the files an edit changes, by URI."""
    out = {}
    for target, edits in edit["changes"].items():
        lines = Path(target.removeprefix("file://")).read_text().split("\n")
        for e in sorted(
            edits,
            key=lambda e: (e["range"]["start"]["line"], e["range"]["start"]["character"]),
            reverse=True,
        ):
            r = e["range"]
            line = lines[r["start"]["line"]]
            lines[r["start"]["line"]] = (
                line[: r["start"]["character"]] + e["newText"] + line[r["end"]["character"] :]
            )
        out[target] = "\n".join(lines)
    return out


def test_rename_a_state_changes_its_declaration_and_transitions(
    server: Client, striker: tuple[Path, str]
) -> None:
    path, text = striker
    renamed = apply(rename(server, path, "goto kick;", 6, "shoot"))
    assert list(renamed) == [uri(path)]
    new = renamed[uri(path)]
    assert "state shoot {" in new and "goto shoot;" in new and "goto kick;" not in new
    assert "kick_to(" in new  # the basic behaviour of the same prefix is left alone


def test_rename_an_option_changes_every_file(
    server: Client, team: Path, striker: tuple[Path, str]
) -> None:
    path, _ = striker
    renamed = apply(rename(server, path, "pass_play(", 1, "pass_together"))
    play, supporter = team / "options" / "pass_play.xabsl", team / "options" / "supporter.xabsl"
    assert set(renamed) == {uri(path), uri(play), uri(supporter)}
    assert "option pass_together {" in renamed[uri(play)]
    assert "pass_together(role = receiver);" in renamed[uri(supporter)]


def test_rename_a_symbol_changes_its_declaration_and_uses(
    server: Client, team: Path, striker: tuple[Path, str]
) -> None:
    path, _ = striker
    renamed = apply(rename(server, path, "ball.opponent_near", 1, "ball.contested"))
    symbols = team / "symbols" / "soccer_symbols.xabsl"
    assert "bool input ball.contested;" in renamed[uri(symbols)]
    assert "ball.contested))" in renamed[uri(path)]


@pytest.mark.parametrize(
    ("needle", "within", "new", "why"),
    [
        ("goto kick;", 6, "pass", "option `striker` already has a state `pass`"),
        ("pass_play(", 1, "striker", "there is already an option `striker`"),
        ("pass_play(", 1, "kick_to", "there is a basic behaviour `kick_to`"),
        ("ball.opponent_near", 1, "ball.distance", "there is already a symbol `ball.distance`"),
        ("ball.opponent_near", 1, "kick.distance", "there is a constant `kick.distance`"),
        ("goto kick;", 6, "state", "`state` is not a name"),
        ("kick.distance", 1, "near", "only states, options and symbols can be renamed"),
    ],
)
def test_rename_is_refused_where_the_new_name_clashes(
    server: Client, striker: tuple[Path, str], needle: str, within: int, new: str, why: str
) -> None:
    path, _ = striker
    with pytest.raises(ServerError) as refused:
        rename(server, path, needle, within, new)
    assert why in str(refused.value)
