"""The wheel as a user installs it: the compiler alone without extras, a match with [all].

Each test builds nothing new: the wheel is built once from a copy of the checkout, and each
installs it into a fresh virtual environment with pip (from pip's cache or the registry).
They take a minute or two together; ``-m "not install"`` leaves them out.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
IGNORED = (".venv", ".git", "build", "out", "*.egg-info", "__pycache__", ".pytest_cache")
IGNORED += (".hypothesis", ".ruff_cache", "*.so", ".mypy_cache")

pytestmark = pytest.mark.install


def _run(*argv: str | Path, cwd: Path, env: dict[str, str] | None = None) -> str:
    done = subprocess.run(
        [str(a) for a in argv], cwd=cwd, env=env, capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, f"{argv}: {done.stdout[-2000:]}{done.stderr[-2000:]}"
    return done.stdout


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("wheel")
    source = work / "source"
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(*IGNORED))
    _run(sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", work, source, cwd=work)
    (built,) = work.glob("xabsl_soccer-*.whl")
    return built


def _environment(folder: Path, wheel: Path, extras: str = "") -> Path:
    venv.create(folder, with_pip=True)
    pip = [folder / "bin" / "python", "-m", "pip", "install", "-q", "--disable-pip-version-check"]
    _run(*pip, f"{wheel}{extras}", cwd=folder)
    return folder / "bin"


def test_the_plain_install_compiles_without_numpy(tmp_path: Path, wheel: Path) -> None:
    bin_ = _environment(tmp_path / "env", wheel)
    out = tmp_path / "hello.dat"
    _run(bin_ / "xabslc", ROOT / "examples" / "hello" / "agents.xabsl", "-i", out, cwd=tmp_path)
    assert out.read_bytes().startswith(b"// Intermediate code for the agents of Hello XABSL")
    python = bin_ / "python"
    probe = "import importlib.util as u; print(u.find_spec('numpy') is None)"
    assert _run(python, "-c", probe, cwd=tmp_path).strip() == "True"
    match = subprocess.run(
        [bin_ / "xabsl-soccer", "match"], capture_output=True, text=True, check=False
    )
    assert match.returncode == 2
    assert "pip install 'xabsl-soccer[vision]'" in match.stderr and "Traceback" not in match.stderr


def test_the_full_install_plays_a_match(tmp_path: Path, wheel: Path) -> None:
    bin_ = _environment(tmp_path / "env", wheel, "[all]")
    env = {**os.environ, "XABSL_SOCCER_CACHE": str(tmp_path / "cache")}
    argv = ("match", "--duration", "10", "--halves", "1", "--quiet", "--seed", "3")
    report = _run(bin_ / "xabsl-soccer", *argv, cwd=tmp_path, env=env)
    assert report.startswith("red (soccer) ") and "possession" in report
