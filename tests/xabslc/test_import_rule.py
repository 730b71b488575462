"""The compiler stands alone: no module of xabslc/ imports runtime/ at module level, and in
runtime/ only declarations.py reaches for the compiler (ARCHITECTURE.md)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _imported(node: ast.AST) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
        return [node.module]
    return []


def _top(name: str) -> str:
    return name.split(".")[0]


def test_xabslc_does_not_import_the_runtime_at_module_level() -> None:
    for path in sorted((ROOT / "xabslc").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            for name in _imported(node):
                assert _top(name) != "runtime", f"{path.relative_to(ROOT)} imports {name}"


def test_only_runtime_declarations_imports_the_compiler() -> None:
    for path in sorted((ROOT / "runtime").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        names = [name for node in ast.walk(tree) for name in _imported(node)]
        if path.name == "declarations.py" and path.parent.name == "runtime":
            assert "xabslc" in {_top(n) for n in names}
            continue
        assert "xabslc" not in {_top(n) for n in names}, f"{path.relative_to(ROOT)}"
