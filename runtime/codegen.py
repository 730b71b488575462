"""Option graph to Python source, for speed.

The source is built only from numbers the reader parsed (printed with ``repr`` of a finite float)
and from indices into the linker's tables (``IV[3]``, ``F2``, ``P0[1]``); no name or other text of
the intermediate code ever reaches it. Each option becomes two functions: ``X<i>(now, cy)`` and
the traced ``T<i>(now, cy, d)`` that also records the activation tree; on request a third,
the explained ``E<i>(now, cy, d)``, records besides which branch of each decision fired (an index
into :attr:`Generated.branches`) and every input symbol read. Deep expressions and
decision trees are split into helper functions so the generated code stays within the limits
of Python's compiler. The namespace entries a function reads that never change after loading
(the value lists, records, parameter lists, host functions) are bound as its keyword-only
defaults, so reading them is a local read; the trace list ``TR``, swapped every traced cycle,
and the option functions stay global.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Any

from runtime.graph import (
    ActionDone,
    Arg,
    Arith,
    Assignment,
    BoolConst,
    Call,
    Compare,
    Conflict,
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
)
from runtime.host import Host, Param, default_value
from runtime.linker import InputSlot, Slot, Tables

HOIST_EXPR = 24  # expression nesting that moves a sub-expression into a helper function
HOIST_STMT = 12  # decision nesting that moves a sub-tree into a helper function
DISPATCH_CHAIN = 16  # states tested one after the other; more are split by bisection on `s`
_KIND_ORDER = {Kind.DECIMAL: 0, Kind.BOOLEAN: 1, Kind.ENUM: 2}
# namespace names fixed once the engine is loaded (not TR, not the option functions)
_BOUND_NAME = re.compile(
    r"(?<![\w.])(IV|OV|BN|_twice|_mod|_div|_perm|_done|_ic|_rd|(?:BF|EV|EN|[RPBCFSG])\d+)\b"
)


@dataclass
class CoopInfo:
    index: int
    option: int
    state: int
    kind: str  # "capacity" | "synchronized"
    number: int


@dataclass(frozen=True)
class Branch:
    """One leaf of a state's decision tree: where the decision of ``state`` can end.

    ``leaf`` counts the state's leaves depth first (``then`` before ``else``), the order in
    which the compiler writes them; ``line`` is the transition's line in the intermediate code.
    """

    option: str
    state: str
    leaf: int
    target: str
    line: int


@dataclass
class Generated:
    source: str  # the untraced functions X<i>
    sites: list[tuple[str, str]]  # (option, state) of each modulo, for its runtime error
    coop: list[CoopInfo]
    option_params: list[list[Param]]
    branches: list[Branch] = field(default_factory=list)  # every decision leaf, by index
    branch_targets: list[int] = field(default_factory=list)  # state index of each branch
    generator: _Generator | None = field(default=None, repr=False)
    _traced: str | None = field(default=None, repr=False)
    _explained: str | None = field(default=None, repr=False)

    def traced_source(self) -> str:
        """The traced functions T<i>, generated on first request."""
        if self._traced is None:
            assert self.generator is not None  # kept until the traced source is made
            self._traced = self.generator.run(traced=True)
        return self._traced

    def explained_source(self) -> str:
        """The explained functions E<i>, generated on first request."""
        if self._explained is None:
            assert self.generator is not None  # kept until the explained source is made
            self._explained = self.generator.run(traced=True, explained=True)
        return self._explained


@dataclass
class _Ctx:
    option: int
    graph_option: Option
    state: State
    state_index: int
    coop: int | None  # coop index of the state, when cooperative
    sub_options: tuple[int, ...]  # options called by the state's actions (for action_done)
    traced: bool
    explained: bool = False  # traced, and recording branches and input reads
    local: bool = True  # inside the option's function, where ``r`` and ``st_`` exist


def generate(graph: Graph, host: Host, tables: Tables) -> Generated:
    return _Generator(graph, host, tables).generated()


def grouped(params: tuple[Param, ...] | list[Param]) -> list[int]:
    """Indices of the declared parameters in assignment order: decimal, boolean, enumerated."""
    return sorted(range(len(params)), key=lambda i: _KIND_ORDER[params[i].type.kind])


class _Generator:
    def __init__(self, graph: Graph, host: Host, tables: Tables) -> None:
        self.graph, self.host, self.t = graph, host, tables
        self.lines: list[str] = []
        self.helpers: list[list[str]] = []
        self.helper_count = 0
        self.sites: list[tuple[str, str]] = []
        self.index = {o.name: i for i, o in enumerate(graph.options)}
        self.coop: list[CoopInfo] = []
        self.coop_of: dict[tuple[int, int], int] = {}
        for i, option in enumerate(graph.options):
            for s, state in enumerate(option.states):
                if state.coop != "n":
                    kind = "capacity" if state.coop == "c" else "synchronized"
                    self.coop_of[(i, s)] = len(self.coop)
                    self.coop.append(CoopInfo(len(self.coop), i, s, kind, state.number))
        self.branches: list[Branch] = []
        self.first_branch: dict[tuple[int, int], int] = {}  # (option, state) -> its first leaf
        self.branch_targets: list[int] = []  # the state index each branch goes to
        for i, option in enumerate(graph.options):
            names = {st.name: k for k, st in enumerate(option.states)}
            for s, state in enumerate(option.states):
                self.first_branch[(i, s)] = len(self.branches)
                assert state.decision is not None  # the reader gives every state its decision
                for leaf, node in enumerate(_leaves(state.decision)):
                    self.branches.append(
                        Branch(option.name, state.name, leaf, node.state, node.line)
                    )
                    self.branch_targets.append(names[node.state])
        self.next_branch = 0
        self.explained = False
        self.option_params: list[list[Param]] = []
        for option in graph.options:
            params = []
            for decl in option.params:
                if decl.type.kind is Kind.ENUM and decl.type.enum not in tables.enums:
                    self.t.problem(
                        "enum",
                        decl.type.enumeration,
                        f"enumeration {decl.type.enum}: type of parameter {decl.name} of "
                        f"option {option.name}, not registered",
                    )
                params.append(Param(decl.name, decl.type))
            self.option_params.append(params)

    # ------------------------------------------------------------ top level

    def generated(self) -> Generated:
        source = self.run(traced=False)
        return Generated(
            source,
            self.sites,
            self.coop,
            self.option_params,
            self.branches,
            self.branch_targets,
            self,
        )

    def run(self, traced: bool, explained: bool = False) -> str:
        """The source of every option's function, untraced, traced or explained."""
        self.lines, self.helpers = [], []
        self.explained = explained
        for i, option in enumerate(self.graph.options):
            self.option_function(i, option, traced)
        for helper in self.helpers:
            self.lines += helper
        return "\n".join(_bind_fixed_names(self.lines)) + "\n"

    def option_function(self, i: int, option: Option, traced: bool) -> None:
        out = self.lines
        names = {s.name: k for k, s in enumerate(option.states)}
        initial = names[option.initial]
        prefix = "E" if self.explained else "T"
        head = f"def {prefix}{i}(now, cy, d):" if traced else f"def X{i}(now, cy):"
        out += [head, f"    r = R{i}", "    t = r.stamp", "    if t != cy - 1:"]
        out += ["        if t == cy:", f"            return _twice({i})", "        r.t0 = now"]
        out += [f"        r.st = {initial}", "        r.st0 = now", "    r.prev = t"]
        out += ["    r.stamp = cy", "    s = r.st"]
        decisions = []
        for s, state in enumerate(option.states):
            start = len(out)
            ctx = self.context(i, option, s, state, traced)
            if _uses_state_time([state.decision]):
                out.append("        st_ = now - r.st0")
            coop = self.coop_of.get((i, s))
            if coop is not None and state.coop == "c":
                out.append(f"        C{coop}.update_conflict()")
            self.next_branch = self.first_branch[(i, s)]
            decision = state.decision
            assert decision is not None  # the reader gives every state its decision
            self.decision(decision, ctx, names, "        ")
            if ctx.explained:
                out.append("        n = BN[b_]")
            keyword = "if"  # only the check of the decided state runs
            for target in sorted(self.targets(decision, names)):
                target_coop = self.coop_of.get((i, target))
                if target_coop is None:
                    continue
                out.append(f"        {keyword} n == {target}:")
                keyword = "elif"
                if target == s:
                    out.append(f"            C{target_coop}.check()")
                else:
                    out.append(f"            if not C{target_coop}.check():")
                    out.append(f"                n = {s}")
            out += [f"        if n != {s}:", "            r.st = s = n", "            r.st0 = now"]
            decisions.append((s, out[start:]))
            del out[start:]
        out += _dispatch(decisions, "    ")
        if traced:
            params = ", ".join(
                self.host_form(f"P{i}[{k}]", p.type) if self.explained else f"P{i}[{k}]"
                for k, p in enumerate(self.option_params[i])
            )
            params = f"({params},)" if option.params else "()"
            branch = ", b_" if self.explained else ""
            out.append(f"    TR.append((d, {i}, {params}, s, now - r.st0, now - r.t0{branch}))")
        actions_present = [s for s, state in enumerate(option.states) if state.actions]
        if actions_present:
            if _uses_state_time([a for s in option.states for a in s.actions]):
                out.append("    st_ = now - r.st0")
        actions = []
        for s, state in enumerate(option.states):
            if not state.actions:
                continue
            start = len(out)
            ctx = self.context(i, option, s, state, traced)
            for action in state.actions:
                self.action(action, ctx, "        ")
            actions.append((s, out[start:]))
            del out[start:]
        out += _dispatch(actions, "    ")

    def context(self, i: int, option: Option, s: int, state: State, traced: bool) -> _Ctx:
        subs = tuple(
            dict.fromkeys(
                self.index[a.name]
                for a in state.actions
                if isinstance(a, Call) and a.option and a.name in self.index
            )
        )
        return _Ctx(i, option, state, s, self.coop_of.get((i, s)), subs, traced, self.explained)

    @staticmethod
    def targets(statement: Statement, names: dict[str, int]) -> set[int]:
        found, pending = set(), [statement]
        while pending:
            node = pending.pop()
            if isinstance(node, If):
                pending += [node.then, node.otherwise]
            else:
                found.add(names[node.state])
        return found

    # ------------------------------------------------------------ decisions

    def decision(self, statement: Statement, ctx: _Ctx, names: dict[str, int], indent: str) -> None:
        leaf = "b_ = {}" if ctx.explained else "n = {}"
        self.statement(statement, ctx, names, indent, self.lines, leaf, 0)

    def leaf(self, node: Transition, names: dict[str, int], ctx: _Ctx) -> int:
        """What a leaf yields: the next state, or (explained) its branch index."""
        if not ctx.explained:
            return names[node.state]
        self.next_branch += 1
        return self.next_branch - 1

    def statement(
        self,
        node: Statement,
        ctx: _Ctx,
        names: dict[str, int],
        indent: str,
        out: list[str],
        leaf: str,
        level: int,
    ) -> None:
        if isinstance(node, Transition):
            out.append(indent + leaf.format(self.leaf(node, names, ctx)))
            return
        if level >= HOIST_STMT:
            name = self.helper_name("_s")
            body = [f"def {name}(now, cy):"]
            ctx = replace(ctx, local=False)
            self.statement(node, ctx, names, "    ", body, "return {}", 0)
            self.helpers.append(body)
            out.append(indent + leaf.format(f"{name}(now, cy)"))
            return
        keyword = "if"
        while isinstance(node, If):
            out.append(f"{indent}{keyword} {self.expr(node.condition, ctx, 0)}:")
            self.statement(node.then, ctx, names, indent + "    ", out, leaf, level + 1)
            keyword, node = "elif", node.otherwise
        out.append(f"{indent}else:")
        out.append(indent + "    " + leaf.format(self.leaf(node, names, ctx)))

    def helper_name(self, prefix: str) -> str:
        self.helper_count += 1
        return f"{prefix}{self.helper_count}"

    # ------------------------------------------------------------ actions

    def action(self, action: Assignment | Call, ctx: _Ctx, indent: str) -> None:
        out = self.lines
        if isinstance(action, Assignment):
            slot = self.t.slots.get(action.symbol)
            if slot is None or slot.type.kind is not action.kind:
                self.t.problem(
                    "output",
                    action.symbol,
                    f"output symbol {action.symbol}: {action.kind.value}, "
                    + ("not registered" if slot is None else f"registered as {slot.type}")
                    + f" (assigned at line {action.line})",
                )
                self.expr(action.value, ctx, 0)
                return
            value = self.typed(action.value, slot.type, ctx, 0)
            if slot.store is not None:
                out.append(f"{indent}OV[{slot.store}] = {value}")
            elif slot.type.kind is Kind.ENUM:
                out.append(
                    f"{indent}S{slot.index}(EN{self.t.enum_index[slot.type.enumeration]}[{value}])"
                )
            else:
                out.append(f"{indent}S{slot.index}({value})")
            return
        if action.option:
            self.option_call(action, ctx, indent)
        else:
            self.behavior_call(action, ctx, indent)

    def option_call(self, call: Call, ctx: _Ctx, indent: str) -> None:
        callee = self.index.get(call.name)
        if callee is None:
            self.t.problem("option", call.name, f"option {call.name}: not in the code")
            return
        params = self.option_params[callee]
        values = self.arguments(call.args, params, ctx, f"option {call.name}", call.line)
        for k in grouped(params):
            self.lines.append(f"{indent}P{callee}[{k}] = {values[k]}")
        if ctx.traced:
            self.lines.append(f"{indent}{'E' if ctx.explained else 'T'}{callee}(now, cy, d + 1)")
        else:
            self.lines.append(f"{indent}X{callee}(now, cy)")

    def behavior_call(self, call: Call, ctx: _Ctx, indent: str) -> None:
        behavior = self.host.behaviors.get(call.name)
        if behavior is None:
            declared = ", ".join(f"{a.name}: {a.type}" for a in call.args)
            self.t.problem(
                "behavior", call.name, f"basic behaviour {call.name}({declared}): not registered"
            )
            self.check_arg_enums(call.args)
            for arg in call.args:
                self.typed(arg.value, arg.type, ctx, 0)
            return
        k = self.t.behaviors[call.name]
        params = behavior.params
        values = self.arguments(call.args, params, ctx, f"basic behaviour {call.name}", call.line)
        out = self.lines
        for j in grouped(params):
            out.append(f"{indent}_a{j} = {self.host_form(values[j], params[j].type)}")
        args = "".join(f"_a{j}, " for j in range(len(params)))
        out += [f"{indent}b = B{k}", f"{indent}if b.stamp < cy - 1:", f"{indent}    b.t0 = now"]
        out.append(f"{indent}b.stamp = cy")
        if ctx.traced:
            out.append(f"{indent}TR.append((d + 1, ~{k}, ({args}), now - b.t0))")
        out.append(f"{indent}BF{k}({args})")

    def arguments(
        self,
        args: tuple[Arg, ...],
        params: tuple[Param, ...] | list[Param],
        ctx: _Ctx,
        owner: str,
        line: int,
    ) -> list[str]:
        """Python text of every declared parameter's value, omitted ones at their default."""
        by_name = {p.name: i for i, p in enumerate(params)}
        values = [self.default_text(p.type) for p in params]
        for arg in args:
            k = by_name.get(arg.name)
            if k is None or params[k].type != arg.type:
                have = "not declared" if k is None else f"declared as {params[k].type}"
                self.t.problem(
                    "param",
                    arg.name,
                    f"parameter {arg.name} ({arg.type}) of {owner}: {have} (line {arg.line})",
                )
                self.expr(arg.value, ctx, 0)
                continue
            values[k] = self.typed(arg.value, params[k].type, ctx, 1)
        return values

    def check_arg_enums(self, args: tuple[Arg, ...]) -> None:
        for arg in args:
            enum = arg.type.enum
            if enum is not None and enum not in self.t.enums:
                self.t.problem(
                    "enum",
                    enum,
                    f"enumeration {enum}: not registered (argument {arg.name}, line {arg.line})",
                )

    def default_text(self, type_: Type) -> str:
        if type_.kind is Kind.ENUM and type_.enum not in self.t.enums:
            return "0"
        return repr(default_value(type_, self.t.enums))

    def host_form(self, text: str, type_: Type) -> str:
        """Enumerated values go to the host as element names."""
        if type_.kind is Kind.ENUM and type_.enum in self.t.enum_index:
            return f"EN{self.t.enum_index[type_.enum]}[{text}]"
        return text

    # ------------------------------------------------------------ expressions

    def typed(self, e: Expr, expected: Type, ctx: _Ctx, depth: int) -> str:
        if expected.kind is Kind.ENUM:
            return self.enum_expr(e, expected.enum, ctx, depth)
        return self.expr(e, ctx, depth)

    def enum_of(self, e: Expr, ctx: _Ctx) -> str | None:
        while isinstance(e, Ternary):
            found = self.enum_of(e.then, ctx)
            if found is not None:
                return found
            e = e.otherwise
        if isinstance(e, EnumValue):
            owner = self.t.elements.get(e.element)
            return owner[0] if owner else None
        slot: InputSlot | Slot | Param | None
        if isinstance(e, InputRef):
            slot = self.t.inputs.get(e.name)
        elif isinstance(e, SymbolRef):
            slot = self.t.slots.get(e.name)
        elif isinstance(e, ParamRef):
            slot = next((p for p in self.option_params[ctx.option] if p.name == e.name), None)
        else:
            return None
        return slot.type.enum if slot is not None and slot.type.kind is Kind.ENUM else None

    def enum_expr(self, e: Expr, enum: str | None, ctx: _Ctx, depth: int) -> str:
        if isinstance(e, EnumValue):
            if enum is not None and enum not in self.t.enums:
                return "0"  # the enumeration itself is reported
            if enum is not None:
                value = self.t.enums[enum].values.get(e.element)
                if value is None:
                    self.t.problem(
                        "element",
                        e.element,
                        f"enumeration element {e.element}: not an element of enumeration "
                        f"{enum} (line {e.line})",
                    )
                    return "0"
                return repr(value)
            owner = self.t.elements.get(e.element)
            if owner is None:
                self.t.problem(
                    "element",
                    e.element,
                    f"enumeration element {e.element}: not registered (line {e.line})",
                )
                return "0"
            return repr(owner[1])
        if isinstance(e, Ternary):
            if depth >= HOIST_EXPR:
                return self.hoist(e, ctx, enum)
            cond = self.expr(e.condition, ctx, depth + 1)
            a = self.enum_expr(e.then, enum, ctx, depth + 1)
            b = self.enum_expr(e.otherwise, enum, ctx, depth + 1)
            return f"({a} if {cond} else {b})"
        actual = self.enum_of(e, ctx)
        if enum is not None and actual is not None and actual != enum:
            self.t.problem(
                "type",
                f"{e.line}:{enum}",
                f"line {e.line}: a value of enumeration {actual} "
                f"where enumeration {enum} is expected",
            )
        return self.expr(e, ctx, depth)

    def hoist(self, e: Expr, ctx: _Ctx, enum: str | None = None) -> str:
        name = self.helper_name("_h")
        ctx = replace(ctx, local=False)
        body = self.enum_expr(e, enum, ctx, 0) if e is not None and enum else self.expr(e, ctx, 0)
        self.helpers.append([f"def {name}(now, cy):", f"    return {body}"])
        return f"{name}(now, cy)"

    def has_calls(self, e: Expr) -> bool:
        pending = [e]
        while pending:
            node = pending.pop()
            if isinstance(node, InputRef):
                slot = self.t.inputs.get(node.name)
                if slot is None or slot.function:
                    return True
            for name in ("left", "right", "operand", "condition", "then", "otherwise"):
                child = getattr(node, name, None)
                if child is not None:
                    pending.append(child)
            pending += getattr(node, "operands", ())
        return False

    def expr(self, e: Expr, ctx: _Ctx, depth: int) -> str:
        if depth >= HOIST_EXPR and not isinstance(
            e, Number | BoolConst | EnumValue | SymbolRef | ParamRef
        ):
            return self.hoist(e, ctx)
        d = depth + 1
        match e:
            case Number(value=value):
                return f"({value!r})" if value < 0 else repr(value)
            case BoolConst(value=value):
                return repr(value)
            case EnumValue():
                return self.enum_expr(e, None, ctx, depth)
            case InputRef():
                return self.input_ref(e, ctx, d)
            case SymbolRef(kind=kind, name=name, line=line):
                slot = self.t.slots.get(name)
                if slot is None or slot.type.kind is not kind:
                    how = "not registered" if slot is None else f"registered as {slot.type}"
                    self.t.problem(
                        "output",
                        name,
                        f"output symbol {name}: {kind.value}, {how} (read at line {line})",
                    )
                    return self.default_text(Type(kind))
                if slot.store is not None:
                    return f"OV[{slot.store}]"
                if kind is Kind.ENUM:
                    return f"EV{self.t.enum_index[slot.type.enumeration]}[G{slot.index}()]"
                return f"G{slot.index}()"
            case ParamRef(kind=kind, name=name, line=line):
                params = self.option_params[ctx.option]
                k = next((j for j, p in enumerate(params) if p.name == name), None)
                if k is None or params[k].type.kind is not kind:
                    self.t.problem(
                        "param",
                        name,
                        f"parameter {name} ({kind.value}) read at line {line} "
                        f"is not a parameter of option {ctx.graph_option.name}",
                    )
                    return self.default_text(Type(kind))
                return f"P{ctx.option}[{k}]"
            case StateTime():
                return "st_" if ctx.local else f"(now - R{ctx.option}.st0)"
            case OptionTime():
                return "(now - r.t0)" if ctx.local else f"(now - R{ctx.option}.t0)"
            case ActionDone():
                if not ctx.sub_options:
                    return "False"
                records = ", ".join(f"R{i}" for i in ctx.sub_options)
                return f"_done(cy, {records})"
            case Conflict():
                if ctx.coop is not None and ctx.state.coop == "c":
                    return f"C{ctx.coop}.conflict"
                return "False"
            case Arith(op=op, left=left, right=right):
                a, b = self.expr(left, ctx, d), self.expr(right, ctx, d)
                if op == "%":
                    self.sites.append((ctx.graph_option.name, ctx.state.name))
                    return f"_mod({a}, {b}, {len(self.sites) - 1})"
                if op == "/":
                    if self.has_calls(left) and self.has_calls(right):
                        return f"_div({b}, {a})"  # the divisor is evaluated first
                    return f"({a} / ({b} or 1e-07))"
                return f"({a} {op} {b})"
            case Compare(op=op, left=left, right=right):
                return f"({self.expr(left, ctx, d)} {op} {self.expr(right, ctx, d)})"
            case EnumEquals(left=left, right=right):
                enum = self.enum_of(left, ctx) or self.enum_of(right, ctx)
                a = self.enum_expr(left, enum, ctx, d)
                b = self.enum_expr(right, enum, ctx, d)
                return f"({a} == {b})"
            case Not(operand=operand):
                return f"(not {self.expr(operand, ctx, d)})"
            case Logic(op=op, operands=operands):
                return "(" + f" {op} ".join(self.expr(o, ctx, d) for o in operands) + ")"
            case Ternary(kind=kind, condition=condition, then=then, otherwise=otherwise):
                if kind is Kind.ENUM:
                    return self.enum_expr(e, self.enum_of(e, ctx), ctx, depth)
                a, b = self.expr(then, ctx, d), self.expr(otherwise, ctx, d)
                return f"({a} if {self.expr(condition, ctx, d)} else {b})"
        raise AssertionError(f"unknown expression {e!r}")

    def input_ref(self, e: InputRef, ctx: _Ctx, depth: int) -> str:
        slot = self.t.inputs.get(e.name)
        if slot is None or slot.type.kind is not e.kind:
            how = "not registered" if slot is None else f"registered as {slot.type}"
            declared = "".join(f", parameter {a.name}: {a.type}" for a in e.args)
            self.t.problem(
                "input",
                e.name,
                f"input symbol {e.name}: {e.kind.value}{declared}, {how} (line {e.line})",
            )
            self.check_arg_enums(e.args)
            return self.default_text(Type(e.kind))
        if not slot.function:
            if e.args:
                self.t.problem(
                    "input",
                    e.name,
                    f"input symbol {e.name}: called with parameters at line "
                    f"{e.line}, registered as a variable",
                )
            if ctx.explained:
                return f"_rd({slot.index}, IV[{slot.store}])"
            return f"IV[{slot.store}]"
        values = self.arguments(e.args, slot.params, ctx, f"input symbol {e.name}", e.line)
        texts = [self.host_form(v, p.type) for v, p in zip(values, slot.params, strict=True)]
        order = grouped(slot.params)
        if order != sorted(order) and sum(self.has_calls(a.value) for a in e.args) > 1:
            group = "".join(f"{texts[k]}, " for k in order)  # evaluated in assignment order
            positions = "".join(f"{order.index(k)}, " for k in range(len(order)))
            args = f"_perm(({group}), ({positions}))"
            call = f"F{slot.index}(*{args})"
        else:
            args = "(" + "".join(f"{t}, " for t in texts) + ")"
            call = f"F{slot.index}({', '.join(texts)})"
        if ctx.traced and slot.params:
            call = f"_ic({slot.index}, F{slot.index}, {args})"
        elif ctx.explained:
            call = f"_rd({slot.index}, {call})"
        if slot.type.kind is Kind.ENUM:
            return f"EV{self.t.enum_index[slot.type.enumeration]}[{call}]"
        return call


