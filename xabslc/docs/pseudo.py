"""Decision trees and actions as readable, linked pseudo-code lines (XABSL-like syntax)."""

from __future__ import annotations

from dataclasses import dataclass

from markupsafe import Markup

from ..model import Action, Assignment, Call, CalleeKind, Decision, If, Option, State, Transition
from .links import BEHAVIORS, Linker, behavior_anchor, option_page, state_anchor


@dataclass(frozen=True)
class Line:
    indent: int
    html: Markup
    common: bool = False  # belongs to the option's common decision or common action
    comment: bool = False  # a doc comment of the source


def decision_lines(option: Option, state: State, linker: Linker) -> list[Line]:
    """The complete decision of ``state``: the common decision first, then the state's own."""
    writer = _Writer(option, state, linker)
    own = state.decision or Transition(state.name, state.span, stay=True)
    if option.common_decision is None:
        writer.tree(own, 0, "", common=False)
    else:
        writer.common_chain(option.common_decision, own, state.decision_doc)
    return writer.lines


def action_lines(option: Option, state: State, linker: Linker) -> list[Line]:
    common = [_action(option, a, linker, True) for a in option.common_action]
    return [*common, *(_action(option, a, linker, False) for a in state.actions)]


def _action(option: Option, action: Action, linker: Linker, common: bool) -> Line:
    if isinstance(action, Assignment):
        value = linker.expression(action.value.to_text(), option.name)
        html = Markup("{} = {};").format(linker.target(action.kind, action.symbol), value)
        return Line(0, html, common)
    return Line(0, call_html(option, action, linker), common)


def call_html(option: Option, call: Call, linker: Linker) -> Markup:
    if call.kind is CalleeKind.OPTION:
        href = option_page(call.callee)
    else:
        href = f"{BEHAVIORS}#{behavior_anchor(call.callee)}"
    arguments = Markup(", ").join(
        linker.expression(a.to_text(), option.name) for a in call.arguments
    )
    return Markup('<a href="{}">{}</a>({});').format(href, call.callee, arguments)


class _Writer:
    def __init__(self, option: Option, state: State, linker: Linker) -> None:
        self.option, self.state, self.linker = option, state, linker
        self.lines: list[Line] = []

    def emit(self, indent: int, html: Markup, common: bool) -> None:
        self.lines.append(Line(indent, html, common))

    def comment(self, indent: int, doc: str | None, common: bool) -> None:
        if doc:
            for text in doc.strip().splitlines():
                self.lines.append(Line(indent, Markup("// {}").format(text.strip()), common, True))

    def condition(self, node: If, keyword: str, indent: int, common: bool) -> None:
        self.comment(indent, node.doc, common)
        text = self.linker.expression(node.condition.to_text(), self.option.name)
        self.emit(indent, Markup("{}if ({})").format(keyword, text), common)

    def common_chain(self, node: If, own: Decision, own_doc: str | None) -> None:
        keyword = ""
        chain: If | None = node
        while chain is not None:
            self.condition(chain, keyword, 0, True)
            self.tree(chain.then, 1, "", common=True)
            self.comment(0, chain.else_doc, True)
            keyword = "else "
            chain = chain.else_ if isinstance(chain.else_, If) else None
        self.comment(0, own_doc, False)  # the doc comment before the state's leading else
        self.tree(own, 0, "else ", common=False)

    def tree(self, node: Decision, indent: int, keyword: str, common: bool) -> None:
        if isinstance(node, If):
            self.condition(node, keyword, indent, common)
            self.tree(node.then, indent + 1, "", common)
            if node.else_ is not None:
                self.comment(indent, node.else_doc, common)
                self.tree(node.else_, indent, "else ", common)
            return
        if keyword:  # a plain else before a transition
            self.emit(indent, Markup(keyword.strip()), common)
            indent += 1
        self.emit(indent, self.transition(node), common)

    def transition(self, node: Transition) -> Markup:
        if node.stay:
            return Markup("stay;")
        return Markup('goto <a href="#{}">{}</a>;').format(state_anchor(node.state), node.state)
