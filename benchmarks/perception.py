"""Perception figures: both camera modes and the acoustic detector against ground truth.

    .venv/bin/python benchmarks/perception.py [--frames N] [--trials N] [--seed S]

Image mode: detection rates and errors by true distance, side by side with the geometric
mode on the same frames (its fitted noise model should make the two agree); time of one
frame (render plus vision) and of one geometric frame on one core (process CPU time, so
that other work on a shared machine does not count), each mode in a pass of its own over
the same frames, and the geometric mode once more between image frames (the figure the
speed-up is reported for: in a match, too, other work runs between frames). Acoustic: three
robots emitting at once at -15 dB per-chip SNR (noise set from the wanted sender's received
amplitude), 0.3 ms clock error, senders out to the field's diagonal. The last line is one
JSON object with the figures the issue names.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core, also for numpy
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections import defaultdict  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from perception.acoustic import AcousticChannel, AcousticDetector, Microphones  # noqa: E402
from perception.fitting.evaluate import (  # noqa: E402
    compare,
    error_pairs,
    false_positives,
    gross_landmark_errors,
    line_point_matches,
    line_point_shared,
    random_frame,
    random_walk,
)
from perception.geometric.fast_camera import GeometricPerception  # noqa: E402
from perception.geometric.noise import default_model  # noqa: E402
from perception.image.pipeline import ImagePerception  # noqa: E402
from perception.visibility.scene import Scene  # noqa: E402
from sim2d.controller import Pose2D, RobotId, SoundEmission  # noqa: E402
from sim2d.field import FieldGeometry  # noqa: E402
from sim2d.geometry import wrap_angle  # noqa: E402

BINS = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0)


def clock_cost() -> float:
    """The CPU clock's own cost: two readings back to back (median), taken off every sample."""
    gaps = []
    for _ in range(2000):
        t0 = time.process_time()
        gaps.append(time.process_time() - t0)
    return float(np.median(gaps))


def image_pass(situations: list, seed: int) -> tuple[list, list[float]]:
    """The image mode's percepts of every frame and its CPU time per frame."""
    image = ImagePerception(seed=seed)
    percepts, times = [], []
    for i, frame in enumerate(situations):
        if i % 100 == 0 and i:
            image = ImagePerception(seed=seed * 1000 + i)  # another match's lighting
        t0 = time.process_time()  # CPU time: the machine may be shared with other work
        percepts.append(image.perceive(frame))
        times.append(time.process_time() - t0)
    return percepts, times


def geometric_pass(situations: list, seed: int, between=None) -> tuple[list, list[float]]:
    """The geometric mode's percepts and CPU time per frame; ``between(frame)`` runs before
    each frame, untimed."""
    geo = GeometricPerception(seed=seed)
    percepts, times = [], []
    for frame in situations:
        if between is not None:
            between(frame)
        t0 = time.process_time()
        percepts.append(geo.perceive(frame))
        times.append(time.process_time() - t0)
    return percepts, times


