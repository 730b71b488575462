"""Does coordination pay? The XABSL team against the same team without roles or passes.

    .venv/bin/python benchmarks/coordination.py [--matches 20] [--duration 120] [--jobs 2]
        [--first-seed 1] [--perception geometric|geometric-fresh|image]

``behaviors/soccer`` (capacity roles: one striker, one supporter, two defenders; synchronized
pass play) plays ``behaviors/soccer_chase`` (the same options with capacities and
synchronisation removed: every field player chases the ball) in seeded matches; the colours
alternate with the seed so that neither team profits from kicking off or from a side. Matches
are short (``--duration`` s of playing time in two halves, default 2 x 60 s; cognition at the
agents' default 10 Hz) to keep the run near six minutes on two free cores (``--jobs``, about
twelve on one). ``--first-seed`` picks the seed range (seeds first-seed .. first-seed +
matches - 1). The crowding share (``TeamStats.crowding_share``: the share of playing time in
which two or more robots of a team go for the ball at once, judged from the simulator's truth
the same way for both teams) has the chase team's as its baseline.

Target: the coordinated team wins on goal difference and has two robots in its striker
capacity state (``TeamStats.two_strikers_share``, as their engines executed it) less than 2%
of the time. The last line is one JSON object with the keys ``matches``, ``goal_difference``,
``wins``, ``losses``, ``multi_striker_share`` (the two-strikers share), ``crowding_share`` and
``crowding_share_chase`` (two or more going for the ball, by the truth).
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

from behaviors.build import CHASE_BEHAVIOR, DEFAULT_BEHAVIOR  # noqa: E402
from behaviors.match import MatchFailure, MatchReport, MatchSpec  # noqa: E402
from behaviors.sensors import PERCEPTION_MODES  # noqa: E402
from behaviors.tournament import LocalPool, run_tournament  # noqa: E402


def main() -> int:
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--matches", type=int, default=20)
    p.add_argument("--duration", type=float, default=120.0, help="playing seconds per match")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--first-seed", type=int, default=1)
    p.add_argument("--perception", choices=PERCEPTION_MODES, default="geometric")
    ns = p.parse_args()
    coordinated, chase = str(DEFAULT_BEHAVIOR), str(CHASE_BEHAVIOR)
    specs = []
    for i in range(ns.matches):
        seed = ns.first_seed + i
        home, away = (coordinated, chase) if i % 2 == 0 else (chase, coordinated)
        specs.append(
            MatchSpec(
                home=home, away=away, seed=seed, duration=ns.duration, perception=ns.perception
            )
        )
    started = time.perf_counter()
    results = run_tournament(specs, LocalPool(ns.jobs))
    reports = [r for r in results if isinstance(r, MatchReport)]
    failed = [f"seed {r.spec.seed}: {r.error}" for r in results if isinstance(r, MatchFailure)]
    if failed:
        sys.exit("matches failed: " + "; ".join(failed))
    wall = time.perf_counter() - started

    print(
        f"\n{ns.matches} matches of {ns.duration:.0f} s playing time (2 halves), "
        f"{ns.perception} perception, {wall:.0f} s"
    )
    print(
        f"{'seed':>5} {'coord':>6} {'score':>7} {'passes':>7} {'2+ at ball':>14} "
        f"{'chase baseline':>15}"
    )
    gd = wins = losses = passes = chase_passes = 0
    multi = chase_multi = strikers = playing = 0.0
    for spec, r in zip(specs, reports, strict=True):
        us = "red" if spec.home == coordinated else "blue"
        them = "blue" if us == "red" else "red"
        diff = r.score[us] - r.score[them]
        gd += diff
        wins, losses = wins + (diff > 0), losses + (diff < 0)
        passes, chase_passes = passes + r.stats[us].passes, chase_passes + r.stats[them].passes
        multi += r.stats[us].crowding_share * ns.duration
        strikers += (r.stats[us].two_strikers_share or 0.0) * ns.duration
        chase_multi += r.stats[them].crowding_share * ns.duration
        playing += ns.duration
        print(
            f"{spec.seed:>5} {us:>6} {r.score[us]:>3}:{r.score[them]:<3} "
            f"{r.stats[us].passes:>3}/{r.stats[them].passes:<3} "
            f"{r.stats[us].crowding_share:>14.2%} {r.stats[them].crowding_share:>15.2%}"
        )
    share = multi / playing if playing else 0.0
    striker_share = strikers / playing if playing else 0.0
    base = chase_multi / playing if playing else 0.0
    draws = ns.matches - wins - losses
    print(
        f"\ncoordinated team: {wins} wins, {draws} draws, {losses} losses, goal difference "
        f"{gd:+d}; two or more going for the ball {share:.2%} of the playing time "
        f"(chase team {base:.1%}, ratio {share / base if base else 0.0:.3f}); passes completed "
        f"{passes / ns.matches:.1f} a match (chase team {chase_passes / ns.matches:.1f}); "
        f"two robots in the striker state {striker_share:.2%} of the playing time"
    )
    targets = gd > 0 and striker_share < 0.02
    print(
        "targets (goal difference > 0, two strikers < 2% of the time): "
        + ("met" if targets else "NOT met")
    )
    print(
        json.dumps(
            {
                "matches": ns.matches,
                "goal_difference": gd,
                "wins": wins,
                "losses": losses,
                "multi_striker_share": round(striker_share, 5),
                "crowding_share": round(share, 5),
                "crowding_share_chase": round(base, 5),
            }
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
