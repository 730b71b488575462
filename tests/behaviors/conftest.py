"""Every behaviour test compiles into its own cache folder."""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XABSL_SOCCER_CACHE", str(tmp_path_factory.getbasetemp() / "xabsl-cache"))
