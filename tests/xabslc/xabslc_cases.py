"""A small valid program to vary in tests, and a helper compiling it in a temporary folder."""

from __future__ import annotations

from pathlib import Path

from xabslc import CompileResult, compile_file

SYMBOLS = """\
namespace io("IO") {
  enum color { red, green, blue };
  enum size { small, large };
  enum phase internal { search, approach };
  float input ball.distance [0..9000] "mm";
  bool input ball.seen;
  enum color input color.seen;
  float input obstacle.at(float angle; bool near;);
  float output head.pan "deg";
  bool output led.on;
  enum size output size.wanted;
  enum color output color.wanted;
  float internal counter;
  enum phase internal current.phase;
  const max.speed = 300 "mm/s";
}
"""
BEHAVIORS = """\
namespace moves("Moves") {
  behavior walk { float speed; bool careful; enum color style; }
  behavior stand {}
}
"""
MAIN = """\
option main {
  float @limit;
  initial state approach {
    decision {
      if (ball.distance < @limit && ball.seen)
        goto arrived;
      else
        stay;
    }
    action {
      walk(speed = max.speed, style = red);
      head.pan = obstacle.at(angle = 10) + counter;
      led.on = color.seen == green;
      size.wanted = large;
      color.wanted = blue;
      counter = 1;
      current.phase = search;
    }
  }
  target state arrived {
    decision { if (state_time > 1000) goto approach; else stay; }
    action { stand(); }
  }
}
"""
AGENTS = """\
/***
Title: Test program
*/
include "io.xabsl";
include "moves.xabsl";
include "main.xabsl";
agent tester("Tester", main);
"""


def files(**override: str) -> dict[str, str]:
    base = {"io.xabsl": SYMBOLS, "moves.xabsl": BEHAVIORS, "main.xabsl": MAIN}
    base["agents.xabsl"] = AGENTS
    for name, text in override.items():
        base[name.replace("_", ".") if name.endswith("_xabsl") else name] = text
    return base


def write(folder: Path, sources: dict[str, str]) -> Path:
    for name, text in sources.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(text.encode("latin-1"))
    return folder / "agents.xabsl"


def build(folder: Path, **override: str) -> CompileResult:
    return compile_file(write(folder, files(**override)))


def with_main(folder: Path, main: str) -> CompileResult:
    return build(folder, main_xabsl=main)


def state_program(action: str = "", decision: str = "") -> str:
    """An option whose single state has the given action items and decision."""
    lines = ["option main {", "  initial state s {", f"    {decision}", "    action {"]
    lines += [f"      {action}", "    }", "  }", "}", ""]
    return "\n".join(lines)
