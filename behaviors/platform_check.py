"""Names a behaviour uses that the soccer platform does not offer, reported against the source.

The engine finds them in the intermediate code; the user wrote them in a behaviour file. This
module takes the engine's list and points each name at its declaration (``file:line:col``),
with what the platform offers instead.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from pathlib import Path

import xabslc
from behaviors.bindings import Inputs, Requests, register
from runtime import Host
from runtime.errors import MissingRegistrations
from xabslc.model import Program, Span

_KIND_NAMES = {"input": "input symbol", "output": "output symbol", "behavior": "basic behaviour"}


def offered(kind: str) -> list[str]:
    """The names of one kind (input, output, behavior, enum) the soccer platform registers."""
    host = Host()
    register(host, Inputs(is_goalie=False), Requests())
    tables: dict[str, Iterable[str]] = {
        "input": host.inputs,
        "output": host.outputs,
        "behavior": host.behaviors,
        "enum": host.enumerations,
    }
    return sorted(tables.get(kind, ()))


def platform_problems(error: MissingRegistrations, agents_file: Path) -> str:
    """One ``file:line:col: error: ...`` line per name the platform lacks (the agents file's
    place when a declaration cannot be found), each with what the platform offers."""
    model = xabslc.compile_file(agents_file, lint=False).model
    lines = []
    for (kind, name), problem in zip(error.names, error.problems, strict=False):
        span = _declaration(model, kind, name)
        where = f"{span.file}:{span.line}:{span.column}" if span else f"{agents_file}:1:1"
        what = _KIND_NAMES.get(kind, kind)
        names = offered(kind)
        if names:
            close = difflib.get_close_matches(name, names, n=1)
            hint = f" (did you mean `{close[0]}`?)" if close else ""
            text = f"the soccer platform does not offer {what} `{name}`{hint}; it offers: "
            lines.append(f"{where}: error: {text}{', '.join(names)}")
        else:
            lines.append(f"{where}: error: the soccer platform cannot run this: {problem}")
    if len(error.names) < len(error.problems):  # problems without a name: as the engine said
        lines += [f"{agents_file}: error: {p}" for p in error.problems[len(error.names) :]]
    return "\n".join(lines)


def _declaration(model: Program | None, kind: str, name: str) -> Span | None:
    if model is None:
        return None
    if kind in ("input", "output"):
        spans = (s.span for s in model.symbols if s.name == name and s.kind.value == kind)
        return next(spans, None)
    if kind == "behavior" and name in model.behaviors:
        return model.behaviors[name].span
    if kind == "enum" and name in model.enumerations:
        return model.enumerations[name].span
    return None
