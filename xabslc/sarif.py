"""Diagnostics as a SARIF 2.1.0 log, the format code-scanning services read.

One run of one tool: the rules are the codes of codes.py, each result names its rule, the place
(a path relative to the folder the compiler ran in, under the base ``SRCROOT``) and, for a
"did you mean" hint, a fix that puts the suggested name in place of the marked text.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any
from urllib.parse import quote

from .codes import CODES
from .diagnostics import Diagnostic

SCHEMA_URI = (
    "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json"
)
_SUGGESTION = re.compile(r"did you mean `([^`]+)`\?")
_LEVELS = {"error": "error", "warning": "warning", "note": "note"}


def suggestion(hint: str | None) -> str | None:
    """The name a "did you mean" hint suggests, if it is one."""
    found = _SUGGESTION.fullmatch(hint or "")
    return found.group(1) if found else None


def to_sarif(diagnostics: list[Diagnostic], root: str | None = None) -> str:
    """The SARIF log of ``diagnostics``; paths are made relative to ``root`` (default: cwd)."""
    return json.dumps(sarif_log(diagnostics, root), indent=2)


def sarif_log(diagnostics: list[Diagnostic], root: str | None = None) -> dict[str, Any]:
    base = Path(root or os.getcwd()).resolve()
    index = {c.code: i for i, c in enumerate(CODES)}
    run: dict[str, Any] = {
        "tool": {"driver": _driver()},
        "originalUriBaseIds": {"SRCROOT": {"uri": base.as_uri() + "/"}},
        "columnKind": "unicodeCodePoints",
        "results": [_result(d, base, index) for d in diagnostics],
    }
    return {"$schema": SCHEMA_URI, "version": "2.1.0", "runs": [run]}


def _driver() -> dict[str, Any]:
    from importlib.metadata import PackageNotFoundError, version

    try:
        number = version("xabsl-soccer")
    except PackageNotFoundError:
        number = "0"
    rules = [
        {
            "id": c.code,
            "name": _rule_name(c.title),
            "shortDescription": {"text": c.title},
            "fullDescription": {"text": c.explanation},
            "help": {"text": f"{c.explanation} Run `xabslc --explain {c.code}` for an example."},
            "defaultConfiguration": {"level": _LEVELS[c.severity]},
        }
        for c in CODES
    ]
    return {"name": "xabslc", "version": number, "rules": rules}


def _rule_name(title: str) -> str:
    """A rule's name in the PascalCase SARIF viewers expect (``AnUnknownName...``)."""
    return "".join(w[:1].upper() + w[1:] for w in re.findall(r"[A-Za-z0-9]+", title))


def _artifact(path: str, base: Path) -> dict[str, str]:
    absolute = Path(path).resolve()
    try:
        relative = absolute.relative_to(base)
    except ValueError:
        return {"uri": absolute.as_uri()}
    return {"uri": quote(relative.as_posix()), "uriBaseId": "SRCROOT"}


def _result(d: Diagnostic, base: Path, index: dict[str, int]) -> dict[str, Any]:
    text = d.message if not d.hint else f"{d.message}\nhint: {d.hint}"
    result: dict[str, Any] = {"level": _LEVELS[d.severity], "message": {"text": text}}
    code = d.code
    if code is not None:
        result["ruleId"] = code
        result["ruleIndex"] = index[code]
    if not d.file:
        return result
    region: dict[str, Any] = {
        "startLine": d.line,
        "startColumn": d.column,
        "endColumn": d.column + d.length,
    }
    if d.source is not None:
        region["snippet"] = {"text": d.source}
    location = {"physicalLocation": {"artifactLocation": _artifact(d.file, base), "region": region}}
    result["locations"] = [location]
    name = suggestion(d.hint)
    if name is not None:
        deleted = {k: region[k] for k in ("startLine", "startColumn", "endColumn")}
        result["fixes"] = [
            {
                "description": {"text": f"write `{name}`"},
                "artifactChanges": [
                    {
                        "artifactLocation": _artifact(d.file, base),
                        "replacements": [
                            {"deletedRegion": deleted, "insertedContent": {"text": name}}
                        ],
                    }
                ],
            }
        ]
    return result
