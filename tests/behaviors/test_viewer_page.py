"""The viewer in a browser, used as a person would: play, scrub, click a robot, read the
panels, follow a doc link, search. Headless chromium driven by Playwright."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from viewer_logs import ROBOTS, browser_or_skip, handmade_log, logged_tree

from behaviors.build import DEFAULT_BEHAVIOR, agents_file, load_behavior
from behaviors.match import MatchSpec, run_match
from behaviors.viewer.docs import find_sites, write_sites
from behaviors.viewer.loader import LogFollower, load
from behaviors.viewer.page import write_standalone
from behaviors.viewer.server import DOCS_URL, MatchSource, ViewerHTTPServer
from sim2d.log import iter_log

RED2 = ROBOTS.index("red2")
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    playwright, browser = browser_or_skip()
    yield browser
    browser.close()
    playwright.stop()


@pytest.fixture(scope="module")
def docs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("docs")
    write_sites(
        folder, {"red": agents_file(DEFAULT_BEHAVIOR), "blue": agents_file(DEFAULT_BEHAVIOR)}
    )
    return folder


def serve(source: MatchSource, docs: Path | None = None) -> ViewerHTTPServer:
    server = ViewerHTTPServer(source, docs)
    server.start()
    return server


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    # the served page forbids eval, which Playwright's wait_for_function needs
    context = browser.new_context(viewport={"width": 1400, "height": 900}, bypass_csp=True)
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    yield page
    context.close()
    assert not errors, errors


def open_page(page: Any, url: str, timeout: float = 30_000) -> None:
    page.goto(url)
    page.wait_for_selector("body[data-ready='1']", timeout=timeout)


def click_robot(page: Any, index: int) -> None:
    body = page.evaluate(f"viewer.robots[{index}]")
    box = page.locator("#field").bounding_box()
    page.mouse.click(box["x"] + body["x"], box["y"] + body["y"])


def tree_of(page: Any) -> list[tuple[str, str]]:
    """The selected robot's tree as the panel shows it now."""
    pairs = page.eval_on_selector_all(
        "#tree li[data-option]", "items => items.map(li => [li.dataset.option, li.dataset.state])"
    )
    return [(option, state) for option, state in pairs]


def settled_tree(
    page: Any, shows: Callable[[list[tuple[str, str]]], bool], seconds: float = 30.0
) -> list[tuple[str, str]]:
    """The tree panel once ``shows`` holds for it, or as it is after ``seconds``: the page
    draws on its next frame, and a robot's records are read when it is first selected."""
    deadline = time.monotonic() + seconds
    tree = tree_of(page)
    while not shows(tree) and time.monotonic() < deadline:
        page.wait_for_timeout(50)
        tree = tree_of(page)
    return tree


def expect_tree(page: Any, expected: list[tuple[str, str]]) -> None:
    assert settled_tree(page, lambda tree: tree == expected) == expected


def expect_in_tree(page: Any, node: tuple[str, str]) -> None:
    assert node in settled_tree(page, lambda tree: node in tree)


