"""Behaviour tests (runtime.testing): test files run on a team of engines, failures that
point at the file, line and tick with the trees, bad files named by line and field, coverage."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from runtime.testing import TestFileError, run_test

ROOT = Path(__file__).resolve().parents[2]
HELLO = ROOT / "examples" / "hello" / "agents.xabsl"

# two robots of examples/hello: the one that sees the ball fetches it (capacity 1)
TEAM = f"""agents = "{HELLO}"
robots = 2
synchronization_ticks = 1
"""


def write(tmp_path: Path, body: str, name: str = "test_case.toml") -> Path:
    path = tmp_path / name
    path.write_text(TEAM + body)
    return path


FETCH = """
[[step]]
for = "1 s"
inputs = { "ball.seen" = true, "ball.distance" = 2000 }

[[step.expect]]
always = true
count = "<= 1"
path = "play.fetch"

[[step.expect]]
robot = 2
path = ["play.fetch", "go_to_ball.walking"]
called = "walk"
args = { x = "> 0" }
outputs = { "head.pan" = 0 }

[[step.expect]]
never = true
robot = 1
path = "play.fetch"
while = { robot = 2, path = "play.fetch" }
"""


def test_a_team_run_meets_its_expectations(tmp_path: Path) -> None:
    result = run_test(write(tmp_path, FETCH))
    assert result.ok, "\n".join(map(str, result.failures))
    # play.search's decision: common `goto line_up` (leaf 0), `goto fetch` (1), `stay` (2)
    # both see the ball: robot 1 wants fetch on all 10 ticks (refused: robot 2 holds it, with
    # the higher priority), robot 2 twice (waiting one synchronization tick, then entering)
    assert result.coverage.branches[("play", "search", 1)] == 12
    assert result.coverage.branches[("play", "search", 2)] == 0
    assert result.coverage.states[("play", "fetch")] == 9  # robot 2 enters at the second tick


def test_a_failing_expectation_names_file_line_tick_and_shows_the_tree(tmp_path: Path) -> None:
    body = FETCH.replace('robot = 2\npath = ["play.fetch"', 'robot = 1\npath = ["play.fetch"')
    path = write(tmp_path, body)
    result = run_test(path)
    assert len(result.failures) == 1
    text = str(result.failures[0])
    lines = (TEAM + body).splitlines()
    line = [n for n, text in enumerate(lines, start=1) if text == "[[step.expect]]"][1]
    assert text.startswith(f"{path}:{line}: tick 9 (900 ms): expected robot 1: the active path")
    assert "activation tree of robot 1 at tick 9:" in text
    assert "    play -> search" in text


def test_a_step_sets_the_priorities_that_decide_a_capacity_state(tmp_path: Path) -> None:
    body = """
[[step]]
for = 5
priorities = [2, 1]
inputs = { "ball.seen" = true, "ball.distance" = 2000 }

[[step.expect]]
always = true
robot = 2
not_path = "play.fetch"

[[step.expect]]
robot = 1
path = "play.fetch"
"""
    result = run_test(write(tmp_path, body))
    assert result.ok, "\n".join(map(str, result.failures))


def test_a_failing_output_expectation_shows_the_output_beside_the_tree(tmp_path: Path) -> None:
    body = FETCH.replace('outputs = { "head.pan" = 0 }', 'outputs = { "head.pan" = "> 10" }')
    result = run_test(write(tmp_path, body))
    assert len(result.failures) == 1
    text = str(result.failures[0])
    assert "output `head.pan` is > 10" in text
    assert "    outputs: head.pan = 0" in text


def test_lost_messages_let_both_robots_take_the_capacity_state(tmp_path: Path) -> None:
    body = """
[[step]]
for = 10
inputs = { "ball.seen" = true, "ball.distance" = 2000 }
drop = [1, 2]

[[step.expect]]
eventually = true
count = "== 2"
path = "play.fetch"
"""
    assert run_test(write(tmp_path, body)).ok


def test_a_stub_feeds_a_basic_behaviour_effect_back_as_inputs(tmp_path: Path) -> None:
    body = """
[stubs.walk]
after = "300 ms"
inputs = { "ball.distance" = 100 }

[[step]]
for = "1 s"
inputs = { "ball.seen" = true, "ball.distance" = 2000 }

[[step.expect]]
robot = 2
path = "go_to_ball.arrived"
"""
    assert run_test(write(tmp_path, body)).ok


def test_the_synchronized_state_waits_for_every_robot(tmp_path: Path) -> None:
    body = """
