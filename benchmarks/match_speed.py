"""How fast does a whole match run? Real-time factor per perception mode and cognition rate.

    .venv/bin/python benchmarks/match_speed.py [--geometric 1200] [--image 240] [--seed 1]
        [--quick]

A match of the XABSL team against itself with every layer on (camera percepts, acoustic
detection, world models with localisation and team ball, XABSL engines with team messages,
motion, physics and rules), one process on one core (numpy single-threaded), at the agents'
default cognition rate (10 Hz) and at the robots' camera rate (30 Hz). The factor is simulated
seconds per second of this process's CPU time (the machine may be shared, so wall time is
printed too). The geometric matches are full ones (2 x 10 minutes of playing time, plus READY
and SET); the image-mode matches are shorter (``--image`` s of playing time) to keep the run
near a quarter of an hour, which the table says. ``--quick`` plays 120 s geometric and 30 s in
image mode (a few minutes in all; the figures are then not the full-match ones). The baseline
is the same match with the simulator's scripted controllers (physics and rules only) measured
in the same run.

Per robot and cognition cycle of the 30 Hz geometric match, the CPU microseconds of each of
the agent's layers: perception (camera percepts and acoustic detection), world models, and
behaviour (input symbols, XABSL engine, team view, messages, motion requests, and the motion
ticks between cycles). ``jit_cold_s``: CPU seconds a fresh process with an empty numba cache
spends more than one with the cache filled, on one short match per perception mode: the
compile time of the kernels it uses; ``jit_warm_s`` is the warm process's whole CPU time.

Targets on one core: at least 10x real time in geometric mode and 2x in image mode at 10 Hz;
15x and 4x at 30 Hz; per robot and cycle world models <= 80 us, behaviour <= 40 us, geometric
perception <= 40 us. The last line is one JSON object with the keys ``realtime_geometric``,
``realtime_image``, ``realtime_geometric_30hz``, ``realtime_image_30hz``,
``us_per_cycle_perception``, ``us_per_cycle_world``, ``us_per_cycle_behaviour``,
``jit_cold_s`` and ``jit_warm_s``.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
# the project first: benchmarks/perception.py must not shadow the perception package
ROOT = Path(__file__).resolve().parent.parent
sys.path[0] = str(ROOT)

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402

import cv2  # noqa: E402

from behaviors.match import MatchReport, MatchSpec, run_match  # noqa: E402
from sim2d.match import Match  # noqa: E402
from sim2d.scripted import chase_team  # noqa: E402

LAYERS = ("physics", "perception", "world", "behaviour")
AGENT_LAYERS = ("perception", "world", "behaviour")
RATES_HZ = (10.0, 30.0)
QUICK_GEOMETRIC_S, QUICK_IMAGE_S = 120.0, 30.0  # playing time of --quick
JIT_MATCH_S = 2.0  # playing time of each match of the compile-time probe

# one short match per perception mode, run in a child process; prints its CPU seconds
JIT_PROBE = f"""
import os, sys, time, warnings
sys.path.insert(0, {str(ROOT)!r})
warnings.filterwarnings("ignore", category=RuntimeWarning)
cpu = time.process_time()
from behaviors.match import MatchSpec, run_match
for mode in ("geometric", "image"):
    run_match(MatchSpec(seed=1, duration={JIT_MATCH_S}, perception=mode))
