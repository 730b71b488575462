"""The compiler refuses what the engine would refuse, at the source, with the same limits."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

import runtime.loops
import runtime.reader
from runtime.loops import check_loops
from runtime.reader import read_code
from xabslc import compile_file, limits

sys.path.insert(0, str(Path(__file__).parent))
from xabslc_cases import files, state_program, write  # noqa: E402


def test_the_compiler_and_the_engine_share_their_limits() -> None:
    assert limits.MAX_CODE_NESTING == runtime.reader.MAX_DEPTH
    assert limits.MAX_COUNT == runtime.reader.MAX_COUNT
    assert limits.MAX_OPTION_DEPTH == runtime.loops.MAX_DEPTH


def _compile(tmp_path: Path, main: str, **more: str):  # type: ignore[no-untyped-def]
    out = tmp_path / "out.dat"
    result = compile_file(write(tmp_path, files(main_xabsl=main, **more)), write=out)
    return result, out


def _engine_reads(code: str) -> None:
    check_loops(read_code(code))


@pytest.mark.parametrize(
    ("action", "decision"),
    [
        ("counter = " + " + ".join(["ball.distance"] * 200) + ";", ""),
        ("counter = " + "-" * 199 + "ball.distance;", ""),
        ("counter = " + "(" * 5000 + "counter" + ")" * 5000 + ";", ""),  # parentheses are free
        ("", "decision { " + "if (ball.seen) " * 199 + "stay; " + "else stay; " * 199 + "}"),
    ],
)
def test_at_the_limit_it_compiles_and_the_engine_reads_it(
    tmp_path: Path, action: str, decision: str
) -> None:
    result, _ = _compile(tmp_path, state_program(action, decision))
    assert result.ok, result.errors
    assert result.code is not None
    _engine_reads(result.code)


@pytest.mark.parametrize(
    ("action", "decision", "what"),
    [
        ("counter = " + " + ".join(["ball.distance"] * 201) + ";", "", "value of `counter`"),
        ("counter = " + "-" * 200 + "ball.distance;", "", "value of `counter`"),
        ("led.on = " + "!" * 3000 + "ball.seen;", "", "value of `led.on`"),
        (
            "",
            "decision { " + "if (ball.seen) " * 200 + "stay; " + "else stay; " * 200 + "}",
            "decision of state `s`",
        ),
        (
            "",
            "decision { if (ball.seen) stay; "
            + "else if (ball.seen) stay; " * 3000
            + "else stay; }",
            "decision of state `s`",
        ),
    ],
)
def test_beyond_the_limit_it_is_too_deep_at_the_source(
    tmp_path: Path, action: str, decision: str, what: str
) -> None:
    result, out = _compile(tmp_path, state_program(action, decision))
    assert not result.ok and not out.exists()
    (error,) = result.errors
    assert what in error.message and "too deep" in error.message
    assert error.file.endswith("main.xabsl") and error.line >= 1


@pytest.mark.parametrize("number", ["1.5", "0", "1000001", "99999999999999999999"])
def test_a_capacity_the_engine_cannot_read_is_refused(tmp_path: Path, number: str) -> None:
    main = state_program("counter = 1;").replace(
        "initial state s {", f"initial state s capacity {number} {{"
    )
    result, out = _compile(tmp_path, main)
    (error,) = result.errors
    assert f"capacity `{number}`" in error.message and "positive whole number" in error.message
    assert (error.line, error.file.endswith("main.xabsl")) == (2, True)
    assert not out.exists()


def _option_chain(tmp_path: Path, count: int):  # type: ignore[no-untyped-def]
    sources = files()
    includes = []
    for k in range(count):
        call = f"o{k + 1}();" if k + 1 < count else "counter = 1;"
        sources[f"o{k}.xabsl"] = (
            f"option o{k} {{ initial state s {{ decision {{ stay; }} action {{ {call} }} }} }}\n"
        )
        includes.append(f'include "o{k}.xabsl";')
    sources["main.xabsl"] = state_program("o0();")
    sources["agents.xabsl"] = sources["agents.xabsl"].replace(
        'include "main.xabsl";', "\n".join([*includes, 'include "main.xabsl";'])
    )
    return compile_file(write(tmp_path, sources))


def test_an_activation_tree_at_the_limit_runs(tmp_path: Path) -> None:
    result = _option_chain(tmp_path, limits.MAX_OPTION_DEPTH - 1)  # with main: 400
    assert result.ok and result.code is not None
    _engine_reads(result.code)


def test_an_activation_tree_beyond_the_limit_is_too_large(tmp_path: Path) -> None:
    (error,) = _option_chain(tmp_path, 3000).errors
    assert "too large" in error.message and "3001 deep" in error.message
    assert error.file.endswith("agents.xabsl")


def test_thousands_of_states_compile_and_load(tmp_path: Path) -> None:
    count = 3000
    states = [
        f"  {'initial ' if k == 0 else ''}state s{k} {{ decision {{ goto s{(k + 1) % count}; }}"
        " action { counter = 1; } }"
        for k in range(count)
    ]
    result, _ = _compile(tmp_path, "option main {\n" + "\n".join(states) + "\n}\n")
    assert result.ok and result.code is not None
    from runtime import Engine, Host

    engine = Engine(result.code, Host())  # only an internal symbol: nothing to register
    engine.tracing = True
    engine.execute(0)
    engine.execute(1)
    assert engine.activation is not None and engine.activation.tree[0].state == "s2"
