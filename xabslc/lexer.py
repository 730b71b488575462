"""The XABSL lexer: one compiled regular expression, reproducing the original's quirks.

It yields lark tokens whose types are the terminal names declared in ``xabsl.lark``. Lexical
errors are fatal for their file (LANGUAGE.md section 2) and raise :class:`LexError`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from lark import Token

KEYWORDS: frozenset[str] = frozenset(
    "option state initial target common decision action if else goto stay true false "
    "state_time option_time action_done conflict capacity synchronized agent namespace "
    "behavior include enum input output internal bool float const function".split()
)

# Operator text -> terminal name; the display text of a terminal is its key here.
PUNCTUATION: dict[str, str] = {
    "<=": "LE",
    ">=": "GE",
    "==": "EQ",
    "!=": "NE",
    "&&": "AND",
    "||": "OR",
    "%": "PERCENT",
    "!": "BANG",
    "<": "LT",
    ">": "GT",
    "{": "LBRACE",
    "}": "RBRACE",
    "(": "LPAR",
    ")": "RPAR",
    ";": "SEMI",
    "+": "PLUS",
    "-": "MINUS",
    "*": "STAR",
    "/": "SLASH",
    "=": "ASSIGN",
    ",": "COMMA",
    "?": "QMARK",
    ":": "COLON",
    "|": "BAR",
}

# How a terminal is shown to a user ("expected `;`").
TERMINAL_TEXT: dict[str, str] = {
    **{name: f"`{text}`" for text, name in PUNCTUATION.items()},
    **{word.upper(): f"`{word}`" for word in KEYWORDS},
    "IDENT": "a name",
    "NUMBER": "a number",
    "STRING": "a string",
    "RANGE": "a range `[..]`",
    "DOC": "a documentation comment",
    "HEADER": "an initial comment",
    "$END": "the end of the file",
}

_MASTER = re.compile(
    r"""
    (?P<ws>[ \t\r\n]+)
  | (?P<header>/\*\*\*.*?\*/)
  | (?P<doc>/\*\*.*?\*/)
  | (?P<block>/\*.*?\*/)
  | (?P<open>/\*)
  | (?P<line>//[^\r\n]*[\r\n])
  | (?P<stray>\*/)
  | (?P<word>[A-Za-z_][A-Za-z0-9_.\-]*)
  | (?P<param>@[A-Za-z_][A-Za-z0-9_.]*)
  | (?P<number>[0-9]+(?:\.[0-9]*)?)
  | (?P<string>"[^"]*")
  | (?P<openstring>")
  | (?P<range>\[[^\]]*\])
  | (?P<openrange>\[)
  | (?P<op><=|>=|==|!=|&&|\|\||[%!<>{}();+\-*/=,?:|])
    """,
    re.VERBOSE | re.DOTALL,
)
_NAME_END = re.compile(r"[A-Za-z0-9_.]*")
_KEYWORD_TYPE = {word: word.upper() for word in KEYWORDS}


@dataclass
class LexError(Exception):
    """A fatal lexical error at a 1-based line and column."""

    message: str
    line: int
    column: int
    hint: str | None = None

    def __str__(self) -> str:
        return f"{self.line}:{self.column}: {self.message}"


def tokenize(text: str) -> list[Token]:
    """All tokens of ``text`` (comments dropped, doc and initial comments kept)."""
    tokens: list[Token] = []
    append = tokens.append
    match = _MASTER.match
    pos, line, line_start, size = 0, 1, 0, len(text)
    while pos < size:
        m = match(text, pos)
        column = pos - line_start + 1
        if m is None:
            raise LexError(
                f"illegal character `{_show(text[pos])}`",
                line,
                column,
                "a number needs a digit before the point (`0.5`)" if text[pos] == "." else None,
            )
        kind = m.lastgroup
        end = m.end()
        value = m.group()
        if kind == "word":
            if value in _KEYWORD_TYPE:
                append(Token(_KEYWORD_TYPE[value], value, pos, line, column))
            else:
                if "-" in value:  # the keyword run is cut back to a name (LANGUAGE.md 2.4)
                    end = _NAME_END.match(text, pos + 1).end()
                    value = text[pos:end]
                append(Token("IDENT", value, pos, line, column))
        elif kind == "op":
            append(Token(PUNCTUATION[value], value, pos, line, column))
        elif kind == "number":
            append(Token("NUMBER", value, pos, line, column))
        elif kind == "param":
            append(Token("IDENT", value, pos, line, column))
        elif kind == "doc":
            append(Token("DOC", value[3:-2].strip(), pos, line, column))
        elif kind == "string":
            append(Token("STRING", value[1:-1], pos, line, column))
        elif kind == "range":
            append(Token("RANGE", value, pos, line, column))
        elif kind == "header":
            append(Token("HEADER", value[4:-2], pos, line, column))
        elif kind == "open":
            raise LexError("comment is never closed", line, column, "close it with `*/`")
        elif kind == "openstring":
            raise LexError("string is never closed", line, column, 'close it with `"`')
        elif kind == "openrange":
            raise LexError("range is never closed", line, column, "close it with `]`")
        elif kind == "stray":
            raise LexError("`*/` outside a comment", line, column)
        newlines = value.count("\n") if kind != "word" else 0
        if newlines:
            line += newlines
            line_start = pos + value.rindex("\n") + 1
        pos = end
    return tokens


def _show(char: str) -> str:
    return char if char.isprintable() else f"\\x{ord(char):02x}"
