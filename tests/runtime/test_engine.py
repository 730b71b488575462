"""The engine through its host API: registration, execution, reset, reload and errors."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from runtime import (
    Engine,
    ExecutionError,
    Host,
    LoadError,
    MissingRegistrations,
    RegistrationError,
)

sys.path.insert(0, str(Path(__file__).parent))
from runtime_cases import dat, host_with, one_state  # noqa: E402

# root: state a (writes option_time to y) goes to b after 100 ms in a; b writes -1.
TWO_STATES = dat(
    "0", "0", "1", "root 0", "2", "a n", "b n", "a",
    "0", "1", "d y", "t", "i > s v 100 t b t a",
    "0", "1", "d y", "v -1", "t b",
    "1", "main root",
)  # fmt: skip


def test_times_come_from_the_host_clock_and_one_transition_per_tick():
    clock = [1000]
    engine = Engine(TWO_STATES, host_with(y=float), clock=lambda: clock[0])
    seen = []
    for now in (1000, 1050, 1101, 1200):
        clock[0] = now
        engine.execute()
        seen.append(engine.outputs["y"])
    assert seen == [0.0, 50.0, -1.0, -1.0]


def test_reset_starts_again_in_the_initial_state():
    engine = Engine(TWO_STATES, host_with(y=float))
    engine.execute(0)
    engine.execute(200)
    assert engine.outputs["y"] == -1.0
    engine.reset()
    engine.execute(300)
    assert engine.outputs["y"] == 0.0  # option_time restarts too


def test_reload_keeps_the_active_state_where_it_still_exists():
    engine = Engine(TWO_STATES, host_with(y=float))
    engine.execute(0)
    engine.execute(200)  # now in b
    renamed = TWO_STATES.replace("d y\r\nv -1", "d y\r\nv -2")
    engine.reload(renamed)
    engine.execute(300)
    assert engine.outputs["y"] == -2.0
    gone = TWO_STATES.replace("b n", "c n").replace("t b", "t c")
    engine.reload(gone)
    engine.execute(400)
    assert engine.outputs["y"] == 0.0  # state b vanished: the option starts afresh in a


def test_inputs_variables_functions_and_parameters():
    code = one_state(
        3,
        "d y", "+ i x 0 i f 2 d f.a v 2 e side f.s v side.right ",
        "e pick", "i choose 0",
        "b flag", "q c o pick v side.left  v true v false",
    )  # fmt: skip
    calls = []
    host = Host()
    host.enumeration("side", ["left", "right"])
    host.input("x", float, 1.5)
    host.input(
        "f", float, lambda a, s: calls.append((a, s)) or 10.0, params={"a": float, "s": "side"}
    )
    host.input("choose", "side", lambda: "side.left")
    host.output("y", float)
    host.output("pick", "side", "side.right")
    host.output("flag", bool)
    engine = Engine(code, host)
    engine.execute(0)
    assert calls == [(2.0, "side.right")]
    assert engine.outputs == {"y": 11.5, "pick": "side.left", "flag": True}
    engine.set_input("x", 4)
    engine.execute(10)
    assert engine.outputs["y"] == 14.0


def test_setter_getter_outputs_and_behaviours_as_function_and_class():
    code = one_state(
        3,
        "d speed", "+ o speed v 1",
        "a walk", "2", "b walk.fast", "v true", "d walk.x", "o speed",
        "a kick", "0",
    )  # fmt: skip
    store = {"speed": 5.0}
    walked, kicked = [], []
    host = Host()
    host.output(
        "speed", float, setter=lambda v: store.update(speed=v), getter=lambda: store["speed"]
    )

    @host.behavior("walk", params={"x": float, "fast": bool})
    def walk(x: float, fast: bool) -> None:
        walked.append((x, fast))

    class Kick:
        name = "kick"
        parameters = ()

        def execute(self) -> None:
            kicked.append(True)

    host.add(Kick())
    engine = Engine(code, host)
    engine.execute(0)
    engine.execute(1)
    assert store["speed"] == 7.0
    assert walked == [(6.0, True), (7.0, True)] and kicked == [True, True]


def test_one_error_lists_every_missing_registration_with_its_type():
    code = one_state(
        4,
        "d y", "i dist 1 d dist.x v 1",
        "e role_out", "i role 0",
        "a walk", "1", "e mode walk.m", "v mode.fast ",
        "b seen", "i ball.seen 0",
    )  # fmt: skip
    with pytest.raises(MissingRegistrations) as error:
        Engine(code, Host())
    text = str(error.value)
    for words in [
        "output symbol y: decimal",
        "input symbol dist: decimal, parameter dist.x: decimal",
        "output symbol role_out: enumerated",
        "input symbol role: enumerated",
        "basic behaviour walk(walk.m: enumerated (mode))",
        "input symbol ball.seen: boolean",
        "enumeration mode: not registered",
    ]:
        assert words in text
    assert "output symbol seen: boolean" in text and len(error.value.problems) == 8


def test_wrongly_typed_registrations_are_listed_too():
    host = host_with(y=bool)
    host.input("x", bool)
    with pytest.raises(MissingRegistrations, match="registered as boolean"):
        Engine(one_state(1, "d y", "i x 0"), host)


def test_registering_a_name_twice_is_an_error():
    host = Host()
    host.input("x", float)
    with pytest.raises(RegistrationError, match="twice"):
        host.input("x", bool)
    host.enumeration("e", ["a"])
    with pytest.raises(RegistrationError, match="twice"):
        host.enumeration("e", ["b"])


def test_modulo_by_less_than_one_names_option_and_state():
    host = host_with(y=float)
    host.input("m", float, 0.5)
    engine = Engine(one_state(1, "d y", "% v 7 i m 0"), host)
    with pytest.raises(ExecutionError, match="option root, state s"):
        engine.execute(0)
    engine.set_input("m", -3.9)
    engine.execute(1)
    assert engine.outputs["y"] == 1.0  # truncated operands, sign of the dividend


def test_division_by_zero_and_divisor_first():
    order = []
    host = host_with(y=float)
    host.input("a", float, lambda: order.append("a") or 7.0)
    host.input("b", float, lambda: order.append("b") or 0.0)
    engine = Engine(one_state(1, "d y", "d i a 0 i b 0"), host)
    engine.execute(0)
    assert engine.outputs["y"] == pytest.approx(7e7)
    assert order == ["b", "a"]


def test_boolean_ternary_loads_and_evaluates():
    host = host_with(f=bool)
    host.input("c", bool, True)
    engine = Engine(one_state(1, "b f", "q i c 0 v false v true"), host)
    engine.execute(0)
    assert engine.outputs["f"] is False
    engine.set_input("c", False)
    engine.execute(1)
    assert engine.outputs["f"] is True


def test_enumerated_input_returning_a_foreign_value_is_a_clear_error():
    host = Host()
    host.enumeration("side", ["left"])
    host.input("s", "side", lambda: "side.middle")
    host.output("o", "side")
    engine = Engine(one_state(1, "e o", "i s 0"), host)
    with pytest.raises(ExecutionError, match="not an element of enumeration side"):
        engine.execute(0)


def test_agents_are_selected_by_name():
    code = dat(
        "0", "0", "2", "one 0", "two 0",
        "1", "s n", "s", "0", "1", "d y", "v 1", "t s",
        "1", "s n", "s", "0", "1", "d y", "v 2", "t s",
        "2", "first one second two",
    )  # fmt: skip
    engine = Engine(code, host_with(y=float))
    assert engine.agents == ["first", "second"] and engine.agent == "first"
    engine.select_agent("second")
    engine.execute(0)
    assert engine.outputs["y"] == 2.0
    with pytest.raises(RegistrationError, match="no agent third"):
        engine.select_agent("third")


def _caller(actions: list[str], sub_actions: list[str]) -> str:
    return dat(
        "0", "0", "2", "root 0", "sub 0",
        "1", "s n", "s", "0", str(len([a for a in actions if a[0] in "ao"])), *actions, "t s",
        "1", "s n", "s", "0", str(len([a for a in sub_actions if a[0] in "ao"])), *sub_actions,
        "t s",
        "1", "main root",
    )  # fmt: skip


def test_loop_check_rejects_recursion_and_twice_called_behaviours():
    host = Host()
    host.behavior("w", lambda: None)
    with pytest.raises(LoadError, match="loops"):
        Engine(_caller(["o sub 0"], ["o root 0"]), host)
    with pytest.raises(LoadError, match="basic behaviour w can occur twice"):
        Engine(_caller(["o sub 0", "a w 0"], ["a w 0"]), host)
    Engine(_caller(["o sub 0"], ["a w 0"]), host).execute(0)


def test_deep_expressions_and_decisions_run():
    host = host_with(y=float, f=bool)
    host.input("x", float, 2.0)
    depth = 180
    engine = Engine(
        one_state(
            2,
            "d y", "+ " * depth + "i x 0 " + "v 1 " * depth,
            "b f", "! " * depth + "v true",
            decision="i v true " * depth + "t s " + "t s " * depth,
        ),
        host,
    )  # fmt: skip
    engine.execute(0)
    assert engine.outputs == {"y": 182.0, "f": True}


def test_state_time_inside_deep_expressions():
    engine = Engine(
        one_state(1, "d y", "+ " * 60 + "s " * 61, decision="i " + "! " * 40 + "> s v 5 t s t s"),
        host_with(y=float),
    )
    engine.execute(0)
    engine.execute(7)
    assert engine.outputs["y"] == 61 * 7.0


def test_input_values_are_checked_and_numpy_scalars_accepted():
    import numpy as np

    host = host_with(y=float)
    host.input("x", float)
    host.input("b", bool)
    engine = Engine(one_state(1, "d y", "i x 0"), host)
    engine.set_input("x", np.float32(2.5))
    engine.set_input("b", np.bool_(True))
    assert engine.input_value("x") == 2.5 and engine.input_value("b") is True
    with pytest.raises(RegistrationError, match="expected a boolean, got 1"):
        engine.set_input("b", 1)
    with pytest.raises(RegistrationError, match="expected a decimal"):
        engine.set_input("x", "far")
    with pytest.raises(RegistrationError, match="not registered"):
        engine.set_input("z", 1.0)


def test_reload_keeps_internal_symbols_and_survives_bad_code():
    code = one_state(1, "d count", "+ o count v 1", internals=("d count",))
    engine = Engine(code, Host())
    engine.execute(0)
    engine.execute(1)
    assert engine.internals == {"count": 2.0}
    with pytest.raises(MissingRegistrations):
        engine.reload(one_state(1, "d count", "i unknown 0", internals=("d count",)))
    engine.execute(2)  # still the old code
    assert engine.internals == {"count": 3.0}
    engine.reload(one_state(1, "d count", "+ o count v 10", internals=("d count",)))
    engine.execute(3)
    assert engine.internals == {"count": 13.0}


def _chain(size: int) -> str:
    lines = ["0", "0", str(size)] + [f"o{k} 0" for k in range(size)]
    for k in range(size):
        calls = ["1", f"o o{k + 1} 0"] if k < size - 1 else ["0"]
        lines += ["1", "s n", "s", "0", *calls, "t s"]
    return dat(*lines, "1", "main o0")


def test_deep_activation_paths_run_or_are_refused_cleanly():
    engine = Engine(_chain(400), Host())
    engine.tracing = True
    assert len(engine.execute(0).tree) == 400
    with pytest.raises(LoadError, match="401 options deep"):
        Engine(_chain(401), Host())
