"""Parse one file's tokens into syntax objects with lark's LALR(1) parser.

The rule callbacks run during parsing (no parse tree is built), which keeps the parser fast.
The lark parser itself is built once per process, from a cached analysis of the grammar.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedInput, UnexpectedToken
from lark.lexer import Lexer

from . import syntax as s
from .lexer import TERMINAL_TEXT, tokenize

GRAMMAR = Path(__file__).with_name("xabsl.lark")


@dataclass
class SyntaxError_(Exception):
    """A syntax error at a token (fatal for its file)."""

    message: str
    line: int
    column: int
    hint: str | None = None
    length: int = 1


def _pos(token: Token) -> s.Pos:
    return (token.line, token.column)


def _name(token: Token) -> s.Name:
    return s.Name(str(token), (token.line, token.column))


def _doc(token: Token | None) -> str | None:
    return None if token is None else str(token)


def _text(token: Token | None) -> str | None:
    return None if token is None else str(token)


class _Build(Transformer):
    """Rule callbacks: children are tokens, syntax objects or None for absent optionals."""

    def file(self, c):
        return c  # [header, *includes, body]

    def agents(self, c):
        return c

    def include(self, c):
        return s.Include(str(c[1]), _pos(c[1]))

    def namespace(self, c):
        return s.NamespaceDecl(_name(c[2]), str(c[4]), c[7:-1], _doc(c[0]))

    def const_decl(self, c):
        doc, _float, _const, name, _eq, minus, number, measure, _semi = c
        return s.ConstDecl(_name(name), str(number), minus is not None, _text(measure), _doc(doc))

    def symbol_decl(self, c):
        doc, (kind, type_, pos), name, range_, measure, params, _semi = c
        return s.SymbolDecl(
            _name(name), kind, type_, _text(range_), _text(measure), params, _doc(doc), pos
        )

    def symbol_head(self, c):
        first = c[0]
        if isinstance(first, Token) and first.type == "FLOAT":
            return (c[1][0], s.TypeRef("float"), _pos(first))
        if isinstance(first, Token) and first.type == "BOOL":
            return (c[1][0], s.TypeRef("bool"), _pos(first))
        if isinstance(first, Token) and first.type == "ENUM":
            return (c[2][0], s.TypeRef("enum", _name(c[1])), _pos(first))
        return (first[0], s.TypeRef("float"), first[1])

    def kind(self, c):
        return (str(c[0]), _pos(c[0]))

    def sym_params(self, c):
        return c[1:-1]

    def enum_decl(self, c):
        doc, _enum, name, internal = c[:4]
        values = [_name(t) for t in c[5:-2] if t.type == "IDENT"]
        return s.EnumDecl(_name(name), internal is not None, values, _doc(doc))

    def behavior_decl(self, c):
        return s.BehaviorDecl(_name(c[2]), c[4:-1], _doc(c[0]))

    def param_decl(self, c):
        doc, type_, name, range_, measure, _semi = c
        return s.ParamDecl(
            _name(name), type_ or s.TypeRef("float"), _text(range_), _text(measure), _doc(doc)
        )

    def param_type(self, c):
        if c[0].type == "ENUM":
            return s.TypeRef("enum", _name(c[1]))
        return s.TypeRef("float" if c[0].type == "FLOAT" else "bool")

    def agent(self, c):
        return s.AgentDecl(_name(c[2]), str(c[4]), _name(c[6]), _doc(c[0]))

    def option(self, c):
        doc, _opt, name, _lb = c[:4]
        params = [x for x in c[4:-1] if isinstance(x, s.ParamDecl)]
        states = [x for x in c[4:-1] if isinstance(x, s.StateDecl)]
        common = next((x for x in c[4:-1] if isinstance(x, tuple)), (None, None))
        return s.OptionDecl(_name(name), params, common[0], common[1], states, _doc(doc))

    def common(self, c):
        return (c[3], c[7] if len(c) > 7 else None)

    def common_action_only(self, c):
        return (None, c[2])

    def state(self, c):
        initial, target, _state, name, coop, _lb, decision, _action, actions, _rb = c
        kind, number = coop if coop else (None, None)
        return s.StateDecl(
            _name(name), initial is not None, target is not None, kind, number, decision, actions
        )

    def coop(self, c):
        return (str(c[0]), _text(c[1]) if len(c) > 1 else None)

    def decision(self, c):
        return s.Decision(c[2], False, _pos(c[0]))

    def decision_else(self, c):
        return s.Decision(c[4], True, _pos(c[0]), _doc(c[2]))

    def braced(self, c):
        return c[1]

    def if_(self, c):
        doc, if_, _lp, cond, _rp, then, else_doc, _else, else_ = c
        return s.IfTree(cond, then, else_, _pos(if_), _doc(doc), _doc(else_doc))

    def cif(self, c):
        doc, if_, _lp, cond, _rp, then = c
        return s.IfTree(cond, then, None, _pos(if_), _doc(doc))

    def transition(self, c):
        if c[0].type == "GOTO":
            return s.Goto(_name(c[1]), _pos(c[0]))
        return s.Goto(None, _pos(c[0]))

    def action_body(self, c):
        return c[1:-1]

    def assignment(self, c):
        return s.Assign(_name(c[0]), c[2])

    def call(self, c):
        name, kind, _lp, args, _rp, _semi = c
        return s.CallItem(_name(name), kind, args or [])

    def call_kind(self, c):
        return str(c[0])

    def arguments(self, c):
        return c[::2]

    def argument(self, c):
        return s.Arg(_name(c[0]), c[2])

    def conditional(self, c):
        return s.Cond(c[0], c[2], c[4], _pos(c[1]))

    def logic(self, c):
        return s.Binary(str(c[1]), c[0], c[2], _pos(c[1]))

    def binary(self, c):
        return s.Binary(str(c[1]), c[0], c[2], _pos(c[1]))

    def unary(self, c):
        return s.Unary(str(c[0]), c[1], _pos(c[0]))

    def number(self, c):
        return s.Num(str(c[0]), _pos(c[0]))

    def boolean(self, c):
        return s.Bool(c[0].type == "TRUE", _pos(c[0]))

    def name(self, c):
        return s.Ref(_name(c[0]), None, _pos(c[0]))

    def function(self, c):
        return s.Ref(_name(c[0]), c[2] or [], _pos(c[0]))

    def primitive(self, c):
        return s.Prim(str(c[0]), _pos(c[0]))

    def paren(self, c):
        return c[1]


class _Tokens(Lexer):
    """Lark lexer that passes through a token list made by :func:`lexer.tokenize`."""

    def __init__(self, lexer_conf) -> None:  # noqa: ANN001 (lark's interface)
        pass

    def lex(self, data):  # noqa: ANN001
        return iter(data)


@cache
def _lark() -> Lark:
    return Lark(
        GRAMMAR.read_text(),
        start="file",
        parser="lalr",
        lexer=_Tokens,
        transformer=_Build(),
        maybe_placeholders=True,
        cache=True,
    )


def parse_tokens(tokens: list[Token], path: str) -> s.File:
    """Parse a file's tokens; raises :class:`SyntaxError_` at the first token not accepted."""
    try:
        header, *includes, body = _lark().parse(tokens)
    except UnexpectedToken as err:
        raise _syntax_error(err, tokens) from None
    except UnexpectedInput as err:  # pragma: no cover - lark raises UnexpectedToken for LALR
        raise SyntaxError_("syntax error", err.line, err.column) from None
    end = (tokens[-1].line, tokens[-1].column) if tokens else (1, 1)
    return s.File(path, _text(header), includes, body, end)


