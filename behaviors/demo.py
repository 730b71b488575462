"""``make demo``: a full match of the embedded team against itself, with a video.

Two halves of two minutes of playing time each (plus the READY and SET phases around every
kick-off), seed 1, geometric perception, 10% radio loss; writes ``out/demo.mp4`` and prints
the score and the statistics. Takes about a minute on one core.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

from behaviors.match import MatchSpec, format_report, run_match

VIDEO = Path("out") / "demo.mp4"


def main() -> int:
    warnings.filterwarnings("ignore", category=RuntimeWarning)  # numpy noise from perception
    VIDEO.parent.mkdir(parents=True, exist_ok=True)
    spec = MatchSpec(seed=1, duration=240.0, halves=2, radio_loss=0.1, video=str(VIDEO))
    print(
        "Demo: the XABSL team of behaviors/soccer against itself, 2 x 2 minutes, seed 1 "
        "(red kicks off and attacks towards +x first) ...",
        flush=True,
    )
    report = run_match(spec, out=sys.stderr)
    print(format_report(report))
    print(f"\nvideo written to {VIDEO} (labels under the robots: the role each one plays)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
