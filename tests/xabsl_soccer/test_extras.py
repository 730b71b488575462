"""Missing extras are named at import; the ``xabsl-soccer`` command hands commands on."""

from __future__ import annotations

import pytest

from xabsl_soccer.cli import COMMANDS, main
from xabsl_soccer.extras import MissingExtra, require


def test_a_missing_library_names_the_extra_to_install() -> None:
    with pytest.raises(MissingExtra) as missing:
        require("sim", "the 2D simulator", "json", "no_such_library_here")
    error = missing.value
    assert isinstance(error, ImportError) and error.missing == ["no_such_library_here"]
    assert str(error) == (
        "the 2D simulator needs no_such_library_here, which is not installed: "
        "pip install 'xabsl-soccer[sim]' (or [all])"
    )


def test_present_libraries_pass() -> None:
    require("sim", "the 2D simulator", "json", "math")


def test_help_lists_the_commands(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert all(command in out for command in COMMANDS)


def test_no_command_is_misuse(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2


def test_commands_go_to_the_match_command_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["match", "--halves", "0"]) == 2
    assert capsys.readouterr().err.strip() == "error: --halves: 0 must be at least 1"


def test_demo_takes_no_options(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["demo", "--seed", "3"]) == 2
    assert "demo takes no options" in capsys.readouterr().err
