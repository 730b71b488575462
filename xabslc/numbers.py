"""Number printing of the intermediate code (INTERMEDIATE_CODE.md section 5), in one place."""

from __future__ import annotations


def float_text(x: float) -> str:
    """``%#.15g`` (``%#.14e`` when that ends in a point) without trailing mantissa zeros."""
    s = f"{x:#.15g}"
    k = s.find("e") if "e" in s else len(s)
    if not s[k - 1].isdigit():
        s = f"{x:#.14e}"
        k = s.find("e") if "e" in s else len(s)
    # `#` keeps the point, so stripping zeros stops at it; one digit stays after the point
    mantissa = s[:k].rstrip("0")
    if mantissa.endswith("."):
        mantissa += "0"
    return mantissa + s[k:]


def number_text(x: float) -> str:
    """A literal's value: the exact integer when integral, else :func:`float_text`."""
    return str(int(x)) if x == int(x) else float_text(x)


def negated_text(text: str) -> str:
    """The text of a literal after folding one unary minus into it (section 5.2)."""
    return float_text(-float(text))


def literal_text(text: str) -> str:
    """How a (possibly folded) literal text is printed after ``v``."""
    return number_text(float(text))
