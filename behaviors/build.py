"""Behaviour folders compiled on the fly, cached by the content of their sources.

A behaviour is a folder holding ``agents.xabsl`` (or the agents file itself). The cache key is
a hash of every source the agents file includes and of the compiler's own sources, so an edit
to either recompiles. The cache lives in ``$XABSL_SOCCER_CACHE`` (default
``~/.cache/xabsl-soccer``); a cache that cannot be written only costs the compile time.
"""

from __future__ import annotations

import hashlib
import os
import re
from dataclasses import dataclass
from pathlib import Path

import xabslc

DEFAULT_BEHAVIOR = Path(__file__).parent / "soccer"
CHASE_BEHAVIOR = Path(__file__).parent / "soccer_chase"
_INCLUDE = re.compile(r'^\s*include\s+"([^"]+)"\s*;', re.MULTILINE)


class BehaviorError(Exception):
    """A behaviour that cannot be played: missing folder or compile errors (the text says)."""


@dataclass(frozen=True)
class Behavior:
    name: str  # the folder's name, for tables
    agents_file: Path
    code: str  # intermediate code
    digest: str  # cache key (sources and compiler)


def agents_file(path: str | os.PathLike[str]) -> Path:
    """The agents file of a behaviour folder (or the file itself)."""
    p = Path(path)
    if p.is_dir():
        p = p / "agents.xabsl"
    if not p.is_file():
        raise BehaviorError(f"{path}: no behaviour here (expected a folder with agents.xabsl)")
    return p


def source_files(agents: Path) -> list[Path]:
    """The agents file and every file it includes, transitively, in include order."""
    seen: dict[Path, None] = {}
    stack = [agents.resolve()]
    while stack:
        path = stack.pop(0)
        if path in seen or not path.is_file():
            continue
        seen[path] = None
        text = path.read_text(encoding="utf-8", errors="replace")
        stack.extend((path.parent / name).resolve() for name in _INCLUDE.findall(text))
    return list(seen)


def _compiler_digest() -> str:
    h = hashlib.sha256()
    root = Path(xabslc.__file__).parent
    for path in sorted(root.rglob("*")):
        if path.suffix in (".py", ".lark") and path.is_file():
            h.update(path.relative_to(root).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def digest_of(agents: Path) -> str:
    h = hashlib.sha256(_compiler_digest().encode())
    for path in source_files(agents):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:32]


def cache_dir() -> Path:
    env = os.environ.get("XABSL_SOCCER_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "xabsl-soccer"


def load_behavior(path: str | os.PathLike[str] = DEFAULT_BEHAVIOR) -> Behavior:
    """Compile (or take from the cache) the behaviour at ``path``.

    Raises :class:`BehaviorError` with the compiler's rendered diagnostics on errors.
    """
    agents = agents_file(path)
    name = agents.parent.name if agents.name == "agents.xabsl" else agents.stem
    digest = digest_of(agents)
    cached = cache_dir() / f"{digest}.dat"
    try:
        with open(cached, encoding="latin-1", newline="") as f:
            return Behavior(name, agents, f.read(), digest)
    except OSError:
        pass
    result = xabslc.compile_file(agents, lint=False)
    if not result.ok or result.code is None:
        text = "\n".join(d.render() for d in result.errors)
        count = len(result.errors)
        raise BehaviorError(f"{text}\n{count} error{'s' if count != 1 else ''} in {agents}")
    try:
        cached.parent.mkdir(parents=True, exist_ok=True)
        xabslc.write_atomically(os.fspath(cached), result.code)
    except OSError:
        pass
    return Behavior(name, agents, result.code, digest)
