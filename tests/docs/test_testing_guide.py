"""docs/testing.md: its TOML examples are valid, and its first example runs and passes."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

from runtime.testing import run_test

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "testing.md"
BLOCK = re.compile(r"```toml\n(.*?)```", re.DOTALL)


def _blocks() -> list[str]:
    return BLOCK.findall(GUIDE.read_text(encoding="utf-8"))


def test_every_toml_example_parses() -> None:
    blocks = _blocks()
    assert len(blocks) >= 4
    for block in blocks:
        tomllib.loads(block)


def test_the_first_example_runs_on_examples_hello(tmp_path: Path) -> None:
    agents = ROOT / "examples" / "hello" / "agents.xabsl"
    text = _blocks()[0].replace('agents = "../agents.xabsl"', f'agents = "{agents}"')
    path = tmp_path / "test_example.toml"
    path.write_text(text)
    result = run_test(path)
    assert result.ok, "\n".join(map(str, result.failures))