def parse_text(text: str, path: str) -> s.File:
    return parse_tokens(tokenize(text), path)


def leading_includes(tokens: list[Token]) -> list[s.Include]:
    """The includes at the head of a file whose later part does not parse."""
    found: list[s.Include] = []
    i = 1 if tokens and tokens[0].type == "HEADER" else 0
    while i + 2 < len(tokens) and tokens[i].type == "INCLUDE" and tokens[i + 1].type == "STRING":
        if tokens[i + 2].type != "SEMI":
            break
        found.append(s.Include(str(tokens[i + 1]), _pos(tokens[i + 1])))
        i += 3
    return found


def _syntax_error(err: UnexpectedToken, tokens: list[Token]) -> SyntaxError_:
    token = err.token
    expected = sorted(TERMINAL_TEXT.get(t, t) for t in err.expected)
    if token.type == "$END":
        last = tokens[-1] if tokens else None
        line, column = (last.line, last.column) if last else (1, 1)
        message = "unexpected end of file"
        length = len(last) if last else 1
    else:
        line, column = token.line, token.column
        shown = token.type if token.type in ("DOC", "HEADER") else repr(str(token))[1:-1]
        what = {"DOC": "documentation comment", "HEADER": "initial comment"}.get(shown)
        message = f"unexpected {what}" if what else f"unexpected `{shown}`"
        length = 3 if what else max(1, len(str(token)))
    hint = _hint(token, expected)
    return SyntaxError_(message, line, column, hint, length)


def _hint(token: Token, expected: list[str]) -> str | None:
    if (
        token.type in TERMINAL_TEXT
        and token.type.isalpha()
        and token.type
        not in (
            "IDENT",
            "NUMBER",
            "STRING",
            "RANGE",
            "DOC",
            "HEADER",
            "$END",
        )
        and "a name" in expected
        and str(token).isidentifier()
    ):
        return f"`{token}` is a keyword and cannot be used as a name"
    if token.type == "DOC":
        return "documentation comments are allowed only before declarations, `if` and `else`"
    if token.type == "HEADER":
        return "a comment starting with `/***` is allowed only at the very start of a file"
    if len(expected) <= 6:
        return "expected " + " or ".join(expected)
    return None
