"""Graphs as DOT text: state machines, decision trees and option-call graphs.

Node names are quoted and escaped, so any name is safe; every graph gets an ``id`` so that the
SVG ids of several graphs inlined in one page do not collide.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from ..model import CalleeKind, Decision, If, Option, Program, State, Transition
from .links import BEHAVIORS, behavior_anchor, option_page, slug, state_anchor
from .transitions import Edge
from .xref import calls

FONT = "Helvetica"  # graphviz-pure has metrics for it; SVG viewers fall back to sans-serif
CAPACITY_FILL = "#fde2b8"
SYNCHRONIZED_FILL = "#cfe3fa"
COMMON_COLOR = "#7a7a7a"
START = "(start)"  # not an identifier, so no state can have this name
COMMON = "(common decision)"  # the source of the common decision's arrows, drawn once each
PAD = "0.3"  # inches around a drawing: a label set in a wider font than laid out stays inside


def quote(text: str) -> str:
    """A DOT double-quoted string; newlines become centred line breaks.

    Renderers disagree on backslash escapes (``\\N`` may become the node name), so free text
    shows a backslash as the look-alike U+29F5 instead.
    """
    escaped = text.replace("\\", "\u29f5").replace('"', '\\"')
    return '"' + escaped.replace("\r", "").replace("\n", "\\n") + '"'


def shorten(text: str, width: int = 34, lines: int = 3) -> str:
    """``text`` broken after ``&&``, ``||`` and ``or`` into at most ``lines`` lines of about
    ``width`` characters, cut with ``...`` when longer."""
    pieces = re.split(r"(?<= &&) | (?=\|\|)|(?<= or) ", text)
    packed: list[str] = []
    for piece in pieces:
        if packed and len(packed[-1]) + 1 + len(piece) <= width:
            packed[-1] += " " + piece
        else:
            packed.append(piece)
    cut = len(packed) > lines or any(len(line) > 2 * width for line in packed)
    packed = [line[: 2 * width] for line in packed[:lines]]
    if cut:
        packed[-1] = packed[-1][: 2 * width - 3].rstrip() + "..."
    return "\n".join(packed)


def _attributes(**values: str | None) -> str:
    parts = [f"{key}={quote(value)}" for key, value in values.items() if value is not None]
    return f" [{', '.join(parts)}]" if parts else ""


def _header(name: str, graph_id: str, rankdir: str = "TB") -> list[str]:
    graph = _attributes(
        id=graph_id,
        rankdir=rankdir,
        fontname=FONT,
        bgcolor="transparent",
        nodesep="0.35",
        ranksep="0.45",
        pad=PAD,
        tooltip=name,
    )
    node = _attributes(
        shape="box",
        style="rounded,filled",
        fillcolor="white",
        fontname=FONT,
        fontsize="11",
        margin="0.12,0.06",
    )
    edge = _attributes(fontname=FONT, fontsize="9", color="#404040", arrowsize="0.7")
    return [f"digraph {quote(name)} {{", f"  graph{graph};", f"  node{node};", f"  edge{edge};"]


def coop_label(state: State) -> str | None:
    """``capacity N``, ``synchronized [N]`` or ``synchronized`` (all team members)."""
    if state.coop is None:
        return None
    if state.coop.kind == "capacity":
        return f"capacity {state.coop.number}"
    return f"synchronized [{state.coop.number}]" if state.coop.number else "synchronized"


def state_machine(option: Option, edges: Iterable[Edge], self_loops: bool = False) -> str:
    """The states of ``option`` and one arrow per transition (own solid); the common
    decision's transitions are dashed and drawn once per target, from one "any state" node
    (they are taken from every state alike)."""
    lines = _header(option.name, f"sm-{slug(option.name)}")
    start = _attributes(
        shape="point", width="0.14", label="", tooltip="initial state", fillcolor="black"
    )
    lines.append(f"  {quote(START)}{start};")
    for state in option.states:
        marks = [m for m in (coop_label(state), "target" * state.target) if m]
        fill = None
        if state.coop is not None:
            fill = CAPACITY_FILL if state.coop.kind == "capacity" else SYNCHRONIZED_FILL
        label = state.name + "".join(f"\n{m}" for m in marks)
        tooltip = state.name + (f": {state.doc.strip()}" if state.doc else "")
        attributes = _attributes(
            label=label,
            URL=f"#{state_anchor(state.name)}",
            tooltip=tooltip,
            fillcolor=fill,
            peripheries="2" if state.target else None,
            penwidth="2" if state.name == option.initial else None,
        )
        lines.append(f"  {quote(state.name)}{attributes};")
    lines.append(f"  {quote(START)} -> {quote(option.initial)};")
    common = {e.target: e for e in edges if e.common}  # the same rule from every state
    if common:
        source = _attributes(
            label="any state\n(common decision)",
            shape="box",
            style="dashed,rounded",
            color=COMMON_COLOR,
            fontcolor=COMMON_COLOR,
            fontsize="9",
            tooltip="the common decision is evaluated before each state's own decision",
        )
        lines.append(f"  {quote(COMMON)}{source};")
    drawn = [e for e in edges if not e.common and (self_loops or not e.self_loop)]
    drawn += [_from_any_state(e) for e in common.values()]
    for edge in drawn:
        full = edge.condition or "always"
        if edge.common:
            full = f"common decision: {full}"
        lines.append(
            f"  {quote(edge.source)} -> {quote(edge.target)}"
            + _attributes(
                label=_room(shorten(edge.label)) if edge.label else None,
                tooltip=full,
                labeltooltip=full,
                URL=None if edge.common else f"#{state_anchor(edge.source)}",
                style="dashed" if edge.common else None,
                color=COMMON_COLOR if edge.common else None,
                fontcolor=COMMON_COLOR if edge.common else None,
            )
            + ";"
        )
    lines.append("}")
    return "\n".join(lines) + "\n"


LABEL_ROOM = 8  # characters of an edge label per space of room kept on each side of it


def _room(label: str) -> str:
    """``label`` with spaces around each line: the layout keeps room for them, a browser
    drops them, so a font wider than the renderer's metrics still does not run into a
    neighbouring label."""
    return "\n".join(
        f"{' ' * (len(line) // LABEL_ROOM + 1)}{line}{' ' * (len(line) // LABEL_ROOM + 1)}"
        for line in label.split("\n")
    )


_ROOM = re.compile(r"(<text\b[^>]*>)(?: |&#160;)+(.*?)(?: |&#160;)+(</text>)")


def without_room(svg: str) -> str:
    """The SVG of a graph with the room of :func:`_room` taken out of its texts again (the
    layout keeps the space; the page shows the label alone)."""
    return _ROOM.sub(r"\1\2\3", svg)


def _from_any_state(edge: Edge) -> Edge:
    """A common-decision edge drawn from the "any state" node."""
    return Edge(COMMON, edge.target, True, edge.condition, edge.label, edge.paths)


def decision_tree(option: Option, state: State) -> str:
    """The complete decision of ``state`` as a tree: conditions branch into yes and no."""
    lines = _header(f"{option.name}.{state.name}", f"dt-{slug(option.name)}-{slug(state.name)}")
    counter = iter(range(1_000_000))

    def node(decision: Decision, common: bool) -> str:
        name = f"n{next(counter)}"
        if isinstance(decision, If):
            text = decision.condition.to_text()
            doc = f"\n{decision.doc.strip()}" if decision.doc else ""
            lines.append(
                f"  {name}"
                + _attributes(
                    label=shorten(text, 34, 4),
                    tooltip=text + doc,
                    shape="box",
                    style="dashed,filled" if common else "filled",
                    fillcolor="#f4f4f4",
                    color=COMMON_COLOR if common else None,
                )
                + ";"
            )
            yes = node(decision.then, common)
            lines.append(f"  {name} -> {yes}{_attributes(label='yes')};")
            if decision.else_ is not None:
                no = node(decision.else_, common)
            else:
                no = node(own, False)  # the end of the common decision
            lines.append(f"  {name} -> {no}{_attributes(label='no')};")
            return name
        assert isinstance(decision, Transition)
        target = state.name if decision.stay else decision.state
        lines.append(
            f"  {name}"
            + _attributes(
                label=f"stay ({target})" if decision.stay else target,
                URL=f"#{state_anchor(target)}",
                tooltip=f"go to state {target}",
                shape="ellipse",
                style="filled",
                fillcolor="#e8f3e8",
            )
            + ";"
        )
        return name

    own = state.decision or Transition(state.name, state.span, stay=True)
    node(option.common_decision or own, option.common_decision is not None)
    lines.append("}")
    return "\n".join(lines) + "\n"


def call_graph(program: Program, root: str, options: list[str], graph_id: str) -> str:
    """The options reachable from ``root`` (``options``) and what each calls."""
    lines = _header(root, graph_id, rankdir="LR")
    behaviors: dict[str, None] = {}
    arrows: dict[tuple[str, str], list[str]] = {}
    for name in options:
        option = program.options[name]
        tooltip = name + (f": {option.doc.strip()}" if option.doc else "")
        attributes = _attributes(
            label=name,
            URL=option_page(name),
            tooltip=tooltip,
            penwidth="2" if name == root else None,
            fillcolor="#fff8dc" if name == root else None,
        )
        lines.append(f"  {quote('option ' + name)}{attributes};")
        for call, state in calls(option):
            kind = "option" if call.kind is CalleeKind.OPTION else "behavior"
            if kind == "behavior":
                behaviors.setdefault(call.callee)
            where = arrows.setdefault((name, f"{kind} {call.callee}"), [])
            where.append(state or "common action")
    for name in behaviors:
        behavior = program.behaviors.get(name)
        tooltip = f"basic behaviour {name}" + (
            f": {behavior.doc.strip()}" if behavior and behavior.doc else ""
        )
        lines.append(
            f"  {quote('behavior ' + name)}"
            + _attributes(
                label=name,
                URL=f"{BEHAVIORS}#{behavior_anchor(name)}",
                tooltip=tooltip,
                shape="box",
                style="filled",
                fillcolor="#ececec",
                fontsize="10",
            )
            + ";"
        )
    for (caller, callee), states in arrows.items():
        tooltip = f"{caller} calls {callee.split(' ', 1)[1]} in " + ", ".join(dict.fromkeys(states))
        lines.append(
            f"  {quote('option ' + caller)} -> {quote(callee)}{_attributes(tooltip=tooltip)};"
        )
    lines.append("}")
    return "\n".join(lines) + "\n"
