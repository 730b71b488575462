"""Where each decision branch of a behaviour is written: file, line and conditions.

The engine knows a branch only by its place in the intermediate code (option, state and the
leaf's rank, depth first); the compiler's model knows its source. ``branch_sources`` joins
the two once per behaviour, from the model of a fresh compile, and keeps the table in the
behaviour cache beside the intermediate code (``<digest>.branches.json``).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import xabslc
from behaviors.build import Behavior, cache_dir
from xabslc import model as m

FORMAT_VERSION = 1  # of the cached table
Conditions = tuple[tuple[str, bool, int], ...]  # (condition text, taken, line of the if)


@dataclass(frozen=True)
class BranchSource:
    """One leaf of a state's decision as written in the sources."""

    option: str
    state: str
    leaf: int  # depth first, then before else: the engine's numbering
    target: str
    file: str | None  # relative to the behaviour folder
    line: int  # of the goto/stay (the state's line for a state without a decision)
    common: bool  # a leaf of the option's common decision
    path: Conditions  # from the root of the decision to the leaf


Key = tuple[str, str, int]


def branch_sources(behavior: Behavior) -> dict[Key, BranchSource]:
    """(option, state, leaf) -> source of every branch of ``behavior``; empty when the
    sources do not compile any more (the code came from the cache)."""
    cached = cache_dir() / f"{behavior.digest}.branches.json"
    try:
        data = json.loads(cached.read_text(encoding="utf-8"))
        if data.get("version") == FORMAT_VERSION:
            return {_key(entry): _entry(entry) for entry in data["branches"]}
    except (OSError, ValueError, KeyError, TypeError):
        pass
    result = xabslc.compile_file(behavior.agents_file, lint=False)
    if result.model is None:
        return {}
    table = sources_of(result.model, behavior.agents_file.parent)
    try:
        cached.parent.mkdir(parents=True, exist_ok=True)
        text = json.dumps(
            {"version": FORMAT_VERSION, "branches": [asdict(s) for s in table.values()]}
        )
        xabslc.write_atomically(os.fspath(cached), text)
    except OSError:
        pass
    return table


def sources_of(program: m.Program, folder: Path) -> dict[Key, BranchSource]:
    """The branch table of a checked program; files relative to ``folder``."""
    table: dict[Key, BranchSource] = {}
    for option in program.options.values():
        for state in option.states:
            own = state.decision or m.Transition(state.name, state.span, stay=True)
            leaves: list[tuple[m.Transition, bool, Conditions]] = []
            _walk_common(option.common_decision, own, (), leaves)
            for leaf, (node, common, path) in enumerate(leaves):
                span = node.span or state.span
                table[(option.name, state.name, leaf)] = BranchSource(
                    option.name,
                    state.name,
                    leaf,
                    node.state,
                    _relative(span.file, folder) if span else None,
                    span.line if span else 0,
                    common,
                    path,
                )
    return table


def _walk_common(
    node: m.Decision | None,
    own: m.Decision,
    path: Conditions,
    out: list[tuple[m.Transition, bool, Conditions]],
) -> None:
    """The common decision's leaves; its missing last else continues with the state's own."""
    if node is None:
        _walk(own, path, False, out)
    elif isinstance(node, m.Transition):
        out.append((node, True, path))
    else:
        _walk(node.then, (*path, _step(node, True)), True, out)
        _walk_common(node.else_, own, (*path, _step(node, False)), out)


def _walk(
    node: m.Decision | None,
    path: Conditions,
    common: bool,
    out: list[tuple[m.Transition, bool, Conditions]],
) -> None:
    if node is None:  # only the end of a common decision has no else
        return
    if isinstance(node, m.Transition):
        out.append((node, common, path))
        return
    _walk(node.then, (*path, _step(node, True)), common, out)
    _walk(node.else_, (*path, _step(node, False)), common, out)


def _step(node: m.If, taken: bool) -> tuple[str, bool, int]:
    return (node.condition.to_text(), taken, node.span.line if node.span else 0)


def _relative(file: str, folder: Path) -> str:
    try:
        return Path(os.path.relpath(Path(file).resolve(), folder.resolve())).as_posix()
    except ValueError:  # another drive
        return Path(file).as_posix()


def _key(entry: dict[str, Any]) -> Key:
    return (entry["option"], entry["state"], int(entry["leaf"]))


def _entry(entry: dict[str, Any]) -> BranchSource:
    path = tuple((str(t), bool(h), int(line)) for t, h, line in entry["path"])
    return BranchSource(
        entry["option"],
        entry["state"],
        int(entry["leaf"]),
        entry["target"],
        entry["file"],
        int(entry["line"]),
        bool(entry["common"]),
        path,
    )
