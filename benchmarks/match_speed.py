"""How fast does a whole match run? Real-time factor per perception mode, time by layer.

    .venv/bin/python benchmarks/match_speed.py [--geometric 1200] [--image 240] [--seed 1]

A match of the XABSL team against itself with every layer on (camera percepts, acoustic
detection, world models with localisation and team ball, XABSL engines with team messages,
motion, physics and rules; cognition at the agents' default 10 Hz), one process on one core
(numpy single-threaded). The factor is simulated seconds per second of this process's CPU
time (the machine may be shared, so wall time is printed too). The geometric match is a full
one (2 x 10 minutes of playing time, plus READY and SET); the image-mode match is shorter by
default (``--image`` s of playing time) to keep the run under ten minutes, which the table
says. The baseline is the same match with the simulator's scripted controllers (physics and
rules only) measured in the same run.

Targets on one core: at least 10x real time in geometric mode, at least 2x in image mode.
The last line is one JSON object with the keys ``realtime_geometric`` and ``realtime_image``.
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

import cv2  # noqa: E402

from behaviors.match import MatchSpec, run_match  # noqa: E402
from sim2d.match import Match  # noqa: E402
from sim2d.scripted import chase_team  # noqa: E402

LAYERS = ("physics", "perception", "world", "behaviour")


def scripted_baseline(spec: MatchSpec) -> tuple[float, float]:
    """Simulated seconds and CPU seconds of the same match with scripted controllers."""
    config = spec.config()
    controllers = chase_team(config)
    cpu = time.process_time()
    result = Match(config, spec.seed, controllers).run()
    return result.time, time.process_time() - cpu


def main() -> int:
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    cv2.setNumThreads(1)  # one core: OpenCV's drawing would otherwise use worker threads
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--geometric", type=float, default=1200.0, help="playing s (full: 1200)")
    p.add_argument("--image", type=float, default=240.0, help="playing s in image mode")
    p.add_argument("--seed", type=int, default=1)
    ns = p.parse_args()
    rows = []
    for mode, duration in (("geometric", ns.geometric), ("image", ns.image)):
        spec = MatchSpec(seed=ns.seed, duration=duration, perception=mode)
        base_sim, base_cpu = scripted_baseline(spec)
        report = run_match(spec, out=sys.stderr)
        rows.append((mode, duration, report, base_sim / base_cpu))
        print(f"{mode}: {report.simulated:.0f} s simulated in {report.cpu:.0f} s", flush=True)

    print()
    print(
        f"{'mode':10} {'playing':>8} {'simulated':>10} {'cpu s':>7} {'wall s':>7} "
        f"{'realtime':>9} {'scripted':>9} {'ratio':>6}  " + "  ".join(f"{k:>10}" for k in LAYERS)
    )
    figures = {}
    for mode, duration, r, base in rows:
        total = sum(r.profile.get(k, 0.0) for k in LAYERS) or 1e-9
        split = "  ".join(f"{100 * r.profile.get(k, 0.0) / total:>9.0f}%" for k in LAYERS)
        full = " (full match)" if duration >= 1200 else " (short match)"
        print(
            f"{mode:10} {duration:>7.0f}s {r.simulated:>9.0f}s {r.cpu:>7.1f} {r.wall:>7.1f} "
            f"{r.realtime:>8.1f}x {base:>8.0f}x {r.realtime / base:>6.3f}  {split}{full}"
        )
        figures[f"realtime_{mode}"] = round(r.realtime, 2)
    print(
        "\nrealtime: simulated s per CPU s of this process; scripted: the same match with "
        "scripted controllers (the baseline); ratio = realtime / scripted"
    )
    camera = {mode: 1e6 * r.profile["camera"] / max(r.camera_frames, 1) for mode, _, r, _ in rows}
    print(
        f"camera percepts in the match: {camera['geometric']:.1f} us a frame in geometric mode "
        f"(the baseline), {camera['image']:.0f} us in image mode "
        f"({camera['image'] / camera['geometric']:.1f}x; wall time, {rows[0][2].camera_frames} "
        f"and {rows[1][2].camera_frames} frames)"
    )
    met = figures["realtime_geometric"] >= 10 and figures["realtime_image"] >= 2
    print(f"targets (geometric >= 10x, image >= 2x): {'met' if met else 'NOT met'}")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
