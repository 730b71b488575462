"""Tournaments on the local process pool and on a real Dask cluster: the same matches, rows for
failed matches, retries, and a results file that a later run resumes."""

from __future__ import annotations

import json
import shutil
from collections.abc import Iterator
from contextlib import redirect_stdout
from io import StringIO
from pathlib import Path
from typing import Any

import pytest
from tournament_faults import DYING_SEED, play_or_die, play_or_raise

from behaviors import tournament
from behaviors.__main__ import main
from behaviors.match import MatchFailure, MatchReport, MatchSpec, format_tournament
from behaviors.tournament import DaskCluster, LocalPool, ResultsFile, run_tournament, settings_of

QUICK = (("initial_duration", 0.5), ("ready_duration", 1.0), ("set_duration", 0.5))
SHORT = ["--duration", "4", "--halves", "1"]  # a few seconds of playing time a match
TIMING = ("wall", "cpu", "realtime", "profile")  # what differs between two runs of a match


def spec(seed: int, **changes: Any) -> MatchSpec:
    fields: dict[str, Any] = dict(seed=seed, duration=2.0, halves=1, rules=QUICK, acoustic=False)
    fields.update(changes)
    return MatchSpec(**fields)


def played(report: dict[str, Any]) -> dict[str, Any]:
    """A report as JSON without its timings: what the match was."""
    return {k: v for k, v in report.items() if k not in TIMING}


def rows(path: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in path.read_text().splitlines()]


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    """Two worker processes; a task whose worker dies is not given to another one."""
    dask = pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        with distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as local:
            yield local


@pytest.fixture(scope="module")
def client(cluster: Any) -> Iterator[Any]:
    connect: Any = pytest.importorskip("distributed").Client

    with connect(cluster, set_as_default=False) as connected:
        yield connected


def test_the_cluster_plays_the_matches_of_the_local_pool(cluster: Any, tmp_path: Path) -> None:
    args = ["tournament", *SHORT, "--matches", "2", "--first-seed", "4", "-q"]
    local, remote = tmp_path / "local.jsonl", tmp_path / "cluster.jsonl"
    assert main([*args, "--jobs", "2", "--out", str(local)]) == 0
    assert main([*args, "--scheduler", cluster.scheduler_address, "--out", str(remote)]) == 0
    by_seed = [{r["seed"]: played(r["report"]) for r in rows(p)} for p in (local, remote)]
    assert sorted(by_seed[0]) == [4, 5]
    assert by_seed[0] == by_seed[1]


def test_cluster_results_come_back_as_they_finish_with_progress(client: Any) -> None:
    out = StringIO()
    backend = DaskCluster(client=client)
    results = run_tournament([spec(s) for s in (2, 3)], backend, out=out)
    assert [r.spec.seed for r in results] == [2, 3]
    assert all(isinstance(r, MatchReport) for r in results)
    assert "1/2 matches" in out.getvalue() and "2/2 matches" in out.getvalue()


def test_a_match_that_raises_on_the_cluster_is_a_row_and_the_others_go_on(
    client: Any, tmp_path: Path
) -> None:
    specs = [spec(0), spec(5, home=str(tmp_path / "not_on_the_workers"))]
    backend = DaskCluster(client=client)
    results = run_tournament(specs, backend, retries=1, out=None)
    assert isinstance(results[0], MatchReport)
    failure = results[1]
    assert isinstance(failure, MatchFailure) and failure.attempts == 2
    assert failure.error.startswith("BehaviorError: ") and "\n" not in failure.error
    assert "not_on_the_workers" in failure.error
    table = format_tournament(results).splitlines()
    assert table[2].split()[:3] == ["5", "error", "(2"] and "1 match failed" in table[-2]


def test_a_worker_that_dies_on_the_cluster_is_reported_and_the_others_go_on(
    client: Any,
) -> None:
    specs = [spec(0), spec(DYING_SEED)]
    backend = DaskCluster(client=client)
    results = run_tournament(specs, backend, out=None, play=play_or_die)
    assert isinstance(results[0], MatchReport)
    assert isinstance(results[1], MatchFailure) and "worker died" in results[1].error