def test_play_scrub_and_click_a_robot_to_read_its_tree(page: Any, tmp_path: Path) -> None:
    handmade_log(tmp_path / "m.jsonl")
    data = load(tmp_path / "m.jsonl")
    server = serve(MatchSource(data))
    try:
        open_page(page, server.url)
        page.get_by_role("button", name="Play").click()
        page.wait_for_function("viewer.time > 0.3")
        page.keyboard.press("Space")
        assert page.evaluate("viewer.playing") is False
        page.locator("#scrubber").fill("2.05")
        page.wait_for_function("Math.abs(viewer.time - 2.05) < 1e-6")
        click_robot(page, RED2)
        page.wait_for_function(f"viewer.selected === {RED2}")
        page.wait_for_function(
            "document.getElementById('robot-title').innerText.startsWith('red2')"
        )
        expect_tree(page, logged_tree(tmp_path / "m.jsonl", "red2", 2.05))
        expect_in_tree(page, ("pass_play", "execute_pass"))
        assert "cycle 21 at 2.00 s" in page.locator("#robot-cycle").inner_text()
        passing = page.locator("#tree li[data-option='pass_play']").inner_text()
        assert "(speed=0.5)" in passing and "state 1.0 s · option 2.0 s" in passing
        assert "kick(x=2) 1.0 s" in page.locator("#tree li.behavior").inner_text()
        transition = page.locator("#transitions li").first.inner_text()
        assert "approach → execute_pass because ball.distance < 0.3" in transition
        assert "options/pass.xabsl:11" in transition
        inputs = page.locator("#inputs").inner_text()
        assert "ball.distance" in inputs and "ball.seen\ttrue" in inputs
        assert "role.striker" in page.locator("#outputs").inner_text()
        team = page.locator("#team").inner_text()
        assert "red2\texecute_pass" in team
        assert (
            "from red3: executing nothing waits to enter execute_pass"
            in page.locator("#messages").inner_text()
        )
        page.keyboard.press("Shift+ArrowLeft")  # back 5 s: to the start, before the pass
        page.wait_for_function("viewer.time === 0")
        expect_in_tree(page, ("pass_play", "approach"))
        page.keyboard.press("ArrowRight")
        page.wait_for_function("Math.abs(viewer.time - 0.1) < 1e-6")
        page.keyboard.press("ArrowUp")
        assert page.evaluate("viewer.speed") == 2
        page.keyboard.press("5")
        assert page.evaluate("viewer.selected") == 4
    finally:
        server.shutdown()


def test_search_jumps_to_when_a_robot_entered_a_state(page: Any, tmp_path: Path) -> None:
    handmade_log(tmp_path / "m.jsonl")
    server = serve(MatchSource(load(tmp_path / "m.jsonl")))
    try:
        open_page(page, server.url)
        page.locator("#search").fill("execute_pass")
        assert page.locator("#search-results li").count() == 1
        assert "1.0 s red2 pass_play.execute_pass" in page.locator("#search-results").inner_text()
        page.locator("#search").press("Enter")
        page.wait_for_function(f"viewer.selected === {RED2} && viewer.time === 1")
        expect_in_tree(page, ("pass_play", "execute_pass"))
        assert page.locator("#tree li.changed").count() >= 1  # the state just entered
        page.locator("#search").fill("pass_play.no_such_state")
        assert page.locator("#search-results li").count() == 0
    finally:
        server.shutdown()


def test_option_and_state_links_open_their_doc_pages(page: Any, tmp_path: Path, docs: Path) -> None:
    handmade_log(tmp_path / "m.jsonl")
    sites = find_sites(docs, ["red", "blue"], DOCS_URL)
    server = serve(MatchSource(load(tmp_path / "m.jsonl", sites)), docs)
    try:
        open_page(page, server.url)
        page.keyboard.press("2")
        page.locator("#scrubber").fill("2")
        link = page.locator("#tree li[data-option='pass_play'] a.state")
        assert link.inner_text() == "execute_pass"
        with page.expect_popup() as popup:
            link.click()
        doc = popup.value
        doc.wait_for_load_state()
        assert doc.url == f"{server.url}docs/red/option-pass_play.html#state-execute_pass"
        assert "pass_play" in doc.title()
        assert doc.locator("[id='state-execute_pass']").count() == 1
        assert page.locator("#tree a.option", has_text="play_soccer").get_attribute("href") == (
            "docs/red/option-play_soccer.html"
        )
    finally:
        server.shutdown()


