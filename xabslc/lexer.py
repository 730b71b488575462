"""The XABSL lexer: one compiled regular expression, reproducing the original's quirks.

It yields ``(terminal, text, line, column)`` tuples whose terminal names are those declared in
``xabsl.lark``. Lexical errors are fatal for their file (LANGUAGE.md section 2) and raise
:class:`LexError`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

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

# Keywords first, accepted only when the whole run of name characters and `-` is the keyword.
# Blanks and tabs are eaten in front of every token; a line break run is a match of its own.
# Keywords are recognised afterwards, only when no `-` follows (the run quirk of 2.4).
_MASTER = re.compile(
    r"""[ \t]*(?:
    (?P<ws>[\r\n][ \t\r\n]*)
  | (?P<name>@?[A-Za-z_][A-Za-z0-9_.]*)
  | (?P<op><=|>=|==|!=|&&|\|\||[%!<>{}();+\-=,?:|])
  | (?P<number>[0-9]+(?:\.[0-9]*)?)
  | (?P<header>/\*\*\*.*?\*/)
  | (?P<doc>/\*\*.*?\*/)
  | (?P<block>/\*.*?\*/)
  | (?P<open>/\*)
  | (?P<line>//[^\r\n]*[\r\n])
  | (?P<stray>\*/)
  | (?P<star>[*/])
  | (?P<string>"[^"]*")
  | (?P<openstring>")
  | (?P<range>\[[^\]]*\])
  | (?P<openrange>\[)
  | (?P<bad>.)
  | $)""",
    re.VERBOSE | re.DOTALL,
)
_KEYWORD_TYPE = {word: word.upper() for word in KEYWORDS}

# A token: (terminal name, text, line, column). Tuples keep the lexer fast.
Tok = tuple[str, str, int, int]


@dataclass
class LexError(Exception):
    """A fatal lexical error at a 1-based line and column; ``tokens`` are those before it."""

    message: str
    line: int
    column: int
    hint: str | None = None
    tokens: list[Tok] | None = None

    def __str__(self) -> str:
        return f"{self.line}:{self.column}: {self.message}"


_SIMPLE = {"number": "NUMBER", "range": "RANGE"}
_FAIL = {
    "open": ("comment is never closed", "close it with `*/`"),
    "stray": ("`*/` outside a comment", None),
    "openstring": ("string is never closed", 'close it with `"`'),
    "openrange": ("range is never closed", "close it with `]`"),
}


def tokenize(text: str) -> list[Tok]:
    """All tokens of ``text`` (comments dropped, doc and initial comments kept)."""
    tokens: list[Tok] = []
    append = tokens.append
    line, line_start = 1, 0
    for m in _MASTER.finditer(text):
        kind = m.lastgroup
        if kind is None:  # blanks at the very end
            continue
        value = m.group(kind)
        pos = m.start(kind)
        if kind == "name":
            if value in _KEYWORD_TYPE and not text.startswith("-", m.end()):
                append((_KEYWORD_TYPE[value], value, line, pos - line_start + 1))
            else:
                append(("IDENT", value, line, pos - line_start + 1))
            continue
        if kind == "op" or kind == "star":
            append((PUNCTUATION[value], value, line, pos - line_start + 1))
            continue
        if kind == "ws" or kind == "line" or kind == "block":
            newlines = value.count("\n")
            if newlines:
                line += newlines
                line_start = pos + value.rindex("\n") + 1
            continue
        column = pos - line_start + 1
        if kind == "number" or kind == "range":
            append((_SIMPLE[kind], value, line, column))
        elif kind == "doc":
            append(("DOC", value[3:-2].strip(), line, column))
        elif kind == "string":
            append(("STRING", value[1:-1], line, column))
        elif kind == "header":
            append(("HEADER", value[4:-2], line, column))
        elif kind == "bad":
            hint = "a number needs a digit before the point (`0.5`)" if value == "." else None
            raise LexError(f"illegal character `{_show(value)}`", line, column, hint, tokens)
        else:
            message, hint = _FAIL[kind]
            raise LexError(message, line, column, hint, tokens)
        if kind != "number":
            newlines = value.count("\n")
            if newlines:
                line += newlines
                line_start = pos + value.rindex("\n") + 1
    return tokens


def _show(char: str) -> str:
    return char if char.isprintable() else f"\\x{ord(char):02x}"
