"""Syntax objects: what one source file says, before names and types are checked.

Positions are character offsets within the file (the file itself is on :class:`File`); the
checker turns them into lines and columns only where a span or a diagnostic needs them.
"""

from __future__ import annotations

from dataclasses import dataclass

Pos = int


@dataclass
class Name:
    text: str
    pos: Pos


@dataclass
class TypeRef:
    kind: str  # "float" | "bool" | "enum"
    enum: Name | None = None


# ---- expressions -----------------------------------------------------------------------------


@dataclass
class Num:
    text: str
    pos: Pos


@dataclass
class Bool:
    value: bool
    pos: Pos


@dataclass
class Ref:
    """A name in an expression; ``args`` is a list for a call ``name(...)``, else None."""

    name: Name
    args: list[Arg] | None
    pos: Pos


@dataclass
class Prim:
    word: str  # state_time | option_time | action_done | conflict
    pos: Pos


@dataclass
class Unary:
    op: str  # "-" | "!"
    operand: Exp
    pos: Pos


@dataclass
class Binary:
    op: str
    left: Exp
    right: Exp
    pos: Pos  # the operator


@dataclass
class Cond:
    cond: Exp
    then: Exp
    else_: Exp
    pos: Pos  # the `?`


Exp = Num | Bool | Ref | Prim | Unary | Binary | Cond


@dataclass
class Arg:
    name: Name
    value: Exp


# ---- options ---------------------------------------------------------------------------------


@dataclass
class Goto:
    target: Name | None  # None for `stay`
    pos: Pos


@dataclass
class IfTree:
    cond: Exp
    then: Tree
    else_: Tree | None  # None only in a common decision's last `if`
    pos: Pos
    doc: str | None = None
    else_doc: str | None = None


Tree = Goto | IfTree


@dataclass
class Assign:
    target: Name
    value: Exp


@dataclass
class CallItem:
    callee: Name
    kind: str | None  # "option" | "behavior" | None
    args: list[Arg]


ActionItem = Assign | CallItem


@dataclass
class Decision:
    tree: Tree
    leading_else: bool
    pos: Pos
    doc: str | None = None


@dataclass
class StateDecl:
    name: Name
    initial: bool
    target: bool
    coop: str | None  # "capacity" | "synchronized"
    coop_number: str | None
    decision: Decision | None
    actions: list[ActionItem]


@dataclass
class ParamDecl:
    name: Name
    type: TypeRef
    range: str | None
    measure: str | None
    doc: str | None


@dataclass
class OptionDecl:
    name: Name
    params: list[ParamDecl]
    common_decision: Tree | None
    common_action: list[ActionItem] | None
    states: list[StateDecl]
    doc: str | None


# ---- namespaces and agents ------------------------------------------------------------------


@dataclass
class ConstDecl:
    name: Name
    text: str
    negative: bool
    measure: str | None
    doc: str | None


@dataclass
class SymbolDecl:
    name: Name
    kind: str  # input | output | internal
    type: TypeRef
    range: str | None
    measure: str | None
    params: list[ParamDecl] | None
    doc: str | None
    pos: Pos  # the first token of the declaration


@dataclass
class EnumDecl:
    name: Name
    internal: bool
    values: list[Name]
    doc: str | None


@dataclass
class BehaviorDecl:
    name: Name
    params: list[ParamDecl]
    doc: str | None


NsItem = ConstDecl | SymbolDecl | EnumDecl | BehaviorDecl


@dataclass
class NamespaceDecl:
    name: Name
    title: str
    items: list[NsItem]
    doc: str | None


@dataclass
class AgentDecl:
    name: Name
    title: str
    root: Name
    doc: str | None


@dataclass
class Include:
    path: str
    pos: Pos


@dataclass
class File:
    """One parsed source file; ``body`` is None for a file holding only includes."""

    path: str
    header: str | None
    includes: list[Include]
    body: NamespaceDecl | OptionDecl | list[AgentDecl] | None
    end: Pos = 0
