"""Cached kernels of modules that call one another are dropped when any of them changes."""

from __future__ import annotations

from pathlib import Path

from perception.kernel_cache import forget_stale


def cached(folder: Path) -> list[str]:
    return sorted(p.name for p in (folder / "__pycache__").glob("*.nb[ic]"))


def test_an_edit_of_a_callee_drops_the_callers_cached_kernels(tmp_path):
    (tmp_path / "callee.py").write_text("x = 1\n")
    (tmp_path / "caller.py").write_text("y = 2\n")
    (tmp_path / "other.py").write_text("z = 3\n")
    group = ("callee", "caller")
    forget_stale("g", group, tmp_path)
    entries = ["caller.look-10.py311.nbi", "caller.look-10.py311.1.nbc", "other.f-1.py311.nbi"]
    for name in entries:
        (tmp_path / "__pycache__" / name).write_text("")
    forget_stale("g", group, tmp_path)  # unchanged sources: the cache stays
    assert cached(tmp_path) == sorted(entries)
    (tmp_path / "callee.py").write_text("x = 5\n")
    forget_stale("g", group, tmp_path)
    assert cached(tmp_path) == ["other.f-1.py311.nbi"]  # only the group's entries go
