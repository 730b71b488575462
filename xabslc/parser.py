"""Parse one file's tokens into syntax objects with the LALR(1) tables of ``xabsl.lark``.

lark analyses the grammar (once, stored by tables.py); a small driver loop runs the tables
over the lexer's tuples and calls the rule methods of ``_Build``, which make the syntax objects
directly. No parse tree is built and lark is not even imported, which keeps start-up and
parsing fast.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache

from . import syntax as s
from .lexer import KEYWORDS, TERMINAL_TEXT, Tok, line_column, tokenize
from .tables import load as load_tables


@dataclass
class SyntaxError_(Exception):
    """A syntax error at a token (fatal for its file); ``later`` holds further ones found by
    re-reading each later state, agent or namespace declaration on its own."""

    message: str
    line: int
    column: int
    hint: str | None = None
    length: int = 1
    later: list[SyntaxError_] = field(default_factory=list)


def _pos(token: Tok) -> s.Pos:
    return token[2]


def _name(token: Tok) -> s.Name:
    return s.Name(token[1], token[2])


def _text(token: Tok | None) -> str | None:
    return None if token is None else token[1]


_doc = _text


# A common part: (common decision tree or None, common action items or None).
_Common = tuple["s.Tree | None", "list[s.ActionItem] | None"]


class _Build:
    """Rule callbacks: children are tokens, syntax objects or None for absent optionals."""

    def file(self, c: list) -> list:
        return c  # [header, *includes, body]

    def agents(self, c: list) -> list[s.AgentDecl]:
        return c

    def include(self, c: list) -> s.Include:
        return s.Include(c[1][1], _pos(c[1]))

    def namespace(self, c: list) -> s.NamespaceDecl:
        return s.NamespaceDecl(_name(c[2]), c[4][1], c[7:-1], _doc(c[0]))

    def const_decl(self, c: list) -> s.ConstDecl:
        doc, _float, _const, name, _eq, minus, number, measure, _semi = c
        return s.ConstDecl(_name(name), number[1], minus is not None, _text(measure), _doc(doc))

    def symbol_decl(self, c: list) -> s.SymbolDecl:
        doc, (kind, type_, pos), name, range_, measure, params, _semi = c
        return s.SymbolDecl(
            _name(name), kind, type_, _text(range_), _text(measure), params, _doc(doc), pos
        )

    def symbol_head(self, c: list) -> tuple[str, s.TypeRef, s.Pos]:
        first = c[0][0]
        if first == "FLOAT":
            return (c[1][0], s.TypeRef("float"), _pos(c[0]))
        if first == "BOOL":
            return (c[1][0], s.TypeRef("bool"), _pos(c[0]))
        if first == "ENUM":
            return (c[2][0], s.TypeRef("enum", _name(c[1])), _pos(c[0]))
        return (c[0][0], s.TypeRef("float"), c[0][1])  # c[0] is (kind, pos) from `kind`

    def kind(self, c: list) -> tuple[str, s.Pos]:
        return (c[0][1], _pos(c[0]))

    def sym_params(self, c: list) -> list[s.ParamDecl]:
        return c[1:-1]

    def enum_decl(self, c: list) -> s.EnumDecl:
        doc, _enum, name, internal = c[:4]
        values = [_name(t) for t in c[5:-2] if t[0] == "IDENT"]
        return s.EnumDecl(_name(name), internal is not None, values, _doc(doc))

    def behavior_decl(self, c: list) -> s.BehaviorDecl:
        return s.BehaviorDecl(_name(c[2]), c[4:-1], _doc(c[0]))

    def param_decl(self, c: list) -> s.ParamDecl:
        doc, type_, name, range_, measure, _semi = c
        return s.ParamDecl(
            _name(name), type_ or s.TypeRef("float"), _text(range_), _text(measure), _doc(doc)
        )

    def param_type(self, c: list) -> s.TypeRef:
        if c[0][0] == "ENUM":
            return s.TypeRef("enum", _name(c[1]))
        return s.TypeRef("float" if c[0][0] == "FLOAT" else "bool")

    def agent(self, c: list) -> s.AgentDecl:
        return s.AgentDecl(_name(c[2]), c[4][1], _name(c[6]), _doc(c[0]))

    def option(self, c: list) -> s.OptionDecl:
        doc, _opt, name, _lb = c[:4]
        params = [x for x in c[4:-1] if isinstance(x, s.ParamDecl)]
        states = [x for x in c[4:-1] if isinstance(x, s.StateDecl)]
        common = next((x for x in c[4:-1] if isinstance(x, tuple)), (None, None))
        return s.OptionDecl(_name(name), params, common[0], common[1], states, _doc(doc))

    def common(self, c: list) -> _Common:
        return (c[3], c[7] if len(c) > 7 else None)

    def common_action_only(self, c: list) -> _Common:
        return (None, c[2])

    def state(self, c: list) -> s.StateDecl:
        initial, target, _state, name, coop, _lb, decision, _action, actions, _rb = c
        kind, number = coop if coop else (None, None)
        return s.StateDecl(
            _name(name), initial is not None, target is not None, kind, number, decision, actions
        )

    def coop(self, c: list) -> tuple[str, str | None]:
        return (c[0][1], _text(c[1]) if len(c) > 1 else None)

    def decision(self, c: list) -> s.Decision:
        return s.Decision(c[2], False, _pos(c[0]))

    def decision_else(self, c: list) -> s.Decision:
        return s.Decision(c[4], True, _pos(c[0]), _doc(c[2]))

    def braced(self, c: list) -> s.Tree:
        return c[1]

    def if_(self, c: list) -> s.IfTree:
        doc, if_, _lp, cond, _rp, then, else_doc, _else, else_ = c
        return s.IfTree(cond, then, else_, _pos(if_), _doc(doc), _doc(else_doc))

    def cif(self, c: list) -> s.IfTree:
        doc, if_, _lp, cond, _rp, then = c
        return s.IfTree(cond, then, None, _pos(if_), _doc(doc))

    def transition(self, c: list) -> s.Goto:
        if c[0][0] == "GOTO":
            return s.Goto(_name(c[1]), _pos(c[0]))
        return s.Goto(None, _pos(c[0]))

    def action_body(self, c: list) -> list[s.ActionItem]:
        return c[1:-1]

    def assignment(self, c: list) -> s.Assign:
        return s.Assign(_name(c[0]), c[2])

    def call(self, c: list) -> s.CallItem:
        name, kind, _lp, args, _rp, _semi = c
        return s.CallItem(_name(name), kind, args or [])

    def call_kind(self, c: list) -> str:
        return c[0][1]

    def arguments(self, c: list) -> list[s.Arg]:
        return c[::2]

    def argument(self, c: list) -> s.Arg:
        return s.Arg(_name(c[0]), c[2])

    def conditional(self, c: list) -> s.Cond:
        return s.Cond(c[0], c[2], c[4], _pos(c[1]))

    def logic(self, c: list) -> s.Binary:
        return s.Binary(c[1][1], c[0], c[2], _pos(c[1]))

    def binary(self, c: list) -> s.Binary:
        return s.Binary(c[1][1], c[0], c[2], _pos(c[1]))

    def unary(self, c: list) -> s.Unary:
        return s.Unary(c[0][1], c[1], _pos(c[0]))

    def number(self, c: list) -> s.Num:
        t = c[0]
        return s.Num(t[1], t[2])

    def boolean(self, c: list) -> s.Bool:
        return s.Bool(c[0][0] == "TRUE", _pos(c[0]))

    def name(self, c: list) -> s.Ref:
        t = c[0]
        return s.Ref(s.Name(t[1], t[2]), None, t[2])

    def function(self, c: list) -> s.Ref:
        return s.Ref(_name(c[0]), c[2] or [], _pos(c[0]))

    def primitive(self, c: list) -> s.Prim:
        return s.Prim(c[0][1], _pos(c[0]))

    def paren(self, c: list) -> s.Exp:
        return c[1]


@dataclass
class _Tables:
    actions: list[dict[str, object]]  # state -> terminal -> next state (int) or reduction
    gotos: list[dict[str, int]]  # state -> rule name -> next state
    start: dict[str, int]  # start symbol -> state
    end: dict[str, int]
    units: dict[tuple[int, int, str], int]  # memo of unit-reduction chains
    after: dict[tuple[int, str, str], int]  # memo: (state below, rule, lookahead) -> state


def _callback(
    build: _Build, method: str, shape: list | None, expand1: bool, helper: bool
) -> Callable[[list], object]:
    """How one rule turns its children into a value (lark's tree-shaping rules).

    ``shape`` says where absent optionals get ``None`` and which children are repetition
    helpers whose lists are spliced in; a helper rule's value is its list of children; an
    ``?rule`` with one child left is that child.
    """
    target = list if helper else getattr(build, method)
    if expand1:
        inner = target

        def target(c: list) -> object:
            return c[0] if len(c) == 1 else inner(c)

    if shape is None:
        return target
    positions, trailing = shape

    def shaped(children: list) -> object:
        out: list = []
        for (nones, inline), child in zip(positions, children, strict=True):
            if nones:
                out.extend([None] * nones)
            if inline:
                if out:
                    out.extend(child)
                else:  # a left-recursive repetition grows its own fresh list
                    out = child
            else:
                out.append(child)
        if trailing:
            out.extend([None] * trailing)
        return target(out)

    return shaped


@cache
def _tables() -> _Tables:
    """The LALR tables (prebuilt, see tables.py) with the rule callbacks attached."""
    data = load_tables()
    build = _Build()
    reductions = []
    for origin, method, size, unit, shape, expand1 in data["rules"]:
        helper = origin.startswith("_")
        callback = None if unit else _callback(build, method, shape, expand1, helper)
        reductions.append((size, callback, origin))
    count = 1 + max(int(k) for k in (*data["actions"], *data["gotos"]))
    actions: list[dict[str, object]] = [{} for _ in range(count)]
    gotos: list[dict[str, int]] = [{} for _ in range(count)]
    for state, row in data["actions"].items():
        actions[int(state)] = {
            k: (v if type(v) is int else reductions[v[0]]) for k, v in row.items()
        }
    for state, row in data["gotos"].items():
        gotos[int(state)] = row
    return _Tables(actions, gotos, data["start"], data["end"], {}, {})


def _drive(tokens: list[Tok], start: str = "file") -> object:
    """Run the LALR(1) automaton; raises :class:`_Stuck` at the first token not accepted."""
    t = _tables()
    actions, gotos, units, after = t.actions, t.gotos, t.units, t.after
    end = t.end[start]
    state = t.start[start]
    states = [state]
    values: list = []
    append, push = states.append, values.append
    for index, token in enumerate([*tokens, _END]):
        kind = token[0]
        while True:
            act = actions[state].get(kind)
            if type(act) is int:  # shift
                append(act)
                push(token)
                state = act
                break
            if act is None:
                if kind == "$END" and state == end:
                    return values[-1]
                raise _Stuck(index, state)
            size, callback, origin = act
            if callback is None:  # a chain of unit reductions keeps the value: one step
                key = (states[-2], state, kind)
                top = units.get(key)
                if top is None:
                    top = units[key] = _unit_chain(t, states[-2], state, kind)
                states[-1] = state = top
                continue
            if size:
                children = values[-size:]
                del values[-size:]
                del states[-size:]
            else:
                children = []
            push(callback(children))
            key = (states[-1], origin, kind)  # goto, then any unit reductions, in one step
            state = after.get(key)
            if state is None:
                below = states[-1]
                state = after[key] = _unit_chain(t, below, gotos[below][origin], kind)
            append(state)
    raise AssertionError("unreachable: $END ends the loop")  # pragma: no cover


_END: Tok = ("$END", "", 0)


def _unit_chain(t: _Tables, below: int, top: int, kind: str) -> int:
    """The state reached from ``top`` over ``below`` after all unit reductions on ``kind``."""
    while True:
        act = t.actions[top].get(kind)
        if type(act) is not tuple or act[1] is not None:
            return top
        top = t.gotos[below][act[2]]


@dataclass
class _Stuck(Exception):
    index: int
    state: int


def parse_tokens(tokens: list[Tok], path: str, text: str) -> s.File:
    """Parse a file's tokens; raises :class:`SyntaxError_` at the first token not accepted."""
    try:
        header, *includes, body = _drive(tokens)
    except _Stuck as stuck:
        error = _syntax_error(stuck, tokens, text)
        error.later = _resume(tokens, stuck.index, text)
        raise error from None
    end = tokens[-1][2] if tokens else 0
    return s.File(path, _text(header), includes, body, end)


# Where a declaration that can be parsed on its own begins: (its start symbol, first tokens).
_RESUME = {"STATE": "state", "AGENT": "agent"}
_PREFIX = {"state": ("INITIAL", "TARGET"), "agent": ("DOC",)}
_NS_ITEM = frozenset("DOC FLOAT BOOL ENUM INPUT OUTPUT INTERNAL CONST BEHAVIOR".split())
_NESTING = {"LBRACE": (1, 0), "RBRACE": (-1, 0), "LPAR": (0, 1), "RPAR": (0, -1)}


def _resume(tokens: list[Tok], after: int, text: str) -> list[SyntaxError_]:
    """Syntax errors in the declarations after a first error, each read on its own.

    A declaration runs up to the next one (a namespace's or option's closing `}` dropped).
    """
    head = next((t[0] for t in tokens if t[0] not in ("HEADER", "INCLUDE", "STRING", "SEMI")), "")
    if head == "NAMESPACE" or (head == "DOC" and any(t[0] == "NAMESPACE" for t in tokens[:9])):
        starts = _namespace_items(tokens, after, text)
    else:
        starts = _keyword_starts(tokens, after)
    errors: list[SyntaxError_] = []
    for n, (begin, symbol) in enumerate(starts):
        stop = starts[n + 1][0] if n + 1 < len(starts) else len(tokens)
        last = stop == len(tokens)
        if symbol != "agent" and last and tokens[-1][0] == "RBRACE" and stop - 1 > begin:
            stop -= 1  # the enclosing option's or namespace's own closing brace
        try:
            _drive(tokens[begin:stop], symbol)
        except _Stuck as stuck:
            # an unfinished part is reported at the token after it (or the end of the file)
            at = begin + stuck.index
            at = len(tokens) if at == stop and last and symbol == "state" else at
            errors.append(_syntax_error(_Stuck(at, stuck.state), tokens, text))
    return errors


def _keyword_starts(tokens: list[Tok], after: int) -> list[tuple[int, str]]:
    """`state` and `agent` begin nothing else: safe places to start reading again."""
    starts: list[tuple[int, str]] = []
    for i in range(after + 1, len(tokens)):
        symbol = _RESUME.get(tokens[i][0])
        if symbol is not None:
            j = i
            while j - 1 > after and tokens[j - 1][0] in _PREFIX[symbol]:
                j -= 1
            starts.append((j, symbol))
    return starts


def _namespace_items(tokens: list[Tok], after: int, text: str) -> list[tuple[int, str]]:
    """Namespace declarations after ``after``: first on their line, directly in the namespace."""
    starts: list[tuple[int, str]] = []
    braces = parens = 0
    for i, (kind, _value, pos) in enumerate(tokens):
        if (
            i > after
            and braces == 1
            and parens == 0
            and kind in _NS_ITEM
            and text.rfind("\n", 0, pos) > tokens[i - 1][2]
            and tokens[i - 1][0] != "DOC"
        ):
            starts.append((i, "ns_item"))
        d_braces, d_parens = _NESTING.get(kind, (0, 0))
        braces += d_braces
        parens += d_parens
    return starts if braces == 0 else []  # unbalanced braces: the nesting cannot be trusted


def parse_text(text: str, path: str) -> s.File:
    return parse_tokens(tokenize(text), path, text)


def leading_includes(tokens: list[Tok]) -> list[s.Include]:
    """The includes at the head of a file whose later part does not parse."""
    found: list[s.Include] = []
    i = 1 if tokens and tokens[0][0] == "HEADER" else 0
    while i + 2 < len(tokens) and tokens[i][0] == "INCLUDE" and tokens[i + 1][0] == "STRING":
        if tokens[i + 2][0] != "SEMI":
            break
        found.append(s.Include(tokens[i + 1][1], _pos(tokens[i + 1])))
        i += 3
    return found


_WORDS = frozenset(k.upper() for k in KEYWORDS)


def _syntax_error(stuck: _Stuck, tokens: list[Tok], text: str) -> SyntaxError_:
    t = _tables()
    expected_kinds = set(t.actions[stuck.state])
    expected = sorted(TERMINAL_TEXT.get(k, k) for k in expected_kinds)
    before = tokens[stuck.index - 1] if stuck.index > 0 else None
    if stuck.index >= len(tokens):
        line, column = line_column(text, before[2]) if before else (1, 1)
        length = len(before[1]) if before else 1
        return SyntaxError_("unexpected end of file", line, column, _expect(expected), length)
    kind, value, offset = tokens[stuck.index]
    line, column = line_column(text, offset)
    before_line = line_column(text, before[2])[0] if before else 0
    what = {"DOC": "documentation comment", "HEADER": "initial comment"}.get(kind)
    message = f"unexpected {what}" if what else f"unexpected `{value}`"
    length = 3 if what else max(1, len(value))
    if kind == "DOC":
        hint = "documentation comments stand only before declarations, `if` and `else`"
    elif kind == "HEADER":
        hint = "a comment starting with `/***` is allowed only at the very start of a file"
    elif before is not None and before[0] == "DOC":
        hint = f"a documentation comment cannot stand before `{value}`"
    elif kind in _WORDS and "IDENT" in expected_kinds:
        hint = f"`{value}` is a keyword and cannot be used as a name"
    elif "SEMI" in expected_kinds and before is not None and before_line < line:
        hint = f"missing `;` at the end of line {before_line}?"
    elif kind == "IDENT" and before is not None and before[0] == "NUMBER" and value[0] in "eE":
        hint = "numbers have no exponent: write the value in full (`1500`)"
    elif kind == "INITIAL" and before is not None and before[0] == "TARGET":
        hint = "write `initial target state`"
    elif before is not None and before[0] == "ELSE" and expected_kinds <= {"IF", "LBRACE", "DOC"}:
        hint = "a common decision has no final `else`: write `else if (...)` or end the chain"
    elif expected_kinds == {"ELSE", "DOC"}:
        hint = "every `if` in a state's decision needs an `else` (`else stay;`)"
    elif expected_kinds == {"ACTION"}:
        hint = "a state needs an action block, even an empty one: `action { }`"
    elif expected_kinds == {"$END"}:
        hint = "a file holds one option or one namespace; move what follows into a file of its own"
    elif kind == "QMARK":
        hint = "a `? :` inside a branch needs parentheses: `c ? 1 : (d ? 2 : 3)`"
    elif kind in ("LT", "LE", "GT", "GE", "EQ", "NE"):
        hint = "comparisons do not chain: write `a < b && b < c`"
    else:
        hint = _expect(expected)
    return SyntaxError_(message, line, column, hint, length)


def _expect(expected: list[str]) -> str | None:
    return "expected " + " or ".join(expected) if 0 < len(expected) <= 6 else None
