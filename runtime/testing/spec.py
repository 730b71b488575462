"""A behaviour test file (TOML, ``docs/testing.md``) read into checked, plain data.

Every field is checked before anything runs; a bad one raises ``TestFileError`` naming the
file, the line of its ``[[step]]`` or ``[[step.expect]]`` table and the field.
"""

from __future__ import annotations

import math
import os
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from runtime.errors import LoadError

DEFAULT_TICK_MS = 100
MAX_TICKS = 100_000  # a test longer than this (2.8 hours at 100 ms) is a mistake
_DURATION = re.compile(r"^\s*(\d+(?:\.\d*)?)\s*(ms|s)\s*$")
_COMPARISON = re.compile(r"^\s*(<=|>=|==|!=|<|>)\s*(-?\d+(?:\.\d*)?)\s*$")
_STEP_HEADER = re.compile(r"^[ \t]*\[\[\s*step\s*\]\]", re.MULTILINE)
_EXPECT_HEADER = re.compile(r"^[ \t]*\[\[\s*step\s*\.\s*expect\s*\]\]", re.MULTILINE)
WHEN_WORDS = ("always", "never", "eventually")
ROBOT_WORDS = ("any", "all")


class TestFileError(LoadError):
    """A test file that cannot be run: ``file:line: field: what is wrong``."""

    __test__ = False  # not a pytest test class

    def __init__(self, file: Path, line: int, where: str, message: str) -> None:
        self.file, self.line, self.where = file, line, where
        prefix = f"{where}: " if where else ""
        super().__init__(f"{file}:{line}: {prefix}{message}")


@dataclass(frozen=True)
class Comparison:
    """``value`` as written in a test: equal to it, or a comparison such as ``"> 2000"``."""

    operator: str  # "==" for plain values
    value: float | bool | str

    def holds(self, actual: object) -> bool:
        wanted = self.value
        if isinstance(wanted, bool) or isinstance(actual, bool):
            equal = actual is wanted
        elif isinstance(wanted, str):
            equal = isinstance(actual, str) and (actual == wanted or actual.endswith("." + wanted))
        elif isinstance(actual, int | float):
            equal = math.isclose(actual, wanted, rel_tol=1e-9, abs_tol=1e-9)
            if self.operator not in ("==", "!="):
                return _ORDER[self.operator](float(actual), float(wanted))
        else:
            equal = False
        return equal if self.operator == "==" else not equal if self.operator == "!=" else False

    def __str__(self) -> str:
        shown = _show(self.value)
        return shown if self.operator == "==" else f"{self.operator} {shown}"


_ORDER = {
    "<": float.__lt__,
    "<=": float.__le__,
    ">": float.__gt__,
    ">=": float.__ge__,
}