def test_names_from_the_log_are_shown_as_text_never_run(page: Any, tmp_path: Path) -> None:
    hostile = "<script>window.pwned=1</script><img src=x onerror='window.pwned=2'>"
    handmade_log(tmp_path / "m.jsonl", option=hostile)
    out = tmp_path / "page.html"
    write_standalone(out, load(tmp_path / "m.jsonl"))
    open_page(page, out.as_uri())
    page.keyboard.press("2")
    page.locator("#search").fill(hostile)
    page.locator("#search").press("Enter")
    page.wait_for_function(f"viewer.selected === {RED2}")
    assert page.evaluate("window.pwned") is None
    assert hostile in page.locator("#tree").inner_text()
    assert page.locator("#tree script, #tree img, #transitions img").count() == 0


def test_the_page_file_works_offline(page: Any, tmp_path: Path) -> None:
    handmade_log(tmp_path / "m.jsonl")
    out = tmp_path / "page.html"
    write_standalone(out, load(tmp_path / "m.jsonl"))
    requests: list[str] = []
    page.on("request", lambda request: requests.append(request.url))
    open_page(page, out.as_uri())
    page.keyboard.press("2")
    expect_in_tree(page, ("pass_play", "approach"))
    assert requests == [out.as_uri()]


def test_labels_of_robots_in_a_crowd_never_overlap(page: Any, tmp_path: Path) -> None:
    handmade_log(tmp_path / "m.jsonl", spread=0.12)  # eight robots within a metre
    out = tmp_path / "page.html"
    write_standalone(out, load(tmp_path / "m.jsonl"))
    for width in (1400, 900):
        page.set_viewport_size({"width": width, "height": 800})
        open_page(page, out.as_uri())
        page.evaluate("viewer.draw()")
        boxes = page.evaluate("viewer.labelBoxes")
        assert len(boxes) == len(ROBOTS)
        for i, a in enumerate(boxes):
            for b in boxes[i + 1 :]:
                apart = (
                    a["x"] + a["w"] <= b["x"] or b["x"] + b["w"] <= a["x"]
                    or a["y"] + a["h"] <= b["y"] or b["y"] + b["h"] <= a["y"]
                )  # fmt: skip
                assert apart, (a, b)


def test_a_damaged_log_is_a_clear_message_in_the_page(page: Any, tmp_path: Path) -> None:
    lines = handmade_log(tmp_path / "m.jsonl")
    path = tmp_path / "live.jsonl"
    path.write_text("".join(lines[:30]) + '{"type": "frame"}\n', encoding="utf-8")
    follower = LogFollower(path)
    server = serve(MatchSource(follower=follower))
    try:
        page.goto(server.url)
        message = page.locator("#message")
        message.wait_for(state="visible")
        assert f"{path}:31: frame.tick and frame.time must be numbers" in message.inner_text()
    finally:
        server.shutdown()


def test_the_live_view_follows_a_growing_log(page: Any, tmp_path: Path) -> None:
    lines = handmade_log(tmp_path / "m.jsonl")
    path = tmp_path / "live.jsonl"
    half = len(lines) // 2
    path.write_text("".join(lines[:half]), encoding="utf-8")
    server = serve(MatchSource(follower=LogFollower(path)))
    try:
        open_page(page, server.url)
        assert page.locator("#live").is_visible()
        before = float(page.locator("#scrubber").get_attribute("max"))
        with open(path, "a", encoding="utf-8") as log:
            log.write("".join(lines[half:]))
        page.wait_for_function(f"Number(document.getElementById('scrubber').max) > {before}")
        page.wait_for_function("Number(document.getElementById('scrubber').max) === 3")
        page.wait_for_function("viewer.time === 3")  # it follows the newest moment
    finally:
        server.shutdown()


QUICK = (("initial_duration", 0.5), ("ready_duration", 4.0), ("set_duration", 0.5))


