"""What an editor keeps between compile runs of one program, so that a run after an edit redoes
only what the edit touched: the text of each file (its unsaved buffer, if open), the parses of
files whose text is unchanged (shareable between programs), the checked option bodies,
their lint and which of them are within the engine's limits."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from .checker import BodyMemo
from .lint import LintMemo
from .model import State
from .sources import ParseCache, read_text


@dataclass
class Session:
    read: Callable[[str], str] = read_text
    parses: ParseCache = field(default_factory=ParseCache)
    bodies: BodyMemo = field(default_factory=BodyMemo)
    lint: LintMemo = field(default_factory=LintMemo)
    limits: dict[str, list[State]] = field(default_factory=dict)  # bodies within the limits
