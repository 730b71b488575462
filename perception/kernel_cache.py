"""Stale kernels: numba's disk cache knows only the source file of the kernel it compiled.

A kernel that calls kernels of other modules has their machine code inside its own cache
entry, and numba checks only the caller's file: after an edit of a callee alone it would run
the old code. ``forget_stale`` drops the cache entries of a group of modules that call one
another whenever any of their sources changes (a hash of them all, kept beside the cache).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

HERE = Path(__file__).resolve().parent


def forget_stale(group: str, modules: tuple[str, ...], folder: Path = HERE) -> None:
    """Delete the cached kernels of ``modules`` (names of files in ``folder``, by default
    this package) unless their sources are those they were compiled from; call at import,
    before any kernel runs."""
    digest = hashlib.sha256()
    for name in modules:
        digest.update((folder / f"{name}.py").read_bytes())
    cache = folder / "__pycache__"
    stamp = cache / f"{group}.kernels-sha256"
    try:
        if stamp.read_text() == digest.hexdigest():
            return
    except OSError:
        pass
    for name in modules:
        for entry in cache.glob(f"{name}.*.nb[ic]"):
            entry.unlink(missing_ok=True)
    try:
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest.hexdigest())
    except OSError:  # a read-only install: numba then caches elsewhere (user-wide)
        pass
