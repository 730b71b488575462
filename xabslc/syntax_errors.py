"""Syntax errors: what the parser could not accept, a hint about it, and the errors after it.

After the first error of a file, each later state, agent or namespace declaration is read on its
own (``resume``), so one run reports the first syntax error of every declaration.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .lalr import Stuck, Tables, drive
from .lexer import KEYWORDS, TERMINAL_TEXT, Tok, line_column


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


_WORDS = frozenset(k.upper() for k in KEYWORDS)


def describe(t: Tables, stuck: Stuck, tokens: list[Tok], text: str) -> SyntaxError_:
    """The error for the token the automaton got stuck at, with a hint where one helps."""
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
        hint = _expect(expected)  # type: ignore[assignment]  # no hint when too many
    return SyntaxError_(message, line, column, hint, length)


def _expect(expected: list[str]) -> str | None:
    return "expected " + " or ".join(expected) if 0 < len(expected) <= 6 else None


# Where a declaration that can be parsed on its own begins: (its start symbol, first tokens).
_RESUME = {"STATE": "state", "AGENT": "agent"}
_PREFIX = {"state": ("INITIAL", "TARGET"), "agent": ("DOC",)}
_NS_ITEM = frozenset("DOC FLOAT BOOL ENUM INPUT OUTPUT INTERNAL CONST BEHAVIOR".split())
_NESTING = {"LBRACE": (1, 0), "RBRACE": (-1, 0), "LPAR": (0, 1), "RPAR": (0, -1)}


def resume(t: Tables, tokens: list[Tok], after: int, text: str) -> list[SyntaxError_]:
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
            drive(t, tokens[begin:stop], symbol)
        except Stuck as stuck:
            # an unfinished part is reported at the token after it (or the end of the file)
            at = begin + stuck.index
            at = len(tokens) if at == stop and last and symbol == "state" else at
            errors.append(describe(t, Stuck(at, stuck.state), tokens, text))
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