def _show(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


@dataclass(frozen=True)
class Check:
    """What must hold for one robot at one tick (every part that is given)."""

    paths: tuple[str, ...] = ()  # the active path contains each (`option` or `option.state`)
    not_paths: tuple[str, ...] = ()
    outputs: tuple[tuple[str, Comparison], ...] = ()  # output or internal symbol values
    called: str | None = None  # a basic behaviour in the activation tree ...
    arguments: tuple[tuple[str, Comparison], ...] = ()  # ... called with these arguments
    not_called: tuple[str, ...] = ()

    def describe(self) -> str:
        parts = [f"the active path contains `{p}`" for p in self.paths]
        parts += [f"the active path does not contain `{p}`" for p in self.not_paths]
        parts += [f"output `{name}` is {c}" for name, c in self.outputs]
        if self.called:
            given = ", ".join(f"{name} {_spaced(c)}" for name, c in self.arguments)
            parts.append(f"`{self.called}` is called" + (f" with {given}" if given else ""))
        parts += [f"`{b}` is not called" for b in self.not_called]
        return " and ".join(parts)


def _spaced(c: Comparison) -> str:
    return f"= {c}" if c.operator == "==" else str(c)


@dataclass(frozen=True)
class Expectation:
    line: int
    check: Check
    when: str  # "at" | "always" | "never" | "eventually"
    first: int  # first tick of the window (the tick for "at"), counted from the run's start
    last: int
    robot: int | str  # a robot number, "any" or "all"
    count: Comparison | None = None  # how many robots satisfy the check, instead of `robot`
    guard: tuple[int, Check] | None = None  # only ticks where this robot satisfies this check


@dataclass
class Step:
    line: int
    ticks: int
    inputs: dict[str, dict[str, Any]]  # "*" or a robot number as text -> symbol -> value
    drop: list[Any]
    expectations: list[Expectation] = field(default_factory=list)
    priorities: list[int] | None = None  # the engines' priorities from the step's start on


@dataclass(frozen=True)
class Stub:
    """While a robot runs basic behaviour ``behavior`` (for ``after_ms``), set ``inputs``."""

    behavior: str
    after_ms: float
    inputs: dict[str, Any]
    line: int = 1


@dataclass
class TestSpec:
    __test__ = False

    path: Path
    agents_file: Path
    agent: str | None
    robots: int
    priorities: list[int]
    synchronization_ticks: int
    tick_ms: float
    stubs: list[Stub]
    steps: list[Step]
    description: str = ""

    @property
    def total_ticks(self) -> int:
        return sum(s.ticks for s in self.steps)


def read_spec(path: Path | str) -> TestSpec:
    """Read and check the test file at ``path``."""
    return _Reader(Path(path)).spec()


class _Reader:
    def __init__(self, path: Path) -> None:
        self.path = path
        try:
            self.text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as error:
            raise TestFileError(path, 1, "", f"cannot read the test file: {error}") from None
        try:
            self.data = tomllib.loads(self.text)
        except tomllib.TOMLDecodeError as error:
            line = re.search(r"line (\d+)", str(error))
            raise TestFileError(
                path, int(line.group(1)) if line else 1, "", f"not TOML: {error}"
            ) from None
        self.step_lines = [_line_of(self.text, m.start()) for m in _STEP_HEADER.finditer(self.text)]
        self.expect_lines = [
            _line_of(self.text, m.start()) for m in _EXPECT_HEADER.finditer(self.text)
        ]

    def fail(self, line: int, where: str, message: str) -> TestFileError:
        return TestFileError(self.path, line, where, message)

    def top_line(self, key: str) -> int:
        found = re.search(rf"^[ \t]*{re.escape(key)}\s*=", self.text, re.MULTILINE)
        return _line_of(self.text, found.start()) if found else 1

    def spec(self) -> TestSpec:
        data = self.data
        known = {
            "description",
            "agents",
            "agent",
            "robots",
            "priorities",
            "synchronization_ticks",
            "tick",
            "stubs",
            "step",
        }
        for key in data:
            if key not in known:
                raise self.fail(self.top_line(key), key, f"unknown field (known: {_list(known)})")
        agents = data.get("agents")
        if not isinstance(agents, str):
            raise self.fail(1, "agents", "the agents file (relative to this file) is required")
        agents_file = Path(os.path.normpath(self.path.parent / agents))
        if not agents_file.is_file():
            raise self.fail(self.top_line("agents"), "agents", f"no such file: {agents_file}")
        robots = self.integer(data, "robots", 1, minimum=1)
        priorities = data.get("priorities", list(range(1, robots + 1)))
        if (
            not isinstance(priorities, list)
            or len(priorities) != robots
            or not all(type(p) is int for p in priorities)
        ):
            raise self.fail(self.top_line("priorities"), "priorities", f"{robots} integers")
        agent = data.get("agent")
        if agent is not None and not isinstance(agent, str):
            raise self.fail(self.top_line("agent"), "agent", "an agent name (text)")
        tick_ms = self.milliseconds(
            data.get("tick", DEFAULT_TICK_MS), self.top_line("tick"), "tick"
        )
        if tick_ms <= 0:
            raise self.fail(self.top_line("tick"), "tick", "must be positive")
        description = data.get("description", "")
        if not isinstance(description, str):
            raise self.fail(self.top_line("description"), "description", "text")
        spec = TestSpec(
            self.path,
            agents_file,
            agent,
            robots,
            priorities,
            self.integer(data, "synchronization_ticks", 0, minimum=0),
            tick_ms,
            self.stubs(data.get("stubs", {}), tick_ms),
            [],
            description,
        )
        steps = data.get("step")
        if not isinstance(steps, list) or not steps:
            raise self.fail(1, "step", "at least one [[step]] table is needed")
        first_tick = 0
        expect_index = 0
        for index, raw in enumerate(steps):
            line = self.step_lines[index] if index < len(self.step_lines) else 1
            step = self.step(raw, line, f"step {index + 1}", spec)
            expectations = raw.get("expect", []) if isinstance(raw, dict) else []
            if not isinstance(expectations, list):
                raise self.fail(line, f"step {index + 1}.expect", "use [[step.expect]] tables")
            for raw_expect in expectations:
                at_line = (
                    self.expect_lines[expect_index]
                    if expect_index < len(self.expect_lines)
                    else line
                )
                expect_index += 1
                step.expectations.append(
                    self.expectation(raw_expect, at_line, step, first_tick, spec)
                )
            spec.steps.append(step)
            first_tick += step.ticks
            if first_tick > MAX_TICKS:
                raise self.fail(
                    line, f"step {index + 1}.for", f"a test runs {MAX_TICKS} ticks at most"
                )
        return spec

    def integer(self, data: dict[str, Any], key: str, default: int, minimum: int) -> int:
        value = data.get(key, default)
        if type(value) is not int or value < minimum:
            raise self.fail(self.top_line(key), key, f"an integer of at least {minimum}")
        return value

    def milliseconds(self, value: object, line: int, where: str) -> float:
        """A duration: ``"2 s"``, ``"150 ms"`` (a bare number is milliseconds)."""
        if isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
        if isinstance(value, str):
            found = _DURATION.match(value)
            if found:
                number = float(found.group(1))
                return number * 1000 if found.group(2) == "s" else number
        raise self.fail(line, where, f'{value!r} is not a duration such as "2 s" or "150 ms"')

    def ticks(self, value: object, line: int, where: str, tick_ms: float) -> int:
        """A span of time as ticks: an integer counts ticks, text such as ``"2 s"`` is time."""
        if type(value) is int:
            if value < 0:
                raise self.fail(line, where, "must not be negative")
            return value
        if not isinstance(value, str):
            raise self.fail(line, where, f'{value!r}: ticks (integer) or a time such as "2 s"')
        return round(self.milliseconds(value, line, where) / tick_ms)

    def stubs(self, raw: object, tick_ms: float) -> list[Stub]:
        first = re.search(r"^[ \t]*\[\s*stubs\b", self.text, re.MULTILINE)
        line = _line_of(self.text, first.start()) if first else 1
        if not isinstance(raw, dict):
            raise self.fail(line, "stubs", "tables [stubs.BEHAVIOUR]")
        found = []
        for name, table in raw.items():
            where = f"stubs.{name}"
            here = _header_line(self.text, where) or line
            if not isinstance(table, dict) or not isinstance(table.get("inputs"), dict):
                raise self.fail(here, where, "needs `inputs = { symbol = value, ... }`")
            for key in table:
                if key not in ("inputs", "after"):
                    raise self.fail(here, f"{where}.{key}", "unknown field (known: after, inputs)")
            after = self.milliseconds(table.get("after", 0), here, f"{where}.after")
            found.append(Stub(name, after, dict(table["inputs"]), here))
        return found

    def step(self, raw: object, line: int, where: str, spec: TestSpec) -> Step:
        if not isinstance(raw, dict):
            raise self.fail(line, where, "a [[step]] table")
        known = {"for", "inputs", "robot", "drop", "expect", "priorities"}
        for key in raw:
            if key not in known:
                raise self.fail(line, f"{where}.{key}", f"unknown field (known: {_list(known)})")
        ticks = self.ticks(raw.get("for", 1), line, f"{where}.for", spec.tick_ms)
        if ticks < 1:
            raise self.fail(line, f"{where}.for", "a step lasts at least one tick")
        inputs: dict[str, dict[str, Any]] = {}
        common = raw.get("inputs", {})
        if not isinstance(common, dict):
            raise self.fail(line, f"{where}.inputs", "a table of symbol = value")
        if common:
            inputs["*"] = dict(common)
        robots = raw.get("robot", {})
        if not isinstance(robots, dict):
            raise self.fail(line, f"{where}.robot", "robot.N = { symbol = value, ... }")
        for number, table in robots.items():
            if not number.isdigit() or not 1 <= int(number) <= spec.robots:
                raise self.fail(line, f"{where}.robot.{number}", f"robots are 1..{spec.robots}")
            if not isinstance(table, dict):
                raise self.fail(line, f"{where}.robot.{number}", "a table of symbol = value")
            inputs[str(int(number))] = dict(table)
        drop = raw.get("drop", [])
        if not isinstance(drop, list):
            raise self.fail(line, f"{where}.drop", "a list of robots and [from, to] pairs")
        for item in drop:
            pair = isinstance(item, list) and len(item) == 2
            numbers = item if pair else [item]
            if not (pair or type(item) is int) or not all(
                type(n) is int and 1 <= n <= spec.robots for n in numbers
            ):
                raise self.fail(
                    line, f"{where}.drop", f"{item!r}: a robot 1..{spec.robots} or a [from, to]"
                )
        priorities = raw.get("priorities")
        if priorities is not None and (
            not isinstance(priorities, list)
            or len(priorities) != spec.robots
            or not all(type(p) is int for p in priorities)
        ):
            raise self.fail(line, f"{where}.priorities", f"{spec.robots} integers")
        return Step(line, ticks, inputs, drop, priorities=priorities)

    def expectation(
        self, raw: object, line: int, step: Step, first_tick: int, spec: TestSpec
    ) -> Expectation:
        where = "expect"
        if not isinstance(raw, dict):
            raise self.fail(line, where, "a [[step.expect]] table")
        known = {"at", "from", *WHEN_WORDS, "robot", "count", "while"} | set(_CHECK_KEYS)
        for key in raw:
            if key not in known:
                raise self.fail(line, f"{where}.{key}", f"unknown field (known: {_list(known)})")
        whens = [w for w in WHEN_WORDS if raw.get(w) is True]
        if len(whens) > 1 or any(w in raw and raw[w] is not True for w in WHEN_WORDS):
            raise self.fail(line, where, "at most one of always/never/eventually = true")
        when = whens[0] if whens else "at"
        last = first_tick + step.ticks - 1
        if "at" in raw and "from" in raw:
            raise self.fail(line, where, "`at` or `from`, not both")
        if when == "at":
            if "from" in raw:
                raise self.fail(
                    line, f"{where}.from", "`from` opens a window: add always, never or eventually"
                )
            offset = (
                self.ticks(raw["at"], line, f"{where}.at", spec.tick_ms)
                if "at" in raw
                else step.ticks - 1
            )
            start = first_tick + offset
        else:
            if "at" in raw:
                raise self.fail(line, f"{where}.at", f"`at` is one tick: {when} takes `from`")
            offset = (
                self.ticks(raw["from"], line, f"{where}.from", spec.tick_ms) if "from" in raw else 0
            )
            start = first_tick + offset
        if start > last:
            raise self.fail(
                line, where, f"the step has {step.ticks} tick(s); tick {offset} of it is beyond"
            )
        check = self.check(raw, line, where, required=True)
        count = None
        if "count" in raw:
            if "robot" in raw:
                raise self.fail(line, where, "`robot` or `count`, not both")
            count = self.comparison(raw["count"], line, f"{where}.count")
            if not isinstance(count.value, float):
                raise self.fail(line, f"{where}.count", 'a number of robots such as "<= 1"')
        robot = self.robot(raw.get("robot", 1), line, f"{where}.robot", spec)
        guard = None
        if "while" in raw:
            table = raw["while"]
            if not isinstance(table, dict):
                raise self.fail(
                    line, f"{where}.while", 'a table such as { robot = 1, path = "a.b" }'
                )
            other = self.robot(table.get("robot", 1), line, f"{where}.while.robot", spec)
            if not isinstance(other, int):
                raise self.fail(line, f"{where}.while.robot", "one robot number")
            extra = set(table) - {"robot"} - set(_CHECK_KEYS)
            if extra:
                raise self.fail(line, f"{where}.while.{sorted(extra)[0]}", "unknown field")
            guard = (other, self.check(table, line, f"{where}.while", required=True))
        return Expectation(line, check, when, start, last, robot, count, guard)

    def robot(self, value: object, line: int, where: str, spec: TestSpec) -> int | str:
        if value in ROBOT_WORDS:
            return str(value)
        if type(value) is not int or not 1 <= value <= spec.robots:
            raise self.fail(line, where, f'a robot 1..{spec.robots}, "any" or "all"')
        return value

    def check(self, raw: dict[str, Any], line: int, where: str, required: bool) -> Check:
        def names(key: str) -> tuple[str, ...]:
            value = raw.get(key, ())
            value = [value] if isinstance(value, str) else value
            if not isinstance(value, list | tuple) or not all(isinstance(v, str) for v in value):
                raise self.fail(line, f"{where}.{key}", "a name or a list of names")
            return tuple(value)

        def table(key: str) -> tuple[tuple[str, Comparison], ...]:
            value = raw.get(key, {})
            if not isinstance(value, dict):
                raise self.fail(line, f"{where}.{key}", "a table of name = value")
            return tuple(
                (name, self.comparison(v, line, f"{where}.{key}.{name}"))
                for name, v in value.items()
            )

        called = raw.get("called")
        if called is not None and not isinstance(called, str):
            raise self.fail(line, f"{where}.called", "the name of a basic behaviour")
        check = Check(
            names("path"),
            names("not_path"),
            table("outputs"),
            called,
            table("args"),
            names("not_called"),
        )
        if check.arguments and not called:
            raise self.fail(line, f"{where}.args", 'arguments need `called = "behaviour"`')
        if required and not any(
            (check.paths, check.not_paths, check.outputs, check.called, check.not_called)
        ):
            raise self.fail(line, where, f"nothing to check (give one of {_list(_CHECK_KEYS)})")
        return check

    def comparison(self, value: object, line: int, where: str) -> Comparison:
        if isinstance(value, bool):
            return Comparison("==", value)
        if isinstance(value, int | float):
            return Comparison("==", float(value))
        if isinstance(value, str):
            found = _COMPARISON.match(value)
            if found:
                return Comparison(found.group(1), float(found.group(2)))
            if value and not any(ch in value for ch in "<>=! "):
                return Comparison("==", value)  # an enumeration element
        raise self.fail(line, where, f'{value!r}: a value or a comparison such as "> 2000"')


_CHECK_KEYS = ("path", "not_path", "outputs", "called", "args", "not_called")


def _list(names: object) -> str:
    return ", ".join(sorted(names))  # type: ignore[call-overload]


def _line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def _header_line(text: str, table: str) -> int | None:
    pattern = r"\s*\.\s*".join(re.escape(part) for part in table.split("."))
    found = re.search(rf"^[ \t]*\[\s*{pattern}\s*\]", text, re.MULTILINE)
    return _line_of(text, found.start()) if found else None
