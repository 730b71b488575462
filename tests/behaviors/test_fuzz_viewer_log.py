"""The viewer's log reader on damaged behaviour logs: a LogError naming the file, or page data.

A hand-made log with behaviour records (tests/viewer_logs.py) is damaged token by token; the
text stays UTF-8. What reaches the page is data, never markup, so the reader's only duty here is
to refuse what it cannot read with one line naming the place.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from fuzzing import FUZZ, mutate, mutation, read_damaged
from hypothesis import given
from hypothesis import strategies as st
from viewer_logs import handmade_log

from behaviors.viewer.loader import load
from sim2d.log import LogError

with tempfile.TemporaryDirectory() as _tmp:
    LOG = "".join(handmade_log(Path(_tmp) / "m.jsonl", seconds=1.0))
PIECES = [
    '"cycle"',
    '"tree"',
    '"nodes"',
    "null",
    "[]",
    "{}",
    "1e400",
    "-1",
    '"<script>"',
    "\n",
    "}",
]


@FUZZ
@given(st.lists(mutation, min_size=1, max_size=4))
def test_a_damaged_behaviour_log_is_a_log_error_or_page_data(steps: list) -> None:
    read_damaged(mutate(LOG, steps, PIECES), load, LogError)
