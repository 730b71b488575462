"""The platform's interface: what the platform files declare (symbols, enumerations,
constants, basic behaviours), as a page of the site and as Markdown.

    python -m xabslc.platform_doc behaviors/soccer/agents.xabsl > docs/platform.md
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..model import Behavior, Constant, Enumeration, Namespace, Parameter, Program, Symbol, Type


@dataclass
class Section:
    """One platform namespace and what it declares, in declaration order."""

    namespace: Namespace
    enumerations: list[Enumeration] = field(default_factory=list)
    symbols: list[Symbol] = field(default_factory=list)
    constants: list[Constant] = field(default_factory=list)
    behaviors: list[Behavior] = field(default_factory=list)


def platform_sections(program: Program) -> list[Section]:
    """The platform's namespaces of ``program`` (none when it has no platform files)."""
    sections = {ns.name: Section(ns) for ns in program.namespaces if ns.platform}
    for e in program.enumerations.values():
        if e.namespace in sections:
            sections[e.namespace].enumerations.append(e)
    for s in program.symbols:
        if s.namespace in sections:
            sections[s.namespace].symbols.append(s)
    for c in program.constants.values():
        if c.namespace in sections:
            sections[c.namespace].constants.append(c)
    for b in program.behaviors.values():
        if b.namespace in sections:
            sections[b.namespace].behaviors.append(b)
    return list(sections.values())


def _flat(text: str | None) -> str:
    return " ".join(text.split()).replace("|", "\\|") if text else ""


def _type(t: Type) -> str:
    return f"enum `{t.enum}`" if t.enum else str(t)


def _cell(text: str | None) -> str:
    return f"`{text}`" if text else ""


def _parameters(params: list[Parameter]) -> str:
    return ", ".join(
        f"`{p.short}`: {_type(p.type)}"
        + (f" {p.range}" if p.range else "")
        + (f" {p.measure}" if p.measure else "")
        for p in params
    )


def markdown(program: Program, title: str, command: str) -> str:
    """The platform's interface as a Markdown page; ``command`` is how it was made."""
    out = [
        f"# {title}",
        "",
        f"Generated from the platform files by `{command}`; do not edit by hand.",
        "Ranges and units are those the declarations give (`[min..max]`, a unit such as `mm`).",
    ]
    for section in platform_sections(program):
        ns = section.namespace
        if out[-1] != "":
            out.append("")
        out += [f"## {ns.title} (`{ns.name}`)", ""]
        if ns.doc:
            out += [_flat(ns.doc), ""]
        if section.enumerations:
            out += [
                "### Enumerations",
                "",
                "| enumeration | elements | description |",
                "|---|---|---|",
            ]
            for e in section.enumerations:
                elements = ", ".join(f"`{v.rsplit('.', 1)[-1]}`" for v in e.values)
                kind = " (internal)" if e.internal else ""
                out.append(f"| `{e.name}`{kind} | {elements} | {_flat(e.doc)} |")
            out.append("")
        if section.symbols:
            out += [
                "### Symbols",
                "",
                "| symbol | kind | type | range | unit | description |",
                "|---|---|---|---|---|---|",
            ]
            for s in section.symbols:
                name = f"`{s.name}`" + (f"({_parameters(s.parameters)})" if s.parameters else "")
                out.append(
                    f"| {name} | {s.kind.value} | {_type(s.type)} | {_cell(s.range)} | "
                    f"{_cell(s.measure)} | {_flat(s.doc)} |"
                )
            out.append("")
        if section.constants:
            out += [
                "### Constants",
                "",
                "| constant | value | unit | description |",
                "|---|---|---|---|",
            ]
            for c in section.constants:
                out.append(f"| `{c.name}` | {c.text} | {_cell(c.measure)} | {_flat(c.doc)} |")
            out.append("")
        if section.behaviors:
            out += ["### Basic behaviours", ""]
            for b in section.behaviors:
                out += [f"#### `{b.name}`", ""]
                if b.doc:
                    out += [_flat(b.doc), ""]
                if b.parameters:
                    out += [
                        "| parameter | type | range | unit | description |",
                        "|---|---|---|---|---|",
                    ]
                    for p in b.parameters:
                        out.append(
                            f"| `{p.short}` | {_type(p.type)} | {_cell(p.range)} | "
                            f"{_cell(p.measure)} | {_flat(p.doc)} |"
                        )
                    out.append("")
                else:
                    out += ["No parameters.", ""]
    while out and out[-1] == "":
        out.pop()
    return "\n".join(out) + "\n"
