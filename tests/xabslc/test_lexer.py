"""The lexer's quirks (LANGUAGE.md section 2)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from xabslc.lexer import LexError, LineTable, line_column, tokenize


def kinds(text: str) -> list[tuple[str, str]]:
    return [(t[0], t[1]) for t in tokenize(text)]


def test_keyword_glued_to_minus_is_a_name() -> None:
    assert kinds("state_time-100") == [("IDENT", "state_time"), ("MINUS", "-"), ("NUMBER", "100")]
    assert kinds("state_time - 100")[0] == ("STATE_TIME", "state_time")


def test_dotted_words_with_keyword_prefix_are_names() -> None:
    assert kinds("state.value option_timer action.ready @speed.x") == [
        ("IDENT", "state.value"),
        ("IDENT", "option_timer"),
        ("IDENT", "action.ready"),
        ("IDENT", "@speed.x"),
    ]


def test_numbers_have_no_exponent_and_keep_their_text() -> None:
    assert kinds("1.5E3 3. 007") == [
        ("NUMBER", "1.5"),
        ("IDENT", "E3"),
        ("NUMBER", "3."),
        ("NUMBER", "007"),
    ]


def test_comments_doc_and_initial_comments() -> None:
    text = "/***\nTitle: T\n*/ a // x\n/* b */ /** doc */ c"
    assert kinds(text) == [
        ("HEADER", "\nTitle: T\n"),
        ("IDENT", "a"),
        ("DOC", "doc"),
        ("IDENT", "c"),
    ]


def test_empty_doc_comment_runs_to_the_next_close() -> None:
    assert kinds("/**/ a */ b") == [("DOC", "/ a"), ("IDENT", "b")]


def test_line_comment_at_end_of_file_without_line_break_is_division() -> None:
    assert [k for k, _ in kinds("a // b")] == ["IDENT", "SLASH", "SLASH", "IDENT"]


def test_line_and_column_count_lf_and_ignore_cr() -> None:
    text = "a\r\n  b\n\tc"
    table = LineTable(text)
    places = [(line_column(text, t[2]), table(t[2])) for t in tokenize(text)]
    assert places == [((1, 1), (1, 1)), ((2, 3), (2, 3)), ((3, 2), (3, 2))]


def test_strings_and_ranges_are_verbatim() -> None:
    assert kinds('"a b" [-100..100]') == [("STRING", "a b"), ("RANGE", "[-100..100]")]


@pytest.mark.parametrize(
    ("text", "message", "line"),
    [
        ("a\n/* never closed", "comment is never closed", 2),
        ("a # b", "illegal character `#`", 1),
        ("x = .5", "illegal character `.`", 1),
        ("a */", "`*/` outside a comment", 1),
        ('"open', "string is never closed", 1),
        ("&", "illegal character `&`", 1),
    ],
)
def test_lexical_errors_name_their_place(text: str, message: str, line: int) -> None:
    with pytest.raises(LexError) as err:
        tokenize(text)
    assert err.value.message == message and err.value.line == line


def test_three_stars_always_open_an_initial_comment() -> None:
    assert kinds("/***/ x */ a") == [("HEADER", "/ x "), ("IDENT", "a")]
    with pytest.raises(LexError):
        tokenize("a /***/")


@settings(max_examples=300, derandomize=True)
@given(st.text(alphabet='ab_@.-09 \t\r\n/*"[]{}();=<>!&|?:,#%+', max_size=60))
def test_tokens_point_at_their_text_in_order(text: str) -> None:
    try:
        tokens = tokenize(text)
    except LexError as err:
        assert err.line >= 1 and err.column >= 1
        return
    offsets = [t[2] for t in tokens]
    assert offsets == sorted(set(offsets))
    for kind, value, pos in tokens:
        if kind not in ("DOC", "HEADER", "STRING"):
            assert text[pos : pos + len(value)] == value
