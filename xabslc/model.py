"""The checked program: what the checker produces and codegen, docs and tools share.

Declarations are plain dataclasses. Names are always the *full* names the intermediate code
uses (``walk.speed``, ``chase_ball.stop.at``, ``color.red``). Every element keeps the source
span of its name so tools can point at it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum


@dataclass(frozen=True)
class Span:
    """A place in a source file (1-based line and column)."""

    file: str
    line: int
    column: int


class Kind(Enum):
    """The three value types of XABSL."""

    DECIMAL = "decimal"
    BOOLEAN = "boolean"
    ENUM = "enum"


@dataclass(frozen=True)
class Type:
    kind: Kind
    enum: str | None = None  # the enumeration's name when kind is ENUM

    def __str__(self) -> str:
        return f"enum {self.enum}" if self.kind is Kind.ENUM else self.kind.value


DECIMAL = Type(Kind.DECIMAL)
BOOLEAN = Type(Kind.BOOLEAN)


@dataclass
class Enumeration:
    name: str
    values: list[str]  # full value names in declaration order (``color.red``)
    internal: bool
    doc: str | None = None
    span: Span | None = None
    namespace: str | None = None


@dataclass
class Parameter:
    """A parameter of a basic behaviour, an option or a parameterised input symbol."""

    name: str  # full name: ``walk.speed``, ``chase_ball.stop.at``
    short: str  # as written by callers: ``speed``, ``stop.at``
    type: Type
    range: str | None = None
    measure: str | None = None
    doc: str | None = None
    span: Span | None = None


class SymbolKind(Enum):
    INPUT = "input"
    OUTPUT = "output"
    INTERNAL = "internal"


@dataclass
class Symbol:
    name: str
    kind: SymbolKind
    type: Type
    parameters: list[Parameter] = field(default_factory=list)  # inputs only
    range: str | None = None
    measure: str | None = None
    doc: str | None = None
    span: Span | None = None
    namespace: str | None = None


@dataclass
class Constant:
    name: str
    text: str  # the value as written, with ``-`` prefixed when negated (``-07.5``)
    value: float
    measure: str | None = None
    doc: str | None = None
    span: Span | None = None
    namespace: str | None = None


@dataclass
class Behavior:
    name: str
    parameters: list[Parameter]
    doc: str | None = None
    span: Span | None = None
    namespace: str | None = None


@dataclass
class Namespace:
    name: str
    title: str
    holds_behaviors: bool
    doc: str | None = None
    span: Span | None = None


@dataclass
class Agent:
    name: str
    title: str
    root: str  # option name
    doc: str | None = None
    span: Span | None = None


@dataclass
class Program:
    """Everything a set of sources declares, checked.

    The declaration fields below are a stable interface for the runtime's replayer and the docs;
    options, states, decision trees and typed expressions are defined further down this module.
    ``symbols`` is a list because an input and an output may share a name.
    """

    title: str
    enumerations: dict[str, Enumeration] = field(default_factory=dict)
    symbols: list[Symbol] = field(default_factory=list)  # declaration order
    constants: dict[str, Constant] = field(default_factory=dict)
    behaviors: dict[str, Behavior] = field(default_factory=dict)
    namespaces: list[Namespace] = field(default_factory=list)
    options: dict = field(default_factory=dict)  # name -> Option (declaration order)
    agents: list[Agent] = field(default_factory=list)
    files: list[str] = field(default_factory=list)  # every source file, in the order read
