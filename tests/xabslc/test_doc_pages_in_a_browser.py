"""The platform and test-coverage pages as a person sees them: Debian's chromium, headless."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from runtime.testing import Coverage, find_test_files, run_test
from xabslc import compile_file
from xabslc.coverage import coverage
from xabslc.docs import write_site

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
sync_api = pytest.importorskip("playwright.sync_api")
if not Path(CHROMIUM).is_file():
    pytest.skip("no chromium to look at the pages with", allow_module_level=True)


def test_platform_and_coverage_pages_show_their_tables(tmp_path: Path) -> None:
    agents = ROOT / "behaviors" / "soccer" / "agents.xabsl"
    observed = Coverage()
    for path in find_test_files([ROOT / "behaviors" / "soccer" / "tests"]):
        observed.merge(run_test(path).coverage)
    program = compile_file(agents).model
    assert program is not None
    write_site(program, tmp_path / "site", coverage=coverage(program, observed.to_json()))
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True)
        page = browser.new_page(viewport={"width": 1200, "height": 900})
        page.goto((tmp_path / "site" / "index.html").as_uri())
        page.click("nav >> text=platform")
        assert page.locator("h1").inner_text() == "Platform"
        row = page.locator("tr", has_text="ball.distance").first
        assert "[0..8000]" in row.inner_text() and "mm" in row.inner_text()
        assert page.locator("h3", has_text="kick_to").is_visible()
        page.click("nav >> text=test coverage")
        assert page.locator("h1").inner_text() == "Test coverage"
        summary = page.locator("table.coverage tr", has_text="field_player").first.inner_text()
        assert "5 / 5" in summary
        untaken = page.locator("section.coverage tr.untaken").first
        color = untaken.locator("td").last.evaluate("e => getComputedStyle(e).backgroundColor")
        assert color == "rgb(251, 234, 234)"  # the branches never taken stand out
        page.screenshot(path=str(tmp_path / "coverage.png"))
        browser.close()
