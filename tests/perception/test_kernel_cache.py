"""A module's cached kernels are dropped when its source or that of a module it imports
changes, and only then."""

from __future__ import annotations

from pathlib import Path

from perception.kernel_cache import drop_stale_kernels


def cached(folder: Path) -> list[str]:
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*.nb[ic]"))


def package(tmp_path: Path) -> Path:
    """pkg/: callee <- sub/caller (through another module), other alone."""
    root = tmp_path / "pkg"
    (root / "sub").mkdir(parents=True)
    (root / "callee.py").write_text("x = 1\n")
    (root / "middle.py").write_text("from pkg.callee import x\n")
    (root / "sub" / "caller.py").write_text("def f():\n    from pkg.middle import x\n")
    (root / "other.py").write_text("import numpy\n")
    return root


def add_entries(root: Path) -> list[str]:
    entries = [
        "__pycache__/callee.f-1.py311.nbi",
        "__pycache__/other.g-1.py311.nbi",
        "sub/__pycache__/caller.look-10.py311.1.nbc",
    ]
    for name in entries:
        (root / name).parent.mkdir(exist_ok=True)
        (root / name).write_text("")
    return entries


def test_an_edit_of_a_callee_drops_its_importers_kernels_only(tmp_path: Path) -> None:
    root = package(tmp_path)
    assert len(drop_stale_kernels(root, "numba 1")) == 4  # first run: nothing known yet
    entries = add_entries(root)
    assert drop_stale_kernels(root, "numba 1") == []  # unchanged sources: the cache stays
    assert cached(root) == entries
    (root / "callee.py").write_text("x = 5\n")
    assert drop_stale_kernels(root, "numba 1") == ["callee.py", "middle.py", "sub/caller.py"]
    assert cached(root) == ["__pycache__/other.g-1.py311.nbi"]


def test_another_numba_version_drops_every_kernel(tmp_path: Path) -> None:
    root = package(tmp_path)
    drop_stale_kernels(root, "numba 1")
    add_entries(root)
    assert len(drop_stale_kernels(root, "numba 2")) == 4 and cached(root) == []