def camera_figures(frames: int, seed: int) -> dict:
    """Both modes on the same frames. Each mode is timed in a pass of its own, as a match runs
    one mode; a third pass times the geometric mode between image frames, whose working set
    (images, colour table) evicts the geometric mode's from the caches."""
    rng = np.random.default_rng(seed)
    situations = [random_frame(rng) for _ in range(frames)]
    for frame in situations[:20]:  # load the compiled kernels before any timing
        ImagePerception(seed=seed + 1).perceive(frame)
        GeometricPerception(seed=seed + 1).perceive(frame)
    clock = clock_cost()
    field = FieldGeometry()
    perceived = {}
    perceived["image"], t_image = image_pass(situations, seed)
    perceived["geometric"], t_geo = geometric_pass(situations, seed)
    _, t_between = geometric_pass(situations, seed, ImagePerception(seed=seed).perceive)
    stats = {"image": defaultdict(list), "geometric": defaultdict(list)}
    line_errs = {"image": [], "geometric": []}
    spurious = {"image": defaultdict(int), "geometric": defaultdict(int)}
    for i, frame in enumerate(situations):
        scene = Scene(frame)
        for mode in ("image", "geometric"):
            p = perceived[mode][i]
            for o in compare(scene, p):
                stats[mode][o.kind].append(o)
            for kind, count in false_positives(scene, p).items():
                spurious[mode][kind] += count
            spurious[mode]["landmark far from its name"] += gross_landmark_errors(frame, p, field)
            pts = np.array([(q.x, q.y) for q in p.line_points]).reshape(-1, 2)
            line_errs[mode].append(line_point_matches(scene, pts))
    return {
        "stats": stats,
        "lines": {m: np.concatenate(v) for m, v in line_errs.items()},
        "line_shared": {m: line_point_shared(v, default_model()) for m, v in line_errs.items()},
        "remembered": remembered(seed),
        "spurious": {m: {k: v / frames for k, v in d.items()} for m, d in spurious.items()},
        "t_image": np.array(t_image) - clock,
        "t_geo": np.array(t_geo) - clock,
        "t_between": np.array(t_between) - clock,
        "clock": clock,
    }


CHANGES = ((0.0, 0.01), (0.05, 0.1), (0.1, 0.2), (0.2, 0.5))


def remembered(seed: int, walks: int = 200) -> dict:
    """How errors last: the correlation of one feature's standardised errors in two frames
    of one walk, by the camera's view change between them (rad turned and tilted plus m
    walked), for objects (ball, landmarks) and for line means, in both modes (the
    geometric mode with fresh errors and with lasting ones, its default)."""
    rng = np.random.default_rng([seed, 11])
    paths = [random_walk(rng, 4) for _ in range(walks)]
    cameras = {
        "image": [ImagePerception(seed=seed * 1000 + i) for i in range(walks)],
        "fresh": [
            GeometricPerception(seed=seed * 1000 + i, lasting_errors=False) for i in range(walks)
        ],
        "lasting": [GeometricPerception(seed=seed * 1000 + i) for i in range(walks)],
    }
    out = {}
    for mode, cams in cameras.items():
        found = error_pairs(paths, cams, default_model())
        for what, pairs in zip(("objects", "lines"), found, strict=True):
            c, z0, z1 = np.array(pairs).T
            out[mode, what] = [
                float(np.corrcoef(z0[sel], z1[sel])[0, 1]) if sel.sum() > 20 else float("nan")
                for sel in ((c >= lo) & (c < hi) for lo, hi in CHANGES)
            ]
    return out


def by_distance(outcomes: list, lo: float, hi: float) -> tuple[int, float, float, float]:
    """Count, detection rate, median |relative distance error|, bearing RMSE (deg)."""
    sel = [o for o in outcomes if lo <= o.distance < hi]
    if not sel:
        return 0, float("nan"), float("nan"), float("nan")
    hit = [o for o in sel if o.found]
    rel = np.median([abs(o.rel_error) for o in hit]) if hit else float("nan")
    bearing = (
        math.degrees(math.sqrt(np.mean([o.bearing_error**2 for o in hit]))) if hit else float("nan")
    )
    return len(sel), len(hit) / len(sel), float(rel), bearing


