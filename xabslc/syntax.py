"""Syntax objects: what one source file says, before names and types are checked.

Positions are character offsets within the file (the file itself is on :class:`File`); the
checker turns them into lines and columns only where a span or a diagnostic needs them.
Plain slotted classes rather than dataclasses: the parser makes tens of thousands of them and
the compiler's start-up time counts (a dataclass costs about a millisecond to define).
"""

from __future__ import annotations

Pos = int


class Name:
    __slots__ = ("text", "pos")

    def __init__(self, text: str, pos: Pos) -> None:
        self.text = text
        self.pos = pos


class TypeRef:
    __slots__ = ("kind", "enum")

    def __init__(self, kind: str, enum: Name | None = None) -> None:
        self.kind = kind  # "float" | "bool" | "enum"
        self.enum = enum


# ---- expressions -----------------------------------------------------------------------------


class Num:
    __slots__ = ("text", "pos")

    def __init__(self, text: str, pos: Pos) -> None:
        self.text = text
        self.pos = pos


class Bool:
    __slots__ = ("value", "pos")

    def __init__(self, value: bool, pos: Pos) -> None:
        self.value = value
        self.pos = pos


class Ref:
    """A name in an expression; ``args`` is a list for a call ``name(...)``, else None."""

    __slots__ = ("name", "args", "pos")

    def __init__(self, name: Name, args: list[Arg] | None, pos: Pos) -> None:
        self.name = name
        self.args = args
        self.pos = pos


class Prim:
    __slots__ = ("word", "pos")

    def __init__(self, word: str, pos: Pos) -> None:
        self.word = word  # state_time | option_time | action_done | conflict
        self.pos = pos


class Unary:
    __slots__ = ("op", "operand", "pos")

    def __init__(self, op: str, operand: Exp, pos: Pos) -> None:
        self.op = op  # "-" | "!"
        self.operand = operand
        self.pos = pos


class Binary:
    __slots__ = ("op", "left", "right", "pos")

    def __init__(self, op: str, left: Exp, right: Exp, pos: Pos) -> None:
        self.op = op
        self.left = left
        self.right = right
        self.pos = pos  # the operator


class Cond:
    __slots__ = ("cond", "then", "else_", "pos")

    def __init__(self, cond: Exp, then: Exp, else_: Exp, pos: Pos) -> None:
        self.cond = cond
        self.then = then
        self.else_ = else_
        self.pos = pos  # the `?`


Exp = Num | Bool | Ref | Prim | Unary | Binary | Cond


class Arg:
    __slots__ = ("name", "value")

    def __init__(self, name: Name, value: Exp) -> None:
        self.name = name
        self.value = value


# ---- options ---------------------------------------------------------------------------------


class Goto:
    __slots__ = ("target", "pos")

    def __init__(self, target: Name | None, pos: Pos) -> None:
        self.target = target  # None for `stay`
        self.pos = pos


class IfTree:
    __slots__ = ("cond", "then", "else_", "pos", "doc", "else_doc")

    def __init__(
        self,
        cond: Exp,
        then: Tree,
        else_: Tree | None,
        pos: Pos,
        doc: str | None = None,
        else_doc: str | None = None,
    ) -> None:
        self.cond = cond
        self.then = then
        self.else_ = else_  # None only in a common decision's last `if`
        self.pos = pos
        self.doc = doc
        self.else_doc = else_doc


Tree = Goto | IfTree


class Assign:
    __slots__ = ("target", "value")

    def __init__(self, target: Name, value: Exp) -> None:
        self.target = target
        self.value = value


class CallItem:
    __slots__ = ("callee", "kind", "args")

    def __init__(self, callee: Name, kind: str | None, args: list[Arg]) -> None:
        self.callee = callee
        self.kind = kind  # "option" | "behavior" | None
        self.args = args


ActionItem = Assign | CallItem


class Decision:
    __slots__ = ("tree", "leading_else", "pos", "doc")

    def __init__(self, tree: Tree, leading_else: bool, pos: Pos, doc: str | None = None) -> None:
        self.tree = tree
        self.leading_else = leading_else
        self.pos = pos
        self.doc = doc


