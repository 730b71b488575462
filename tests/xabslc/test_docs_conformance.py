"""Documentation of every conformance compile case: complete pages, marks, links, graphs."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
from conftest import conformance_cases, require_conformance

from xabslc import compile_file
from xabslc.docs import write_site
from xabslc.docs.graphs import coop_label

sys.path.insert(0, str(Path(__file__).parent))
from test_docs_support import broken_links, parse  # noqa: E402

CASES = conformance_cases("compile")


@pytest.fixture(scope="module")
def sites(tmp_path_factory) -> dict[str, tuple[object, Path]]:
    """Every case's program and site, generated once for the module."""
    require_conformance()
    root = tmp_path_factory.mktemp("conformance")
    built = {}
    for case in CASES:
        result = compile_file(case / "agents.xabsl")
        assert result.ok, (case.name, result.errors)
        out = root / case.name
        write_site(result.model, out)
        built[case.name] = (result.model, out)
    return built


@pytest.mark.parametrize("case", [c.name for c in CASES])
def test_case_site_is_complete_and_links_resolve(sites, case: str) -> None:
    program, site = sites[case]
    assert broken_links(site) == []
    index = (site / "index.html").read_text()
    for agent in program.agents:
        assert f'href="agent-{agent.name}.html"' in index
        assert (site / "graphs" / f"agent-{agent.name}.svg").is_file()
    for option in program.options.values():
        page = site / f"option-{option.name}.html"
        ids = parse(page).ids
        text = page.read_text()
        dot = (site / "graphs" / f"option-{option.name}.dot").read_text()
        svg = (site / "graphs" / f"option-{option.name}.svg").read_text()
        assert "<svg" in svg and "<svg" in text
        for state in option.states:
            assert f"state-{state.name}" in ids
            node = re.search(rf'^  "{re.escape(state.name)}" \[label="([^"]*)"', dot, re.M)
            assert node, (option.name, state.name)
            mark = coop_label(state)
            if mark:
                assert mark in node.group(1)
                assert f'<span class="mark {state.coop.kind}">{mark}</span>' in text
            assert (site / "graphs" / f"option-{option.name}--{state.name}.dot").is_file()


def test_cooperative_case_marks_capacity_and_synchronized(sites) -> None:
    if "26-cooperative" not in sites:
        pytest.skip("case 26-cooperative is absent")
    _, site = sites["26-cooperative"]
    dot = (site / "graphs" / "option-team_play.dot").read_text()
    assert '"chase" [label="chase\\ncapacity 1"' in dot
    assert '"gather" [label="gather\\nsynchronized"' in dot  # all team members
    assert '"kickoff" [label="kickoff\\nsynchronized [4]\\ntarget"' in dot
    assert '"defend" [label="defend\\ncapacity 2"' in dot
    # the common decision's transition, drawn once from the "any state" node
    assert re.search(r'"\(common decision\)" -> "gather" \[[^]]*style="dashed"', dot)


def test_doc_comments_of_the_sources_are_shown(sites) -> None:
    if "29-comments" not in sites:
        pytest.skip("case 29-comments is absent")
    _, site = sites["29-comments"]
    page = (site / "option-documented.html").read_text()
    for doc in (
        "an option with documentation",
        "a documented parameter",
        "bad sensor",
        "documentation before else",
        "doc on the inner if",
    ):
        assert doc in page, doc
    assert "the only agent" in (site / "agent-doc.html").read_text()
