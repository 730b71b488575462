"""The match log with behaviour: its size for a full match and what recording costs.

Plays the same seeded 4-a-side match three ways, in one process after a short warm-up match:
without a log, with a log of the simulator's lines only (``--no-behaviour-log``), and with
every robot's behaviour records (the default of ``match --log``); the three take turns for
``--repeat`` rounds (the machine's load changes) and each keeps its least CPU time. Reports
the CPU seconds of each, the log sizes (plain, and gzip-compressed as ``.jsonl.gz`` writes it) and

    log_overhead = (with behaviour) / (log without behaviour) - 1

(the cost of recording behaviour), beside the cost against no log at all. The default is the
full 2 x 10 min match (1200 s of play); ``--duration`` plays a shorter one. Last line: one JSON
object.

    .venv/bin/python benchmarks/match_log.py [--duration 1200] [--seed 1] [--repeat 2]

``measure()`` is the same as a function, for other benchmarks.
"""

from __future__ import annotations

import argparse
import dataclasses
import gzip
import json
import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from behaviors.match import MatchSpec, run_match  # noqa: E402

MB = 1e6


def _cpu(spec: MatchSpec) -> float:
    start = time.process_time()
    run_match(spec)
    return time.process_time() - start


def measure(
    duration: float = 1200.0, seed: int = 1, halves: int = 2, repeat: int = 2
) -> dict[str, Any]:
    """Play the three matches; sizes in MB (10^6 bytes), times in CPU seconds."""
    base = MatchSpec(seed=seed, duration=duration, halves=halves)
    with tempfile.TemporaryDirectory() as folder:
        plain = Path(folder) / "frames.jsonl"
        full = Path(folder) / "behaviour.jsonl"
        _cpu(MatchSpec(seed=seed, duration=2.0, halves=1, log=str(full)))  # warm-up
        specs = {
            "no_log": base,
            "log_only": dataclasses.replace(base, log=str(plain), behaviour_log=False),
            "with_behaviour": dataclasses.replace(base, log=str(full)),
        }
        cpu = {name: math.inf for name in specs}
        for _ in range(repeat):
            for name, spec in specs.items():
                cpu[name] = min(cpu[name], _cpu(spec))
        no_log, log_only, with_behaviour = cpu["no_log"], cpu["log_only"], cpu["with_behaviour"]
        text = full.read_bytes()
        packed = gzip.compress(text, mtime=0)
        return {
            "duration": duration,
            "cpu_no_log": round(no_log, 2),
            "cpu_log_without_behaviour": round(log_only, 2),
            "cpu_log_with_behaviour": round(with_behaviour, 2),
            "log_mb_without_behaviour": round(plain.stat().st_size / MB, 2),
            "log_mb_full_match": round(len(text) / MB, 2),
            "log_gz_mb_full_match": round(len(packed) / MB, 2),
            "log_overhead": round(with_behaviour / log_only - 1, 3),
            "log_overhead_vs_no_log": round(with_behaviour / no_log - 1, 3),
        }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--duration", type=float, default=1200.0, help="playing seconds (1200)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--repeat", type=int, default=2, help="rounds of the three matches (2)")
    ns = p.parse_args()
    r = measure(ns.duration, ns.seed, repeat=max(1, ns.repeat))
    rows = [
        ("no log", r["cpu_no_log"], "-"),
        ("log without behaviour", r["cpu_log_without_behaviour"], r["log_mb_without_behaviour"]),
        ("log with behaviour", r["cpu_log_with_behaviour"], r["log_mb_full_match"]),
        ("  the same, .jsonl.gz", "", r["log_gz_mb_full_match"]),
    ]
    print(f"match of {ns.duration:g} s playing time, seed {ns.seed}")
    print(f"{'':26}{'cpu s':>9}{'log MB':>9}")
    for name, cpu, size in rows:
        print(f"{name:26}{cpu!s:>9}{size!s:>9}")
    print(
        f"recording behaviour costs {100 * r['log_overhead']:.1f}% (target <= 10%), "
        f"{100 * r['log_overhead_vs_no_log']:.1f}% against no log; "
        f"log {r['log_mb_full_match']} MB (target < 40 MB)"
    )
    print(json.dumps(r))


if __name__ == "__main__":
    main()
