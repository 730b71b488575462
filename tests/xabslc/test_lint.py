"""Warnings beyond the original compiler, and the activation-tree errors the engine needs."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from xabslc_cases import build, with_main  # noqa: E402

AGENTS_WITH = (
    '/***\nTitle: T\n*/\ninclude "io.xabsl";\ninclude "moves.xabsl";\ninclude "main.xabsl";\n'
    'include "sub.xabsl";\nagent tester("Tester", main);\n'
)


def warnings(result) -> list[str]:
    return [d.message for d in result.warnings]


def test_clean_program_has_no_warnings(tmp_path: Path) -> None:
    assert build(tmp_path).diagnostics == []


def test_unreachable_and_dead_end_states(tmp_path: Path) -> None:
    main = """option main {
  initial state a { decision { if (ball.seen) goto b; else stay; } action { } }
  state b { action { led.on = true; } }
  state c { decision { if (ball.seen) goto a; else stay; } action { } }
}
"""
    found = warnings(with_main(tmp_path, main))
    assert "state `c` of option `main` can never be reached" in found
    assert "state `b` of option `main` can never be left" in found


def test_unused_symbols_parameters_and_options(tmp_path: Path) -> None:
    sub = "option sub {\n  float @unused;\n  initial state s { action { } }\n}\n"
    result = build(tmp_path, sub_xabsl=sub, agents_xabsl=AGENTS_WITH)
    found = warnings(result)
    assert "option `sub` is never used" in found
    assert "parameter `@unused` of option `sub` is never read" in found
    assert result.ok


def test_conflict_outside_capacity_state(tmp_path: Path) -> None:
    main = """option main {
  initial state a capacity 1 { decision { if (conflict) goto b; else stay; } action { } }
  state b { decision { if (conflict) goto a; else stay; } action { } }
}
"""
    found = warnings(with_main(tmp_path, main))
    assert sum("`conflict` outside a capacity state" in w for w in found) == 1


def test_subsequent_option_cycle_is_an_error(tmp_path: Path) -> None:
    sub = "option sub {\n  initial state s { action { main(); } }\n}\n"
    main = "option main {\n  float @limit;\n  initial state s { action { sub(); } }\n}\n"
    result = build(tmp_path, sub_xabsl=sub, main_xabsl=main, agents_xabsl=AGENTS_WITH)
    (d,) = result.errors
    assert d.message == "subsequent options form a cycle: main -> sub -> main"
    assert Path(d.file).name == "sub.xabsl" and result.code is None


def test_behaviour_reachable_twice_is_an_error(tmp_path: Path) -> None:
    sub = "option sub {\n  initial state s { action { stand(); } }\n}\n"
    main = "option main {\n  initial state s { action { stand(); sub(); } }\n}\n"
    result = build(tmp_path, sub_xabsl=sub, main_xabsl=main, agents_xabsl=AGENTS_WITH)
    (d,) = result.errors
    assert "basic behaviour `stand` could run twice" in d.message
    assert d.line == 2
