"""Shared test fixtures: where the reference material of ../shared lives."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = Path(__import__("os").environ.get("XABSL_SHARED", ROOT.parent / "shared"))
CONFORMANCE = SHARED / "xabsl" / "conformance"


def conformance_cases(kind: str) -> list[Path]:
    """The case folders of ``conformance/<kind>`` (empty when ../shared is absent)."""
    folder = CONFORMANCE / kind
    return sorted(p for p in folder.iterdir() if p.is_dir()) if folder.is_dir() else []


def require_conformance() -> None:
    if not CONFORMANCE.is_dir():
        pytest.skip(f"conformance folder {CONFORMANCE} is absent (set XABSL_SHARED to its parent)")