def _leaves(statement: Statement) -> list[Transition]:
    """The transitions of a decision tree, depth first, ``then`` before ``otherwise``."""
    found: list[Transition] = []
    pending = [statement]
    while pending:
        node = pending.pop()
        if isinstance(node, Transition):
            found.append(node)
        else:
            pending += [node.otherwise, node.then]
    return found


def _children(node: object) -> list[Any]:
    """The sub-expressions, arguments and sub-statements of a node."""
    found = [getattr(node, n, None) for n in ("left", "right", "operand", "condition")]
    found += [getattr(node, n, None) for n in ("then", "otherwise", "value")]
    found += list(getattr(node, "operands", ()))
    found += [a.value for a in getattr(node, "args", ())]
    return [c for c in found if c is not None]


def _uses_state_time(roots: list[Any]) -> bool:
    pending = list(roots)
    while pending:
        node = pending.pop()
        if isinstance(node, StateTime):
            return True
        pending += _children(node)
    return False


def _bind_fixed_names(lines: list[str]) -> list[str]:
    """The functions of ``lines`` with the fixed namespace names they read as keyword-only
    defaults (``def X0(now, cy, *, IV=IV, R0=R0):``)."""
    starts = [k for k, line in enumerate(lines) if line.startswith("def ")] + [len(lines)]
    out = lines[: starts[0]]
    for begin, end in zip(starts, starts[1:], strict=False):
        header, body = lines[begin], lines[begin + 1 : end]
        names = sorted(set(_BOUND_NAME.findall("\n".join(body))))
        if names:
            assert header.endswith("):")
            bound = ", ".join(f"{name}={name}" for name in names)
            header = f"{header[:-2]}, *, {bound}):"
        out += [header, *body]
    return out


def _dispatch(cases: list[tuple[int, list[str]]], indent: str) -> list[str]:
    """Code running the lines of the case whose number equals ``s``.

    ``cases`` are (state number, lines written at an 8-space indent), ascending. Up to
    ``DISPATCH_CHAIN`` cases are an ``if``/``elif`` chain; longer lists are halved by
    ``if s < middle:``, so thousands of states nest only about log2(n) blocks deep (a long
    ``elif`` chain would exhaust the Python compiler's recursion).
    """
    if not cases:
        return []
    if len(cases) <= DISPATCH_CHAIN:
        out: list[str] = []
        for k, (s, lines) in enumerate(cases):
            out.append(f"{indent}{'if' if k == 0 else 'elif'} s == {s}:")
            out += [indent + "    " + line[8:] for line in lines] or [f"{indent}    pass"]
        return out
    middle = len(cases) // 2
    return [
        f"{indent}if s < {cases[middle][0]}:",
        *_dispatch(cases[:middle], indent + "    "),
        f"{indent}else:",
        *_dispatch(cases[middle:], indent + "    "),
    ]
