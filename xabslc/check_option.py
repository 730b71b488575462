"""Checking one option: states, decision trees, action blocks and typed expressions."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from . import model as m
from . import syntax as s
from .diagnostics import did_you_mean
from .numbers import negated_text

if TYPE_CHECKING:
    from .checker import Checker

_QUERY_TYPES = {
    "state_time": m.DECIMAL,
    "option_time": m.DECIMAL,
    "action_done": m.BOOLEAN,
    "conflict": m.BOOLEAN,
}
_ARITHMETIC = frozenset("+-*/%")
_RELATIONAL = frozenset(("<", "<=", ">", ">="))


def start(e: s.Exp) -> s.Pos:
    """The position of an expression's first token."""
    while isinstance(e, s.Binary | s.Cond):
        e = e.left if isinstance(e, s.Binary) else e.cond
    return e.pos


def end(e: s.Exp) -> s.Pos:
    """The offset just after an expression's last token (closing parentheses left out)."""
    while True:
        t = type(e)
        if t is s.Binary:
            e = e.right
        elif t is s.Cond:
            e = e.else_
        elif t is s.Unary:
            e = e.operand
        elif t is s.Ref:
            return e.pos + len(e.name.text)
        elif t is s.Num:
            return e.pos + len(e.text)
        elif t is s.Bool:
            return e.pos + (4 if e.value else 5)
        else:
            return e.pos + len(e.word)


def _shown(e: m.Expression, limit: int = 60) -> str:
    """An expression's text for a hint, shortened when long."""
    text = e.to_text()
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _type_word(t: m.Type) -> str:
    return f"a value of enumeration `{t.enum}`" if t.kind is m.Kind.ENUM else f"a {t.kind.value}"