class StateDecl:
    __slots__ = ("name", "initial", "target", "coop", "coop_number", "decision", "actions")

    def __init__(
        self,
        name: Name,
        initial: bool,
        target: bool,
        coop: str | None,
        coop_number: str | None,
        decision: Decision | None,
        actions: list[ActionItem],
    ) -> None:
        self.name = name
        self.initial = initial
        self.target = target
        self.coop = coop  # "capacity" | "synchronized"
        self.coop_number = coop_number
        self.decision = decision
        self.actions = actions


class ParamDecl:
    __slots__ = ("name", "type", "range", "measure", "doc")

    def __init__(
        self, name: Name, type: TypeRef, range: str | None, measure: str | None, doc: str | None
    ) -> None:
        self.name = name
        self.type = type
        self.range = range
        self.measure = measure
        self.doc = doc


class OptionDecl:
    __slots__ = ("name", "params", "common_decision", "common_action", "states", "doc")

    def __init__(
        self,
        name: Name,
        params: list[ParamDecl],
        common_decision: Tree | None,
        common_action: list[ActionItem] | None,
        states: list[StateDecl],
        doc: str | None,
    ) -> None:
        self.name = name
        self.params = params
        self.common_decision = common_decision
        self.common_action = common_action
        self.states = states
        self.doc = doc


# ---- namespaces and agents ------------------------------------------------------------------


class ConstDecl:
    __slots__ = ("name", "text", "negative", "measure", "doc")

    def __init__(
        self, name: Name, text: str, negative: bool, measure: str | None, doc: str | None
    ) -> None:
        self.name = name
        self.text = text
        self.negative = negative
        self.measure = measure
        self.doc = doc


class SymbolDecl:
    __slots__ = ("name", "kind", "type", "range", "measure", "params", "doc", "pos")

    def __init__(
        self,
        name: Name,
        kind: str,
        type: TypeRef,
        range: str | None,
        measure: str | None,
        params: list[ParamDecl] | None,
        doc: str | None,
        pos: Pos,
    ) -> None:
        self.name = name
        self.kind = kind  # input | output | internal
        self.type = type
        self.range = range
        self.measure = measure
        self.params = params
        self.doc = doc
        self.pos = pos  # the first token of the declaration


class EnumDecl:
    __slots__ = ("name", "internal", "values", "doc")

    def __init__(self, name: Name, internal: bool, values: list[Name], doc: str | None) -> None:
        self.name = name
        self.internal = internal
        self.values = values
        self.doc = doc


class BehaviorDecl:
    __slots__ = ("name", "params", "doc")

    def __init__(self, name: Name, params: list[ParamDecl], doc: str | None) -> None:
        self.name = name
        self.params = params
        self.doc = doc


NsItem = ConstDecl | SymbolDecl | EnumDecl | BehaviorDecl


class NamespaceDecl:
    __slots__ = ("name", "title", "items", "doc")

    def __init__(self, name: Name, title: str, items: list[NsItem], doc: str | None) -> None:
        self.name = name
        self.title = title
        self.items = items
        self.doc = doc


class AgentDecl:
    __slots__ = ("name", "title", "root", "doc")

    def __init__(self, name: Name, title: str, root: Name, doc: str | None) -> None:
        self.name = name
        self.title = title
        self.root = root
        self.doc = doc


class Include:
    __slots__ = ("path", "pos")

    def __init__(self, path: str, pos: Pos) -> None:
        self.path = path
        self.pos = pos


class File:
    """One parsed source file; ``body`` is None for a file holding only includes."""

    __slots__ = ("path", "header", "includes", "body", "end")

    def __init__(
        self,
        path: str,
        header: str | None,
        includes: list[Include],
        body: NamespaceDecl | OptionDecl | list[AgentDecl] | None,
        end: Pos = 0,
    ) -> None:
        self.path = path
        self.header = header
        self.includes = includes
        self.body = body
        self.end = end
