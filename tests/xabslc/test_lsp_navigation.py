"""Hover, go to definition, find references and the outline, driven through the protocol on a
copy of the soccer team."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest

from xabslc.lsp.client import Client, uri

sys.path.insert(0, str(Path(__file__).parent))
import lsp_team  # noqa: E402
from lsp_team import position  # noqa: E402

team, server = lsp_team.team, lsp_team.server  # the fixtures


@pytest.fixture(scope="module")
def opened(server: Client, team: Path) -> Client:
    for name in ("striker", "pass_play", "align_for_pass"):
        path = team / "options" / f"{name}.xabsl"
        server.open(path, path.read_text())
        server.diagnostics(path)
    return server


def ask(client: Client, method: str, path: Path, needle: str, within: int = 1, **extra: Any) -> Any:
    line, character = position(path.read_text(), needle, within)
    return client.at(method, path, line, character, **extra)


def place(team: Path, location: dict[str, Any]) -> tuple[str, str]:
    """The file (relative to the team) and the text a location marks."""
    path = Path(location["uri"].removeprefix("file://"))
    lines = path.read_text().splitlines()
    r = location["range"]
    line = lines[r["start"]["line"]]
    return path.relative_to(team).as_posix(), line[r["start"]["character"] : r["end"]["character"]]


def test_hover_on_a_symbol_shows_its_declaration_range_unit_and_doc(
    opened: Client, team: Path
) -> None:
    striker = team / "options" / "striker.xabsl"
    shown = ask(opened, "textDocument/hover", striker, "pass.receiver_available")["contents"]
    assert shown["kind"] == "markdown"
    assert "bool input pass.receiver_available;" in shown["value"]
    assert "True when a free teammate stands well placed to receive a pass." in shown["value"]
    shown = ask(opened, "textDocument/hover", striker, "ball.distance <")["contents"]["value"]
    assert 'float input ball.distance [0..8000] "mm";' in shown
    assert "namespace `soccer_symbols`" in shown


def test_hover_on_an_option_shows_its_doc_and_parameters(opened: Client, team: Path) -> None:
    striker = team / "options" / "striker.xabsl"
    shown = ask(opened, "textDocument/hover", striker, "pass_play(")["contents"]["value"]
    assert "enum pass_role @role;" in shown and "Pass play for two robots." in shown
    assert "`prepare` (initial)" in shown


def test_hover_on_a_state_summarises_its_decision(opened: Client, team: Path) -> None:
    play = team / "options" / "pass_play.xabsl"
    shown = ask(opened, "textDocument/hover", play, "state prepare", within=7)["contents"]["value"]
    assert "initial state prepare" in shown
    assert "goes to `given_up` when `state_time > 4000`" in shown
    assert "goes to `execute_pass` when `state_time <= 4000 && action_done`" in shown
    assert "activates `align_for_pass`" in shown


def test_hover_on_a_basic_behaviour_and_a_constant(opened: Client, team: Path) -> None:
    striker = team / "options" / "striker.xabsl"
    shown = ask(opened, "textDocument/hover", striker, "kick_to(")["contents"]["value"]
    assert 'float speed [0..3] "m/s";' in shown
    shown = ask(opened, "textDocument/hover", striker, "kick.distance")["contents"]["value"]
    assert 'const kick.distance = 260 "mm";' in shown


@pytest.mark.parametrize(
    ("file", "needle", "within", "target", "text"),
    [
        (
            "options/striker.xabsl",
            "ball.distance <",
            1,
            "symbols/soccer_symbols.xabsl",
            "ball.distance",
        ),
        ("options/striker.xabsl", "goto kick;", 6, "options/striker.xabsl", "kick"),
        ("options/striker.xabsl", "pass_play(", 1, "options/pass_play.xabsl", "pass_play"),
        ("options/striker.xabsl", "role = passer", 8, "symbols/soccer_symbols.xabsl", "passer"),
        ("options/striker.xabsl", "role = passer", 1, "options/pass_play.xabsl", "role"),
        (
            "options/striker.xabsl",
            "approach_ball(",
            1,
            "symbols/soccer_behaviors.xabsl",
            "approach_ball",
        ),
        ("options/striker.xabsl", "aim.x =", 1, "symbols/soccer_behaviors.xabsl", "aim.x"),
        (
            "options/striker.xabsl",
            "kick.distance",
            1,
            "symbols/soccer_symbols.xabsl",
            "kick.distance",
        ),
        ("options/pass_play.xabsl", "@role);", 2, "options/pass_play.xabsl", "role"),
        (
            "symbols/soccer_symbols.xabsl",
            "enum game_state input",
            6,
            "symbols/soccer_symbols.xabsl",
            "game_state",
        ),
        ("agents.xabsl", "play_soccer);", 1, "options/play_soccer.xabsl", "play_soccer"),
    ],
)
def test_go_to_definition(
    opened: Client, team: Path, file: str, needle: str, within: int, target: str, text: str
) -> None:
    (location,) = ask(opened, "textDocument/definition", team / file, needle, within)
    assert place(team, location) == (target, text)


def test_hover_on_an_include_says_what_the_file_declares(opened: Client, team: Path) -> None:
    agents = team / "agents.xabsl"
    shown = ask(opened, "textDocument/hover", agents, '"symbols/soccer_behaviors', 3)
    assert (
        "declares namespace `soccer_behaviors` (Soccer basic behaviours)"
        in shown["contents"]["value"]
    )
    shown = ask(opened, "textDocument/hover", agents, '"options/striker', 3)
    assert "declares option `striker`" in shown["contents"]["value"]


def test_go_to_definition_of_an_include_opens_the_file(opened: Client, team: Path) -> None:
    (location,) = ask(
        opened, "textDocument/definition", team / "agents.xabsl", '"options/striker', 3
    )
    assert location["uri"] == uri(team / "options" / "striker.xabsl")


def test_find_references_of_a_state_an_option_and_an_enumeration_value(
    opened: Client, team: Path
) -> None:
    play = team / "options" / "pass_play.xabsl"
    found = ask(
        opened,
        "textDocument/references",
        play,
        "state given_up",
        8,
        context={"includeDeclaration": True},
    )
    assert (
        sorted(place(team, loc) for loc in found) == [("options/pass_play.xabsl", "given_up")] * 2
    )
    found = ask(
        opened,
        "textDocument/references",
        play,
        "option pass_play",
        8,
        context={"includeDeclaration": False},
    )
    assert sorted(place(team, loc)[0] for loc in found) == [
        "options/striker.xabsl",
        "options/supporter.xabsl",
    ]
    align = team / "options" / "align_for_pass.xabsl"
    found = ask(
        opened,
        "textDocument/references",
        align,
        "== passer",
        4,
        context={"includeDeclaration": True},
    )
    files = {place(team, loc) for loc in found}
    assert ("symbols/soccer_symbols.xabsl", "passer") in files
    assert ("options/striker.xabsl", "passer") in files


def test_the_outline_lists_the_option_its_parameters_and_states(opened: Client, team: Path) -> None:
    play = team / "options" / "pass_play.xabsl"
    (option,) = opened.request("textDocument/documentSymbol", {"textDocument": {"uri": uri(play)}})
    assert option["name"] == "pass_play" and option["detail"] == "option"
    names = [c["name"] for c in option["children"]]
    assert names == ["@role", "prepare", "execute_pass", "finished", "given_up"]
    prepare = option["children"][1]
    assert prepare["detail"] == "initial" and prepare["selectionRange"]["start"]["line"] == 9


def test_the_outline_of_a_namespace_lists_its_declarations(opened: Client, team: Path) -> None:
    behaviors = team / "symbols" / "soccer_behaviors.xabsl"
    (namespace,) = opened.request(
        "textDocument/documentSymbol", {"textDocument": {"uri": uri(behaviors)}}
    )
    assert namespace["name"] == "soccer_behaviors"
    assert "walk_to" in [c["name"] for c in namespace["children"]]
