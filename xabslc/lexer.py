"""The XABSL lexer: one compiled regular expression, reproducing the original's quirks.

It yields ``(terminal, text, offset)`` tuples whose terminal names are those declared in
``xabsl.lark``. Lexical errors are fatal for their file (LANGUAGE.md section 2) and raise
:class:`LexError`.
"""

from __future__ import annotations

import re
from bisect import bisect_right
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
# White space is eaten in front of every token; positions are offsets (see line_column).
# Keywords are recognised afterwards, only when no `-` follows (the run quirk of 2.4).
_MASTER = re.compile(
    r"""[ \t\r\n]*(?:
    (?P<name>@?[A-Za-z_][A-Za-z0-9_.]*)
  | (?P<op><=|>=|==|!=|&&|\|\||[%!<>{}();+\-=,?:|])
  | (?P<number>[0-9]+(?:\.[0-9]*)?)
  | (?P<header>/\*\*\*.*?\*/)
  | (?P<doc>/\*\*(?!\*).*?\*/)
  | (?P<block>/\*(?!\*).*?\*/)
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

# A token: (terminal name, text, offset). Tuples keep the lexer fast.
Tok = tuple[str, str, int]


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
    for m in _MASTER.finditer(text):
        kind = m.lastgroup
        if kind == "name":
            value = m.group(kind)
            if value in _KEYWORD_TYPE and not text.startswith("-", m.end()):
                append((_KEYWORD_TYPE[value], value, m.start(kind)))
            else:
                append(("IDENT", value, m.start(kind)))
        elif kind == "op" or kind == "star":
            value = m.group(kind)
            append((PUNCTUATION[value], value, m.start(kind)))
        elif kind == "number":
            append(("NUMBER", m.group(kind), m.start(kind)))
        elif kind is None or kind == "line" or kind == "block":
            continue  # white space at the end, comments
        else:
            _other(kind, m.group(kind), m.start(kind), text, tokens)
    return tokens


def _other(kind: str, value: str, pos: int, text: str, tokens: list[Tok]) -> None:
    if kind == "range":
        tokens.append(("RANGE", value, pos))
    elif kind == "doc":
        tokens.append(("DOC", value[3:-2].strip(), pos))
    elif kind == "string":
        tokens.append(("STRING", value[1:-1], pos))
    elif kind == "header":
        tokens.append(("HEADER", value[4:-2], pos))
    elif kind == "bad":
        hint = "a number needs a digit before the point (`0.5`)" if value == "." else None
        line, column = line_column(text, pos)
        raise LexError(f"illegal character `{_show(value)}`", line, column, hint, tokens)
    else:
        message, hint = _FAIL[kind]
        line, column = line_column(text, pos)
        raise LexError(message, line, column, hint, tokens)


def line_column(text: str, offset: int) -> tuple[int, int]:
    """1-based line (counting LF) and column of a character offset."""
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


class LineTable:
    """Offsets to lines and columns for one text, by binary search over its line starts."""

    def __init__(self, text: str) -> None:
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def __call__(self, offset: int) -> tuple[int, int]:
        line = bisect_right(self.starts, offset)
        return line, offset - self.starts[line - 1] + 1


def _show(char: str) -> str:
    return char if char.isprintable() else f"\\x{ord(char):02x}"
