"""The VS Code extension: its manifest names files that exist, and its TextMate grammar, run
as VS Code runs it (vscode-textmate with Oniguruma, from npm), highlights the soccer team."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import pytest

from xabslc.lexer import KEYWORDS

ROOT = Path(__file__).resolve().parents[2]
EXTENSION = ROOT / "editors" / "vscode"
SOCCER = sorted((ROOT / "behaviors" / "soccer").rglob("*.xabsl"))
MANIFEST = json.loads((EXTENSION / "package.json").read_text())
GRAMMAR = EXTENSION / "syntaxes" / "xabsl.tmLanguage.json"


def test_the_manifest_names_the_language_grammar_and_entry_point() -> None:
    (language,) = MANIFEST["contributes"]["languages"]
    assert language["id"] == "xabsl" and ".xabsl" in language["extensions"]
    json.loads((EXTENSION / language["configuration"]).read_text())
    (grammar,) = MANIFEST["contributes"]["grammars"]
    assert (EXTENSION / grammar["path"]).resolve() == GRAMMAR
    assert json.loads(GRAMMAR.read_text())["scopeName"] == grammar["scopeName"]
    assert (EXTENSION / MANIFEST["main"]).is_file()
    settings = MANIFEST["contributes"]["configuration"]["properties"]
    assert settings["xabsl.server.args"]["default"] == ["lsp"]


def _tokenizer() -> Path:
    """A folder with the grammar checker's npm packages (installed once per version set)."""
    if shutil.which("node") is None or shutil.which("npm") is None:
        pytest.skip("node and npm are needed to check the grammar (apt install nodejs npm)")
    wanted = [f"{name}@{version}" for name, version in MANIFEST["devDependencies"].items()]
    tag = "-".join(w.replace("/", "_").replace("^", "") for w in wanted)
    folder = Path(tempfile.gettempdir()) / f"xabsl-grammar-check-{tag}"
    if not (folder / "node_modules" / "vscode-textmate").is_dir():
        folder.mkdir(parents=True, exist_ok=True)
        done = subprocess.run(
            ["npm", "install", "--no-audit", "--no-fund", "--prefix", str(folder), *wanted],
            capture_output=True,
            text=True,
        )
        if done.returncode != 0:
            pytest.skip(f"npm could not install {' '.join(wanted)}: {done.stderr.strip()[-300:]}")
    return folder


@pytest.fixture(scope="module")
def tokens() -> dict[str, dict[str, Any]]:
    folder = _tokenizer()
    env = {**os.environ, "NODE_PATH": str(folder / "node_modules")}
    done = subprocess.run(
        ["node", str(EXTENSION / "test" / "grammar-check.js"), str(GRAMMAR), *map(str, SOCCER)],
        capture_output=True,
        text=True,
        env=env,
    )
    assert done.returncode == 0, done.stderr
    found: dict[str, dict[str, Any]] = json.loads(done.stdout)
    return found


def test_every_file_ends_outside_any_comment_or_string(tokens: dict[str, dict[str, Any]]) -> None:
    assert len(tokens) == len(SOCCER)
    assert [f for f, found in tokens.items() if found["open"]] == []


def test_keywords_numbers_comments_and_names_get_their_scopes(
    tokens: dict[str, dict[str, Any]],
) -> None:
    seen: dict[str, set[str]] = {}
    for found in tokens.values():
        for text, scope in found["tokens"]:
            seen.setdefault(scope.split(".")[0], set())
            if scope.startswith(("comment", "string")):
                continue
            if text in KEYWORDS:
                assert scope.startswith(
                    ("keyword", "storage", "constant.language", "variable.language")
                ), (text, scope)
            elif text[0].isdigit():
                assert scope.startswith("constant.numeric"), (text, scope)
            elif text[0].isalpha() or text[0] == "_":
                assert scope.startswith(("variable", "entity")), (text, scope)
    scopes = {scope for found in tokens.values() for _, scope in found["tokens"]}
    assert "comment.block.documentation.xabsl" in scopes
    assert "comment.block.header.xabsl" in scopes
    assert "comment.line.double-slash.xabsl" in scopes
    assert "string.quoted.double.xabsl" in scopes and "constant.other.range.xabsl" in scopes


def test_declared_names_and_dotted_names_are_single_tokens(
    tokens: dict[str, dict[str, Any]],
) -> None:
    striker = tokens[str(ROOT / "behaviors" / "soccer" / "options" / "striker.xabsl")]["tokens"]
    assert ["striker", "entity.name.function.xabsl"] in striker
    assert ["approach", "entity.name.section.state.xabsl"] in striker
    assert ["ball.distance", "variable.other.xabsl"] in striker
    assert ["state_time", "variable.language.xabsl"] in striker
    symbols = tokens[str(ROOT / "behaviors" / "soccer" / "symbols" / "soccer_symbols.xabsl")]
    assert ["game_state", "entity.name.type.enum.xabsl"] in symbols["tokens"]
