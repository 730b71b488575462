"""State-machine graphs as a person sees them: headless Chromium on the soccer team's pages.

Every text of a graph lies inside its drawing and no two edge labels overlap, in the page's
font and in a wider one (a machine without Helvetica-like fonts); a large graph keeps its
natural size in a frame that zooms and pans instead of being shrunk.

Needs Playwright (``pip install playwright``, in the dev extra) and Debian's chromium
(``apt-get install chromium``); Playwright's own browser download is not used.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from xabslc import compile_file
from xabslc.docs import write_site

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = Path("/usr/bin/chromium")
WIDE_FONT = "svg text { font-family: 'DejaVu Sans', sans-serif !important; }"

if importlib.util.find_spec("playwright") is None or not CHROMIUM.exists():
    pytest.skip(
        "needs Playwright and Chromium: pip install playwright; apt-get install chromium",
        allow_module_level=True,
    )

# every text's box and the edge group it belongs to, in CSS pixels relative to its <svg>
_MEASURE = """
() => Array.from(document.querySelectorAll('figure.graph svg')).map(svg => {
  const s = svg.getBoundingClientRect();
  const box = svg.viewBox.baseVal;
  return {
    id: svg.querySelector('g.graph').id, width: s.width, natural: box.width * 4 / 3,
    texts: Array.from(svg.querySelectorAll('text')).map(t => {
      const r = t.getBoundingClientRect();
      const edge = t.closest('g.edge');
      return {text: t.textContent, edge: edge ? edge.id : null,
              x1: r.left - s.left, y1: r.top - s.top, x2: r.right - s.left, y2: r.bottom - s.top};
    }),
    svgWidth: s.width, svgHeight: s.height,
  };
})
"""


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    result = compile_file(ROOT / "behaviors" / "soccer" / "agents.xabsl", lint=False)
    assert result.model is not None
    folder = tmp_path_factory.mktemp("site")
    write_site(result.model, folder)
    return folder


@pytest.fixture(scope="module")
def browser():  # type: ignore[no-untyped-def]
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(
            executable_path=str(CHROMIUM), args=["--no-sandbox"], headless=True
        )
        yield launched
        launched.close()


def _graphs(browser, page_file: Path, wide: bool, shot: Path | None = None) -> list[dict]:  # type: ignore[no-untyped-def]
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    page.goto(page_file.as_uri())
    if wide:
        page.add_style_tag(content=WIDE_FONT)
    if shot is not None:
        page.screenshot(path=str(shot))
    measured = page.evaluate(_MEASURE)
    page.close()
    return measured


def _overlap(a: dict, b: dict) -> bool:
    return a["x1"] < b["x2"] and b["x1"] < a["x2"] and a["y1"] < b["y2"] and b["y1"] < a["y2"]


@pytest.mark.parametrize("wide", [False, True], ids=["page font", "wider font"])
def test_graph_texts_stay_inside_and_edge_labels_apart(browser, site: Path, wide: bool) -> None:  # type: ignore[no-untyped-def]
    pages = sorted(site.glob("option-*.html"))
    assert len(pages) >= 10
    for page_file in pages:
        looked_at = page_file.stem in ("option-play_soccer", "option-field_player")
        shot = site / f"{page_file.stem}{'-wide' if wide else ''}.png" if looked_at else None
        for graph in _graphs(browser, page_file, wide, shot):
            for t in graph["texts"]:
                inside = (
                    t["x1"] >= -0.5
                    and t["y1"] >= -0.5
                    and t["x2"] <= graph["svgWidth"] + 0.5
                    and t["y2"] <= graph["svgHeight"] + 0.5
                )
                assert inside, f"{page_file.name} {graph['id']}: {t['text']!r} is clipped"
            labels = [t for t in graph["texts"] if t["edge"] and t["text"].strip()]
            for i, a in enumerate(labels):
                for b in labels[i + 1 :]:
                    clash = a["edge"] != b["edge"] and _overlap(a, b)
                    assert not clash, f"{graph['id']}: {a['text']!r} runs into {b['text']!r}"


def test_a_large_graph_keeps_its_natural_size_and_zooms(browser, site: Path) -> None:  # type: ignore[no-untyped-def]
    page = browser.new_page(viewport={"width": 800, "height": 900})
    page.goto((site / "option-field_player.html").as_uri())
    frame = page.locator("figure.graph .graph-frame").first
    svg = frame.locator("svg")
    natural = svg.evaluate("s => s.viewBox.baseVal.width * 4 / 3")
    assert svg.bounding_box()["width"] == pytest.approx(natural, abs=1)  # not shrunk
    assert frame.evaluate("f => f.scrollWidth > f.clientWidth")  # panned in its frame
    page.locator("figure.graph .graph-tools button", has_text="fit").first.click()
    assert svg.bounding_box()["width"] <= frame.bounding_box()["width"]
    page.locator("figure.graph .graph-tools button", has_text="+").first.click()
    assert "%" in page.locator("figure.graph .graph-tools span").first.inner_text()
    page.close()
