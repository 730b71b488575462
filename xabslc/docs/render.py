"""DOT to SVG with a Graphviz command: ``$XABSLC_DOT``, a system ``dot`` or ``graphviz-pure``."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ENVIRONMENT = "XABSLC_DOT"  # a renderer command, or "none" to write DOT only


class GraphRenderError(Exception):
    """Graphviz failed on one graph (``graph`` names it) or could not be run."""

    def __init__(self, message: str, graph: str | None = None) -> None:
        super().__init__(f"{graph}: {message}" if graph else message)
        self.graph = graph


def find_renderer() -> Path | None:
    """The Graphviz command to use, or None when there is none.

    ``$XABSLC_DOT`` wins (``none`` disables rendering); then ``dot`` on PATH; then the
    ``graphviz-pure`` executable installed beside this Python, then on PATH.
    """
    chosen = os.environ.get(ENVIRONMENT)
    if chosen is not None:
        if chosen.strip().lower() in ("", "none"):
            return None
        found = shutil.which(chosen)
        if found is None:
            raise GraphRenderError(f"{ENVIRONMENT}={chosen!r} is not an executable command")
        return Path(found)
    for candidate in (
        shutil.which("dot"),
        _beside_python("graphviz-pure"),
        shutil.which("graphviz-pure"),
    ):
        if candidate:
            return Path(candidate)
    return None


def _beside_python(name: str) -> str | None:
    folder = Path(sys.executable).parent  # a venv's bin folder; not resolved on purpose
    for path in (folder / name, folder / f"{name}.exe"):
        if path.is_file() and os.access(path, os.X_OK):
            return str(path)
    return None


def render_svg(dot: str, renderer: Path, graph: str) -> str:
    """The SVG of the DOT text ``dot``, from the DOT file name ``graph`` (for messages)."""
    try:
        done = subprocess.run(
            [str(renderer), "-Tsvg"],
            input=dot.encode("utf-8"),
            capture_output=True,
            timeout=120,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired) as err:
        raise GraphRenderError(f"cannot run {renderer}: {err}", graph) from err
    if done.returncode != 0 or b"<svg" not in done.stdout:
        message = done.stderr.decode("utf-8", "replace").strip() or f"exit {done.returncode}"
        raise GraphRenderError(f"{renderer.name} failed: {message}", graph)
    return done.stdout.decode("utf-8")


def inline(svg: str) -> str:
    """The ``<svg>`` element alone, for embedding in HTML (no XML prolog, DOCTYPE, comment)."""
    start = svg.find("<svg")
    return svg[start:].strip() if start >= 0 else svg
