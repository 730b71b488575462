"""Typed, context-directed reading of intermediate code (.dat) into an option graph.

The file is a stream of white-space separated tokens whose meaning depends on the context
(``d`` is a decimal assignment in an action list and a division inside a decimal expression).
Expressions and decision trees are read with an explicit stack, so deeply nested code cannot
exhaust Python's recursion; nesting beyond ``max_depth`` is rejected with a clean error.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable
from dataclasses import dataclass

from runtime.errors import CodeError
from runtime.files import MAX_CODE_BYTES, read_bounded
from runtime.graph import (
    BOOLEAN,
    DECIMAL,
    ActionDone,
    AgentDecl,
    Arg,
    Arith,
    Assignment,
    BoolConst,
    Call,
    Compare,
    Conflict,
    Declaration,
    EnumDecl,
    EnumEquals,
    EnumValue,
    Expr,
    Graph,
    If,
    InputRef,
    Kind,
    Logic,
    Not,
    Number,
    Option,
    OptionTime,
    ParamRef,
    State,
    Statement,
    StateTime,
    SymbolRef,
    Ternary,
    Transition,
    Type,
    enum_type,
)

HEADER = "// Intermediate code for the agents of "
MAX_DEPTH = 200
MAX_COUNT = 1_000_000
_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
_COUNT = re.compile(r"\d+")
_STATEMENT = "statement"  # a fourth reading context beside the three value kinds

_ARITH = {"+": "+", "-": "-", "*": "*", "d": "/", "%": "%"}
_COMPARE = {"=": "==", "n": "!=", "<": "<", "l": "<=", ">": ">", "g": ">="}


@dataclass
class _Frame:
    """A node whose children are still being read."""

    build: Callable[[list], object]
    kinds: list  # child contexts in order (fixed arity), or None for argument lists
    children: list
    arg_count: int = 0
    arg_heads: list | None = None  # (type, name, line) of each argument read so far


def read_code(text: str | bytes, source: str = "<code>", max_depth: int = MAX_DEPTH) -> Graph:
    """Read intermediate code; raise CodeError naming the line and token at fault."""
    if isinstance(text, bytes | bytearray):
        try:
            text = bytes(text).decode("utf-8")
        except UnicodeDecodeError as error:
            line = bytes(text).count(b"\n", 0, error.start) + 1
            raise CodeError(source, line, None, "the code is not UTF-8 text") from None
    if not isinstance(text, str):
        raise TypeError(f"intermediate code is text, not {type(text).__name__}")
    return _Reader(text, source, max_depth).graph()


def read_file(path: str | os.PathLike[str], max_depth: int = MAX_DEPTH) -> Graph:
    """Read a .dat file (a regular file of at most ``MAX_CODE_BYTES``, else FileError)."""
    return read_code(read_bounded(path, MAX_CODE_BYTES), os.fspath(path), max_depth)


class _Reader:
    def __init__(self, text: str, source: str, max_depth: int) -> None:
        self.source, self.max_depth = source, max_depth
        self.title = ""
        self.tokens: list[tuple[str, int]] = []
        lines = text.split("\n")
        leading = True
        for number, line in enumerate(lines, start=1):
            stripped = line.strip()
            if leading and (not stripped or stripped.startswith("//")):
                if stripped.startswith(HEADER.strip()) and not self.title:
                    self.title = line.rstrip("\r\n")[len(HEADER) :].strip()
                continue
            leading = False
            self.tokens.extend((token, number) for token in line.split())
        self.pos = 0

    # ------------------------------------------------------------ tokens

    def fail(self, message: str, back: int = 1) -> CodeError:
        index = self.pos - back
        if 0 <= index < len(self.tokens):
            token, line = self.tokens[index]
            return CodeError(self.source, line, token, message)
        line = self.tokens[-1][1] if self.tokens else 1
        return CodeError(self.source, line, None, message)

    def next(self, what: str) -> tuple[str, int]:
        if self.pos >= len(self.tokens):
            self.pos += 1
            raise self.fail(f"code ends where {what} was expected")
        token = self.tokens[self.pos]
        self.pos += 1
        return token

    def name(self, what: str) -> tuple[str, int]:
        return self.next(what)

    def count(self, what: str) -> int:
        token, _ = self.next(what)
        if not _COUNT.fullmatch(token) or int(token) > MAX_COUNT:
            raise self.fail(f"expected {what} (a count up to {MAX_COUNT})")
        return int(token)

    def number(self, what: str) -> float:
        token, _ = self.next(what)
        if not _NUMBER.fullmatch(token):
            raise self.fail(f"expected {what}")
        value = float(token)
        if not math.isfinite(value):
            raise self.fail(f"{what} is out of range")
        return value

    def typed(self, what: str) -> tuple[Type, str, int]:
        """``d name`` / ``b name`` / ``e enum name``."""
        token, line = self.next(what)
        if token == "d":
            return DECIMAL, self.name(f"the name of {what}")[0], line
        if token == "b":
            return BOOLEAN, self.name(f"the name of {what}")[0], line
        if token == "e":
            enum = self.name(f"the enumeration of {what}")[0]
            return enum_type(enum), self.name(f"the name of {what}")[0], line
        raise self.fail(f"expected d, b or e introducing {what}")

    # ------------------------------------------------------------ file layout

    def graph(self) -> Graph:
        enumerations = []
        for _ in range(self.count("the number of internal enumerations")):
            name, line = self.name("an enumeration name")
            size = self.count(f"the number of elements of enumeration {name}")
            elements = tuple(self.name(f"an element of {name}")[0] for _ in range(size))
            if len(set(elements)) != len(elements):
                raise self.fail(f"enumeration {name} lists an element twice")
            enumerations.append(EnumDecl(name, elements, line))
        internals = []
        for _ in range(self.count("the number of internal symbols")):
            type_, name, line = self.typed("an internal symbol")
            internals.append(Declaration(type_, name, line))
        options: list[Option] = []
        option_names: set[str] = set()
        for _ in range(self.count("the number of options")):
            name, line = self.name("an option name")
            if name in option_names:
                raise self.fail(f"option {name} is declared twice")
            option_names.add(name)
            params = []
            for _ in range(self.count(f"the number of parameters of option {name}")):
                type_, pname, pline = self.typed(f"a parameter of option {name}")
                params.append(Declaration(type_, pname, pline))
            options.append(Option(name, params, line))
        for option in options:
            self.option_body(option)
        agents: list[AgentDecl] = []
        agent_names: set[str] = set()
        count = self.count("the number of agents")
        if count == 0:
            raise self.fail("the code declares no agent")
        for _ in range(count):
            name, line = self.name("an agent name")
            if name in agent_names:
                raise self.fail(f"agent {name} is declared twice")
            agent_names.add(name)
            root, _ = self.name(f"the root option of agent {name}")
            if root not in option_names:
                raise self.fail(f"agent {name} names unknown option {root}")
            agents.append(AgentDecl(name, root, line))
        if self.pos < len(self.tokens):
            self.pos += 1
            raise self.fail("unexpected token after the agent list")
        return Graph(self.title, enumerations, internals, options, agents, self.source)

    def option_body(self, option: Option) -> None:
        size = self.count(f"the number of states of option {option.name}")
        if size == 0:
            raise self.fail(f"option {option.name} has no states")
        names: set[str] = set()
        for _ in range(size):
            name, line = self.name(f"a state name of option {option.name}")
            if name in names:
                raise self.fail(f"state {name} appears twice in option {option.name}")
            names.add(name)
            marker, _ = self.next(f"the cooperation marker of state {name}")
            number = 0
            if marker in ("c", "s"):
                number = self.count(f"the number of cooperative state {name}")
            elif marker != "n":
                raise self.fail(f"expected n, c or s after state {name}")
            option.states.append(State(name, marker, number, line))
        option.initial, _ = self.name(f"the initial state of option {option.name}")
        if option.initial not in names:
            raise self.fail(f"initial state {option.initial} is not a state of {option.name}")
        for state in option.states:
            where = f"state {state.name} of option {option.name}"
            flag, _ = self.next(f"the target flag of {where}")
            if flag not in ("0", "1"):
                raise self.fail(f"expected target flag 0 or 1 of {where}")
            state.target = flag == "1"
            for _ in range(self.count(f"the number of actions of {where}")):
                state.actions.append(self.action(where))
            state.decision = self.tree(_STATEMENT)
            self.check_targets(option, state, names)

    def check_targets(self, option: Option, state: State, names: set[str]) -> None:
        pending: list[Statement] = [state.decision]
        while pending:
            node = pending.pop()
            if isinstance(node, If):
                pending += [node.then, node.otherwise]
            elif node.state not in names:
                raise CodeError(
                    self.source,
                    node.line,
                    node.state,
                    f"transition of state {state.name} to a state option {option.name} lacks",
                )

    def action(self, where: str) -> Assignment | Call:
        token, line = self.next(f"an action of {where}")
        if token in ("o", "a"):
            name, _ = self.name("a behaviour name")
            return Call(token == "o", name, self.args(f"the call of {name}"), line)
        kind = {"d": Kind.DECIMAL, "b": Kind.BOOLEAN, "e": Kind.ENUM}.get(token)
        if kind is None:
            raise self.fail(f"expected an action (d, b, e, o or a) of {where}")
        symbol, _ = self.name("the symbol of an assignment")
        return Assignment(kind, symbol, self.tree(kind), line)

    def args(self, what: str) -> tuple[Arg, ...]:
        result = []
        for _ in range(self.count(f"the argument count of {what}")):
            type_, name, line = self.typed(f"an argument of {what}")
            result.append(Arg(type_, name, self.tree(type_.kind), line))
        return tuple(result)

    # ------------------------------------------------------------ expressions and decisions

    def tree(self, context: object) -> Expr | Statement:
        """Read one expression or statement without recursion."""
        stack: list[_Frame] = []
        while True:
            item = self.item(context)
            if isinstance(item, _Frame):
                if len(stack) >= self.max_depth:
                    raise self.fail(f"code nested deeper than {self.max_depth} levels")
                stack.append(item)
            elif not stack:
                return item
            else:
                stack[-1].children.append(item)
            while True:  # the next child to read, finishing every complete frame on the way
                top = stack[-1]
                context = self.next_context(top)
                if context is not None:
                    break
                stack.pop()
                done = top.build(top.children)
                if not stack:
                    return done
                stack[-1].children.append(done)

    def has_more(self, frame: _Frame) -> bool:
        if frame.kinds is not None:
            return len(frame.children) < len(frame.kinds)
        return len(frame.children) < frame.arg_count

    def next_context(self, frame: _Frame) -> object:
        if not self.has_more(frame):
            return None
        if frame.kinds is not None:
            return frame.kinds[len(frame.children)]
        type_, name, line = self.typed("an argument of an input symbol")
        frame.arg_heads.append((type_, name, line))
        return type_.kind

    def item(self, context: object) -> Expr | Statement | _Frame:
        token, line = self.next("an expression" if context is not _STATEMENT else "a decision")
        if context is _STATEMENT:
            if token == "t":
                return Transition(self.name("a state name")[0], line)
            if token == "i":
                return _Frame(
                    lambda c: If(c[0], c[1], c[2], line),
                    [Kind.BOOLEAN, _STATEMENT, _STATEMENT],
                    [],
                )
            raise self.fail("expected a decision (t or i)")
        kind: Kind = context  # type: ignore[assignment]
        if token == "i":
            name, _ = self.name("an input symbol name")
            frame = _Frame(None, None, [], self.count(f"the argument count of {name}"), [])
            frame.build = lambda c, f=frame: InputRef(
                kind,
                name,
                tuple(
                    Arg(t, n, v, ln) for (t, n, ln), v in zip(f.arg_heads, f.children, strict=True)
                ),
                line,
            )
            return frame
        if token == "o":
            return SymbolRef(kind, self.name("a symbol name")[0], line)
        if token == "p":
            return ParamRef(kind, self.name("a parameter name")[0], line)
        if token == "q":
            return _Frame(
                lambda c: Ternary(kind, c[0], c[1], c[2], line), [Kind.BOOLEAN, kind, kind], []
            )
        if kind is Kind.DECIMAL:
            if token in ("v", "c"):
                return Number(self.number("a decimal number"), line)
            if token in _ARITH:
                op = _ARITH[token]
                return _Frame(lambda c: Arith(op, c[0], c[1], line), [kind, kind], [])
            if token == "s":
                return StateTime(line)
            if token == "t":
                return OptionTime(line)
        elif kind is Kind.BOOLEAN:
            if token == "v":
                value, _ = self.next("true or false")
                if value not in ("true", "false"):
                    raise self.fail("expected true or false")
                return BoolConst(value == "true", line)
            if token in ("&", "|"):
                op = "and" if token == "&" else "or"
                size = self.count("the operand count")
                if size == 0:
                    raise self.fail("expected at least one operand")
                return _Frame(lambda c: Logic(op, tuple(c), line), [kind] * size, [])
            if token == "!":
                return _Frame(lambda c: Not(c[0], line), [kind], [])
            if token in _COMPARE:
                op = _COMPARE[token]
                return _Frame(
                    lambda c: Compare(op, c[0], c[1], line), [Kind.DECIMAL, Kind.DECIMAL], []
                )
            if token == "c":
                return _Frame(lambda c: EnumEquals(c[0], c[1], line), [Kind.ENUM, Kind.ENUM], [])
            if token == "t":
                return ActionDone(line)
            if token == "x":
                return Conflict(line)
        elif token == "v":
            return EnumValue(self.name("an enumeration element")[0], line)
        raise self.fail(f"unknown item in a {kind.value} expression")
