"""A short match end to end: compile, perceive, believe, decide, play; seeded and repeatable."""

from __future__ import annotations

from io import StringIO
from pathlib import Path

import pytest

from behaviors.__main__ import main
from behaviors.build import CHASE_BEHAVIOR
from behaviors.match import MatchSpec, format_report, run_match
from behaviors.tournament import run_tournament

QUICK = (("initial_duration", 0.5), ("ready_duration", 4.0), ("set_duration", 0.5))


def spec(seed: int = 1, **changes: object) -> MatchSpec:
    fields: dict[str, object] = dict(seed=seed, duration=6.0, halves=1, rules=QUICK)
    fields.update(changes)
    return MatchSpec(**fields)  # type: ignore[arg-type]


def test_a_short_match_plays_and_reports_statistics(tmp_path: Path) -> None:
    log, video = tmp_path / "m.jsonl", tmp_path / "m.gif"
    report = run_match(spec(log=str(log), video=str(video)))
    assert set(report.score) == {"red", "blue"}
    assert report.simulated >= 11.0 - 1e-6  # 0.5 + 4 + 0.5 + 6 s, more after a goal
    assert not report.controller_errors
    for team in ("red", "blue"):
        stats = report.stats[team]
        assert 0.0 <= stats.possession <= 1.0
        assert stats.localization_error < 0.5  # metres, from the agents' own beliefs
        assert 0.0 <= stats.crowding_share <= 1.0 and stats.chasing_time > 0.0
    assert sum(s.possession for s in report.stats.values()) == pytest.approx(1.0, abs=0.01)
    assert log.stat().st_size > 0 and video.stat().st_size > 0
    text = format_report(report)
    assert "possession" in text and "2+ going for the ball" in text and "localisation error" in text


def test_the_same_seed_plays_the_same_match(tmp_path: Path) -> None:
    logs = [tmp_path / "a.jsonl", tmp_path / "b.jsonl"]
    for path in logs:
        run_match(spec(seed=4, duration=3.0, log=str(path), away=str(CHASE_BEHAVIOR)))
    assert logs[0].read_bytes() == logs[1].read_bytes()


def test_tournament_in_this_process_moves_the_bar_after_every_match() -> None:
    out = StringIO()
    reports = run_tournament([spec(seed=s, duration=1.0, acoustic=False) for s in (2, 6)], out=out)
    assert [r.spec.seed for r in reports] == [2, 6]
    assert "1/2 matches" in out.getvalue() and "2/2 matches" in out.getvalue()


def test_bad_option_values_are_errors_without_traceback(capsys: pytest.CaptureFixture) -> None:
    assert main(["match", "--radio-loss", "1.5"]) == 2
    assert capsys.readouterr().err.startswith("error: --radio-loss: 1.5 is outside")