print(time.process_time() - cpu)
"""


def scripted_baseline(spec: MatchSpec) -> tuple[float, float]:
    """Simulated seconds and CPU seconds of the same match with scripted controllers."""
    config = spec.config()
    controllers = chase_team(config)
    cpu = time.process_time()
    result = Match(config, spec.seed, controllers).run()
    return result.time, time.process_time() - cpu


def jit_seconds() -> tuple[float, float]:
    """CPU seconds of the probe with an empty numba cache and again with it filled."""

    def probe(cache: str) -> float:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, OPENBLAS_NUM_THREADS="1")
        run = subprocess.run(
            [sys.executable, "-c", JIT_PROBE], env=env, capture_output=True, text=True, check=True
        )
        return float(run.stdout.split()[-1])

    with tempfile.TemporaryDirectory(prefix="numba-cache-") as cache:
        cold = probe(cache)
        warm = probe(cache)
    return cold, warm


def us_per_cycle(report: MatchReport, layer: str) -> float:
    """CPU microseconds of an agent layer per robot and cognition cycle."""
    return 1e6 * report.profile.get(layer, 0.0) / max(report.camera_frames, 1)


def main() -> int:
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    cv2.setNumThreads(1)  # one core: OpenCV's drawing would otherwise use worker threads
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--geometric", type=float, default=1200.0, help="playing s (full: 1200)")
    p.add_argument("--image", type=float, default=240.0, help="playing s in image mode")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--quick", action="store_true", help="120 s geometric, 30 s image")
    ns = p.parse_args()
    if ns.quick:
        ns.geometric, ns.image = QUICK_GEOMETRIC_S, QUICK_IMAGE_S
    rows = []
    for mode, duration in (("geometric", ns.geometric), ("image", ns.image)):
        base_sim, base_cpu = scripted_baseline(MatchSpec(seed=ns.seed, duration=duration))
        for hz in RATES_HZ:
            spec = MatchSpec(seed=ns.seed, duration=duration, perception=mode, cognition_hz=hz)
            report = run_match(spec, out=sys.stderr)
            rows.append((mode, hz, duration, report, base_sim / base_cpu))
            print(
                f"{mode} {hz:.0f} Hz: {report.simulated:.0f} s simulated in {report.cpu:.0f} s",
                flush=True,
            )
    cold, warm = jit_seconds()

    print()
    print(
        f"{'mode':10} {'rate':>5} {'playing':>8} {'simulated':>10} {'cpu s':>7} {'wall s':>7} "
        f"{'realtime':>9} {'scripted':>9} {'ratio':>6}  "
        + "  ".join(f"{k:>10}" for k in LAYERS)
        + "  "
        + "  ".join(f"{k[:5] + ' us':>8}" for k in AGENT_LAYERS)
    )
    figures: dict[str, float] = {}
    for mode, hz, duration, r, base in rows:
        total = sum(r.profile.get(k, 0.0) for k in LAYERS) or 1e-9
        split = "  ".join(f"{100 * r.profile.get(k, 0.0) / total:>9.0f}%" for k in LAYERS)
        per_cycle = "  ".join(f"{us_per_cycle(r, k):>8.0f}" for k in AGENT_LAYERS)
        full = " (full match)" if duration >= 1200 else " (short match)"
        print(
            f"{mode:10} {hz:>3.0f}Hz {duration:>7.0f}s {r.simulated:>9.0f}s {r.cpu:>7.1f} "
            f"{r.wall:>7.1f} {r.realtime:>8.1f}x {base:>8.0f}x {r.realtime / base:>6.3f}  "
            f"{split}  {per_cycle}{full}"
        )
        suffix = "" if hz == 10.0 else f"_{hz:.0f}hz"
        figures[f"realtime_{mode}{suffix}"] = round(r.realtime, 2)
    print(
        "\nrealtime: simulated s per CPU s of this process; scripted: the same match with "
        "scripted controllers (the baseline); ratio = realtime / scripted; layer shares and "
        "us (per robot and cognition cycle) in CPU time"
    )
    geometric_30hz = next(r for mode, hz, _, r, _ in rows if mode == "geometric" and hz == 30.0)
    for layer in AGENT_LAYERS:
        figures[f"us_per_cycle_{layer}"] = round(us_per_cycle(geometric_30hz, layer), 1)
    figures["jit_cold_s"] = round(cold - warm, 2)
    figures["jit_warm_s"] = round(warm, 2)
    print(
        f"numba kernels: a fresh process with an empty cache takes {cold:.1f} CPU s for a "
        f"{JIT_MATCH_S:.0f} s match per perception mode, {warm:.1f} s with the cache filled: "
        f"{cold - warm:.1f} s compiling"
    )
    camera = {
        mode: 1e6 * r.profile["camera"] / max(r.camera_frames, 1)
        for mode, hz, _, r, _ in rows
        if hz == 10.0
    }
    print(
        f"camera percepts at 10 Hz: {camera['geometric']:.1f} us a frame in geometric mode, "
        f"{camera['image']:.0f} us in image mode ({camera['image'] / camera['geometric']:.1f}x)"
    )
    targets = {
        "realtime_geometric": (">=", 10.0),
        "realtime_image": (">=", 2.0),
        "realtime_geometric_30hz": (">=", 15.0),
        "realtime_image_30hz": (">=", 4.0),
        "us_per_cycle_world": ("<=", 80.0),
        "us_per_cycle_behaviour": ("<=", 40.0),
        "us_per_cycle_perception": ("<=", 40.0),
    }
    for key, (op, bound) in targets.items():
        met = figures[key] >= bound if op == ">=" else figures[key] <= bound
        print(f"target {key} {op} {bound:g}: {figures[key]:g} {'met' if met else 'NOT met'}")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
