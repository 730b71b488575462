"""Pseudo-noise codes: the small set of Kasami sequences of length 1023.

An m-sequence ``u`` of degree 10 and its decimation by 2^5 + 1 (a sequence ``w`` of period
31) give 32 codes: ``u`` itself and ``u XOR shift(w, k)``. Any two of them, at any shift,
correlate by at most 33 of 1023 chips (the Welch bound is met for this family), so a robot
can pick its teammates' codes out of a mixture of all robots' codes.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

DEGREE = 10
LENGTH: int = 2**DEGREE - 1
# x^10 + x^3 + 1 is primitive over GF(2): its LFSR runs through all 1023 non-zero states
TAPS = (10, 3)
CODES_PER_TEAM = 8


def m_sequence(degree: int = DEGREE, taps: tuple[int, ...] = TAPS) -> np.ndarray:
    """Bits (0/1) of one period of the maximal-length LFSR sequence with feedback ``taps``."""
    n = 2**degree - 1
    state = [1] * degree
    out = np.empty(n, dtype=np.uint8)
    for i in range(n):
        out[i] = state[-1]
        feedback = 0
        for t in taps:
            feedback ^= state[t - 1]
        state = [feedback] + state[:-1]
    return out


@lru_cache(maxsize=2)
def kasami_codes(degree: int = DEGREE) -> np.ndarray:
    """The small Kasami set as chips of +-1: shape (2^(degree/2), 2^degree - 1)."""
    if degree % 2:
        raise ValueError(f"Kasami degree={degree}: the small set needs an even degree")
    u = m_sequence(degree)
    n = len(u)
    q = 2 ** (degree // 2) + 1
    w = u[(np.arange(n) * q) % n]
    period = 2 ** (degree // 2) - 1
    bits = [u] + [u ^ np.roll(w, -k) for k in range(period)]
    codes: np.ndarray = 1.0 - 2.0 * np.array(bits, dtype=float)
    codes.flags.writeable = False
    return codes


def code_index(team: str, number: int, team_colors: tuple[str, str] = ("red", "blue")) -> int:
    """Which Kasami code a robot emits: one block of codes per team, one code per number."""
    if team not in team_colors:
        raise ValueError(f"team={team!r}: expected one of {team_colors}")
    if not 0 <= number < CODES_PER_TEAM:
        raise ValueError(f"robot number={number}: expected 0..{CODES_PER_TEAM - 1}")
    return team_colors.index(team) * CODES_PER_TEAM + number
