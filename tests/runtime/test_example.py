"""The example a newcomer reads first keeps working."""

from __future__ import annotations

import runpy
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "drive_engine.py"


def test_drive_engine_example_prints_activation_trees(capsys):
    runpy.run_path(str(EXAMPLE), run_name="__main__")
    out = capsys.readouterr().out
    assert "fetch -> shoot [target]" in out
    assert "look -> tracking" in out and "kick!" in out
