"""The site: pages from jinja2 templates, graphs as DOT and SVG, written all at once."""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import jinja2
from markupsafe import Markup, escape

from ..coverage import OptionCoverage
from ..model import Option, Program, State, Symbol, SymbolKind, Type
from . import graphs, links
from .interface import platform_sections
from .links import Linker
from .pseudo import Line, action_lines, decision_lines
from .render import GraphRenderError, find_renderer, inline, render_svg
from .transitions import Edge, edges
from .xref import CrossReference, Place, reachable

HERE = Path(__file__).parent
MARKER = ".xabslc-docs"  # marks a folder this module wrote, so that it may replace it
SELF_LOOPS = "XABSLC_DOC_SELF_LOOPS"  # "1": draw stay transitions in state-machine graphs
_OFF = ("", "0", "false", "no", "off")


class DocsError(Exception):
    """The site cannot be written; ``path`` is the folder or file concerned."""

    def __init__(self, message: str, path: Path | None = None) -> None:
        super().__init__(f"{path}: {message}" if path else message)
        self.path = path


def _warn(message: str) -> None:
    print(f"xabslc: warning: {message}", file=sys.stderr)


def write_site(
    program: Program,
    out_dir: str | os.PathLike[str],
    *,
    self_loops: bool | None = None,
    warn: Callable[[str], None] = _warn,
    coverage: list[OptionCoverage] | None = None,
) -> list[Path]:
    """Write the documentation of ``program`` into ``out_dir``; return the files, sorted.

    The site is built beside ``out_dir`` and moved into place only when complete; an
    existing ``out_dir`` is replaced only if it is empty or an earlier site. Self-loops are
    drawn when ``self_loops`` is true (default: ``$XABSLC_DOC_SELF_LOOPS`` is set and not 0).
    Without a Graphviz renderer the pages and DOT files are written and ``warn`` says so.
    With ``coverage`` (from ``xabslc test``) the site has a page of the tests' coverage.
    """
    target = Path(out_dir)
    check_target(target)
    if self_loops is None:
        self_loops = os.environ.get(SELF_LOOPS, "").strip().lower() not in _OFF
    try:
        renderer = find_renderer()
    except GraphRenderError as err:
        raise DocsError(str(err)) from err
    try:
        files = build(program, renderer, self_loops=self_loops, coverage=coverage)
    except GraphRenderError as err:
        raise DocsError(f"cannot render graph {err}") from err
    if renderer is None:
        warn(
            "no Graphviz renderer found (install graphviz or graphviz-pure, or set XABSLC_DOT); "
            f"wrote the graphs as DOT files only, in {target / 'graphs'}"
        )
    _replace(target, files)
    return sorted(target / name for name in files)


def build(
    program: Program,
    renderer: Path | None,
    *,
    self_loops: bool = False,
    coverage: list[OptionCoverage] | None = None,
) -> dict[str, bytes]:
    """Every file of the site by relative path (``renderer`` None: DOT only)."""
    return _Builder(program, renderer, self_loops, coverage).files()


@dataclass
class Graph:
    dot_path: str
    svg: Markup | None  # inline SVG, None when not rendered


@dataclass
class StatePage:
    state: State
    anchor: str
    marks: list[tuple[str, str]]  # (css class, text)
    actions: list[Line]
    decision: list[Line]
    edges: list[Edge]
    tree: Graph


