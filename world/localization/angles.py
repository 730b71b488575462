"""Interval arithmetic on angles (radians), the heart of the pose-space constraints.

An angle interval is a pair ``(lo, hi)`` with ``lo <= hi`` that is *not* wrapped: ``hi`` may
exceed pi. Its width is below 2*pi, or it stands for the whole circle.
"""

from __future__ import annotations

import math

TAU = 2.0 * math.pi
HALF_PI = 0.5 * math.pi
THREE_HALF_PI = 1.5 * math.pi


def cos_range(lo: float, hi: float) -> tuple[float, float]:
    """Minimum and maximum of cos over the angle interval [lo, hi]."""
    if hi - lo >= TAU:
        return -1.0, 1.0
    a, b = math.cos(lo), math.cos(hi)
    if a > b:
        a, b = b, a
    # is there a multiple of 2*pi (cos = 1), or pi plus one (cos = -1), in [lo, hi]?
    top = 1.0 if math.ceil(lo / TAU) * TAU <= hi else b
    bottom = -1.0 if math.pi + math.ceil((lo - math.pi) / TAU) * TAU <= hi else a
    return bottom, top


def cos_sin_range(lo: float, hi: float) -> tuple[float, float, float, float]:
    """``cos_range`` and ``sin_range`` of one interval at once: (cos min, cos max, sin min,
    sin max)."""
    width = hi - lo
    if width >= TAU:
        return -1.0, 1.0, -1.0, 1.0
    ca, cb, sa, sb = math.cos(lo), math.cos(hi), math.sin(lo), math.sin(hi)
    c0, c1 = (ca, cb) if ca < cb else (cb, ca)
    s0, s1 = (sa, sb) if sa < sb else (sb, sa)
    # an extreme lies inside when the next angle after lo where it is taken comes before hi
    r = lo % TAU
    if (TAU - r) % TAU <= width:
        c1 = 1.0
    if (math.pi - r) % TAU <= width:
        c0 = -1.0
    if (HALF_PI - r) % TAU <= width:
        s1 = 1.0
    if (THREE_HALF_PI - r) % TAU <= width:
        s0 = -1.0
    return c0, c1, s0, s1


def sin_range(lo: float, hi: float) -> tuple[float, float]:
    """Minimum and maximum of sin over the angle interval [lo, hi]."""
    return cos_range(lo - HALF_PI, hi - HALF_PI)


def _clip_to_arcs(
    lo: float, hi: float, arcs: tuple[tuple[float, float], ...]
) -> tuple[float, float] | None:
    """Hull of [lo, hi] intersected with the periodic union of ``arcs``."""
    best_lo, best_hi = math.inf, -math.inf
    for u, v in arcs:
        k = math.ceil((lo - v) / TAU) * TAU
        while u + k <= hi:
            a = u + k if u + k > lo else lo
            b = v + k if v + k < hi else hi
            if a <= b:
                if a < best_lo:
                    best_lo = a
                if b > best_hi:
                    best_hi = b
            k += TAU
    return (best_lo, best_hi) if best_lo <= best_hi else None


def restrict_cos(lo: float, hi: float, c_lo: float, c_hi: float) -> tuple[float, float] | None:
    """Hull of the angles a in [lo, hi] with cos a in [c_lo, c_hi]; None when there is none."""
    if c_lo > 1.0 or c_hi < -1.0 or c_lo > c_hi:
        return None
    if c_lo <= -1.0 and c_hi >= 1.0:
        return lo, hi
    p = math.acos(min(1.0, c_hi))
    q = math.acos(max(-1.0, c_lo))
    if hi - lo >= TAU:  # the whole circle: the smaller hull of the two arcs
        return (-q, q) if q <= math.pi - p else (p, TAU - p)
    return _clip_to_arcs(lo, hi, ((p, q), (-q, -p)))


def restrict_sin(lo: float, hi: float, s_lo: float, s_hi: float) -> tuple[float, float] | None:
    """Hull of the angles a in [lo, hi] with sin a in [s_lo, s_hi]; None when there is none."""
    got = restrict_cos(lo - HALF_PI, hi - HALF_PI, s_lo, s_hi)
    return None if got is None else (got[0] + HALF_PI, got[1] + HALF_PI)


def intersect(lo: float, hi: float, other_lo: float, other_hi: float) -> tuple[float, float] | None:
    """Hull of the intersection of two angle intervals (circularly); None when disjoint."""
    if other_hi - other_lo >= TAU:
        return lo, hi
    if hi - lo >= TAU:
        return other_lo, other_hi
    return _clip_to_arcs(lo, hi, ((other_lo, other_hi),))