@pytest.fixture(scope="module")
def match_being_played(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Path, Any]]:
    """A short match of the soccer behaviour, played in a thread while the tests look."""
    folder = tmp_path_factory.mktemp("match")
    log = folder / "m.jsonl"
    patch = pytest.MonkeyPatch()
    patch.setenv("XABSL_SOCCER_CACHE", str(folder / "cache"))
    spec = MatchSpec(seed=2, duration=6.0, halves=1, rules=QUICK, log=str(log))
    load_behavior(spec.home)  # compiled before the match starts
    thread = threading.Thread(target=run_match, args=(spec,), daemon=True)
    thread.start()
    yield log, thread
    thread.join()
    patch.undo()


def test_the_live_view_follows_a_match_while_it_is_played(
    page: Any, match_being_played: tuple[Path, Any]
) -> None:
    log, thread = match_being_played
    server = serve(MatchSource(follower=LogFollower(log, wait=True)))
    try:
        open_page(page, server.url, timeout=300_000)  # the first frame comes after kick-off
        assert page.locator("#live").is_visible()
        page.keyboard.press("3")
        thread.join()
        page.wait_for_function("document.getElementById('live').hidden", timeout=60_000)
        end = load(log).take()["end"]["time"]
        page.wait_for_function(f"Math.abs(viewer.time - {end}) < 0.2")
        expect_tree(page, logged_tree(log, "red3", end))
        score = page.locator("#score").inner_text()
        assert score.startswith("red (soccer)") and score.endswith("(soccer) blue")
    finally:
        server.shutdown()


def test_a_played_match_shows_each_robots_tree_at_a_logged_moment(
    page: Any, match_being_played: tuple[Path, Any]
) -> None:
    log, thread = match_being_played
    thread.join()
    playing = [
        r["time"] for _, r in iter_log(log) if r["type"] == "frame" and r["state"] == "PLAYING"
    ]
    cycles = [
        (r["time"], r["tick"])
        for _, r in iter_log(log)
        if r["type"] == "record" and r["robot"] == "red3" and playing[0] <= r["time"] <= playing[-1]
    ]
    time, tick = cycles[len(cycles) // 2]
    server = serve(MatchSource(load(log)))
    try:
        # playing and pausing are the hand-made log's test; this one reads a played match
        open_page(page, server.url, timeout=120_000)
        page.locator("#scrubber").fill(str(time))
        page.wait_for_function(f"Math.abs(viewer.time - {time}) < 1e-6")
        click_robot(page, ROBOTS.index("red3"))
        page.wait_for_function(f"viewer.selected === {ROBOTS.index('red3')}")
        expect_tree(page, logged_tree(log, "red3", time))
        assert f"(tick {tick})" in page.locator("#robot-cycle").inner_text()
        assert page.locator("#inputs tr").count() > 0
        assert page.locator("#team tbody tr").count() == 4
    finally:
        server.shutdown()


def test_match_view_shows_the_match_as_it_is_played_until_ctrl_c(page: Any, tmp_path: Path) -> None:
    log = tmp_path / "m.jsonl"
    command = [sys.executable, "-m", "behaviors", "match", "--view", "--no-browser",
               "--duration", "2", "--halves", "1", "--log", str(log)]  # fmt: skip
    env = {**os.environ, "XABSL_SOCCER_CACHE": str(tmp_path / "cache")}
    match = subprocess.Popen(
        command, stdout=subprocess.PIPE, text=True, env=env, cwd=ROOT,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # as in a terminal
    )  # fmt: skip
    try:
        assert match.stdout is not None
        first = match.stdout.readline()
        assert first.startswith("watching the match at http://127.0.0.1:"), first
        open_page(page, first.split()[4])
        page.wait_for_function("document.getElementById('live').hidden", timeout=240_000)
        assert page.locator("#score").inner_text() == (
            f"red (soccer) {load(log).take()['end']['score']['red']} : "
            f"{load(log).take()['end']['score']['blue']} (soccer) blue"
        )
        while "the match is over" not in match.stdout.readline():
            pass
        match.send_signal(signal.SIGINT)
        assert match.wait(timeout=30) == 0
    finally:
        match.kill()
        match.wait()
