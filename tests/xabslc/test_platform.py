"""The platform's files: their unused declarations are not the team's business."""

from __future__ import annotations

from pathlib import Path

from xabslc import compile_file
from xabslc.platform import has_pragma, outside

SYMBOLS = """/** What the robot offers. */
namespace robot("Robot") {
  bool input ball.seen;
  float input ball.distance "mm";
  float output head.pan "deg";
  const near = 250 "mm";
}
"""
MOVES = 'namespace moves("Moves") {\n  behavior stand {}\n}\n'
MINE = 'namespace mine("Mine") {\n  bool internal my.flag;\n}\n'
MAIN = """option main {
  initial state wait {
    decision { if (ball.seen) goto done; else stay; }
    action { stand(); }
  }
  target state done { action { stand(); } }
}
"""


def _team(root: Path, platform_folder: str, symbols: str = SYMBOLS) -> Path:
    (root / platform_folder).mkdir(parents=True, exist_ok=True)
    (root / platform_folder / "robot.xabsl").write_text(symbols)
    (root / platform_folder / "moves.xabsl").write_text(MOVES)
    team = root / "team"
    team.mkdir(exist_ok=True)
    (team / "mine.xabsl").write_text(MINE)
    (team / "main.xabsl").write_text(MAIN)
    prefix = "" if platform_folder.startswith("team") else "../"
    inner = platform_folder.removeprefix("team/")
    (team / "agents.xabsl").write_text(
        f'include "{prefix}{inner}/robot.xabsl";\ninclude "{prefix}{inner}/moves.xabsl";\n'
        'include "mine.xabsl";\ninclude "main.xabsl";\nagent a("A", main);\n'
    )
    return team / "agents.xabsl"


def _unused(agents: Path) -> list[str]:
    return [d.message for d in compile_file(agents).warnings]


def test_symbols_included_from_outside_the_team_folder_may_go_unused(tmp_path: Path) -> None:
    found = _unused(_team(tmp_path, "platform"))
    assert found == ["internal symbol `my.flag` is never used"]


def test_the_team_own_symbols_are_still_reported(tmp_path: Path) -> None:
    found = _unused(_team(tmp_path, "team/platform"))
    assert "input symbol `ball.distance` is never used" in found
    assert "constant `near` is never used" in found
    assert "internal symbol `my.flag` is never used" in found


def test_the_pragma_marks_a_file_inside_the_team_folder_as_the_platform(tmp_path: Path) -> None:
    found = _unused(_team(tmp_path, "team/platform", "// xabsl: platform\n" + SYMBOLS))
    assert found == ["internal symbol `my.flag` is never used"]


def test_pragma_must_stand_on_its_own_line() -> None:
    assert has_pragma('/** x */\n  //  xabsl: platform\nnamespace n("N") {}')
    assert not has_pragma("// xabsl: platform-ish\n")
    assert not has_pragma("const a = 1; // xabsl: platform\n")


def test_outside_compares_normalised_paths(tmp_path: Path) -> None:
    team = tmp_path / "team"
    assert outside(str(team / ".." / "platform" / "a.xabsl"), str(team))
    assert not outside(str(team / "sub" / ".." / "a.xabsl"), str(team))
    assert outside(str(tmp_path / "team2" / "a.xabsl"), str(team))


def test_shipped_team_and_its_chase_variant_compile_without_warnings() -> None:
    root = Path(__file__).resolve().parents[2] / "behaviors"
    for team in ("soccer", "soccer_chase"):
        assert compile_file(root / team / "agents.xabsl").diagnostics == []


def test_a_syntax_error_leaves_the_other_files_checked_and_says_so(tmp_path: Path) -> None:
    agents = _team(tmp_path, "platform")
    (agents.parent / "mine.xabsl").write_text('namespace mine("Mine") {\n  bool internal x\n}\n')
    main = MAIN.replace("goto done;", "goto gone;")
    (agents.parent / "main.xabsl").write_text(main)
    result = compile_file(agents)
    shown = [(Path(d.file).name, d.severity, d.message) for d in result.diagnostics]
    assert shown[0][:2] == ("mine.xabsl", "error")
    assert shown[1][:2] == ("mine.xabsl", "note")
    assert "checked without this file's declarations" in shown[1][2]
    assert ("main.xabsl", "error", "no state `gone` in option `main`") in shown


def test_names_the_broken_file_may_declare_are_left_out_others_are_reported(
    tmp_path: Path,
) -> None:
    agents = _team(tmp_path, "platform")
    (agents.parent / "mine.xabsl").write_text(
        'namespace mine("Mine") {\n  bool internal my.flag\n  float internal my.count;\n}\n'
    )
    action = "action { my.flag = true; my.count = 1; your.count = 2; stnd(); }"
    (agents.parent / "main.xabsl").write_text(MAIN.replace("action { stand(); }", action, 1))
    messages = [d.message for d in compile_file(agents).errors]
    assert "no option or basic behaviour `stnd`" in messages  # a typo, not in the broken file
    assert any("`your.count`" in m for m in messages)
    assert not any("my.flag" in m or "my.count" in m for m in messages)  # in mine.xabsl


def test_an_unreadable_include_leaves_out_every_unknown_name(tmp_path: Path) -> None:
    agents = _team(tmp_path, "platform")
    text = agents.read_text().replace('include "mine.xabsl";', 'include "gone.xabsl";')
    agents.write_text(text)
    main = MAIN.replace("action { stand(); }", "action { whatever(); }", 1)
    (agents.parent / "main.xabsl").write_text(main)
    messages = [d.message for d in compile_file(agents).errors]
    assert any("cannot read included file `gone.xabsl`" in m for m in messages)
    assert not any("whatever" in m for m in messages)
