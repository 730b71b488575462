"""Names and numbers of the code never become Python text that runs."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from runtime import CodeError, Engine, Host, MissingRegistrations

sys.path.insert(0, str(Path(__file__).parent))
from runtime_cases import dat, one_state  # noqa: E402

EVIL = "__import__('os').system('touch${IFS}PWNED')"
EVIL_NAMES = [
    EVIL,
    "x);__import__('os').system('touch${IFS}PWNED');(",
    '\\\'"""',
    "{EV0}",
    "R0.stamp",
    "1e5",
]


@pytest.mark.parametrize("name", EVIL_NAMES)
def test_hostile_symbol_names_are_plain_names(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = one_state(2, f"d {name}", f"+ i {name} 0 v 1", f"a {name}", "1", f"d {name}.p", "v 2")
    with pytest.raises(MissingRegistrations) as error:
        Engine(code, Host())
    assert name in str(error.value)
    seen = []
    host = Host()
    host.input(name, float, 41.0)
    host.output(name, float)
    host.behavior(name, seen.append, params={f"{name}.p": float})
    engine = Engine(code, host)
    engine.execute(0)
    assert engine.outputs[name] == 42.0 and seen == [2.0]
    assert name not in engine._gen.source
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize("number", ["1e999", "__import__('os')", "0x10", "1_000", "inf", "-nan"])
def test_numbers_are_only_parsed_decimals(number):
    with pytest.raises(CodeError):
        Engine(one_state(1, "d y", f"v {number}"), Host())


def test_hostile_state_and_option_names_are_handled():
    name = "__import__('os').getcwd()"
    code = dat(
        "0", "0", "1", f"{name} 0", "1", f"{name} n", name, "0", "0", f"t {name}", "1",
        f"{name} {name}",
    )  # fmt: skip
    engine = Engine(code, Host())
    engine.tracing = True
    assert engine.execute(0).tree[0].option == name
