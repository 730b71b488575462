"""The checked program as intermediate code, byte for byte as the original writes it."""

from __future__ import annotations

from . import model as m
from .numbers import literal_text


def _order(name: str) -> str:
    return name.lower()


def _param_line(p: m.Parameter | m.Argument | m.Symbol, name: str) -> str:
    t = p.type
    if t.kind is m.Kind.ENUM:
        return f"e {t.enum} {name}"
    return f"{'d' if t.kind is m.Kind.DECIMAL else 'b'} {name}"


class _Writer:
    def __init__(self) -> None:
        self.lines: list[str] = []
        self.out = self.lines.append

    def exp(self, e: m.Expression) -> None:
        out = self.out
        if type(e) is m.SymbolRef:
            if e.kind is m.SymbolKind.INPUT:
                out(f"i {e.name}")
                self.arguments(e.arguments or [])
            else:
                out(f"o {e.name}")
        elif type(e) is m.Number:
            out(f"v {literal_text(e.literal)}")
        elif type(e) is m.Logic:
            out(f"{'&' if e.op == '&&' else '|'} {len(e.operands)}")
            for o in e.operands:
                self.exp(o)
        elif type(e) is m.Binary:
            if e.left.type.kind is m.Kind.ENUM:
                if e.op == "!=":
                    out("!")
                out("c")
            else:
                out(_BINARY[e.op])
            self.exp(e.left)
            self.exp(e.right)
        elif type(e) is m.ParameterRef:
            out(f"p {e.name}")
        elif type(e) is m.ConstantRef:
            out(f"c {e.text}")
        elif type(e) is m.EnumValue:
            out(f"v {e.value} ")
        elif type(e) is m.BooleanValue:
            out("v true" if e.value else "v false")
        elif type(e) is m.Query:
            out(_QUERY[e.word])
        elif type(e) is m.Unary:
            if e.op == "!":
                out("!")
            else:
                out("-")
                out("v 0")
            self.exp(e.operand)
        elif type(e) is m.Conditional:
            out("q")
            self.exp(e.condition)
            self.exp(e.then)
            self.exp(e.else_)
        else:  # pragma: no cover - every model expression is handled above
            raise TypeError(f"cannot write {type(e).__name__}")

    def arguments(self, args: list[m.Argument]) -> None:
        self.out(str(len(args)))
        for a in args:
            self.out(_param_line(a, a.parameter))
            self.exp(a.value)

    def action(self, a: m.Action) -> None:
        if isinstance(a, m.Assignment):
            self.out(f"{_TYPE_LETTER[a.type.kind]} {a.symbol}")
            self.exp(a.value)
        else:
            self.out(f"{'o' if a.kind is m.CalleeKind.OPTION else 'a'} {a.callee}")
            self.arguments(a.arguments)

    def decision(self, d: m.Decision | None) -> None:
        """A decision tree; a ``None`` else-part (the end of a common decision) writes nothing."""
        while isinstance(d, m.If):
            self.out("i")
            self.exp(d.condition)
            self.decision(d.then)
            d = d.else_
        if d is not None:
            self.out(f"t {d.state}")

    def common_prefix(self, o: m.Option) -> list[str]:
        """The lines of the common decision, which every state's decision continues (3.4)."""
        if o.common_decision is None:
            return []
        start = len(self.lines)
        self.decision(o.common_decision)
        prefix = self.lines[start:]
        del self.lines[start:]
        return prefix

    def option(self, o: m.Option) -> None:
        out = self.out
        out(str(len(o.states)))
        for st in o.states:
            if st.coop is None:
                out(f"{st.name} n")
            elif st.coop.kind == "capacity":
                out(f"{st.name} c {st.coop.number}")
            else:
                out(f"{st.name} s {st.coop.number or '0'}")
        out("")
        out(o.initial)
        prefix = self.common_prefix(o)
        for st in o.states:
            out("1" if st.target else "0")
            actions = o.actions_of(st)
            out(str(len(actions)))
            for a in actions:
                self.action(a)
            self.lines.extend(prefix)  # == decision_of(st), with the common chain rendered once
            self.decision(st.decision or m.Transition(st.name))
        out("")
        out("")
        out("")


_BINARY = {
    "+": "+",
    "-": "-",
    "*": "*",
    "/": "d",
    "%": "%",
    "==": "=",
    "!=": "n",
    "<": "<",
    "<=": "l",
    ">": ">",
    ">=": "g",
}
_QUERY = {"state_time": "s", "option_time": "t", "action_done": "t", "conflict": "x"}
_TYPE_LETTER = {m.Kind.DECIMAL: "d", m.Kind.BOOLEAN: "b", m.Kind.ENUM: "e"}


def generate(program: m.Program) -> str:
    """The intermediate code of a checked, error-free program (CRLF line ends)."""
    w = _Writer()
    out = w.out
    out(f"// Intermediate code for the agents of {program.title}")
    out("")
    enums = sorted(
        (e for e in program.enumerations.values() if e.internal), key=lambda e: _order(e.name)
    )
    out(str(len(enums)))
    for e in enums:
        out(" ".join([e.name, str(len(e.values)), *e.values]))
    internals = sorted(
        (s for s in program.symbols if s.kind is m.SymbolKind.INTERNAL),
        key=lambda s: _order(s.name),
    )
    out(str(len(internals)))
    for s in internals:
        out(
            _param_line(s, s.name)
            if s.type.kind is not m.Kind.ENUM
            else f"e {s.type.enum} {s.name}"
        )
    out("")
    options = sorted(program.options.values(), key=lambda o: _order(o.name))
    out(str(len(options)))
    for o in options:
        out(
            " ".join(
                [o.name, str(len(o.parameters)), *(_param_line(p, p.name) for p in o.parameters)]
            )
        )
    out("")
    for o in options:
        w.option(o)
    out(str(len(program.agents)))
    out(" ".join(f"{a.name} {a.root}" for a in program.agents))
    return "\r\n".join(w.lines) + "\r\n"
