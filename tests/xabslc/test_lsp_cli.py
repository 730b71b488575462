"""`xabslc lsp` on the command line: its usage, misuse, and the message without the extra."""

from __future__ import annotations

import subprocess
import sys


def run(*args: str, code: str = "") -> subprocess.CompletedProcess[str]:
    program = f"{code}\nimport sys\nfrom xabslc.cli import main\nsys.exit(main({list(args)!r}))"
    return subprocess.run([sys.executable, "-c", program], capture_output=True, text=True)


def test_help_says_what_it_is() -> None:
    done = run("lsp", "--help")
    assert done.returncode == 0 and "language server" in done.stdout


def test_unknown_arguments_are_misuse() -> None:
    done = run("lsp", "--tcp")
    assert done.returncode == 2
    assert "xabslc: error: unknown arguments: --tcp" in done.stderr


def test_without_pygls_it_says_what_to_install() -> None:
    done = run("lsp", code="import sys\nsys.modules['pygls'] = None")
    assert done.returncode == 2
    assert done.stderr.strip() == (
        "xabslc: error: the language server needs pygls and lsprotocol (pygls is missing): "
        "pip install 'xabsl-soccer[lsp]'"
    )
