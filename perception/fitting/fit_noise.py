"""Fit the geometric mode's noise model from image-mode runs and save it.

    python -m perception.fitting.fit_noise [--frames N] [--seed S] [--out PATH]

Random situations (``evaluate.random_frame``) are rendered and run through the vision; per
percept kind and distance bin the detection rate, the relative distance bias and spread and
the bearing spread are measured against the scene's truth (spreads robustly, from the median
absolute deviation, so that rare gross errors do not inflate them). The share of line
points' errors one line's points have in common in a frame is measured too, and the
geometric mode's setting chosen that shows the same share on the same frames.
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from dataclasses import replace
from pathlib import Path

import numpy as np

from perception.fitting.evaluate import (
    ErrorPair,
    compare,
    error_pairs,
    false_positives,
    line_point_matches,
    line_point_shared,
    random_frame,
    random_walk,
)
from perception.geometric.fast_camera import GeometricPerception
from perception.geometric.noise import (
    DEFAULT_BINS,
    KINDS,
    MODEL_FILE,
    KindErrors,
    NoiseModel,
    Persistence,
)
from perception.image.pipeline import ImagePerception
from perception.image.scanlines import ROW_STEP
from perception.visibility.scene import Scene
from sim2d.controller import SensorFrame

LINE_MIN_WIDTH_PX = 0.03


def fit(frames: int = 1500, seed: int = 0) -> NoiseModel:
    bins = list(DEFAULT_BINS)
    edges = np.asarray(bins[1:-1])
    n_bins = len(bins) - 1
    rng = np.random.default_rng(seed)
    found: dict[str, list[list[tuple[float, float]]]] = defaultdict(
        lambda: [[] for _ in range(n_bins)]
    )
    seen: dict[str, np.ndarray] = defaultdict(lambda: np.zeros(n_bins))
    hits: dict[str, np.ndarray] = defaultdict(lambda: np.zeros(n_bins))
    line_errs = []
    candidates = np.zeros(n_bins)
    spurious: dict[str, int] = defaultdict(int)
    with_points = 0  # frames with line points: spurious crossings need lines to meet
    perception = ImagePerception(seed=seed)
    columns = None
    situations = []  # (frame, scene) pairs, for the line points' shared share
    for i in range(frames):
        if i % 100 == 0:  # lighting of another match now and then
            perception = ImagePerception(seed=seed * 1000 + i)
        frame = random_frame(rng)
        percepts = perception.perceive(frame)
        scene = Scene(frame, perception.field, look=perception.look)
        situations.append((frame, scene))
        for o in compare(scene, percepts):
            b = int(np.searchsorted(edges, o.distance))
            seen[o.kind][b] += 1
            if o.found:
                hits[o.kind][b] += 1
                found[o.kind][b].append((o.rel_error, o.bearing_error))
        for kind, count in false_positives(scene, percepts).items():
            spurious[kind] += count
        with_points += len(percepts.line_points) > 0
        result = perception.last
        assert result is not None
        line_errs.append(line_point_matches(scene, result.line_points))
        if columns is None:  # the columns the image mode looks for lines on
            step = perception.vision.scan_step
            columns = np.arange(step // 2, scene.camera.intrinsics.width, step) + 0.5
        cand = scene.line_points(columns, LINE_MIN_WIDTH_PX, ROW_STEP)
        candidates += np.bincount(
            np.searchsorted(edges, np.hypot(cand[:, 0], cand[:, 1])), minlength=n_bins
        )[:n_bins]
    kinds = {}
    for kind in KINDS:
        if kind == "line_point":
            errs = np.concatenate(line_errs) if line_errs else np.zeros((0, 3))
            per_bin: list[list[tuple[float, float]]] = [[] for _ in range(n_bins)]
            for d, e, _ in errs:
                per_bin[int(np.searchsorted(edges, d))].append((e, 0.0))
            counts = np.array([len(p) for p in per_bin], dtype=float)
            detect = np.minimum(counts / np.maximum(candidates, 1), 1.0)
            kinds[kind] = _errors(per_bin, detect, candidates)
            continue
        detect = hits[kind] / np.maximum(seen[kind], 1)
        kinds[kind] = _errors(found[kind], detect, seen[kind])
    rates = {kind: round(count / frames, 5) for kind, count in spurious.items()}
    rates["crossing"] = round(spurious["crossing"] / max(with_points, 1), 5)
    model = NoiseModel(bins, kinds, LINE_MIN_WIDTH_PX, frames, rates)
    target = line_point_shared(line_errs, model)
    model.line_point_shared = round(_simulated_shared(target, model, situations, seed), 4)
    model.object_persistence, model.line_persistence = _persistence(model, seed, frames // 8)
    return model


def _persistence(model: NoiseModel, seed: int, walks: int) -> tuple[Persistence, Persistence]:
    """How the image mode's errors last over ``walks`` short walks (``evaluate.random_walk``,
    a lighting each): the objects' directly, the lines' shared errors by the slow share
    whose geometric percepts of the same walks show the image mode's (their means over a
    line's points dilute it, as ``_simulated_shared`` says)."""
    rng = np.random.default_rng([seed, 7])
    paths = [random_walk(rng, 4) for _ in range(walks)]
    images = [ImagePerception(seed=seed * 1000 + i) for i in range(walks)]
    objects, lines = error_pairs(paths, images, model)
    slow, change = _decay_fit(objects)
    objects_kept = Persistence(round(slow, 4), round(change, 4))
    line_slow, line_change = _decay_fit(lines)

    def shown(share: float) -> float:
        trial = replace(model, line_persistence=Persistence(share, line_change))
        cameras = [
            GeometricPerception(noise=trial, seed=seed + i, lasting_errors=True)
            for i in range(walks)
        ]
        return _decay_fit(error_pairs(paths, cameras, model)[1], line_change)[0]

    lo, hi = 0.0, 0.95
    for _ in range(7):  # to 0.01
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if shown(mid) < line_slow else (lo, mid)
    return objects_kept, Persistence(round((lo + hi) / 2, 4), round(line_change, 4))


