"""Matches whose worker process dies, for the tournament tests (importable by worker processes).

A process killed in the middle of a match (out of memory, a crash in compiled code) is what
``play_or_die`` stands for: it ends its process at once for the seed ``DYING_SEED``."""

from __future__ import annotations

import os

from behaviors.match import MatchReport, MatchSpec, run_match

DYING_SEED = 1
EXIT_STATUS = 3


def play_or_die(spec: MatchSpec) -> MatchReport:
    if spec.seed == DYING_SEED:
        os._exit(EXIT_STATUS)
    return run_match(spec)