[[step]]
for = 5
robot.1 = { "kickoff.whistle" = true }

[[step.expect]]
never = true
robot = "any"
path = "play.line_up"

[[step]]
for = 5
robot.2 = { "kickoff.whistle" = true }

[[step.expect]]
robot = "all"
path = "play.line_up"
"""
    assert run_test(write(tmp_path, body)).ok


@pytest.mark.parametrize(
    ("body", "line", "message"),
    [
        ("colour = 1\n[[step]]\n", 4, "colour: unknown field"),
        ('[[step]]\ninputs = { "ball.seenn" = true }\n', 4, "no input symbol `ball.seenn`"),
        ('[[step]]\ninputs = { "ball.seen" = 1 }\n', 4, "`ball.seen` is a boolean"),
        ('[[step]]\nfor = "2 parsecs"\n', 4, "step 1.for: '2 parsecs' is not a duration"),
        ('[[step]]\n[[step.expect]]\npath = "play.dance"\n', 5, "no option or state `play.dance`"),
        ('[[step]]\nfor = 2\n[[step.expect]]\nat = 5\npath = "play"\n', 6, "beyond"),
        ('[[step]]\n[[step.expect]]\nrobot = 3\npath = "play"\n', 5, "expect.robot"),
        ("[[step]]\n[[step.expect]]\nalways = true\n", 5, "nothing to check"),
        ("[[step]]\npriorities = [1]\n", 4, "step 1.priorities: 2 integers"),
        ('[[step]]\nfor = "3 h"\n', 4, "not a duration"),
        ('[[step]]\nfor = "20000 s"\n', 4, "100000 ticks at most"),
        ('[[step]]\n[[step.expect]]\nnever = true\nat = 0\npath = "play"\n', 5, "expect.at"),
        ("[[step]\n", 4, "not TOML"),
        ("", 1, "at least one [[step]]"),
        ("[stubs.dance]\ninputs = {}\n[[step]]\n", 4, "stubs.dance: no such basic behaviour"),
    ],
)
def test_a_bad_test_file_is_one_line_naming_the_line_and_field(
    tmp_path: Path, body: str, line: int, message: str
) -> None:
    path = write(tmp_path, body)
    with pytest.raises(TestFileError) as caught:
        run_test(path)
    text = str(caught.value)
    assert text.startswith(f"{path}:{line}: "), text
    assert message in text
    assert "\n" not in text


def _xabslc(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, "-m", "xabslc", "test", *args]
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True, check=False)


def test_xabslc_test_reports_passes_failures_and_coverage(tmp_path: Path) -> None:
    write(tmp_path, FETCH, "test_ok.toml")
    done = _xabslc(str(tmp_path), "--coverage", "--doc", str(tmp_path / "site"))
    assert done.returncode == 0, done.stderr
    assert "ok     " in done.stdout and "1 of 1 test file(s) passed" in done.stdout
    assert "go_to_ball" in done.stdout and "never entered: arrived" in done.stdout
    page = (tmp_path / "site" / "coverage.html").read_text()
    assert "Test coverage" in page and "go_to_ball" in page
    write(tmp_path, FETCH.replace("robot = 2\npath", "robot = 1\npath"), "test_bad.toml")
    failed = _xabslc(str(tmp_path), "-q")
    assert failed.returncode == 1
    assert "FAILED" in failed.stdout and "activation tree of robot 1" in failed.stdout
    write(tmp_path, "colour = 1\n[[step]]\n", "test_misuse.toml")
    misuse = _xabslc(str(tmp_path / "test_misuse.toml"))
    assert misuse.returncode == 2 and "colour: unknown field" in misuse.stderr
    assert _xabslc(str(tmp_path / "nothing_here")).returncode == 2


def test_the_pytest_plugin_collects_test_files(tmp_path: Path) -> None:
    write(tmp_path, FETCH, "test_fetch.toml")
    write(tmp_path, FETCH.replace("robot = 2\npath", "robot = 1\npath"), "test_wrong.toml")
    command = [sys.executable, "-m", "pytest", "-p", "runtime.testing.pytest_plugin", "-q"]
    command += ["-p", "no:cacheprovider", "--rootdir", str(tmp_path), str(tmp_path)]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, check=False)
    assert "1 failed, 1 passed" in done.stdout, done.stdout + done.stderr
    assert "test_wrong.toml:" in done.stdout and "activation tree of robot 1" in done.stdout
