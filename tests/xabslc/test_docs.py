"""Documentation site of the soccer behaviour: pages, graphs, links, determinism, safety."""

from __future__ import annotations

import html
import re
import sys
from pathlib import Path

import pytest

from xabslc import compile_file
from xabslc.docs import DocsError, write_site
from xabslc.docs.links import Linker
from xabslc.docs.pseudo import decision_lines
from xabslc.docs.render import find_renderer

sys.path.insert(0, str(Path(__file__).parent))
from test_docs_support import broken_links, parse, site_bytes  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SOCCER = ROOT / "behaviors" / "soccer" / "agents.xabsl"
EDGE = re.compile(r'^  "([^"]+)" -> "([^"]+)"(.*);$', re.M)


@pytest.fixture(scope="module")
def program():
    result = compile_file(SOCCER)
    assert result.ok, result.errors
    return result.model


@pytest.fixture(scope="module")
def site(program, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("soccer") / "docs"
    files = write_site(program, out, self_loops=False)
    assert files == sorted(files) and all(f.is_file() for f in files)
    return out


def dot_edges(site: Path, option: str) -> list[tuple[str, str, str]]:
    text = (site / "graphs" / f"option-{option}.dot").read_text()
    return [m.groups() for m in EDGE.finditer(text) if m.group(1) != "(start)"]


def test_every_option_and_state_has_a_page_section(program, site: Path) -> None:
    index = (site / "index.html").read_text()
    for option in program.options.values():
        page = site / f"option-{option.name}.html"
        assert f'href="option-{option.name}.html"' in index
        ids = parse(page).ids
        dot = (site / "graphs" / f"option-{option.name}.dot").read_text()
        for state in option.states:
            assert f"state-{state.name}" in ids
            assert f'"{state.name}" [label="{state.name}' in dot
            assert (site / "graphs" / f"option-{option.name}--{state.name}.svg").is_file()
    for agent in program.agents:
        assert (site / f"agent-{agent.name}.html").is_file()


def test_capacity_and_synchronized_states_are_marked(site: Path) -> None:
    page = (site / "option-field_player.html").read_text()
    assert page.count('<span class="mark capacity">capacity 1</span>') >= 2
    assert '<span class="mark capacity">capacity 2</span>' in page
    dot = (site / "graphs" / "option-field_player.dot").read_text()
    assert '"defender" [label="defender\\ncapacity 2"' in dot
    passing = (site / "graphs" / "option-pass_play.dot").read_text()
    assert '"execute_pass" [label="execute_pass\\nsynchronized [1]"' in passing
    assert "synchronized [1]" in (site / "option-pass_play.html").read_text()
    assert "synchronized [1]" in (site / "graphs" / "option-pass_play.svg").read_text()


def test_initial_and_target_states_are_marked(site: Path) -> None:
    dot = (site / "graphs" / "option-pass_play.dot").read_text()
    assert '"(start)" -> "prepare";' in dot
    assert re.search(r'"prepare" \[[^]]*penwidth="2"', dot)
    assert re.search(r'"finished" \[[^]]*peripheries="2"', dot)
    assert re.search(r'"given_up" \[label="given_up\\ntarget"', dot)


def test_all_internal_links_resolve(site: Path) -> None:
    assert broken_links(site) == []


def test_transitions_drawn_once_without_self_loops_and_common_ones_dashed(site: Path) -> None:
    edges = dot_edges(site, "field_player")
    pairs = [(a, b, "dashed" in rest) for a, b, rest in edges]
    assert len(pairs) == len(set(pairs))
    assert all(a != b for a, b, _ in pairs)
    # the common decision's transition is drawn once, from the "any state" node
    assert [(a, b) for a, b, dashed in pairs if dashed] == [("(common decision)", "search")]
    assert ("search", "search", True) not in pairs
    assert ("striker", "supporter", False) in pairs


def test_edge_labels_are_short_and_tooltips_full(program, site: Path) -> None:
    from xabslc.docs.graphs import shorten
    from xabslc.docs.transitions import edges

    # the behaviour's conditions change as it is tuned: take the longest one it has now
    option = program.options["field_player"]
    longest = max(
        (e for s in option.states for e in edges(option, s) if not e.self_loop),
        key=lambda e: len(e.condition),
    )
    assert len(longest.condition) > 60, "the soccer team has a long condition to shorten"
    (rest,) = [
        r
        for a, b, r in dot_edges(site, "field_player")
        if (a, b) == (longest.source, longest.target)
    ]
    label = re.search(r'label="([^"]*)"', rest).group(1)
    tooltip = re.search(r'tooltip="([^"]*)"', rest).group(1)
    shown = [line.strip() for line in label.split("\\n")]
    assert shown == shorten(longest.label).split("\n") and len(label) < len(tooltip)
    assert tooltip == longest.condition
    svg = (site / "graphs" / "option-field_player.svg").read_text()
    assert html.escape(longest.condition, quote=False) in svg  # the tooltip survives rendering


def test_self_loops_on_request(program, tmp_path: Path, monkeypatch) -> None:
    write_site(program, tmp_path / "a", self_loops=True)
    loops = [(a, b) for a, b, _ in dot_edges(tmp_path / "a", "field_player")]
    assert ("striker", "striker") in loops
    monkeypatch.setenv("XABSLC_DOC_SELF_LOOPS", "1")
    write_site(program, tmp_path / "b")
    assert ("prepare", "prepare") in [(a, b) for a, b, _ in dot_edges(tmp_path / "b", "pass_play")]


def test_pseudo_code_shows_common_part_docs_and_links(program) -> None:
    option = program.options["field_player"]
    lines = decision_lines(option, option.state("striker"), Linker.of(program))
    text = [re.sub(r"<[^>]+>", "", str(line.html)) for line in lines]
    assert text[0] == "if (!ball.seen &amp;&amp; !team_ball.valid)" and lines[0].common
    assert text[1] == "goto search;" and lines[1].indent == 1
    assert "else if (conflict &amp;&amp; team.ball_distance_rank &gt;= 1)" in text
    assert text[-2:] == ["else", "stay;"] and not lines[-1].common
    assert 'href="symbols.html#input-ball.seen"' in str(lines[0].html)


def test_option_page_lists_callers_parameters_and_actions(site: Path) -> None:
    page = (site / "option-pass_play.html").read_text()
    assert 'id="param-pass_play.role"' in page
    assert '<a href="option-field_player.html' in page or "called by" in page
    assert '<a href="behaviors.html#behavior-stand">stand</a>();' in page
    behaviors = (site / "behaviors.html").read_text()
    assert 'id="behavior-walk_to"' in behaviors and "pass_play.finished" in behaviors


def test_output_is_deterministic_and_rewrites_in_place(program, site: Path, tmp_path: Path) -> None:
    again = tmp_path / "again"
    write_site(program, again)
    assert site_bytes(again) == site_bytes(site)
    write_site(program, again)  # an earlier site is replaced
    assert site_bytes(again) == site_bytes(site)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["again"]  # no temporary folders left


def test_refuses_a_foreign_folder_or_a_file(program, tmp_path: Path) -> None:
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me")
    with pytest.raises(DocsError, match="not empty"):
        write_site(program, tmp_path / "mine")
    assert [p.name for p in (tmp_path / "mine").iterdir()] == ["notes.txt"]
    (tmp_path / "file").write_text("x")
    with pytest.raises(DocsError, match="not a folder"):
        write_site(program, tmp_path / "file")


def test_failing_renderer_leaves_the_old_site_untouched(program, tmp_path, monkeypatch) -> None:
    out = tmp_path / "docs"
    write_site(program, out)
    before = site_bytes(out)
    bad = tmp_path / "bad-dot"
    bad.write_text("#!/bin/sh\necho 'syntax error in line 1' >&2\nexit 1\n")
    bad.chmod(0o755)
    monkeypatch.setenv("XABSLC_DOT", str(bad))
    with pytest.raises(DocsError, match="syntax error in line 1"):
        write_site(program, out)
    assert site_bytes(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad-dot", "docs"]


def test_without_renderer_writes_dot_and_says_so(program, tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("XABSLC_DOT", "none")
    said: list[str] = []
    files = write_site(program, tmp_path / "docs", warn=said.append)
    assert len(said) == 1 and "no Graphviz renderer" in said[0] and "DOT" in said[0]
    assert not [f for f in files if f.suffix == ".svg"]
    assert (tmp_path / "docs" / "graphs" / "option-field_player.dot").is_file()
    assert "Graph not rendered" in (tmp_path / "docs" / "option-field_player.html").read_text()
    assert broken_links(tmp_path / "docs") == []
    monkeypatch.setenv("XABSLC_DOT", str(tmp_path / "no-such-dot"))
    with pytest.raises(DocsError, match="XABSLC_DOT"):
        write_site(program, tmp_path / "docs")


def test_bundled_renderer_found_beside_python(tmp_path: Path, monkeypatch) -> None:
    if not (Path(sys.executable).parent / "graphviz-pure").is_file():
        pytest.skip("graphviz-pure is not installed beside this Python")
    monkeypatch.delenv("XABSLC_DOT", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path))  # no system dot
    assert find_renderer().name == "graphviz-pure"


HOSTILE = r"""/***
Title: <b>bold</b> & "quoted"
*/
include "hostile_symbols.xabsl";
include "hostile_option.xabsl";
/** agent </title><script>alert(1)</script> */
agent a_gent("Agent \ <i>", hostile);
"""
HOSTILE_SYMBOLS = r"""namespace syms("Sym <s>") {
  /** symbol doc with "quotes" and \backslash\ and <tags> */
  float input x;
  float output y;
}
"""
HOSTILE_OPTION = r"""/** option doc ]]> --> <script>alert("x")</script> \N \G */
option hostile {
  /** param "doc" <b> */
  float @p;
  initial state s1 {
    decision {
        /** if doc "quoted" \ <svg onload=alert(1)> */
        if (x < 3 && @p > 1)
          goto s2;
        else
          stay;
    }
    action { y = x; }
  }
  target state s2 capacity 3 {
    action { y = 0; }
  }
}
"""


def test_hostile_doc_text_is_escaped_in_pages_and_graphs(tmp_path: Path) -> None:
    (tmp_path / "agents.xabsl").write_text(HOSTILE)
    (tmp_path / "hostile_symbols.xabsl").write_text(HOSTILE_SYMBOLS)
    (tmp_path / "hostile_option.xabsl").write_text(HOSTILE_OPTION)
    result = compile_file(tmp_path / "agents.xabsl")
    assert result.ok, result.errors
    site = tmp_path / "docs"
    write_site(result.model, site)
    assert broken_links(site) == []
    for page in site.glob("*.html"):
        text = page.read_text().replace('<script src="static/graphs.js" defer></script>', "", 1)
        assert "<script" not in text and "<b>" not in text and "<svg onload" not in text, page
    option = (site / "option-hostile.html").read_text()
    assert "&lt;script&gt;" in option and "&lt;svg onload=alert(1)&gt;" in option
    tree = (site / "graphs" / "option-hostile--s1.dot").read_text()
    assert 'if doc \\"quoted\\" \u29f5 <svg' in tree  # quotes escaped, backslash a look-alike
    calls = (site / "graphs" / "agent-a_gent.dot").read_text()
    assert "\u29f5N \u29f5G" in calls  # not the renderer's \\N (node name) escape
    assert "\u29f5N \u29f5G" in (site / "graphs" / "agent-a_gent.svg").read_text()
    svg = (site / "graphs" / "option-hostile.svg").read_text()
    assert "<script" not in svg and "s2" in svg


def test_site_does_not_depend_on_where_the_sources_lie(site: Path, tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    relative = compile_file("behaviors/soccer/agents.xabsl").model
    write_site(relative, tmp_path / "docs")
    assert site_bytes(tmp_path / "docs") == site_bytes(site)
    assert "<code>options/pass_play.xabsl:" in (site / "option-pass_play.html").read_text()


def test_command_line_writes_the_site(tmp_path: Path, capsys) -> None:
    from xabslc.cli import main

    assert main([str(SOCCER), "--doc", str(tmp_path / "docs"), "-q"]) == 0
    assert (tmp_path / "docs" / "option-field_player.html").is_file()
    assert broken_links(tmp_path / "docs") == []


def test_transition_conditions_read_like_the_source(program) -> None:
    from xabslc.docs.transitions import edges

    option = program.options["pass_play"]
    found = {e.target: e for e in edges(option, option.state("prepare"))}
    assert re.fullmatch(r"state_time <= \d+ && action_done", found["execute_pass"].condition)
    assert found["execute_pass"].label == "action_done"
    assert found["prepare"].self_loop and found["prepare"].label == "else"
    (done,) = edges(option, option.state("finished"))
    assert done.self_loop and done.condition == ""


def test_doc_comment_before_a_leading_else_is_shown(program) -> None:
    option = program.options["field_player"]
    striker = option.state("striker")
    assert striker.decision_doc, "the soccer striker documents its first own branch"
    lines = decision_lines(option, striker, Linker.of(program))
    comments = [str(line.html) for line in lines if line.comment and not line.common]
    expected = [f"// {text.strip()}" for text in striker.decision_doc.strip().splitlines()]
    assert comments == [html.escape(c, quote=False) for c in expected]
