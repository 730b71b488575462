"""Parse one file's tokens into syntax objects with the LALR(1) tables of ``xabsl.lark``.

lark analyses the grammar once (tables.py stores the result); the driver in lalr.py runs the
tables over the lexer's tuples and calls the rule methods of ``_Build`` below, which make the
syntax objects directly. No parse tree is built and lark is not even imported, which keeps
start-up and parsing fast.
"""

from __future__ import annotations

from functools import cache
from typing import Any, cast

from . import syntax as s
from .lalr import Stuck, Tables, build_tables, drive
from .lexer import Tok, tokenize
from .syntax_errors import SyntaxError_, describe, resume
from .tables import load as load_tables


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

    def file(self, c: list[Any]) -> list[Any]:
        return c  # [header, *includes, body]

    def agents(self, c: list[Any]) -> list[s.AgentDecl]:
        return c

    def include(self, c: list[Any]) -> s.Include:
        return s.Include(c[1][1], _pos(c[1]))

    def namespace(self, c: list[Any]) -> s.NamespaceDecl:
        return s.NamespaceDecl(_name(c[2]), c[4][1], c[7:-1], _doc(c[0]))

    def const_decl(self, c: list[Any]) -> s.ConstDecl:
        doc, _float, _const, name, _eq, minus, number, measure, _semi = c
        return s.ConstDecl(_name(name), number[1], minus is not None, _text(measure), _doc(doc))

    def symbol_decl(self, c: list[Any]) -> s.SymbolDecl:
        doc, (kind, type_, pos), name, range_, measure, params, _semi = c
        return s.SymbolDecl(
            _name(name), kind, type_, _text(range_), _text(measure), params, _doc(doc), pos
        )

    def symbol_head(self, c: list[Any]) -> tuple[str, s.TypeRef, s.Pos]:
        first = c[0][0]
        if first == "FLOAT":
            return (c[1][0], s.TypeRef("float"), _pos(c[0]))
        if first == "BOOL":
            return (c[1][0], s.TypeRef("bool"), _pos(c[0]))
        if first == "ENUM":
            return (c[2][0], s.TypeRef("enum", _name(c[1])), _pos(c[0]))
        return (c[0][0], s.TypeRef("float"), c[0][1])  # c[0] is (kind, pos) from `kind`

    def kind(self, c: list[Any]) -> tuple[str, s.Pos]:
        return (c[0][1], _pos(c[0]))

    def sym_params(self, c: list[Any]) -> list[s.ParamDecl]:
        return c[1:-1]

    def enum_decl(self, c: list[Any]) -> s.EnumDecl:
        doc, _enum, name, internal = c[:4]
        values = [_name(t) for t in c[5:-2] if t[0] == "IDENT"]
        return s.EnumDecl(_name(name), internal is not None, values, _doc(doc))

    def behavior_decl(self, c: list[Any]) -> s.BehaviorDecl:
        return s.BehaviorDecl(_name(c[2]), c[4:-1], _doc(c[0]))

    def param_decl(self, c: list[Any]) -> s.ParamDecl:
        doc, type_, name, range_, measure, _semi = c
        return s.ParamDecl(
            _name(name), type_ or s.TypeRef("float"), _text(range_), _text(measure), _doc(doc)
        )

    def param_type(self, c: list[Any]) -> s.TypeRef:
        if c[0][0] == "ENUM":
            return s.TypeRef("enum", _name(c[1]))
        return s.TypeRef("float" if c[0][0] == "FLOAT" else "bool")

    def agent(self, c: list[Any]) -> s.AgentDecl:
        return s.AgentDecl(_name(c[2]), c[4][1], _name(c[6]), _doc(c[0]))

    def option(self, c: list[Any]) -> s.OptionDecl:
        doc, _opt, name, _lb = c[:4]
        params = [x for x in c[4:-1] if isinstance(x, s.ParamDecl)]
        states = [x for x in c[4:-1] if isinstance(x, s.StateDecl)]
        common = next((x for x in c[4:-1] if isinstance(x, tuple)), (None, None))
        return s.OptionDecl(_name(name), params, common[0], common[1], states, _doc(doc))

    def common(self, c: list[Any]) -> _Common:
        return (c[3], c[7] if len(c) > 7 else None)

    def common_action_only(self, c: list[Any]) -> _Common:
        return (None, c[2])

    def state(self, c: list[Any]) -> s.StateDecl:
        initial, target, _state, name, coop, _lb, decision, _action, actions, _rb = c
        kind, number = coop if coop else (None, None)
        return s.StateDecl(
            _name(name), initial is not None, target is not None, kind, number, decision, actions
        )

    def coop(self, c: list[Any]) -> tuple[str, str | None]:
        return (c[0][1], _text(c[1]) if len(c) > 1 else None)

    def decision(self, c: list[Any]) -> s.Decision:
        return s.Decision(c[2], False, _pos(c[0]))

    def decision_else(self, c: list[Any]) -> s.Decision:
        return s.Decision(c[4], True, _pos(c[0]), _doc(c[2]))

    def braced(self, c: list[Any]) -> s.Tree:
        return cast(s.Tree, c[1])

    def if_(self, c: list[Any]) -> s.IfTree:
        doc, if_, _lp, cond, _rp, then, else_doc, _else, else_ = c
        return s.IfTree(cond, then, else_, _pos(if_), _doc(doc), _doc(else_doc))

    def cif(self, c: list[Any]) -> s.IfTree:
        doc, if_, _lp, cond, _rp, then = c
        return s.IfTree(cond, then, None, _pos(if_), _doc(doc))

    def transition(self, c: list[Any]) -> s.Goto:
        if c[0][0] == "GOTO":
            return s.Goto(_name(c[1]), _pos(c[0]))
        return s.Goto(None, _pos(c[0]))

    def action_body(self, c: list[Any]) -> list[s.ActionItem]:
        return c[1:-1]

    def assignment(self, c: list[Any]) -> s.Assign:
        return s.Assign(_name(c[0]), c[2])

    def call(self, c: list[Any]) -> s.CallItem:
        name, kind, _lp, args, _rp, _semi = c
        return s.CallItem(_name(name), kind, args or [])

    def call_kind(self, c: list[Any]) -> str:
        return str(c[0][1])

    def arguments(self, c: list[Any]) -> list[s.Arg]:
        return c[::2]

    def argument(self, c: list[Any]) -> s.Arg:
        return s.Arg(_name(c[0]), c[2])

    def conditional(self, c: list[Any]) -> s.Cond:
        return s.Cond(c[0], c[2], c[4], _pos(c[1]))

    def logic(self, c: list[Any]) -> s.Binary:
        return s.Binary(c[1][1], c[0], c[2], _pos(c[1]))

    def binary(self, c: list[Any]) -> s.Binary:
        return s.Binary(c[1][1], c[0], c[2], _pos(c[1]))

    def unary(self, c: list[Any]) -> s.Unary:
        return s.Unary(c[0][1], c[1], _pos(c[0]))

    def number(self, c: list[Any]) -> s.Num:
        t = c[0]
        return s.Num(t[1], t[2])

    def boolean(self, c: list[Any]) -> s.Bool:
        return s.Bool(c[0][0] == "TRUE", _pos(c[0]))

    def name(self, c: list[Any]) -> s.Ref:
        t = c[0]
        return s.Ref(s.Name(t[1], t[2]), None, t[2])

    def function(self, c: list[Any]) -> s.Ref:
        return s.Ref(_name(c[0]), c[2] or [], _pos(c[0]))

    def primitive(self, c: list[Any]) -> s.Prim:
        return s.Prim(c[0][1], _pos(c[0]))

    def paren(self, c: list[Any]) -> s.Exp:
        return cast(s.Exp, c[1])


@cache
def _tables() -> Tables:
    """The parse tables with this module's rule methods, made once per process."""
    return build_tables(load_tables(), _Build())


def parse_tokens(tokens: list[Tok], path: str, text: str) -> s.File:
    """Parse a file's tokens; raises :class:`SyntaxError_` at the first token not accepted."""
    try:
        header, *includes, body = cast(list[Any], drive(_tables(), tokens))
    except Stuck as stuck:
        error = describe(_tables(), stuck, tokens, text)
        error.later = resume(_tables(), tokens, stuck.index, text)
        raise error from None
    end = tokens[-1][2] if tokens else 0
    return s.File(path, _text(header), includes, body, end)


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


__all__ = ["SyntaxError_", "leading_includes", "parse_text", "parse_tokens"]