def test_a_worker_that_dies_in_the_local_pool_is_retried_and_the_pool_goes_on() -> None:
    specs = [spec(0), spec(DYING_SEED), spec(2)]
    results = run_tournament(specs, LocalPool(jobs=2), retries=1, out=None, play=play_or_die)
    dead = results[1]
    assert isinstance(dead, MatchFailure) and dead.attempts == 2
    assert "worker process died" in dead.error
    # the match in flight beside it when the pool broke played again, with no attempt charged
    assert isinstance(results[0], MatchReport) and isinstance(results[2], MatchReport)


def test_results_are_appended_as_they_finish_and_read_back(tmp_path: Path) -> None:
    path = tmp_path / "results.jsonl"
    specs = [spec(0), spec(DYING_SEED)]
    results = run_tournament(specs, results=ResultsFile(path), out=None, play=play_or_raise)
    lines = rows(path)
    assert [r["seed"] for r in lines] == [0, DYING_SEED]
    assert "report" in lines[0]
    assert lines[1]["error"] == f"RuntimeError: seed {DYING_SEED} failed"
    kept = ResultsFile(path).finished(settings_of(specs[0]))
    assert list(kept) == [0]  # the failed seed is played again on resume
    assert kept[0].to_dict() == results[0].to_dict()  # type: ignore[union-attr]


@pytest.fixture(scope="module")
def two_finished(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """The results file of a two-match tournament on the command line, and its table."""
    path = tmp_path_factory.mktemp("results") / "two.jsonl"
    out = StringIO()
    with redirect_stdout(out):
        assert main([*TWO_MATCHES, "--out", str(path), "-q"]) == 0
    return path, out.getvalue()


TWO_MATCHES = ["tournament", *SHORT, "--jobs", "1", "--matches", "2"]


def test_resume_plays_only_the_seeds_not_in_the_file(
    two_finished: tuple[Path, str], tmp_path: Path, capsys: Any
) -> None:
    path = tmp_path / "results.jsonl"
    shutil.copy(two_finished[0], path)
    assert main([*TWO_MATCHES, "--matches", "3", "--out", str(path), "--resume"]) == 0
    again = capsys.readouterr()
    assert [r["seed"] for r in rows(path)] == [0, 1, 2]
    assert "tournament: 1/1 matches" in again.err  # one match played, two kept
    table = again.out.splitlines()
    assert [line.split()[0] for line in table[1:4]] == ["0", "1", "2"]
    assert table[1:3] == two_finished[1].splitlines()[1:3]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (["--duration", "5"], "line 1: a match of other settings (duration differ"),
        (["--radio-loss", "0.5"], "line 1: a match of other settings (radio_loss"),
    ],
)
def test_resume_refuses_the_results_of_another_tournament(
    two_finished: tuple[Path, str], capsys: Any, change: list[str], message: str
) -> None:
    path = two_finished[0]
    assert main([*TWO_MATCHES, "--out", str(path), "--resume", *change]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: --resume: {path}, ") and message in err
    assert len(err.splitlines()) == 1


def test_a_damaged_results_file_is_one_line(tmp_path: Path, capsys: Any) -> None:
    path = tmp_path / "results.jsonl"
    path.write_text('{"seed": 1, "sett\n')  # the last line of an interrupted write
    assert main(["tournament", *SHORT, "--out", str(path), "--resume"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: --resume: {path}, line 1: not a results row")
    assert len(err.splitlines()) == 1


@pytest.mark.parametrize(
    ("extra", "option"),
    [
        (["--retries", "-1"], "--retries"),
        (["--resume"], "--resume"),
        (["--out", "/proc/results.jsonl"], "--out"),  # cannot be created, even by root
        (["--scheduler", "tcp://127.0.0.1:9"], "--scheduler"),
    ],
)
def test_bad_tournament_options_are_one_line(
    capsys: Any, monkeypatch: pytest.MonkeyPatch, extra: list[str], option: str
) -> None:
    monkeypatch.setattr(tournament, "CONNECT_TIMEOUT", 1.0)  # nothing listens there
    assert main(["tournament", *SHORT, "--matches", "1", *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {option}: ") and len(err.splitlines()) == 1


def test_out_refuses_a_file_with_results_unless_resumed(tmp_path: Path, capsys: Any) -> None:
    path = tmp_path / "results.jsonl"
    path.write_text("{}\n")
    assert main(["tournament", *SHORT, "--out", str(path)]) == 2
    assert "add --resume" in capsys.readouterr().err
