"""``python -m behaviors``: every bad option is one line naming it, exit 2, before kick-off."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from behaviors.__main__ import main
from behaviors.build import CHASE_BEHAVIOR
from behaviors.match import MatchSpec, format_tournament, run_match

QUICK = (("initial_duration", 0.5), ("ready_duration", 1.0), ("set_duration", 0.5))


def _error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err and "Traceback" not in err
    return err


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["match", "--halves", "0"], "--halves"),
        (["tournament", "--halves", "0"], "--halves"),
        (["match", "--duration", "1"], "--duration"),
        (["match", "--duration", "nan"], "--duration"),
        (["match", "--seed", "-3"], "--seed"),
        (["tournament", "--first-seed", "-1"], "--first-seed"),
        (["tournament", "--jobs", "0"], "--jobs"),
        (["match", "--radio-loss", "2"], "--radio-loss"),
        (["match", "--home", "/no/such/team"], "--home"),
        (["tournament", "--away", "/no/such/team"], "--away"),
        (["match", "--video", "x.avi"], "--video"),
        (["match", "--log", "x.txt"], "--log"),
        (["match", "--log", "/no/such/dir/m.jsonl"], "--log"),
        (["match", "--video", "/no/such/dir/m.mp4"], "--video"),
    ],
)
def test_bad_options_are_named_before_kick_off(
    capsys: pytest.CaptureFixture[str], argv: list[str], option: str
) -> None:
    assert _error(capsys, argv).startswith(f"error: {option}: ")


def test_duration_too_short_for_the_halves_says_so_in_the_users_terms(
    capsys: pytest.CaptureFixture[str],
) -> None:
    err = _error(capsys, ["match", "--duration", "1"])
    assert "0.5 s a half" in err and "rules." not in err


def test_log_and_video_folders_are_treated_alike(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    missing = tmp_path / "missing"
    log = _error(capsys, ["match", "--log", str(missing / "m.jsonl")])
    video = _error(capsys, ["match", "--video", str(missing / "m.mp4")])
    assert "does not exist" in log and "does not exist" in video
    assert not missing.exists()  # no folder made for either


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into read-only folders")
def test_a_read_only_folder_is_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    tmp_path.chmod(0o500)
    try:
        assert "not writable" in _error(capsys, ["match", "--log", str(tmp_path / "m.jsonl")])
    finally:
        tmp_path.chmod(0o700)


def test_a_gzip_log_is_written_compressed(tmp_path: Path) -> None:
    import gzip

    log = tmp_path / "m.jsonl.gz"
    run_match(MatchSpec(seed=2, duration=1.0, halves=1, rules=QUICK, log=str(log)))
    first = gzip.decompress(log.read_bytes()).decode().splitlines()[0]
    assert '"type":"header"' in first


def test_the_api_checks_output_paths_before_kick_off(tmp_path: Path) -> None:
    from sim2d.config import ConfigError

    with pytest.raises(ConfigError, match="^video: .*unknown file type"):
        run_match(MatchSpec(duration=1.0, halves=1, rules=QUICK, video=str(tmp_path / "v.avi")))


def test_going_for_the_ball_is_counted_for_a_team_without_a_striker_state() -> None:
    spec = MatchSpec(
        seed=3, duration=8.0, halves=1, rules=QUICK, home=str(CHASE_BEHAVIOR), acoustic=False
    )
    report = run_match(spec)
    chasers = report.stats["red"]
    assert chasers.chasing_time > 0.0 and chasers.crowding_share > 0.0


def test_tournament_summary_counts_in_the_singular_and_plural() -> None:
    spec = MatchSpec(seed=5, duration=1.0, halves=1, rules=QUICK, acoustic=False)
    report = run_match(spec)
    text = format_tournament([report])
    assert "1 draw," in text or "1 win," in text or "1 loss," in text
    assert "0 losses" in text or "0 wins" in text
