"""A copy of the soccer team in a temporary folder and a language server started on it."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from xabslc.lsp.client import Client

SOCCER = Path(__file__).resolve().parents[2] / "behaviors" / "soccer"


@pytest.fixture(scope="module")
def team(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("team") / "soccer"
    shutil.copytree(SOCCER, folder)
    return folder


@pytest.fixture(scope="module")
def server(team: Path) -> Iterator[Client]:
    with Client(team) as client:
        yield client


def position(text: str, needle: str, within: int = 1, nth: int = 0) -> tuple[int, int]:
    """The 0-based line and character ``within`` characters into the nth occurrence of
    ``needle``."""
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    at += within
    line = text.count("\n", 0, at)
    return line, at - (text.rfind("\n", 0, at) + 1)
