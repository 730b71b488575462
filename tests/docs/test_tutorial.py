"""docs/tutorial.md, run as a reader would: its files written, its commands run in order.

The commands run in a fresh folder that holds the checkout's `behaviors/` (a link), as the
tutorial's reader works in the checkout's top folder; nothing is written into the checkout.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TUTORIAL = ROOT / "docs" / "tutorial.md"
BLOCK = re.compile(
    r"(?:<!-- file: (?P<file>\S+) -->\n)?```(?P<kind>\w+)\n(?P<code>.*?)```", re.DOTALL
)


def test_the_tutorial_runs_from_an_empty_folder_to_a_match(tmp_path: Path) -> None:
    (tmp_path / "behaviors").symlink_to(ROOT / "behaviors")
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["XABSL_SOCCER_CACHE"] = str(tmp_path / "cache")
    env["PYTHONPATH"] = str(ROOT)
    ran: list[str] = []
    for block in BLOCK.finditer(TUTORIAL.read_text(encoding="utf-8")):
        code = block.group("code")
        if block.group("file"):
            target = tmp_path / block.group("file")
            assert target.parent.is_dir(), f"the tutorial writes {target} before its folder"
            target.write_text(code, encoding="utf-8")
        elif block.group("kind") == "sh":
            done = subprocess.run(
                ["bash", "-e", "-c", code],
                cwd=tmp_path,
                env=env,
                capture_output=True,
                text=True,
                check=False,
            )
            assert done.returncode == 0, f"{code}\n{done.stdout}\n{done.stderr}"
            ran.append(code)
            if code.startswith("xabslc my_team/agents.xabsl\n"):
                assert done.stderr == "", "the tutorial's team compiles without warnings"
            if "behaviors match" in code:
                assert "red (my_team)" in done.stdout and "(soccer) blue" in done.stdout
    assert any("behaviors match" in c for c in ran) and any("xabslc test" in c for c in ran)
    assert (tmp_path / "my_team" / "match.jsonl").stat().st_size > 0
    site = tmp_path / "my_team" / "site"
    assert (site / "platform.html").is_file() and (site / "coverage.html").is_file()
    assert "chase_ball" in (site / "option-play.html").read_text(encoding="utf-8")
