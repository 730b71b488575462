"""docs/language.md: every ```xabsl example compiles (or is refused as its marker says).

Markers in an HTML comment on the line before a block: ``file: NAME`` saves the block as a
file that joins every later example; ``standalone`` compiles the block alone; ``error: TEXT``
expects an error saying TEXT. A block without an agent gets an agents file that includes
every file and starts the block's option (or the first saved option).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from xabslc import compile_file

GUIDE = Path(__file__).resolve().parents[2] / "docs" / "language.md"
BLOCK = re.compile(r"(?:<!-- (?P<marker>[^>]*?) -->\n)?```xabsl\n(?P<code>.*?)```", re.DOTALL)
OPTION = re.compile(r"^\s*option\s+([A-Za-z_][A-Za-z0-9_.]*)", re.MULTILINE)


@dataclass
class Example:
    line: int
    code: str
    marker: str
    files: dict[str, str]  # the files saved before it


def _examples() -> list[Example]:
    text = GUIDE.read_text(encoding="utf-8")
    saved: dict[str, str] = {}
    found = []
    for match in BLOCK.finditer(text):
        marker, code = match.group("marker") or "", match.group("code")
        found.append(
            Example(text.count("\n", 0, match.start("code")) + 1, code, marker, dict(saved))
        )
        if marker.startswith("file:"):
            saved[marker.removeprefix("file:").strip()] = code
    return found


def _compile(example: Example, folder: Path) -> list[str]:
    files = {} if example.marker == "standalone" else dict(example.files)
    name = (
        example.marker.removeprefix("file:").strip() if example.marker.startswith("file:") else ""
    )
    if re.search(r"^\s*agent\s", example.code, re.MULTILINE):
        files["agents.xabsl"] = example.code
    else:
        files[name or "example.xabsl"] = example.code
        options = OPTION.findall(example.code) or [
            o for code in example.files.values() for o in OPTION.findall(code)
        ]
        root = options[0] if options else "doc_root"
        if not options:
            files["doc_root.xabsl"] = "option doc_root {\n  initial state s { action { } }\n}\n"
        includes = "".join(f'include "{f}";\n' for f in files)
        files["agents.xabsl"] = f'{includes}agent doc("Doc", {root});\n'
    for file, code in files.items():
        (folder / file).write_text(code, encoding="utf-8")
    result = compile_file(folder / "agents.xabsl", lint=False)
    return [d.render() for d in result.errors]


EXAMPLES = _examples()


def test_the_guide_has_an_example_of_each_construct() -> None:
    code = "\n".join(e.code for e in EXAMPLES)
    for word in (
        "namespace",
        "input",
        "output",
        "internal",
        "enum",
        "const",
        "behavior",
        "option",
        "initial state",
        "target state",
        "common decision",
        "common action",
        "capacity",
        "synchronized",
        "conflict",
        "state_time",
        "option_time",
        "action_done",
        "include",
        "agent",
        "@speed",
    ):
        assert word in code, word


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda e: f"line{e.line}")
def test_example_compiles(example: Example, tmp_path: Path) -> None:
    errors = _compile(example, tmp_path)
    if example.marker.startswith("error:"):
        wanted = example.marker.removeprefix("error:").strip()
        assert any(wanted in e for e in errors), f"docs/language.md:{example.line}: {errors}"
    else:
        assert errors == [], f"docs/language.md:{example.line}:\n" + "\n".join(errors)