def print_camera(fig: dict) -> None:
    stats = fig["stats"]
    print("Camera percepts against ground truth (image mode | geometric mode, same frames)")
    print(f"{'kind':9s} {'distance':>9s} {'n':>5s} | {'rate':>5s} {'|rel d|':>7s} {'bear°':>6s} |"
          f" {'rate':>5s} {'|rel d|':>7s} {'bear°':>6s}")  # fmt: skip
    for kind in ("ball", "goal", "post", "beacon", "robot", "crossing"):
        for lo, hi in zip(BINS, BINS[1:], strict=False):
            n, r1, e1, b1 = by_distance(stats["image"][kind], lo, hi)
            _, r2, e2, b2 = by_distance(stats["geometric"][kind], lo, hi)
            if n == 0:
                continue
            print(f"{kind:9s} {lo:3.1f}-{hi:3.1f} m {n:5d} | {r1:5.2f} {e1:7.3f} {b1:6.2f} |"
                  f" {r2:5.2f} {e2:7.3f} {b2:6.2f}")  # fmt: skip
    print()
    print("Line points: median |relative range error| by true distance (image | geometric)")
    for lo, hi in zip(BINS, BINS[1:], strict=False):
        row = []
        for mode in ("image", "geometric"):
            e = fig["lines"][mode]
            sel = e[(e[:, 0] >= lo) & (e[:, 0] < hi)] if len(e) else e
            row.append(
                (len(sel), float(np.median(np.abs(sel[:, 1]))) if len(sel) else float("nan"))
            )
        print(f"  {lo:3.1f}-{hi:3.1f} m  image {row[0][0]:6d} pts {row[0][1]:7.4f} |"
              f"  geometric {row[1][0]:6d} pts {row[1][1]:7.4f}")  # fmt: skip
    img, geo = fig["line_shared"]["image"], fig["line_shared"]["geometric"]
    print("Share of the (standardised) range errors that one line's points have in common in")
    print(f"a frame: image {img:5.2f} | geometric {geo:5.2f}")
    print("Errors remembered between two frames of one walk: correlation by the camera's view")
    print("change (rad turned and tilted + m walked): image, geometric with fresh errors")
    print("(lasting_errors=False), geometric with lasting ones (the default)")
    print("  view change   " + "  ".join(f"{lo:4.2f}-{hi:4.2f}" for lo, hi in CHANGES))
    for what in ("objects", "lines"):
        for mode in ("image", "fresh", "lasting"):
            row = "  ".join(f"{r:9.2f}" for r in fig["remembered"][mode, what])
            print(f"  {what:7s} {mode:9s} {row}")
    print()
    print("Spurious percepts per frame (nothing true behind them)")
    for kind in ("ball", "landmark", "robot", "crossing"):
        img, geo = (
            fig["spurious"]["image"].get(kind, 0.0),
            fig["spurious"]["geometric"].get(kind, 0.0),
        )
        print(f"  {kind:9s} image {img:6.3f} | geometric {geo:6.3f}")
    far = "landmark far from its name"
    img, geo = (fig["spurious"][m].get(far, 0.0) for m in ("image", "geometric"))
    print("Landmarks seen with a reliable distance but more than 30% or 0.2 rad from the one")
    print(f"they name, per frame: image {img:6.3f} | geometric {geo:6.3f}")
    print()


def print_times(fig: dict, frames: int) -> None:
    image = fig["t_image"]
    rows = (
        ("image: render + vision (baseline)", image),
        ("geometric, in a pass of its own", fig["t_geo"]),
        ("geometric, between image frames", fig["t_between"]),
    )
    print(f"CPU time per frame on one core over the same {frames} frames (the clock's own")
    print(f"{1e6 * fig['clock']:.2f} us taken off each sample)")
    print(f"  {'mode':34s} {'median ms':>10s} {'mean ms':>9s} {'image / mode':>13s}")
    for name, t in rows:
        median, mean = np.median(t), np.mean(t)
        ratio = np.median(image) / median
        print(f"  {name:34s} {1e3 * median:10.4f} {1e3 * mean:9.4f} {ratio:13.2f}")
    print("geometric_speedup is the last row's ratio (medians): in a match, too, other work runs")
    print("between two frames of one camera and evicts the geometric mode's code and data from")
    print("the caches (benchmarks/match_speed.py measures the camera frames inside matches)")
    print()


