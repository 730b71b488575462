"""Tournaments: seeded matches on a local process pool or a Dask cluster, results as they finish.

    results = run_tournament(specs, LocalPool(jobs=2), retries=1, results=ResultsFile(path))
    results = run_tournament(specs, DaskCluster("tcp://scheduler:8786"))

Both backends hand out ``concurrent.futures`` futures behind one small interface
(:class:`Backend`): the tournament submits matches, takes each result as it finishes, shows
the progress and appends the row to the results file at once. A match that raises, or whose
worker dies, becomes a :class:`MatchFailure` row (its error in one line) after ``retries``
further attempts; the other matches go on.

A dying worker process breaks a local ``ProcessPoolExecutor`` for every match in it, and which
match's process died is not known: the local pool keeps only ``jobs`` matches in flight, starts
a fresh pool after a death and plays the matches it lost again one at a time, so that only the
match whose process dies on its own counts the attempt. A Dask scheduler re-runs the tasks of
a dead worker on the others by itself and gives up on a task after its ``allowed-failures``
deaths (``KilledWorker``).

The results file holds one JSON object a line, in the order the matches finished: the
tournament's settings (everything of the spec but the seed and the log path), the seed, and
the report or the error. :meth:`ResultsFile.finished` reads it back for ``--resume``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any, Protocol, TextIO

from behaviors.match import MatchFailure, MatchReport, MatchSpec, run_match
from behaviors.progress import Progress
from sim2d.config import ConfigError
from xabsl_soccer.extras import require

CONNECT_TIMEOUT = 10.0  # s to reach a Dask scheduler before giving up
PER_SPEC_ONLY = ("seed", "log", "video")  # MatchSpec fields that differ between the matches

PlayMatch = Callable[[MatchSpec], MatchReport]
Result = MatchReport | MatchFailure


class Backend(Protocol):
    """Where matches run: a future for each submitted match, and how many to keep in flight."""

    in_flight: int  # matches submitted at once (more wait in the tournament)

    def submit(self, play: PlayMatch, spec: MatchSpec) -> Future[MatchReport]: ...

    def close(self) -> None: ...


class LocalPool:
    """``jobs`` processes of this machine (``jobs == 1``: the matches run in this process)."""

    def __init__(self, jobs: int = 1) -> None:
        self.jobs = jobs
        self.in_flight = jobs
        self._pool: ProcessPoolExecutor | None = None

    def submit(self, play: PlayMatch, spec: MatchSpec) -> Future[MatchReport]:
        if self.jobs <= 1:  # one after the other in this process, the bar moving on
            future: Future[MatchReport] = Future()
            try:
                future.set_result(play(spec))
            except Exception as exc:  # handed to the tournament through the future
                future.set_exception(exc)
            return future
        if self._pool is not None:
            try:
                return self._pool.submit(play, spec)
            except BrokenProcessPool:  # a worker died: a fresh pool for the next matches
                self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = ProcessPoolExecutor(max_workers=self.jobs)
        return self._pool.submit(play, spec)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class DaskCluster:
    """The workers of a Dask distributed scheduler (``address``), or of a given client.

    Every worker needs this project installed (``pip install 'xabsl-soccer[cluster]'``) and the
    behaviour folders at the paths the specs name."""

    def __init__(self, address: str | None = None, client: Any = None) -> None:
        require("cluster", "tournaments on a cluster (--scheduler)", "distributed")
        import distributed

        connect: Any = distributed.Client  # untyped
        self._own = client is None
        if client is None:
            try:
                client = connect(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
            except (OSError, TimeoutError, ValueError) as exc:
                raise ConfigError(
                    "--scheduler", f"cannot reach {address}: {one_line(exc)}"
                ) from None
        self.client = client
        self._executor = client.get_executor(pure=False)  # every match runs, even twice
        self.in_flight = sys.maxsize  # the scheduler queues and balances them itself

    def submit(self, play: PlayMatch, spec: MatchSpec) -> Future[MatchReport]:
        future: Future[MatchReport] = self._executor.submit(play, spec)
        return future

    def close(self) -> None:
        self._executor.shutdown(wait=False)
        if self._own:
            self.client.close()


def run_tournament(
    specs: Sequence[MatchSpec],
    backend: Backend | None = None,
    *,
    retries: int = 0,
    results: ResultsFile | None = None,
    out: TextIO | None = sys.stderr,
    play: PlayMatch = run_match,
) -> list[Result]:
    """Play ``specs`` on ``backend`` (default: in this process) with their progress on ``out``
    (None: silent), each result appended to ``results`` as it finishes. Every match gets up to
    ``1 + retries`` attempts; the results come back in the order of ``specs``. The backend is
    closed at the end (a client given to :class:`DaskCluster` stays open)."""
    backend = backend if backend is not None else LocalPool(1)
    done: list[Result | None] = [None] * len(specs)
    attempts = [0] * len(specs)
    waiting = list(range(len(specs)))[::-1]  # a stack: the first spec is submitted first
    running: dict[Future[MatchReport], int] = {}
    suspects: set[int] = set()  # lost with a broken pool beside other matches: run alone
    alone: int | None = None  # the suspect running by itself
    simulated = 0.0
    try:
        with Progress(len(specs), "matches", "tournament", out) as progress:
            while waiting or running:
                while waiting and alone is None and len(running) < backend.in_flight:
                    index = waiting[-1]
                    if index in suspects:
                        if running:
                            break
                        alone = index
                    waiting.pop()
                    attempts[index] += 1
                    running[backend.submit(play, specs[index])] = index
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    index = running.pop(future)
                    ran_alone, alone = index == alone, None if index == alone else alone
                    error = future.exception()
                    result: Result
                    if error is None:
                        result = future.result()
                        simulated += result.simulated
                    elif isinstance(error, BrokenProcessPool) and not ran_alone:
                        attempts[index] -= 1  # which match's process died is not known
                        suspects.add(index)
                        waiting.append(index)
                        continue
                    elif attempts[index] <= retries:
                        waiting.append(index)
                        continue
                    else:
                        result = MatchFailure(specs[index], one_line(error), attempts[index])
                    done[index] = result
                    if results is not None:
                        results.append(result)
                    count = sum(r is not None for r in done)
                    progress.update(count, f"{simulated:.0f} s simulated")
    finally:
        for future in running:
            future.cancel()
        backend.close()
    return [r for r in done if r is not None]


def one_line(error: BaseException) -> str:
    """``Kind: first line of the message``; a dead worker said as such."""
    if isinstance(error, BrokenProcessPool):
        return "its worker process died while it ran alone in the pool"
    if type(error).__name__ == "KilledWorker":
        return "the match's worker died on every attempt the scheduler allows (KilledWorker)"
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0]}" if text else type(error).__name__


# -- the results file -----------------------------------------------------------------------


def settings_of(spec: MatchSpec) -> dict[str, Any]:
    """What all matches of a tournament share: the spec but for its seed and outputs."""
    fields = dataclasses.asdict(spec)
    for name in PER_SPEC_ONLY:
        fields.pop(name)
    fields["rules"] = [list(pair) for pair in spec.rules]
    return fields


class ResultsFile:
    """A JSON-lines file of a tournament's results, one line appended as each match finishes."""

    def __init__(self, path: str | Path, option: str = "--out") -> None:
        self.path, self.option = Path(path), option

    def check_new(self) -> None:
        """The file can be written and holds no earlier tournament (else: ``--resume``)."""
        if self.path.is_dir():
            raise ConfigError(self.option, f"{self.path} is a folder")
        if not self.path.parent.is_dir():
            raise ConfigError(self.option, f"{self.path}: no such folder {self.path.parent}")
        try:
            self.path.open("a", encoding="utf-8").close()  # an empty file until a match ends
        except OSError as exc:
            raise ConfigError(
                self.option, f"{self.path} cannot be written: {exc.strerror}"
            ) from None
        if self.path.exists() and self.path.stat().st_size > 0:
            raise ConfigError(
                self.option, f"{self.path} holds results already: add --resume to continue it"
            )

    def finished(self, settings: dict[str, Any]) -> dict[int, MatchReport]:
        """The reports in the file by seed; ConfigError naming the line at fault when a line
        is damaged or belongs to a tournament of other settings."""
        reports: dict[int, MatchReport] = {}
        if not self.path.exists():
            return reports
        try:
            lines = self.path.read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError) as exc:
            raise ConfigError(self.option, f"{self.path}: cannot read it: {exc}") from None
        for number, line in enumerate(lines, 1):
            where = f"{self.path}, line {number}"
            if not line.strip():
                continue
            try:
                row = json.loads(line)
                seed = int(row["seed"])
                theirs = row["settings"]
                report = MatchReport.from_dict(row["report"]) if "report" in row else None
            except (ValueError, KeyError, TypeError, AttributeError) as exc:
                raise ConfigError("--resume", f"{where}: not a results row ({exc})") from None
            if theirs != settings:
                differ = sorted(
                    k for k in settings.keys() | theirs.keys() if settings.get(k) != theirs.get(k)
                )
                raise ConfigError(
                    "--resume",
                    f"{where}: a match of other settings ({', '.join(differ)} differ "
                    f"from this tournament's)",
                )
            if report is not None:
                reports[seed] = report
            else:
                reports.pop(seed, None)  # failed last time: played again
        return reports

    def append(self, result: Result) -> None:
        row: dict[str, Any] = {"settings": settings_of(result.spec), "seed": result.spec.seed}
        if isinstance(result, MatchReport):
            row["report"] = result.to_dict()
        else:
            row["error"], row["attempts"] = result.error, result.attempts
        with self.path.open("a", encoding="utf-8") as file:
            file.write(json.dumps(row) + "\n")


