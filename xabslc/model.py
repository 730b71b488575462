"""The checked program: what the checker produces and codegen, docs and tools share.

Declarations are plain dataclasses. Names are always the *full* names the intermediate code
uses (``walk.speed``, ``chase_ball.stop.at``, ``color.red``). Every element keeps the source
span of its name so tools can point at it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import ClassVar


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
    platform: bool = False  # declared in a platform file (``xabslc/platform.py``)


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
    options: dict[str, Option] = field(default_factory=dict)  # declaration order
    agents: list[Agent] = field(default_factory=list)
    files: list[str] = field(default_factory=list)  # every source file, in the order read


# ---- typed expressions ---------------------------------------------------------------------
# Every node has a ``type`` and ``to_text()``, which gives source-like text with the fewest
# parentheses that keep its meaning (``a + b * c``, ``(a + b) * c``). ``level`` is the binding
# strength of LANGUAGE.md 4.1 (1 binds tightest).


class Expression:
    type: Type
    level: ClassVar[int] = 0

    def to_text(self) -> str:
        raise NotImplementedError

    def _wrapped(self, level: int) -> str:
        text = self.to_text()
        return f"({text})" if self.level > level else text


@dataclass
class Number(Expression):
    """A decimal literal; ``text`` as written, ``literal`` after folding unary minus."""

    text: str
    literal: str
    type: Type = DECIMAL

    def to_text(self) -> str:
        return self.text


@dataclass
class BooleanValue(Expression):
    value: bool
    type: Type = BOOLEAN

    def to_text(self) -> str:
        return "true" if self.value else "false"


@dataclass
class EnumValue(Expression):
    value: str  # full name: ``color.red``
    type: Type

    def to_text(self) -> str:
        return self.value


@dataclass
class ConstantRef(Expression):
    name: str
    text: str  # the constant's value text (``-07.5``)
    type: Type = DECIMAL

    def to_text(self) -> str:
        return self.name


@dataclass
class Argument:
    """``name = value`` in a call or a parameterised input."""

    parameter: str  # full name (``walk.speed``)
    short: str  # as written (``speed``)
    type: Type
    value: Expression
    span: Span | None = None

    def to_text(self) -> str:
        return f"{self.short} = {self.value.to_text()}"


@dataclass
class SymbolRef(Expression):
    """An input, output or internal symbol; inputs may carry arguments."""

    name: str
    kind: SymbolKind
    type: Type
    arguments: list[Argument] | None = None  # None when written without parentheses

    def to_text(self) -> str:
        if self.arguments is None:
            return self.name
        return f"{self.name}({', '.join(a.to_text() for a in self.arguments)})"


@dataclass
class ParameterRef(Expression):
    name: str  # full name: ``chase_ball.stop.at``
    short: str  # ``stop.at``
    type: Type

    def to_text(self) -> str:
        return f"@{self.short}"


@dataclass
class Query(Expression):
    """``state_time``, ``option_time`` (decimal), ``action_done``, ``conflict`` (boolean)."""

    word: str
    type: Type
    span: Span | None = None

    def to_text(self) -> str:
        return self.word


@dataclass
class Unary(Expression):
    op: str  # "-" (decimal) or "!" (boolean)
    operand: Expression
    type: Type
    level: ClassVar[int] = 1

    def to_text(self) -> str:
        inner = self.operand._wrapped(1)
        return f"{self.op} {inner}" if inner.startswith("-") else f"{self.op}{inner}"


_LEVELS = {"*": 2, "/": 2, "%": 2, "+": 3, "-": 3, "&&": 5, "||": 6}


@dataclass
class Binary(Expression):
    """Arithmetic (decimal) or comparison (boolean; operands decimal or one enumeration)."""

    op: str
    left: Expression
    right: Expression
    type: Type

    @property
    def level(self) -> int:  # type: ignore[override]
        return _LEVELS.get(self.op, 4)

    def to_text(self) -> str:
        level = self.level
        left_level = level if level in (2, 3) else level - 1  # arithmetic is left-associative
        right_level = level - 1
        return f"{self.left._wrapped(left_level)} {self.op} {self.right._wrapped(right_level)}"


@dataclass
class Logic(Expression):
    """``&&`` or ``||`` over two or more operands (nested same operators are flattened)."""

    op: str
    operands: list[Expression]
    type: Type = BOOLEAN

    @property
    def level(self) -> int:  # type: ignore[override]
        return _LEVELS[self.op]

    def to_text(self) -> str:
        return f" {self.op} ".join(o._wrapped(self.level) for o in self.operands)


@dataclass
class Conditional(Expression):
    condition: Expression
    then: Expression
    else_: Expression
    type: Type
    level: ClassVar[int] = 7

    def to_text(self) -> str:
        return f"{self.condition._wrapped(6)} ? {self.then._wrapped(6)} : {self.else_._wrapped(6)}"


# ---- options ---------------------------------------------------------------------------------


@dataclass
class Transition:
    """``goto state;`` or ``stay;`` (a transition to the current state)."""

    state: str
    span: Span | None = None
    stay: bool = False


@dataclass
class If:
    condition: Expression
    then: Decision
    else_: Decision | None  # None only at the end of a common decision
    doc: str | None = None
    else_doc: str | None = None
    span: Span | None = None


Decision = Transition | If


@dataclass
class Assignment:
    symbol: str
    kind: SymbolKind  # output or internal
    type: Type
    value: Expression
    span: Span | None = None


class CalleeKind(Enum):
    OPTION = "option"
    BEHAVIOR = "behavior"

    # Members are singletons, so identity hashing agrees with equality; Enum's own hash is
    # Python code, and the activation check hashes kinds for every call it follows.
    __hash__ = object.__hash__


@dataclass
class Call:
    """A subsequent option or basic behaviour, with arguments in the order written."""

    callee: str
    kind: CalleeKind
    arguments: list[Argument]
    span: Span | None = None


Action = Assignment | Call


@dataclass
class Coop:
    """A cooperation attribute: ``capacity N`` or ``synchronized [N]`` (number text as written)."""

    kind: str  # "capacity" | "synchronized"
    number: str | None


@dataclass
class State:
    name: str
    initial: bool
    target: bool
    coop: Coop | None
    decision: Decision | None  # the state's own tree (after its leading else); None: stays
    actions: list[Action]  # the state's own items (the option's common action comes first)
    span: Span | None = None
    leading_else: bool = False
    doc: str | None = None  # states take no doc comment in the language; for tools
    decision_doc: str | None = None  # a doc comment right after `decision {` (before `else`)


@dataclass
class Option:
    name: str
    parameters: list[Parameter]
    states: list[State]  # declaration order
    initial: str
    common_decision: If | None = None  # an if/else-if chain whose last else_ is None
    common_action: list[Action] = field(default_factory=list)
    doc: str | None = None
    span: Span | None = None
    file: str | None = None

    def state(self, name: str) -> State:
        return next(s for s in self.states if s.name == name)

    def decision_of(self, state: State) -> Decision:
        """The complete decision of ``state``: the common chain, then the state's own tree."""
        own = state.decision or Transition(state.name, state.span, stay=True)
        return _chain(self.common_decision, own) if self.common_decision else own

    def actions_of(self, state: State) -> list[Action]:
        """The common action items, then the state's own."""
        return [*self.common_action, *state.actions]


def _chain(node: Decision | None, tail: Decision) -> Decision:
    if node is None:
        return tail
    if isinstance(node, Transition):
        return node
    return If(
        node.condition, node.then, _chain(node.else_, tail), node.doc, node.else_doc, node.span
    )
