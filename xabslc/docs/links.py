"""Where every documented element lives: page file names, anchors and linked source text."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from markupsafe import Markup, escape

from ..model import Program, SymbolKind

INDEX = "index.html"
SYMBOLS = "symbols.html"
BEHAVIORS = "behaviors.html"
PLATFORM = "platform.html"
COVERAGE = "coverage.html"

_UNSAFE = re.compile(r"[^A-Za-z0-9_.-]")


def slug(name: str) -> str:
    """A file-name-safe form of ``name`` (identifiers pass unchanged)."""
    return _UNSAFE.sub(lambda m: f"_{ord(m.group()):02x}", name)


def option_page(name: str) -> str:
    return f"option-{slug(name)}.html"


def agent_page(name: str) -> str:
    return f"agent-{slug(name)}.html"


def state_anchor(name: str) -> str:
    return f"state-{slug(name)}"


def param_anchor(name: str) -> str:
    return f"param-{slug(name)}"


def symbol_anchor(kind: SymbolKind, name: str) -> str:
    return f"{kind.value}-{slug(name)}"


def enum_anchor(name: str) -> str:
    return f"enum-{slug(name)}"


def const_anchor(name: str) -> str:
    return f"const-{slug(name)}"


def behavior_anchor(name: str) -> str:
    return f"behavior-{slug(name)}"


_WORD = re.compile(r"(@?[A-Za-z_][A-Za-z0-9_.]*)(\s*=(?!=))?")


@dataclass
class Linker:
    """Turns expression text into HTML whose names link to their declarations."""

    read: dict[str, str] = field(default_factory=dict)  # name in an expression -> href
    written: dict[tuple[SymbolKind, str], str] = field(default_factory=dict)

    @classmethod
    def of(cls, program: Program) -> Linker:
        linker = cls()
        for symbol in sorted(program.symbols, key=lambda s: s.kind is SymbolKind.OUTPUT):
            href = f"{SYMBOLS}#{symbol_anchor(symbol.kind, symbol.name)}"
            linker.read.setdefault(symbol.name, href)
            linker.written[(symbol.kind, symbol.name)] = href
        for name in program.constants:
            linker.read.setdefault(name, f"{SYMBOLS}#{const_anchor(name)}")
        for enum in program.enumerations.values():
            for value in enum.values:
                linker.read.setdefault(value, f"{SYMBOLS}#{enum_anchor(enum.name)}")
        return linker

    def expression(self, text: str, option: str | None = None) -> Markup:
        """``text`` escaped, with known names linked (``@p`` to ``option``'s parameter p).

        Names followed by a single ``=`` are argument names and stay plain.
        """
        out: list[str] = []
        last = 0
        for match in _WORD.finditer(text):
            out.append(str(escape(text[last : match.start()])))
            word, assign = match.group(1), match.group(2)
            href = None
            if not assign:
                if word.startswith("@"):
                    href = f"#{param_anchor(f'{option}.{word[1:]}')}" if option else None
                else:
                    href = self.read.get(word)
            out.append(_link(word, href) + str(escape(assign or "")))
            last = match.end()
        out.append(str(escape(text[last:])))
        return Markup("".join(out))

    def target(self, kind: SymbolKind, name: str) -> Markup:
        return Markup(_link(name, self.written.get((kind, name))))


def _link(text: str, href: str | None) -> str:
    if href is None:
        return str(escape(text))
    return f'<a href="{escape(href)}">{escape(text)}</a>'
