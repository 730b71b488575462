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

# One token per match, white space in front of it eaten; the text alone tells the token's kind.
# Keywords are recognised afterwards, only when no `-` follows (the run quirk of 2.4).
_TOKEN = re.compile(
    r"""[ \t\r\n]*(
    @?[A-Za-z_][A-Za-z0-9_.]*
  | <=|>=|==|!=|&&|\|\||[%!<>{}();+\-=,?:|]
  | [0-9]+(?:\.[0-9]*)?
  | /\*\*\*.*?\*/ | /\*\*(?!\*).*?\*/ | /\*(?!\*).*?\*/ | /\*
  | //[^\r\n]*[\r\n]
  | \*/ | [*/]
  | "[^"]*" | "
  | \[[^\]]*\] | \[
  | .
  | $)""",
    re.VERBOSE | re.DOTALL,
)
_NAME_START = frozenset("_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ")
_DIGITS = frozenset("0123456789")
_KEYWORD_TYPE = {word: word.upper() for word in KEYWORDS}
_FIXED = {**_KEYWORD_TYPE, **PUNCTUATION}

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


def tokenize(text: str) -> list[Tok]:
    """All tokens of ``text`` (comments dropped, doc and initial comments kept)."""
    tokens: list[Tok] = []
    append = tokens.append
    starts = text.startswith
    fixed = _FIXED.get
    # matched one at a time: a lexical error stops the work where it is
    for match in _TOKEN.finditer(text):
        value = match.group(1)
        pos = match.start(1)
        kind = fixed(value)
        first = value[:1]
        if kind is not None:
            if first in _NAME_START and starts("-", pos + len(value)):
                kind = "IDENT"  # `state_time-100`: the keyword run is not a keyword
            append((kind, value, pos))
        elif first in _NAME_START or (first == "@" and len(value) > 1):
            append(("IDENT", value, pos))
        elif first in _DIGITS:
            append(("NUMBER", value, pos))
        elif value:
            _other(value, pos, text, tokens)
    return tokens


def _other(value: str, pos: int, text: str, tokens: list[Tok]) -> None:
    """Comments, strings, ranges and lexical errors."""
    closed = len(value) >= 2
    if value.startswith("/*"):
        closed = len(value) >= 4 and value.endswith("*/")
        if closed and value.startswith("/***"):
            tokens.append(("HEADER", value[4:-2], pos))
        elif closed and value.startswith("/**"):
            tokens.append(("DOC", value[3:-2].strip(), pos))
        elif closed:
            return  # a block comment
        else:
            _fail(text, pos, tokens, "comment is never closed", "close it with `*/`")
    elif value.startswith("//"):
        return
    elif value.startswith('"') and closed:
        tokens.append(("STRING", value[1:-1], pos))
    elif value.startswith("[") and closed:
        tokens.append(("RANGE", value, pos))
    elif value == '"':
        _fail(text, pos, tokens, "string is never closed", 'close it with `"`')
    elif value == "[":
        _fail(text, pos, tokens, "range is never closed", "close it with `]`")
    elif value == "*/":
        _fail(text, pos, tokens, "`*/` outside a comment", None)
    else:
        hint = "a number needs a digit before the point (`0.5`)" if value == "." else None
        _fail(text, pos, tokens, f"illegal character `{_show(value)}`", hint)


def _fail(text: str, pos: int, tokens: list[Tok], message: str, hint: str | None) -> None:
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
