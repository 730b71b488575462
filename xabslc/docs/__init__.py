"""A static HTML site documenting a checked XABSL program.

>>> from xabslc import compile_file
>>> from xabslc.docs import write_site
>>> write_site(compile_file("agents.xabsl").model, Path("site"))

Graphs are written as DOT (``graphs/*.dot``) and rendered to SVG with a system ``dot`` when
there is one, else with the bundled ``graphviz-pure`` executable; ``XABSLC_DOT`` names another
renderer. Self-loops (``stay``) are left out of the state-machine graphs unless
``self_loops=True`` is passed or ``XABSLC_DOC_SELF_LOOPS=1`` is set.
"""

from __future__ import annotations

from .render import GraphRenderError, find_renderer
from .site import DocsError, write_site

__all__ = ["DocsError", "GraphRenderError", "find_renderer", "write_site"]
