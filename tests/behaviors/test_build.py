"""Behaviour folders compile on the fly, are cached by content, and report errors clearly."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from behaviors.__main__ import main
from behaviors.build import (
    CHASE_BEHAVIOR,
    DEFAULT_BEHAVIOR,
    BehaviorError,
    cache_dir,
    load_behavior,
    source_files,
)


def test_default_and_chase_behaviours_compile_and_are_cached() -> None:
    team = load_behavior(DEFAULT_BEHAVIOR)
    assert team.name == "soccer" and "field_player" in team.code
    assert (cache_dir() / f"{team.digest}.dat").is_file()
    assert load_behavior(DEFAULT_BEHAVIOR).code == team.code  # from the cache
    chase = load_behavior(CHASE_BEHAVIOR)
    assert chase.digest != team.digest
    assert "capacity" not in (CHASE_BEHAVIOR / "options" / "field_player.xabsl").read_text()


def test_sources_follow_includes() -> None:
    names = {p.name for p in source_files(CHASE_BEHAVIOR / "agents.xabsl")}
    assert {"soccer_symbols.xabsl", "field_player.xabsl", "goalie.xabsl"} <= names
    assert "pass_play.xabsl" not in names


def _broken_team(tmp_path: Path) -> Path:
    team = tmp_path / "team"
    shutil.copytree(DEFAULT_BEHAVIOR, team)
    goalie = team / "options" / "goalie.xabsl"
    goalie.write_text(goalie.read_text().replace("ball.seen && ball.x", "ball.sen && ball.x"))
    return team


def test_an_edit_recompiles_and_errors_name_file_line_and_column(tmp_path: Path) -> None:
    team = _broken_team(tmp_path)
    with pytest.raises(BehaviorError) as info:
        load_behavior(team)
    text = str(info.value)
    assert "goalie.xabsl:5:" in text and "ball.sen" in text and "1 error" in text


def test_match_command_stops_before_kickoff_on_compile_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    team = _broken_team(tmp_path)
    code = main(["match", "--away", str(team), "--duration", "5", "--seed", "1"])
    err = capsys.readouterr().err
    assert code == 1
    assert "goalie.xabsl:5:" in err and "Traceback" not in err


def test_missing_folder_is_a_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["match", "--home", str(tmp_path / "nothing")]) == 2  # misuse
    assert capsys.readouterr().err.startswith("error: --home: ")


def test_symbols_the_platform_does_not_offer_stop_the_match(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    team = tmp_path / "team"
    shutil.copytree(DEFAULT_BEHAVIOR, team)
    symbols = team / "symbols" / "soccer_symbols.xabsl"
    text = symbols.read_text().replace(
        "  bool input ball.seen;", "  bool input ball.seen;\n  float input ball.height;"
    )
    symbols.write_text(text)
    goalie = team / "options" / "goalie.xabsl"
    goalie.write_text(
        goalie.read_text().replace("ball.seen && ball.x", "ball.height < 1 && ball.x")
    )
    code = main(["match", "--away", str(team), "--duration", "5"])
    err = capsys.readouterr().err
    assert code == 1
    assert "ball.height" in err and "soccer platform" in err and "Traceback" not in err
