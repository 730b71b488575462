"""Which source files are the platform's: declarations a behaviour uses but does not own.

A file is the platform's when it lies outside the agents file's folder (a team including the
symbols of the robot it runs on) or when a line of it is the pragma comment
``// xabsl: platform``. The platform declares everything the robot offers; a team uses what
it needs, so the platform's unused symbols and constants are not worth a warning.
"""

from __future__ import annotations

import os
import re
from functools import lru_cache

from .model import Program

PRAGMA = "// xabsl: platform"
_PRAGMA = re.compile(r"^[ \t]*//[ \t]*xabsl:[ \t]*platform[ \t]*\r?$", re.MULTILINE)


def has_pragma(text: str) -> bool:
    """True when ``text`` holds the platform pragma on a line of its own."""
    return "xabsl:" in text and _PRAGMA.search(text) is not None  # the test first: fast


@lru_cache(maxsize=4096)  # an editor asks for every file after every edit
def outside(file: str, folder: str) -> bool:
    """True when ``file`` does not lie in ``folder`` or below it."""
    relative = os.path.relpath(os.path.abspath(file), os.path.abspath(folder))
    return relative == os.pardir or relative.startswith(os.pardir + os.sep)


def platform_files(agents_file: str, texts: dict[str, str]) -> set[str]:
    """The files of ``texts`` (path to source text) that are the platform's."""
    folder = os.path.dirname(agents_file) or os.curdir
    return {path for path, text in texts.items() if outside(path, folder) or has_pragma(text)}


def mark_platform(program: Program, agents_file: str, texts: dict[str, str]) -> None:
    """Set ``platform`` on every namespace of ``program`` declared in a platform file."""
    platform = platform_files(agents_file, texts)
    for namespace in program.namespaces:
        namespace.platform = namespace.span is not None and namespace.span.file in platform
