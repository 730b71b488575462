"""Matches that fail, for the tournament tests (importable by worker processes).

``play_or_die`` stands for a process killed in the middle of a match (out of memory, a crash in
compiled code): it ends its process at once for the seed ``DYING_SEED``. ``play_or_raise``
raises there instead."""

from __future__ import annotations

import os

from behaviors.match import MatchReport, MatchSpec, run_match

DYING_SEED = 1
EXIT_STATUS = 3


def play_or_die(spec: MatchSpec) -> MatchReport:
    if spec.seed == DYING_SEED:
        os._exit(EXIT_STATUS)
    return run_match(spec)


def play_or_raise(spec: MatchSpec) -> MatchReport:
    if spec.seed == DYING_SEED:
        raise RuntimeError(f"seed {spec.seed} failed\non two lines")
    return run_match(spec)
