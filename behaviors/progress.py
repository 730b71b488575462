"""Progress of long runs (matches, tournaments): a bar on a terminal, plain lines in a file.

On a terminal the bar is tqdm's (it redraws one line and estimates the time left). When the
output is redirected there are no carriage returns: one plain line each tenth of the way,
with the same estimate. ``Progress(..., out=None)`` shows nothing (``--quiet``).

    with Progress(600.0, "s played", "match") as progress:
        progress.update(played, note=f"{simulated:.0f} s simulated")
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO

from tqdm import tqdm

PLAIN_STEPS = 10  # plain lines in a redirected run: one each tenth of the total


class Progress:
    """Progress towards ``total`` (in ``unit``) on ``out`` (default: standard error)."""

    def __init__(
        self, total: float, unit: str, label: str, out: TextIO | None = sys.stderr
    ) -> None:
        self.total, self.unit, self.label, self.out = max(total, 1e-9), unit, label, out
        self.done = 0.0
        self.started = time.perf_counter()
        self._next_line = 1
        self._bar: tqdm | None = None
        if out is not None and _is_terminal(out):
            self._bar = tqdm(
                total=total,
                unit=unit,
                desc=label,
                file=out,
                leave=False,
                dynamic_ncols=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f} {unit} "
                "[{elapsed}<{remaining}{postfix}]",
            )

    def update(self, done: float, note: str = "") -> None:
        """``done`` of ``total`` are done; ``note`` is shown beside (e.g. the simulated time)."""
        done = min(max(done, 0.0), self.total)
        step, self.done = done - self.done, done
        if self._bar is not None:
            if note:
                self._bar.set_postfix_str(note, refresh=False)
            self._bar.update(step)
            return
        if self.out is None:
            return
        fraction = done / self.total
        if fraction * PLAIN_STEPS + 1e-9 < self._next_line:
            return
        self._next_line = int(fraction * PLAIN_STEPS + 1e-9) + 1
        elapsed = time.perf_counter() - self.started
        left = elapsed * (1.0 - fraction) / fraction if fraction > 0 else float("nan")
        extra = f", {note}" if note else ""
        self.out.write(
            f"{self.label}: {done:.0f}/{self.total:.0f} {self.unit} ({fraction:.0%}){extra}, "
            f"{elapsed:.0f} s elapsed, about {left:.0f} s left\n"
        )
        self.out.flush()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()


def _is_terminal(out: TextIO) -> bool:
    try:
        return out.isatty()
    except (AttributeError, ValueError):  # closed or not a real stream
        return False