CHANGE_BINS = (0.0, 0.01, 0.05, 0.1, 0.2, 0.35, 0.5, 0.8, 1.2, 2.0)


def _decay_fit(pairs: list[ErrorPair], change: float | None = None) -> tuple[float, float]:
    """The slow share p and the view change s that fit corr(z, z') = p exp(-c / s) to the
    pairs' correlations in bins of view change c (least squares, weighted by the bins'
    counts, over a grid of s unless ``change`` is given)."""
    if not pairs:
        return 0.0, 0.0
    c, z0, z1 = np.array(pairs).T
    centres, corrs, counts = [], [], []
    for lo, hi in zip(CHANGE_BINS, CHANGE_BINS[1:], strict=False):
        sel = (c >= lo) & (c < hi)
        if sel.sum() >= 30 and z0[sel].std() > 0 and z1[sel].std() > 0:
            centres.append(float(np.mean(c[sel])))
            corrs.append(float(np.corrcoef(z0[sel], z1[sel])[0, 1]))
            counts.append(float(sel.sum()))
    if not centres:
        return 0.0, 0.0
    x, r, w = np.array(centres), np.array(corrs), np.array(counts)
    best = (np.inf, 0.0, 0.0)
    for s in [change] if change else np.geomspace(0.01, 5.0, 200):
        f = np.exp(-x / s)
        p = float(np.clip(np.sum(w * r * f) / np.sum(w * f * f), 0.0, 0.95))
        err = float(np.sum(w * (r - p * f) ** 2))
        best = min(best, (err, p, float(s)))
    return best[1], best[2]


def _simulated_shared(
    target: float, model: NoiseModel, situations: list[tuple[SensorFrame, Scene]], seed: int
) -> float:
    """The ``line_point_shared`` whose geometric percepts of the same frames show the
    image mode's share ``target``, as ``evaluate.line_point_shared`` measures it (by
    bisection). The measure understates the share: a bearing error moves a point along a
    line the camera sees at a grazing angle, an error of its own."""

    def measured(share: float) -> float:
        # fresh errors: the share is a property of one frame, not of the errors' memory
        camera = GeometricPerception(
            noise=replace(model, line_point_shared=share), seed=seed, lasting_errors=False
        )
        rows = []
        for frame, scene in situations:
            points = camera.perceive(frame).line_points
            xy = np.array([(p.x, p.y) for p in points]).reshape(-1, 2)
            rows.append(line_point_matches(scene, xy))
        return line_point_shared(rows, model)

    lo, hi = 0.0, 0.9
    for _ in range(7):  # to 0.01
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if measured(mid) < target else (lo, mid)
    return (lo + hi) / 2


def _errors(
    per_bin: list[list[tuple[float, float]]], detect: np.ndarray, seen: np.ndarray
) -> KindErrors:
    """Robust per-bin statistics; thin bins borrow from their neighbours."""
    n = len(per_bin)
    stats = []
    for b in range(n):
        pool = list(per_bin[b])
        reach = 1
        while len(pool) < 12 and reach < n:
            for j in (b - reach, b + reach):
                if 0 <= j < n:
                    pool += per_bin[j]
            reach += 1
        if not pool:
            stats.append((0.0, 0.1, 0.05))
            continue
        e = np.array(pool)
        med = np.median(e, axis=0)
        mad = 1.4826 * np.median(np.abs(e - med), axis=0)
        stats.append((float(med[0]), float(max(mad[0], 1e-3)), float(max(mad[1], 1e-3))))
    rate = [float(detect[b]) if seen[b] >= 5 else float("nan") for b in range(n)]
    rate = _fill_nan(rate)
    return KindErrors(
        detect=[round(r, 4) for r in rate],
        dist_bias=[round(s[0], 5) for s in stats],
        dist_sigma=[round(s[1], 5) for s in stats],
        bearing_sigma=[round(s[2], 5) for s in stats],
    )


def _fill_nan(values: list[float]) -> list[float]:
    known = [(i, v) for i, v in enumerate(values) if v == v]
    if not known:
        return [0.9] * len(values)
    return [
        v if v == v else min(known, key=lambda kv: abs(kv[0] - i))[1] for i, v in enumerate(values)
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m perception.fitting.fit_noise", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--frames", type=int, default=1500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=MODEL_FILE)
    args = parser.parse_args(argv)
    if args.frames < 10:
        parser.error(f"--frames={args.frames}: need at least 10 frames for a fit")
    model = fit(args.frames, args.seed)
    model.save(args.out)
    print(f"noise model from {args.frames} image-mode frames written to {args.out}")
    for kind in KINDS:
        e = model.kinds[kind]
        print(f"  {kind:10s} detect {e.detect}")
    print(f"  spurious percepts per frame: {model.false_rates}")
    print(f"  line points: share of error variance common to a line: {model.line_point_shared}")
    print(f"  errors remembered between views: objects {model.object_persistence},")
    print(f"    lines {model.line_persistence}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
