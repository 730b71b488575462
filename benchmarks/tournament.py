"""How well do tournaments scale? Matches per minute on one and two local processes and on a
two-worker Dask cluster.

    .venv/bin/python benchmarks/tournament.py [--matches 4] [--duration 60] [--first-seed 0]

The same seeded matches (the XABSL team against itself, ``--duration`` s of playing time in one
half, geometric perception) are played three times through ``behaviors.tournament``: in this
process (``--jobs 1``), on a pool of two processes (``--jobs 2``, the pool started inside the
timing as the command line does) and on a ``dask.distributed.LocalCluster`` of two worker
processes with one thread each (started and warmed up by one short match a worker before the
timing: a cluster outlives its tournaments). The wall clock decides; the machine's load average
(``os.getloadavg``) is printed beside each run, since other work on the cores slows the
parallel runs most.

Targets: two jobs play at least 1.7 times the matches per minute of one (``scaling_2_jobs``);
the cluster loses at most 0.15 of the two-process pool's rate (``cluster_overhead``, 1 - its
rate over the pool's). The reports of the three runs are checked to be the same matches. The
last line is one JSON object with the keys ``matches``, ``matches_per_minute_1_job``,
``matches_per_minute_2_jobs``, ``matches_per_minute_cluster``, ``scaling_2_jobs``,
``cluster_overhead`` and ``load_average``.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
# the project first: benchmarks/perception.py must not shadow the perception package
sys.path[0] = str(Path(__file__).resolve().parent.parent)

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Callable  # noqa: E402
from typing import Any  # noqa: E402

from behaviors.match import MatchReport, MatchSpec, run_match  # noqa: E402
from behaviors.tournament import (  # noqa: E402
    Backend,
    DaskCluster,
    LocalPool,
    Result,
    run_tournament,
)

WARM_UP = MatchSpec(seed=99, duration=2.0, halves=1)  # compiles the behaviour, loads kernels
TIMING = ("wall", "cpu", "realtime", "profile")


def timed(specs: list[MatchSpec], backend: Backend) -> tuple[float, float, list[Result]]:
    """Wall seconds, the mean load average over the run, and the results."""
    load0 = os.getloadavg()[0]
    started = time.perf_counter()
    results = run_tournament(specs, backend, out=None)
    wall = time.perf_counter() - started
    failed = [r for r in results if not isinstance(r, MatchReport)]
    if failed:
        sys.exit(f"matches failed: {failed}")
    return wall, (load0 + os.getloadavg()[0]) / 2, results


def played(results: list[Result]) -> list[dict[str, Any]]:
    return [
        {k: v for k, v in r.to_dict().items() if k not in TIMING}
        for r in results
        if isinstance(r, MatchReport)
    ]


def on_cluster(specs: list[MatchSpec]) -> tuple[float, float, list[Result]]:
    import distributed

    cluster_type: Callable[..., Any] = distributed.LocalCluster
    client_type: Callable[..., Any] = distributed.Client
    with cluster_type(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with client_type(cluster, set_as_default=False) as client:
            warm = [
                client.submit(run_match, WARM_UP, pure=False, workers=[w])
                for w in client.scheduler_info()["workers"]
            ]
            client.gather(warm)
            return timed(specs, DaskCluster(client=client))


def main() -> int:
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--matches", type=int, default=4)
    p.add_argument("--duration", type=float, default=60.0, help="playing seconds per match")
    p.add_argument("--first-seed", type=int, default=0)
    ns = p.parse_args()
    specs = [
        MatchSpec(seed=ns.first_seed + i, duration=ns.duration, halves=1) for i in range(ns.matches)
    ]
    run_match(WARM_UP)  # the behaviour compiled and cached, the kernels loaded, for every run
    runs = {
        "1 job (this process)": timed(specs, LocalPool(1)),
        "2 jobs (process pool)": timed(specs, LocalPool(2)),
        "2-worker LocalCluster": on_cluster(specs),
    }
    rates = {name: 60.0 * ns.matches / wall for name, (wall, _, _) in runs.items()}
    one, two, cluster = rates.values()
    same = len({json.dumps(played(results)) for _, _, results in runs.values()}) == 1
    print(f"\n{ns.matches} matches of {ns.duration:.0f} s playing time, one half, 2 cores")
    print(f"{'run':24} {'wall s':>8} {'matches/min':>12} {'ratio':>7} {'load avg':>9}")
    for name, (wall, load, _) in runs.items():
        print(f"{name:24} {wall:8.1f} {rates[name]:12.2f} {rates[name] / one:7.2f} {load:9.1f}")
    scaling, overhead = two / one, 1.0 - cluster / two
    print(
        f"\nscaling with 2 jobs {scaling:.2f} (target >= 1.7); cluster overhead {overhead:.2f} "
        f"of the pool's rate (target <= 0.15); the same matches in all runs: {same}"
    )
    print(
        json.dumps(
            {
                "matches": ns.matches,
                "matches_per_minute_1_job": round(one, 3),
                "matches_per_minute_2_jobs": round(two, 3),
                "matches_per_minute_cluster": round(cluster, 3),
                "scaling_2_jobs": round(scaling, 3),
                "cluster_overhead": round(overhead, 3),
                "same_matches": same,
                "load_average": [round(load, 1) for _, load, _ in runs.values()],
            }
        )
    )
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
