"""A symbol the soccer platform lacks is reported where the behaviour declares it."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from behaviors.__main__ import main
from behaviors.build import DEFAULT_BEHAVIOR
from behaviors.platform_check import offered


def test_an_unknown_input_is_reported_at_its_declaration(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    team = tmp_path / "team"
    shutil.copytree(DEFAULT_BEHAVIOR, team)
    symbols = team / "symbols" / "soccer_symbols.xabsl"
    lines = symbols.read_text().splitlines()
    where = next(i for i, line in enumerate(lines) if line.strip() == "bool input ball.seen;")
    lines.insert(where + 1, "  float input ball.height;")
    symbols.write_text("\n".join(lines) + "\n")
    goalie = team / "options" / "goalie.xabsl"
    goalie.write_text(
        goalie.read_text().replace("ball.seen && ball.x", "ball.height < 1 && ball.x")
    )
    assert main(["match", "--away", str(team), "--duration", "5"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"{symbols}:{where + 2}:15: error: ")
    assert "input symbol `ball.height`" in err and "line " not in err.split("offers:")[0]
    assert err.endswith(", ".join(offered("input")))
