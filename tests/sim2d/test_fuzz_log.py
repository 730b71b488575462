"""The match-log reader on damaged logs: a LogError naming the place, or a log read back.

A real log of a short scripted match is damaged token by token (deletions, swaps,
duplications, truncations, foreign values); the text stays UTF-8.
"""

from __future__ import annotations

from fuzzing import FUZZ, mutate, mutation, read_damaged
from hypothesis import given
from hypothesis import strategies as st

from sim2d.config import MatchConfig, RulesConfig, TimingConfig
from sim2d.log import LogError, read_log
from sim2d.match import Match
from sim2d.scripted import chase_team

_CONFIG = MatchConfig(rules=RulesConfig(half_duration=2.0, halves=1), timing=TimingConfig())
LOG = Match(_CONFIG, 3, chase_team(_CONFIG)).run(3.0).log.text()
PIECES = ['"header"', '"frame"', '"end"', "null", "[]", "{}", "1e400", "-1", '"x"', "\n", "}"]


@FUZZ
@given(st.lists(mutation, min_size=1, max_size=4))
def test_a_damaged_log_is_a_log_error_or_a_log(steps: list) -> None:
    read_damaged(mutate(LOG, steps, PIECES), read_log, LogError)