class OptionChecker:
    def __init__(self, checker: Checker, decl: s.OptionDecl, option: m.Option) -> None:
        self.c = checker
        self.decl = decl
        self.option = option
        self.params = {p.short: p for p in option.parameters}
        self.state_names: set[str] = set()
        self.state = ""  # the state being checked, for `stay`
        self.readable = checker.readable()

    def error(self, message: str, pos: s.Pos, hint: str | None = None, length: int = 1) -> None:
        self.c.error(message, pos, hint, length)

    # ---- states --------------------------------------------------------------------------

    def run(self) -> None:
        decl, option = self.decl, self.option
        for st in decl.states:
            if st.name.text in self.state_names:
                self.c.name_error(f"state `{st.name.text}` is defined more than once", st.name)
            self.state_names.add(st.name.text)
        if decl.common_decision is not None:
            self.state = ""
            tree = self.tree(decl.common_decision, common=True)
            option.common_decision = tree if isinstance(tree, m.If) else None
        if decl.common_action is not None:
            option.common_action = self.actions(decl.common_action)
        seen: set[str] = set()
        for st in decl.states:
            if st.name.text in seen:
                continue
            seen.add(st.name.text)
            option.states.append(self.state_of(st))
        initials = [st for st in decl.states if st.initial]
        if not initials:
            self.c.name_error(
                f"option `{option.name}` has no initial state",
                decl.name,
                "mark one state `initial state ...`",
            )
        else:
            option.initial = initials[0].name.text
            for extra in initials[1:]:
                self.c.name_error(
                    f"option `{option.name}` has a second initial state `{extra.name.text}`",
                    extra.name,
                    f"`{option.initial}` is already the initial state",
                )

    def state_of(self, st: s.StateDecl) -> m.State:
        self.state = st.name.text
        decision: m.Decision | None = None
        leading_else = False
        if st.decision is not None:
            leading_else = st.decision.leading_else
            if leading_else and self.decl.common_decision is None:
                self.error(
                    "a decision starts with `else` but the option has no common decision",
                    st.decision.pos,
                    "remove the leading `else`",
                    8,
                )
            elif not leading_else and self.decl.common_decision is not None:
                self.c.warning(
                    "the decision does not start with `else` after the common decision",
                    st.decision.pos,
                    "begin it with `else`, continuing the common decision",
                )
            decision = self.tree(st.decision.tree, common=False)
        coop = m.Coop(st.coop, st.coop_number) if st.coop else None
        return m.State(
            st.name.text,
            st.initial,
            st.target,
            coop,
            decision,
            self.actions(st.actions),
            self.c.span(st.name.pos),
            leading_else,
            decision_doc=st.decision.doc if st.decision else None,
        )

    def tree(self, t: s.Tree, common: bool) -> m.Decision | None:
        if isinstance(t, s.Goto):
            if t.target is None:
                if common:
                    self.error(
                        "`stay` is not possible in a common decision",
                        t.pos,
                        "name the state: `goto <state>;`",
                        4,
                    )
                    return None
                return m.Transition(self.state, self.c.span(t.pos), stay=True)
            name = t.target.text
            if name not in self.state_names:
                hint = did_you_mean(name, self.state_names)
                if name in self.c.program.options:
                    hint = (
                        f"`{name}` is an option: `goto` names a state of this option; an option "
                        f"is called in a state's action block: `action {{ {name}(); }}`"
                    )
                self.c.name_error(
                    f"no state `{name}` in option `{self.option.name}`", t.target, hint
                )
                return None
            return m.Transition(name, self.c.span(t.target.pos))
        cond = self.typed(t.cond, m.BOOLEAN)
        then = self.tree(t.then, common)  # no `stay` anywhere in a common decision
        else_ = None if t.else_ is None else self.tree(t.else_, common)
        if cond is None or then is None or (t.else_ is not None and else_ is None):
            return None
        return m.If(cond, then, else_, t.doc, t.else_doc, self.c.span(t.pos))

    # ---- actions -------------------------------------------------------------------------

    def actions(self, items: list[s.ActionItem]) -> list[m.Action]:
        out: list[m.Action] = []
        for item in items:
            done = self.assignment(item) if isinstance(item, s.Assign) else self.call(item)
            if done is not None:
                out.append(done)
        return out

    def assignment(self, a: s.Assign) -> m.Assignment | None:
        name = a.target.text
        c = self.c
        symbol = c.outputs.get(name) or c.internals.get(name)
        if symbol is None:
            if name in c.inputs:
                hint = f"`{name}` is an input symbol; only output and internal symbols are set"
            elif name in c.program.constants:
                hint = f"`{name}` is a constant"
            elif name.startswith("@"):
                hint = "option parameters are set by the caller"
            else:
                hint = did_you_mean(name, [*c.outputs, *c.internals])
            known = name in c.inputs or name in c.program.constants or name.startswith("@")
            report = c.name_error if known else c.missing  # known: a real error in any case
            report(f"no matching symbol: no output or internal symbol `{name}`", a.target, hint)
            self.exp(a.value, None)  # report errors inside the value too
            return None
        value = self.typed(a.value, symbol.type)
        if value is None:
            return None
        return m.Assignment(name, symbol.kind, symbol.type, value, c.span(a.target.pos))

    def call(self, item: s.CallItem) -> m.Call | None:
        c = self.c
        name = item.callee.text
        option = c.program.options.get(name) if item.kind != "behavior" else None
        behavior = c.program.behaviors.get(name) if item.kind != "option" else None
        if option is not None and behavior is not None:
            c.name_error(
                f"multiple matching symbols: `{name}` is an option and a basic behaviour",
                item.callee,
                f"write `{name} option(...)` or `{name} behavior(...)`",
            )
            return None
        if option is None and behavior is None:
            what = {"option": "option", "behavior": "basic behaviour"}.get(
                item.kind or "", "option or basic behaviour"
            )
            pool = [*c.program.options, *c.program.behaviors]
            c.missing(f"no {what} `{name}`", item.callee, did_you_mean(name, pool))
            for arg in item.args:
                self.exp(arg.value, None)
            return None
        callee = option or behavior
        assert callee is not None
        args = self.arguments(item.args, callee.parameters, name)
        if args is None:
            return None
        kind = m.CalleeKind.OPTION if option is not None else m.CalleeKind.BEHAVIOR
        return m.Call(name, kind, args, c.span(item.callee.pos))

    def arguments(
        self, args: list[s.Arg], params: list[m.Parameter], owner: str
    ) -> list[m.Argument] | None:
        by_name: dict[str, m.Parameter] = {}
        for p in params:
            by_name[p.short] = p
            by_name[p.name] = p
        out: list[m.Argument] = []
        ok = True
        given: set[str] = set()
        for arg in args:
            p = by_name.get(arg.name.text)
            if p is None:
                shorts = [q.short for q in params]
                hint = did_you_mean(arg.name.text, shorts) or (
                    f"`{owner}` has the parameters {', '.join(shorts)}"
                    if shorts
                    else f"`{owner}` has no parameters"
                )
                self.c.name_error(f"`{owner}` has no parameter `{arg.name.text}`", arg.name, hint)
                self.exp(arg.value, None)
                ok = False
                continue
            if p.name in given:
                self.c.name_error(f"parameter `{p.short}` is set more than once", arg.name)
                ok = False
                continue
            given.add(p.name)
            value = self.typed(arg.value, p.type)
            if value is None:
                ok = False
                continue
            out.append(m.Argument(p.name, p.short, p.type, value, self.c.span(arg.name.pos)))
        return out if ok else None

    # ---- expressions ---------------------------------------------------------------------

    def typed(self, e: s.Exp, want: m.Type) -> m.Expression | None:
        """Check ``e`` where a value of type ``want`` is needed."""
        got = self.exp(e, want.enum)  # None unless an enumeration is wanted
        if got is None:
            return None
        if got.type is not want and got.type != want:
            if want.kind is m.Kind.ENUM and got.type.kind is m.Kind.ENUM:
                message = (
                    f"mismatching enumeration: expected a value of `{want.enum}`, "
                    f"found one of `{got.type.enum}`"
                )
            else:
                message = f"wrong type: expected {_type_word(want)}, found {_type_word(got.type)}"
            first = start(e)
            hint = f"`{_shown(got)}` is {_type_word(got.type)}"
            self.error(message, first, hint, max(1, end(e) - first))
            return None
        return got

    def exp(self, e: s.Exp, enum: str | None) -> m.Expression | None:
        """Check an expression; ``enum`` names the enumeration context (LANGUAGE.md 8.4)."""
        t = type(e)
        if t is s.Ref:
            return self.ref(e, enum)
        if t is s.Binary:
            return self.binary(e)
        if t is s.Num:
            if math.isinf(float(e.text)):
                self.error("number is too large", e.pos, length=len(e.text))
                return None
            return m.Number(e.text, e.text)
        if t is s.Bool:
            return m.BooleanValue(e.value)
        if t is s.Prim:
            return m.Query(e.word, _QUERY_TYPES[e.word], self.c.span(e.pos))
        if t is s.Unary:
            return self.unary(e)
        return self.conditional(e, enum)

    def unary(self, e: s.Unary) -> m.Expression | None:
        if e.op == "!":
            operand = self.typed(e.operand, m.BOOLEAN)
            return None if operand is None else m.Unary("!", operand, m.BOOLEAN)
        operand = self.typed(e.operand, m.DECIMAL)
        if isinstance(operand, m.Number):  # folded into the literal (INTERMEDIATE_CODE 4.4)
            text = f"- {operand.text}" if operand.text.startswith("-") else f"-{operand.text}"
            return m.Number(text, negated_text(operand.literal))
        return None if operand is None else m.Unary("-", operand, m.DECIMAL)

    def conditional(self, e: s.Cond, enum: str | None) -> m.Expression | None:
        cond = self.typed(e.cond, m.BOOLEAN)
        then = self.exp(e.then, enum)
        else_ = self.exp(e.else_, enum)
        if cond is None or then is None or else_ is None:
            return None
        if then.type != else_.type:
            self.error(
                f"the branches differ in type: {_type_word(then.type)} "
                f"and {_type_word(else_.type)}",
                start(e.else_),
                "both branches of `? :` must have the same type",
            )
            return None
        return m.Conditional(cond, then, else_, then.type)

    def binary(self, e: s.Binary) -> m.Expression | None:
        op = e.op
        if op in _ARITHMETIC or op in _RELATIONAL:
            left = self.typed(e.left, m.DECIMAL)
            right = self.typed(e.right, m.DECIMAL)
            if left is None or right is None:
                return None
            return m.Binary(op, left, right, m.DECIMAL if op in _ARITHMETIC else m.BOOLEAN)
        if op in ("&&", "||"):
            left = self.typed(e.left, m.BOOLEAN)
            right = self.typed(e.right, m.BOOLEAN)
            if left is None or right is None:
                return None
            operands: list[m.Expression] = []
            for o in (left, right):
                if isinstance(o, m.Logic) and o.op == op:
                    operands.extend(o.operands)
                else:
                    operands.append(o)
            return m.Logic(op, operands)
        # == and !=: the left operand decides, and opens an enumeration context on the right
        left = self.exp(e.left, None)
        if left is None:
            self.exp(e.right, None)
            return None
        if left.type.kind is m.Kind.BOOLEAN:
            self.error(
                f"type mismatch: `{op}` cannot compare boolean values",
                e.pos,
                "for booleans write `a && b`, `!a`, or `a ? b : !b`",
                2,
            )
            return None
        if type(left) is m.Conditional and left.type.kind is m.Kind.ENUM:
            self.error(  # the original compiler fails on this form
                f"a `? :` of enumeration values cannot be the left operand of `{op}`",
                start(e.left),
                "put an enumerated symbol on the left: `symbol == value`",
            )
            return None
        right = self.typed(e.right, left.type)
        if right is None:
            return None
        return m.Binary(op, left, right, m.BOOLEAN)

    def ref(self, e: s.Ref, enum: str | None) -> m.Expression | None:
        c = self.c
        name = e.name.text
        if name[0] == "@":
            p = self.params.get(name[1:]) or next(
                (q for q in self.option.parameters if q.name == name[1:]), None
            )
            if p is None:
                hint = did_you_mean(name, [f"@{q.short}" for q in self.option.parameters])
                c.name_error(
                    f"no matching symbol: option `{self.option.name}` has no parameter `{name}`",
                    e.name,
                    hint or "declare it at the top of the option: float @name;",
                )
                return None
            if e.args is not None:
                c.name_error(f"parameter `{name}` takes no arguments", e.name)
                return None
            return m.ParameterRef(p.name, p.short, p.type)
        hits = self.readable.get(name, ())
        value = c.values[enum].get(name) if enum is not None else None
        if value is not None and not hits:
            if e.args is not None:
                c.name_error(f"`{name}` takes no arguments", e.name)
                return None
            return m.EnumValue(value, c.enum_type(enum))
        if not hits:
            c.missing(f"no matching symbol `{name}`", e.name, self.unknown_hint(name, enum))
            for arg in e.args or []:
                self.exp(arg.value, None)
            return None
        if len(hits) > 1 or value is not None:
            kinds = [
                "a constant" if isinstance(h, m.Constant) else f"an {h.kind.value} symbol"
                for h in hits
            ]
            if value is not None:
                kinds.append(f"a value of enumeration `{enum}`")
            c.name_error(f"multiple matching symbols: `{name}` is {' and '.join(kinds)}", e.name)
            return None
        hit = hits[0]
        if isinstance(hit, m.Constant):
            got: m.Expression = m.ConstantRef(name, hit.text)
        else:
            got = m.SymbolRef(name, hit.kind, hit.type)
        if e.args is not None:
            if not isinstance(got, m.SymbolRef) or got.kind is not m.SymbolKind.INPUT:
                c.name_error(
                    f"`{name}` takes no arguments", e.name, "only input symbols take parameters"
                )
                return None
            args = self.arguments(e.args, c.inputs[name].parameters, name)
            if args is None:
                return None
            got.arguments = args
        return got

    def unknown_hint(self, name: str, enum: str | None) -> str | None:
        c = self.c
        if name in _QUERY_TYPES:
            return f"write a blank between `{name}` and `-`"
        owners = [e for e, values in c.values.items() if name in values]
        if owners:
            if enum is None:
                return (
                    f"`{name}` is a value of enumeration `{owners[0]}`; values are found only "
                    "where an enumeration is expected (put the symbol on the left of `==`)"
                )
            return f"`{name}` is a value of enumeration `{owners[0]}`, not of `{enum}`"
        pool = [*c.program.constants, *c.inputs, *c.outputs, *c.internals]
        if enum is not None:
            pool.extend(c.values[enum])
        return did_you_mean(name, pool)