class _Builder:
    def __init__(
        self,
        program: Program,
        renderer: Path | None,
        self_loops: bool,
        coverage: list[OptionCoverage] | None = None,
    ) -> None:
        self.program = program
        self.coverage = coverage
        self.platform = platform_sections(program)
        self.renderer = renderer
        self.self_loops = self_loops
        self.linker = Linker.of(program)
        self.xref = CrossReference.of(program)
        self.out: dict[str, bytes] = {}
        self.env = jinja2.Environment(
            loader=jinja2.FileSystemLoader(HERE / "templates"),
            autoescape=True,
            undefined=jinja2.StrictUndefined,
            keep_trailing_newline=True,
            trim_blocks=True,
            lstrip_blocks=True,
        )
        self.env.filters["doc"] = _doc_html
        self.env.filters["summary"] = _summary
        self.env.filters["expr"] = self.linker.expression
        self.env.globals.update(
            links=links,
            program=program,
            type_html=self.type_html,
            place_href=place_href,
            place_text=place_text,
            coop_label=graphs.coop_label,
            source_name=self.source_name,
            SymbolKind=SymbolKind,
            has_platform=bool(self.platform),
            has_coverage=coverage is not None,
        )

    def files(self) -> dict[str, bytes]:
        self.out[MARKER] = b"xabslc documentation site\n"
        self.out["static/style.css"] = (HERE / "static" / "style.css").read_bytes()
        self.out["static/graphs.js"] = (HERE / "static" / "graphs.js").read_bytes()
        self.page(links.INDEX, "index.html", title=self.program.title or "Behaviour")
        for agent in self.program.agents:
            options = reachable(self.program, agent.root)
            name = f"agent-{links.slug(agent.name)}"
            dot = graphs.call_graph(self.program, agent.root, options, f"cg-{name}")
            graph = self.graph(f"graphs/{name}", dot)
            self.page(
                links.agent_page(agent.name),
                "agent.html",
                agent=agent,
                options=options,
                graph=graph,
                title=f"Agent {agent.name}",
            )
        for option in self.program.options.values():
            self.option_page(option)
        self.page(links.SYMBOLS, "symbols.html", title="Symbols", groups=self.symbol_groups())
        self.page(links.BEHAVIORS, "behaviors.html", title="Basic behaviours")
        if self.platform:
            self.page(links.PLATFORM, "platform.html", title="Platform", sections=self.platform)
        if self.coverage is not None:
            self.page(links.COVERAGE, "coverage.html", title="Test coverage", options=self.coverage)
        return dict(sorted(self.out.items()))

    def page(self, name: str, template: str, **context: object) -> None:
        text = self.env.get_template(template).render(xref=self.xref, page=name, **context)
        self.out[name] = text.encode("utf-8")

    def graph(self, stem: str, dot: str) -> Graph:
        self.out[f"{stem}.dot"] = dot.encode("utf-8")
        if self.renderer is None:
            return Graph(f"{stem}.dot", None)
        svg = graphs.without_room(render_svg(dot, self.renderer, f"{stem}.dot"))
        self.out[f"{stem}.svg"] = svg.encode("utf-8")
        return Graph(f"{stem}.dot", Markup(inline(svg)))

    def option_page(self, option: Option) -> None:
        stem = f"graphs/option-{links.slug(option.name)}"
        states = []
        all_edges: list[Edge] = []
        for state in option.states:
            found = edges(option, state)
            all_edges.extend(found)
            tree = self.graph(
                f"{stem}--{links.slug(state.name)}", graphs.decision_tree(option, state)
            )
            states.append(
                StatePage(
                    state,
                    links.state_anchor(state.name),
                    _marks(option, state),
                    action_lines(option, state, self.linker),
                    decision_lines(option, state, self.linker),
                    found,
                    tree,
                )
            )
        machine = self.graph(stem, graphs.state_machine(option, all_edges, self.self_loops))
        self.page(
            links.option_page(option.name),
            "option.html",
            option=option,
            states=states,
            graph=machine,
            self_loops=self.self_loops,
            title=f"Option {option.name}",
        )

    def source_name(self, file: str) -> str:
        """``file`` relative to the agents file's folder, so pages do not depend on the checkout."""
        if not self.program.files:
            return file
        try:
            return Path(os.path.relpath(file, os.path.dirname(self.program.files[0]))).as_posix()
        except ValueError:  # another drive
            return file

    def type_html(self, type_: Type) -> Markup:
        if type_.enum is None:
            return Markup(escape(str(type_)))
        href = f"{links.SYMBOLS}#{links.enum_anchor(type_.enum)}"
        return Markup('enum <a href="{}">{}</a>').format(href, type_.enum)

    def symbol_groups(self) -> list[tuple[str, str, list[Symbol]]]:
        groups = []
        for kind, title in (
            (SymbolKind.INPUT, "Input symbols"),
            (SymbolKind.OUTPUT, "Output symbols"),
            (SymbolKind.INTERNAL, "Internal symbols"),
        ):
            members = [s for s in self.program.symbols if s.kind is kind]
            if members:
                groups.append((kind.value, title, members))
        return groups


def _marks(option: Option, state: State) -> list[tuple[str, str]]:
    marks = []
    if state.name == option.initial:
        marks.append(("initial", "initial"))
    if state.target:
        marks.append(("target", "target"))
    coop = graphs.coop_label(state)
    if coop and state.coop is not None:
        marks.append((state.coop.kind, coop))
    return marks


def place_href(place: Place) -> str:
    page = links.option_page(place.option)
    return f"{page}#{links.state_anchor(place.state)}" if place.state else page


def place_text(place: Place) -> str:
    return f"{place.option}.{place.state}" if place.state else f"{place.option} (common)"


def _doc_html(text: str | None) -> Markup:
    """Doc comment text as paragraphs (blank lines separate them)."""
    if not text:
        return Markup("")
    paragraphs = [" ".join(p.split()) for p in text.strip().split("\n\n")]
    return Markup("").join(Markup("<p>{}</p>").format(p) for p in paragraphs if p)


def _summary(text: str | None) -> str:
    """The first sentence of a doc comment."""
    if not text:
        return ""
    flat = " ".join(text.split())
    end = flat.find(". ")
    return flat if end < 0 else flat[: end + 1]


# ---- writing --------------------------------------------------------------------------------


def check_target(target: Path) -> None:
    """DocsError unless a site may be written into ``target`` (new, empty, or an earlier site)."""
    if target.exists() and not target.is_dir():
        raise DocsError("exists and is not a folder", target)
    if target.is_dir() and any(target.iterdir()) and not (target / MARKER).is_file():
        raise DocsError(
            "is not empty and holds no earlier documentation site; choose a new or empty folder",
            target,
        )


def _replace(target: Path, files: dict[str, bytes]) -> None:
    """Write ``files`` into a fresh folder beside ``target``, then swap it into place."""
    parent = target.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        building = Path(tempfile.mkdtemp(prefix=f".{target.name}.new-", dir=parent))
    except OSError as err:
        raise DocsError(f"cannot create a folder: {err.strerror}", parent) from err
    old: Path | None = None
    try:
        for name, data in files.items():
            path = building / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        umask = os.umask(0o022)
        os.umask(umask)
        os.chmod(building, 0o777 & ~umask)
        if target.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=parent))
            os.replace(target, old / "site")
        os.replace(building, target)
    except OSError as err:
        shutil.rmtree(building, ignore_errors=True)
        if old is not None and not target.exists():
            os.replace(old / "site", target)
        raise DocsError(f"cannot write the site: {err.strerror or err}", target) from err
    except BaseException:
        shutil.rmtree(building, ignore_errors=True)
        raise
    finally:
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
