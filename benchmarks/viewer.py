"""The match viewer's speed: how fast a full match log opens in Chromium, how fast the page
redraws while the timeline is scrubbed, and what recording behaviour costs the match.

    python benchmarks/viewer.py                 # a full 2 x 10 min match (1200 s of play), seed 1
    python benchmarks/viewer.py --duration 120  # a shorter match, for a quick look
    python benchmarks/viewer.py --keep DIR      # keep the two logs (and match times) in DIR
    python benchmarks/viewer.py --reuse DIR     # measure the viewer again on the logs in DIR

The match is played twice with the same seed, with the behaviour log and without it (the
baseline); each log is then opened in headless Chromium (Debian's, driven by Playwright)
through the viewer's server and as its ``--html`` file, and scrubbed across with a robot
selected (its panels redrawn with the field). Figures are medians of ``--repeat`` runs.

The last line is one JSON object: ``load_s_full_match`` (s from navigation to the first drawn
frame, served), ``scrub_fps`` (redrawn frames a second while scrubbing), ``log_mb_full_match``
(MB = 10^6 bytes, with behaviour) and ``log_overhead`` (match CPU time with the behaviour log /
without - 1).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from behaviors.match import MatchSpec, run_match  # noqa: E402
from behaviors.viewer.loader import load  # noqa: E402
from behaviors.viewer.page import write_standalone  # noqa: E402
from behaviors.viewer.server import MatchSource, ViewerHTTPServer  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
SCRUB_STEPS = 240  # positions visited in one scrub across the match
SELECTED = "3"  # the key that selects the robot whose panels are redrawn (red3)

# One scrub across the timeline as a dragged slider does it: an input event, then the next
# animation frame, in which the viewer draws. Returns frames drawn and seconds taken.
SCRUB = """async (steps) => {
  const scrubber = document.getElementById("scrubber");
  const end = Number(scrubber.max);
  const frame = () => new Promise((resolve) => requestAnimationFrame(resolve));
  await frame();
  const before = viewer.stats;
  const t0 = performance.now();
  for (let i = 0; i < steps; i++) {
    scrubber.value = String((end * (i + 0.5)) / steps);
    scrubber.dispatchEvent(new Event("input", { bubbles: true }));
    await frame();
  }
  const seconds = (performance.now() - t0) / 1000;
  const after = viewer.stats;
  return { frames: after.draws - before.draws, seconds,
           drawMs: (after.drawMs - before.drawMs) / Math.max(1, after.draws - before.draws) };
}"""


@dataclass
class Figures:
    cpu: float  # s of match CPU time
    megabytes: float
    prepare: float  # s: the log read and made into the page's data (python, before serving)
    served: float  # s: navigation to the first drawn frame, served
    file: float  # s: the same, the --html file
    fps: float
    draw_ms: float


def play(spec: MatchSpec) -> float:
    report = run_match(spec)
    return report.cpu


def measure(
    log: Path, folder: Path, repeat: int, browser: Any
) -> tuple[float, float, float, float, float]:
    t0 = time.perf_counter()
    chunks = [load(log)]
    source = MatchSource(chunks)
    source.answer(0)
    prepare = time.perf_counter() - t0
    page_file = folder / f"{log.stem}.html"
    write_standalone(page_file, chunks)
    server = ViewerHTTPServer(source, None)
    server.start()
    served, opened, fps, draw = [], [], [], []
    try:
        for _ in range(repeat):
            for url, into in ((server.url, served), (page_file.as_uri(), opened)):
                page = browser.new_page(viewport={"width": 1400, "height": 900})
                t = time.perf_counter()
                page.goto(url, wait_until="commit")
                page.wait_for_selector("body[data-ready='1']", timeout=120_000)
                into.append(time.perf_counter() - t)
                if into is served:
                    page.keyboard.press(SELECTED)
                    result = page.evaluate(SCRUB, SCRUB_STEPS)
                    fps.append(result["frames"] / result["seconds"])
                    draw.append(result["drawMs"])
                page.close()
    finally:
        server.shutdown()
        server.server_close()
    median = statistics.median
    return prepare, median(served), median(opened), median(fps), median(draw)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--duration", type=float, default=1200.0, help="playing seconds (default 1200: 2 x 10 min)"
    )
    p.add_argument("--halves", type=int, default=2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--repeat", type=int, default=3, help="page loads and scrubs per log")
    p.add_argument("--keep", metavar="DIR", help="keep the logs and pages in DIR")
    p.add_argument("--reuse", metavar="DIR", help="the logs and match times of an earlier --keep")
    ns = p.parse_args(argv)
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        print("error: needs Playwright (pip install -e '.[dev]')", file=sys.stderr)
        return 2
    if not Path(CHROMIUM).is_file():
        print(f"error: needs {CHROMIUM} (apt-get install -y chromium)", file=sys.stderr)
        return 2
    folder = Path(ns.reuse or ns.keep or tempfile.mkdtemp(prefix="viewer-bench-"))
    folder.mkdir(parents=True, exist_ok=True)
    base = dict(seed=ns.seed, duration=ns.duration, halves=ns.halves)
    logs = {True: folder / "with_behaviour.jsonl", False: folder / "without_behaviour.jsonl"}
    times = folder / "match_cpu.json"
    if ns.reuse:
        saved = json.loads(times.read_text())
        cpu = {True: saved["with"], False: saved["without"]}
        base = saved["spec"]
    else:
        cpu = {}
        for behaviour, log in logs.items():
            print(f"playing seed {ns.seed} ({ns.duration:.0f} s), behaviour log {behaviour} ...",
                  file=sys.stderr, flush=True)  # fmt: skip
            spec = MatchSpec(**base, log=str(log), behaviour_log=behaviour)  # type: ignore[arg-type]
            cpu[behaviour] = play(spec)
        times.write_text(json.dumps({"with": cpu[True], "without": cpu[False], "spec": base}))
    figures = {}
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        for behaviour, log in logs.items():
            prepare, served, opened, fps, draw = measure(log, folder, ns.repeat, browser)
            figures[behaviour] = Figures(
                cpu[behaviour], log.stat().st_size / 1e6, prepare, served, opened, fps, draw
            )
        browser.close()
    on, off = figures[True], figures[False]
    rows = [
        ("match CPU time (s)", on.cpu, off.cpu),
        ("log size (MB)", on.megabytes, off.megabytes),
        ("view: log to page data (s)", on.prepare, off.prepare),
        ("page load, served (s)", on.served, off.served),
        ("page load, --html file (s)", on.file, off.file),
        ("scrub redraws per s", on.fps, off.fps),
        ("one redraw (ms)", on.draw_ms, off.draw_ms),
    ]
    print(f"{base['duration']:.0f} s of play, seed {base['seed']}, {base['halves']} halves; "
          f"medians of {ns.repeat}")  # fmt: skip
    print(f"{'':30}{'behaviour':>12}{'baseline':>12}{'ratio':>8}")
    for name, a, b in rows:
        print(f"{name:30}{a:12.2f}{b:12.2f}{a / b if b else float('nan'):8.2f}")
    print("baseline: the same match without behaviour records; targets: load <= 2 s, "
          ">= 30 fps, < 40 MB, overhead <= 10%")  # fmt: skip
    result = {
        "load_s_full_match": round(on.served, 3),
        "scrub_fps": round(on.fps, 1),
        "log_mb_full_match": round(on.megabytes, 2),
        "log_overhead": round(on.cpu / off.cpu - 1, 4),
    }
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