# -- the command line -----------------------------------------------------------------------


def add_options(command: argparse.ArgumentParser) -> None:
    """``tournament``'s options for where the matches run and where their results go."""
    command.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the matches on this Dask scheduler's workers (pip install '.[cluster]'); "
        "--jobs is then not used",
    )
    command.add_argument(
        "--retries", type=int, default=0, help="re-run a match that failed this often (default 0)"
    )
    command.add_argument(
        "--out", metavar="FILE", help="append each result to this JSON-lines file as it finishes"
    )
    command.add_argument(
        "--resume",
        action="store_true",
        help="continue the tournament of --out FILE: play only the seeds not finished there",
    )


def check_results_file(ns: argparse.Namespace, spec: MatchSpec) -> None:
    """``--out`` and ``--resume`` before any match: a file to continue must be this
    tournament's and undamaged; a new one must not hold results already."""
    if ns.out is None:
        return
    results = ResultsFile(ns.out)
    if ns.resume:
        results.finished(settings_of(spec))
    else:
        results.check_new()


def play_from_options(
    ns: argparse.Namespace, specs: Sequence[MatchSpec], out: TextIO | None
) -> list[Result]:
    """The tournament the options describe, the finished matches of ``--resume`` included."""
    results = ResultsFile(ns.out) if ns.out is not None else None
    kept: dict[int, MatchReport] = {}
    if results is not None and ns.resume:
        kept = results.finished(settings_of(specs[0]))
    backend: Backend = DaskCluster(ns.scheduler) if ns.scheduler else LocalPool(ns.jobs)
    remaining = [spec for spec in specs if spec.seed not in kept]
    try:
        played = run_tournament(remaining, backend, retries=ns.retries, results=results, out=out)
    except KeyboardInterrupt:
        kept_where = f": the finished ones are in {ns.out}" if ns.out else ""
        print(f"tournament interrupted{kept_where}", file=sys.stderr)
        raise SystemExit(130) from None
    by_seed = {result.spec.seed: result for result in played}
    return [kept[spec.seed] if spec.seed in kept else by_seed[spec.seed] for spec in specs]
