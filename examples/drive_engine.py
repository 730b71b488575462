"""Drive a compiled XABSL behaviour by hand and watch its activation tree.

A tiny ball fetcher is compiled with xabslc, its symbols and basic behaviours are registered
with the engine's host API, and a few ticks are executed with inputs set by hand.

    .venv/bin/python examples/drive_engine.py
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from runtime import Engine, Host  # noqa: E402
from xabslc import compile_file  # noqa: E402

SOURCES = {
    "agents.xabsl": """/***
Title: Ball fetcher
*/
include "symbols.xabsl";
include "behaviors.xabsl";
include "fetch.xabsl";
include "look.xabsl";
agent fetcher("Fetcher", fetch);
""",
    "symbols.xabsl": """namespace fetch_symbols("Fetcher symbols") {
  enum head_mode { scan, track };
  bool input ball.seen;
  float input ball.distance "mm";
  enum head_mode output head.mode;
}
""",
    "behaviors.xabsl": """namespace fetch_behaviors("Fetcher behaviours") {
  behavior walk { float speed "mm/s"; }
  behavior kick { }
}
""",
    "fetch.xabsl": """/** Find the ball, walk to it, kick it. */
option fetch {
  initial state search {
    decision {
      if (ball.seen) goto approach;
      else stay;
    }
    action { look(); walk(speed = 0); }
  }
  state approach {
    decision {
      if (!ball.seen && state_time > 1000) goto search;
      else if (ball.distance < 200) goto shoot;
      else stay;
    }
    action { look(); walk(speed = ball.distance > 1000 ? 300 : ball.distance / 4); }
  }
  target state shoot {
    decision {
      if (state_time > 500) goto search;
      else stay;
    }
    action { kick(); }
  }
}
""",
    "look.xabsl": """/** Point the head at the ball when it is seen, scan otherwise. */
option look {
  initial state scanning {
    decision { if (ball.seen) goto tracking; else stay; }
    action { head.mode = scan; }
  }
  state tracking {
    decision { if (!ball.seen) goto scanning; else stay; }
    action { head.mode = track; }
  }
}
""",
}


def compile_sources() -> str:
    with tempfile.TemporaryDirectory() as folder:
        for name, text in SOURCES.items():
            (Path(folder) / name).write_text(text, encoding="utf-8")
        result = compile_file(Path(folder) / "agents.xabsl")
        if not result.ok:
            raise SystemExit("\n".join(str(d) for d in result.errors))
        assert result.code is not None  # compiled without errors
        return result.code


def main() -> None:
    host = Host()
    host.enumeration("head_mode", ["scan", "track"])
    host.input("ball.seen", bool, False)
    host.input("ball.distance", float, 3000.0)
    host.output("head.mode", "head_mode")

    @host.behavior("walk", params={"speed": float})
    def walk(speed: float) -> None:
        print(f"    walk at {speed:.0f} mm/s")

    host.behavior("kick", lambda: print("    kick!"))

    engine = Engine(compile_sources(), host)
    engine.tracing = True
    script = [  # time (ms), ball seen, ball distance (mm)
        (0, False, 3000.0),
        (100, True, 2500.0),
        (200, True, 800.0),
        (300, True, 150.0),
        (400, True, 150.0),
        (1000, True, 150.0),
    ]
    for now, seen, distance in script:
        engine.set_input("ball.seen", seen)
        engine.set_input("ball.distance", distance)
        print(f"t = {now} ms (ball seen: {seen}, distance: {distance:.0f} mm)")
        activation = engine.execute(now)
        assert activation is not None  # tracing is on
        print("  " + activation.pretty().replace("\n", "\n  "))
        print(f"  outputs: {engine.outputs}\n")


if __name__ == "__main__":
    main()
