"""Straight lines through field line points in the image, compiled: RANSAC hypotheses
through point pairs, taken greedily, and principal lines through each one's inliers.

The point pairs are drawn from the caller's numpy generator (``draw_pairs``: the numbers of
``rng.integers``, without its call overhead), so that the same generator gives the same
lines.
"""

from __future__ import annotations

import math

import numpy as np

from perception.jit import kernel

TOLERANCE_PX = 1.2  # RANSAC inlier distance from a line in the image
MIN_PAIR_PX = 6.0  # a pair closer than this gives no hypothesis
MIN_LENGTH_PX = 16
MAX_SAGITTA_PX = 0.4  # a straight line's middle may lie this far off its ends' line
MAX_BEND = 0.002  # ... plus this fraction of its length (an arc bends more)
_LOW = np.uint64(0xFFFFFFFF)
_HALF = np.uint64(32)


def draw_pairs(rng: np.random.Generator, n: int, count: int) -> np.ndarray:
    """``rng.integers(n, size=(count, 2))``: the same numbers, the generator left in the same
    state, at a fifth of the cost. numpy draws a bounded integer by Lemire's method from the
    next 32-bit half of the generator's raw 64-bit outputs (low half first, a spare high half
    kept for the next draw); here the raw outputs are fetched in one call and the method runs
    in a kernel. A spare half already kept (``has_uint32``) or a bound outside 2 .. 2**32
    leaves the draw to numpy."""
    bits = rng.bit_generator
    if not 2 <= n <= 1 << 32 or bits.state["has_uint32"]:
        return rng.integers(n, size=(count, 2))
    raw = bits.random_raw(count)  # two halves per pair: enough unless a draw is rejected
    out, used = _bounded(raw, n, 2 * count)
    while used < 0:  # rejected draws (about one in 2**32 / n) took more halves
        raw = np.concatenate((raw, bits.random_raw(1)))
        out, used = _bounded(raw, n, 2 * count)
    if used % 2:  # the last raw output's high half is numpy's spare for the next draw
        state = dict(bits.state)
        state["has_uint32"], state["uinteger"] = 1, int(raw[-1] >> _HALF)
        bits.state = state
    return out.reshape(count, 2)


@kernel
def _bounded(raw: np.ndarray, n: int, count: int) -> tuple[np.ndarray, int]:
    """``count`` integers in 0 .. n - 1 from the 32-bit halves of ``raw`` (numpy's
    ``buffered_bounded_lemire_uint32``), and how many halves they took (-1: too few)."""
    bound = np.uint64(n)
    threshold = (np.uint64(1 << 32) - bound) % bound  # leftovers below it are rejected
    out = np.empty(count, np.int64)
    half = 0
    for i in range(count):
        while True:
            if half >= 2 * raw.size:
                return out, -1
            word = raw[half // 2]
            value = word & _LOW if half % 2 == 0 else word >> _HALF
            half += 1
            m = value * bound
            if m & _LOW >= threshold:
                break
        out[i] = np.int64(m >> _HALF)
    return out, half


@kernel
def take_lines(
    points: np.ndarray, pairs: np.ndarray, free: np.ndarray, budget: int, min_points: int
) -> tuple[np.ndarray, bool]:
    """Lines (K, 6) rows ``u, v, du, dv, t0, t1`` (a point, unit direction and range of t
    along it) from the hypotheses through ``pairs`` (H, 2) of ``points`` (N, 2): the one with
    most inliers among the ``free`` points is taken (the first of equals), its inliers leave
    ``free`` (updated in place), and so on while one has ``min_points``. Taken sets are fitted
    (and dropped when short or bent) once ``budget`` are taken; taking goes on while fewer
    than ``budget`` lines came of it. Also whether the hypotheses ran out."""
    near = _inliers(points, pairs)  # (N, H)
    n, hypotheses = near.shape
    count = np.zeros(hypotheses, np.intp)  # inliers among the free points
    for i in range(n):
        if free[i]:
            for h in range(hypotheses):
                count[h] += near[i, h]
    lines = np.empty((budget, 6))
    found = 0
    taken = np.zeros((budget, n), np.bool_)
    n_taken = 0
    while found < budget:
        best = np.argmax(count)
        exhausted = count[best] < min_points
        if not exhausted:
            for i in range(n):
                if free[i] and near[i, best]:
                    taken[n_taken, i] = True
                    free[i] = False
                    for h in range(hypotheses):
                        count[h] -= near[i, h]
            n_taken += 1
        if exhausted or found + n_taken == budget:
            for t in range(n_taken):
                if _principal_line(points, taken[t], lines[found]):
                    found += 1
                taken[t] = False
            n_taken = 0
        if exhausted:
            return lines[:found], True
    return lines[:found], False


@kernel
def _inliers(points: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """(N, H): the points within ``TOLERANCE_PX`` of the line through each pair (none for a
    pair closer than ``MIN_PAIR_PX``)."""
    hypotheses, n = pairs.shape[0], points.shape[0]
    near = np.zeros((n, hypotheses), np.bool_)
    for h in range(hypotheses):
        pu, pv = points[pairs[h, 0], 0], points[pairs[h, 0], 1]
        du, dv = points[pairs[h, 1], 0] - pu, points[pairs[h, 1], 1] - pv
        norm = math.hypot(du, dv)
        if not norm > MIN_PAIR_PX:
            continue
        inv = 1.0 / norm
        a, b = -dv * inv, du * inv  # a u + b v + c = 0, (a, b) of unit length
        c = -(a * pu + b * pv)
        for i in range(n):
            near[i, h] = abs(a * points[i, 0] + b * points[i, 1] + c) < TOLERANCE_PX
    return near


@kernel
def _principal_line(points: np.ndarray, mask: np.ndarray, out: np.ndarray) -> bool:
    """The principal line of the points of ``mask`` into ``out`` (a row of ``take_lines``),
    unless it is short or bent: when the middle third of the points lies off the line through
    the outer thirds (its sagitta)."""
    n = 0
    su = sv = 0.0
    for i in range(mask.size):
        if mask[i]:
            su += points[i, 0]
            sv += points[i, 1]
            n += 1
    mu, mv = su / n, sv / n
    suu = svv = suv = 0.0
    for i in range(mask.size):
        if mask[i]:
            cu, cv = points[i, 0] - mu, points[i, 1] - mv
            suu += cu * cu
            svv += cv * cv
            suv += cu * cv
    angle = 0.5 * math.atan2(2 * suv, suu - svv)
    du, dv = math.cos(angle), math.sin(angle)
    t0, t1 = np.inf, -np.inf
    for i in range(mask.size):
        if mask[i]:
            t = (points[i, 0] - mu) * du + (points[i, 1] - mv) * dv
            t0, t1 = min(t0, t), max(t1, t)
    length = t1 - t0
    if length < MIN_LENGTH_PX:
        return False
    lo, hi = t0 + length / 3, t0 + 2 * length / 3
    inner = outer = 0.0
    k = 0
    for i in range(mask.size):
        if mask[i]:
            cu, cv = points[i, 0] - mu, points[i, 1] - mv
            t = cu * du + cv * dv
            off = cv * du - cu * dv
            if lo <= t <= hi:
                inner += off
                k += 1
            else:
                outer += off
    if 0 < k < n and abs(inner / k - outer / (n - k)) > MAX_SAGITTA_PX + length * MAX_BEND:
        return False
    out[0], out[1], out[2], out[3], out[4], out[5] = mu, mv, du, dv, t0, t1
    return True