def acoustic_figures(trials: int, seed: int, snr_db: float = -15.0) -> dict:
    rng = np.random.default_rng(seed)
    field = FieldGeometry()
    me = RobotId("red", 1)
    hits = false = silent = 0
    bearing_err, range_err = [], []
    for trial in range(trials):
        pose = Pose2D(
            float(rng.uniform(-field.half_length, field.half_length)),
            float(rng.uniform(-field.half_width, field.half_width)),
            float(rng.uniform(-math.pi, math.pi)),
        )
        pan = float(rng.uniform(-0.5, 0.5))
        bearing = float(rng.uniform(-math.pi / 3, math.pi / 3))  # within +-60 deg of the head
        distance = float(rng.uniform(0.5, field.diagonal))
        a = pose.theta + pan + bearing
        wanted = (pose.x + distance * math.cos(a), pose.y + distance * math.sin(a))
        sounds = [SoundEmission(RobotId("red", 2), wanted, 1.0)]
        for who in (RobotId("blue", 2), RobotId("blue", 3)):  # two more robots at once
            while True:
                q = (float(rng.uniform(-3, 3)), float(rng.uniform(-2, 2)))
                if math.dist(q, (pose.x, pose.y)) > 0.4 and math.dist(q, wanted) > 0.4:
                    break
            sounds.append(SoundEmission(who, q, 1.0 + float(rng.uniform(-0.01, 0.01))))
        channel = AcousticChannel(clock_error=0.0003, seed=seed * 100003 + trial)
        amp = channel.received_amplitude(distance)
        channel.noise_std = amp / 10 ** (snr_db / 20)
        detector = AcousticDetector(me, (1, 2, 3, 4), channel=channel)
        start, n = channel.window(tuple(sounds), detector.max_range)
        signal = channel.record(tuple(sounds), Microphones.on_head(pose, pan), start, n)
        found = {d.sender: d for d in detector.detect(signal, {2: 1.0, 3: 1.0, 4: 1.0}, pan)}
        if 2 in found:
            hits += 1
            err = wrap_angle(found[2].bearing - (pan + bearing))
            bearing_err.append(err)
            range_err.append(found[2].distance - distance)
        silent += 2
        false += sum(1 for k in (3, 4) if k in found)
    return {
        "detect": hits / trials,
        "false": false / silent,
        "bearing_rmse_deg": math.degrees(math.sqrt(np.mean(np.square(bearing_err)))),
        "range_rmse_m": float(math.sqrt(np.mean(np.square(range_err)))),
        "trials": trials,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=600)
    parser.add_argument("--trials", type=int, default=400)
    parser.add_argument("--seed", type=int, default=2026)
    args = parser.parse_args(argv)
    cv2.setNumThreads(1)
    fig = camera_figures(args.frames, args.seed)
    print_camera(fig)
    img_ms = float(np.median(fig["t_image"]) * 1e3)
    speedup = float(np.median(fig["t_image"]) / np.median(fig["t_between"]))
    print_times(fig, args.frames)
    balls = fig["stats"]["image"]["ball"]
    found = [o for o in balls if o.found]
    ac = acoustic_figures(args.trials, args.seed)
    print(f"Acoustic ({ac['trials']} trials, 3 robots emitting, -15 dB per chip, 0.3 ms clocks)")
    print(f"  right sender detected   {ac['detect']:.3f}   (target >= 0.95)")
    print(f"  false detections        {ac['false']:.4f}  (target <= 0.01)")
    print(f"  bearing RMSE, +-60 deg  {ac['bearing_rmse_deg']:.2f} deg (target <= 5)")
    diagonal = FieldGeometry().diagonal
    print(f"  range RMSE to {diagonal:.1f} m    {ac['range_rmse_m']:.3f} m  (target <= 0.15)")
    result = {
        "frame_ms_median": round(img_ms, 3),
        "geometric_speedup": round(speedup, 2),
        "ball_detect_rate": round(len(found) / max(len(balls), 1), 4),
        "ball_distance_rel_error": round(float(np.median([abs(o.rel_error) for o in found])), 4),
        "acoustic_detect_rate_m15db": round(ac["detect"], 4),
        "acoustic_false_rate": round(ac["false"], 4),
        "bearing_rmse_deg": round(ac["bearing_rmse_deg"], 3),
        "range_rmse_m": round(ac["range_rmse_m"], 4),
    }
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
