"""Progress: a redrawn bar on a terminal, plain lines (no carriage return) in a file, or none."""

from __future__ import annotations

import io

from behaviors.__main__ import main
from behaviors.match import MatchSpec, run_match
from behaviors.progress import PLAIN_STEPS, Progress
from behaviors.tournament import run_tournament

QUICK = (("initial_duration", 0.5), ("ready_duration", 1.0), ("set_duration", 0.5))


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_redirected_progress_is_plain_lines_with_the_time_left() -> None:
    out = io.StringIO()
    with Progress(100.0, "s played", "match", out) as progress:
        for done in range(0, 101, 5):
            progress.update(done, f"{done + 7} s simulated")
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue()
    assert len(lines) == PLAIN_STEPS
    assert lines[-1].startswith("match: 100/100 s played (100%), 107 s simulated")
    assert all("s left" in line for line in lines)


def test_a_terminal_gets_a_redrawn_bar() -> None:
    out = _Terminal()
    with Progress(10.0, "s played", "match", out) as progress:
        for done in range(11):
            progress.update(done)
    assert "\r" in out.getvalue() and "s played" in out.getvalue()


def test_a_match_reports_its_progress_in_played_seconds() -> None:
    out = io.StringIO()
    run_match(MatchSpec(seed=1, duration=2.0, halves=1, rules=QUICK, acoustic=False), out=out)
    assert out.getvalue().splitlines()[-1].startswith("match: 2/2 s played (100%)")


def test_quiet_silences_the_progress(capsys) -> None:  # type: ignore[no-untyped-def]
    argv = ["match", "--duration", "2", "--halves", "1", "--no-acoustic", "--quiet"]
    assert main(argv) == 0
    assert capsys.readouterr().err == ""


def test_a_tournament_counts_matches_and_simulated_time() -> None:
    out = io.StringIO()
    specs = [MatchSpec(seed=s, duration=1.0, halves=1, rules=QUICK, acoustic=False) for s in (1, 2)]
    run_tournament(specs, out=out)
    last = out.getvalue().splitlines()[-1]
    assert last.startswith("tournament: 2/2 matches (100%)") and "s simulated" in last
