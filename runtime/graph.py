"""The option graph: intermediate code as plain data.

The reader produces it, the linker checks it against the host's registrations and the code
generator turns it into Python. Names are the full names of the intermediate code. Every node
keeps the line of its first token so later stages can point at the code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum


class Kind(Enum):
    """The three value types of XABSL."""

    DECIMAL = "decimal"
    BOOLEAN = "boolean"
    ENUM = "enumerated"


@dataclass(frozen=True)
class Type:
    kind: Kind
    enum: str | None = None  # the enumeration's name when kind is ENUM

    def __str__(self) -> str:
        return f"enumerated ({self.enum})" if self.kind is Kind.ENUM else self.kind.value

    @property
    def enumeration(self) -> str:
        """The enumeration's name (a type of kind ENUM has one)."""
        if self.enum is None:
            raise ValueError(f"type {self} names no enumeration")
        return self.enum


DECIMAL = Type(Kind.DECIMAL)
BOOLEAN = Type(Kind.BOOLEAN)


def enum_type(name: str) -> Type:
    return Type(Kind.ENUM, name)


# ---------------------------------------------------------------- expressions


@dataclass(frozen=True)
class Number:
    value: float
    line: int


@dataclass(frozen=True)
class BoolConst:
    value: bool
    line: int


@dataclass(frozen=True)
class EnumValue:
    element: str  # full element name, ``role.goalie``
    line: int


@dataclass(frozen=True)
class Arg:
    """One argument at a call site: ``d walk.speed`` followed by its value."""

    type: Type  # enum name is given in the code for enumerated arguments
    name: str
    value: Expr
    line: int


@dataclass(frozen=True)
class InputRef:
    """An input symbol read (``i name``); ``args`` as written at the reference."""

    kind: Kind
    name: str
    args: tuple[Arg, ...]
    line: int


@dataclass(frozen=True)
class SymbolRef:
    """An output or internal symbol read (``o name``)."""

    kind: Kind
    name: str
    line: int


@dataclass(frozen=True)
class ParamRef:
    """A parameter of the option containing the expression (``p option.param``)."""

    kind: Kind
    name: str
    line: int


@dataclass(frozen=True)
class StateTime:
    line: int


@dataclass(frozen=True)
class OptionTime:
    line: int


@dataclass(frozen=True)
class ActionDone:
    line: int


@dataclass(frozen=True)
class Conflict:
    line: int


@dataclass(frozen=True)
class Arith:
    op: str  # + - * / %
    left: Expr
    right: Expr
    line: int


@dataclass(frozen=True)
class Compare:
    """Decimal comparison; ``op`` is a Python operator (``==``, ``<=``...)."""

    op: str
    left: Expr
    right: Expr
    line: int


@dataclass(frozen=True)
class EnumEquals:
    left: Expr
    right: Expr
    line: int


@dataclass(frozen=True)
class Not:
    operand: Expr
    line: int


@dataclass(frozen=True)
class Logic:
    op: str  # "and" | "or"
    operands: tuple[Expr, ...]
    line: int


@dataclass(frozen=True)
class Ternary:
    kind: Kind
    condition: Expr
    then: Expr
    otherwise: Expr
    line: int


Expr = (
    Number
    | BoolConst
    | EnumValue
    | InputRef
    | SymbolRef
    | ParamRef
    | StateTime
    | OptionTime
    | ActionDone
    | Conflict
    | Arith
    | Compare
    | EnumEquals
    | Not
    | Logic
    | Ternary
)


# ---------------------------------------------------------------- statements and actions


@dataclass(frozen=True)
class Transition:
    state: str
    line: int


@dataclass(frozen=True)
class If:
    condition: Expr
    then: Statement
    otherwise: Statement
    line: int


Statement = Transition | If


@dataclass(frozen=True)
class Assignment:
    """``d x`` / ``b x`` / ``e x`` followed by the value: an output or internal symbol write."""

    kind: Kind
    symbol: str
    value: Expr
    line: int


@dataclass(frozen=True)
class Call:
    """A subsequent option (``o``) or basic behaviour (``a``) with the arguments written."""

    option: bool
    name: str
    args: tuple[Arg, ...]
    line: int


Action = Assignment | Call


# ---------------------------------------------------------------- structure


@dataclass(frozen=True)
class Declaration:
    """A typed name: an option parameter or an internal symbol."""

    type: Type
    name: str
    line: int


@dataclass
class State:
    name: str
    coop: str  # "n" normal, "c" capacity, "s" synchronized
    number: int  # capacity, or minimum for synchronized (0 when none was written)
    line: int
    target: bool = False
    actions: list[Action] = field(default_factory=list)
    decision: Statement | None = None


@dataclass
class Option:
    name: str
    params: list[Declaration]
    line: int
    states: list[State] = field(default_factory=list)
    initial: str = ""

    def state(self, name: str) -> State | None:
        return next((s for s in self.states if s.name == name), None)


@dataclass(frozen=True)
class EnumDecl:
    name: str
    elements: tuple[str, ...]  # full element names; internal enumerations number them 0..n-1
    line: int


@dataclass(frozen=True)
class AgentDecl:
    name: str
    root: str
    line: int


@dataclass
class Graph:
    title: str
    enumerations: list[EnumDecl]
    internals: list[Declaration]
    options: list[Option]
    agents: list[AgentDecl]
    source: str = "<code>"

    def option(self, name: str) -> Option | None:
        return next((o for o in self.options if o.name == name), None)
