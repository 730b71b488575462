"""Running a behaviour test: the team loop of the replayer over the test's steps, then its
expectations checked against every robot's activation tree, outputs and basic behaviours."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from runtime.declarations import Declarations, compile_behaviour
from runtime.errors import RuntimeEngineError
from runtime.graph import Kind
from runtime.replay import Scenario, run_ticks, team
from runtime.testing.coverage import Coverage
from runtime.testing.spec import (
    Check,
    Comparison,
    Expectation,
    TestFileError,
    TestSpec,
    read_spec,
)
from runtime.trace import BehaviorEntry, OptionEntry, TickRecord


@dataclass
class Failure:
    """An expectation that did not hold, with the trees of the tick where it failed."""

    file: Path
    line: int
    tick: int
    time: int
    expected: str
    trees: list[tuple[str, str]]  # (whose, the activation tree as indented text)

    def __str__(self) -> str:
        lines = [
            f"{self.file}:{self.line}: tick {self.tick} ({self.time} ms): expected {self.expected}"
        ]
        for whose, tree in self.trees:
            lines.append(f"  activation tree of {whose} at tick {self.tick}:")
            lines.extend(f"    {row}" for row in tree.splitlines())
        return "\n".join(lines)


@dataclass
class TestResult:
    __test__ = False

    spec: TestSpec
    failures: list[Failure] = field(default_factory=list)
    coverage: Coverage = field(default_factory=Coverage)

    @property
    def ok(self) -> bool:
        return not self.failures


def run_test(path: Path | str) -> TestResult:
    """Read, check and run the behaviour test at ``path`` (``TestFileError``: it cannot run)."""
    spec = read_spec(path)
    try:
        code, decls = compile_behaviour(spec.agents_file)
    except RuntimeEngineError as error:
        raise TestFileError(spec.path, 1, "agents", str(error)) from None
    scenario = Scenario(spec.robots, spec.synchronization_ticks, spec.priorities, spec.agent, [])
    try:
        robots = team(code, decls, scenario, explaining=True)  # branches taken, for coverage
    except RuntimeEngineError as error:
        raise TestFileError(spec.path, 1, "agent", str(error)) from None
    names = _Names(robots[0][0], decls)
    _check_names(spec, names)
    scenario.ticks = _ticks(spec, names)
    stubs = {s.behavior: s for s in spec.stubs}
    records: list[list[TickRecord]] = [[] for _ in scenario.ticks]
    coverage = Coverage()
    priorities = _priorities(spec)
    _set_priorities(robots, priorities.get(0))
    for record in run_ticks(scenario, robots, decls):
        records[record.tick].append(record)
        coverage.add(record, robots[record.agent - 1][0].decisions)
        if record.agent == spec.robots:  # the tick is over: the next one may change priorities
            _set_priorities(robots, priorities.get(record.tick + 1))
        for entry in record.activation.behaviors:
            stub = stubs.get(entry.behavior)
            if stub and entry.time >= stub.after_ms and record.tick + 1 < len(scenario.ticks):
                given = scenario.ticks[record.tick + 1].setdefault("inputs", {})
                mine = given.setdefault(str(record.agent), {})
                for name, value in stub.inputs.items():  # the step's own inputs come first
                    if name not in given.get("*", {}):
                        mine.setdefault(name, names.value(name, value))
    result = TestResult(spec, coverage=coverage)
    for step in spec.steps:
        for expectation in step.expectations:
            failure = _verify(spec, expectation, records)
            if failure:
                result.failures.append(failure)
    return result


def find_test_files(paths: Iterable[Path | str]) -> list[Path]:
    """The test files named or found (``test_*.toml``, recursively) under ``paths``."""
    found: list[Path] = []
    for path in map(Path, paths):
        found.extend(sorted(path.rglob("test_*.toml")) if path.is_dir() else [path])
    return found


class _Names:
    """What a test may name: inputs, outputs and internals, basic behaviours, options, states."""

    def __init__(self, engine: Any, decls: Declarations) -> None:
        self.inputs = {d.name: d for d in decls.inputs}
        self.enumerations = decls.enumerations
        self.outputs = set(engine.outputs) | set(engine.internals)
        self.behaviors = set(decls.behaviors)
        self.paths = {o.name for o in engine.graph.options}
        self.paths |= {f"{o.name}.{s.name}" for o in engine.graph.options for s in o.states}

    def value(self, name: str, value: Any) -> Any:
        """An input value as the engine takes it: enumeration elements get their full name."""
        decl = self.inputs[name]
        if decl.type.kind is Kind.ENUM and isinstance(value, str) and "." not in value:
            return f"{decl.type.enum}.{value}"
        return value

    def problem(self, name: str, value: Any) -> str | None:
        decl = self.inputs.get(name)
        if decl is None:
            return f"no input symbol `{name}`"
        if decl.params and isinstance(value, dict):
            return None  # a table of cases, checked by the replayer's rules
        kind = decl.type.kind
        if kind is Kind.BOOLEAN and not isinstance(value, bool):
            return f"`{name}` is a boolean: true or false"
        if kind is Kind.DECIMAL and (isinstance(value, bool) or not isinstance(value, int | float)):
            return f"`{name}` is a decimal: a number"
        if kind is Kind.ENUM:
            elements = self.enumerations.get(decl.type.enum or "", [])
            if not isinstance(value, str) or self.value(name, value) not in elements:
                shown = ", ".join(e.rsplit(".", 1)[-1] for e in elements)
                return f"`{name}` takes an element of {decl.type.enum}: {shown}"
        return None


def _check_names(spec: TestSpec, names: _Names) -> None:
    def inputs(table: dict[str, Any], line: int, where: str) -> None:
        for name, value in table.items():
            problem = names.problem(name, value)
            if problem:
                raise TestFileError(spec.path, line, f"{where}.{name}", problem)

    def check(c: Check, line: int, where: str) -> None:
        for path in (*c.paths, *c.not_paths):
            if path not in names.paths:
                raise TestFileError(spec.path, line, where, f"no option or state `{path}`")
        for name, _ in c.outputs:
            if name not in names.outputs:
                raise TestFileError(spec.path, line, where, f"no output symbol `{name}`")
        for behavior in (*([c.called] if c.called else []), *c.not_called):
            if behavior not in names.behaviors:
                raise TestFileError(spec.path, line, where, f"no basic behaviour `{behavior}`")

    for stub in spec.stubs:
        if stub.behavior not in names.behaviors:
            where = f"stubs.{stub.behavior}"
            raise TestFileError(spec.path, stub.line, where, "no such basic behaviour")
        inputs(stub.inputs, stub.line, f"stubs.{stub.behavior}.inputs")
    for index, step in enumerate(spec.steps, start=1):
        for key, table in step.inputs.items():
            where = f"step {index}." + ("inputs" if key == "*" else f"robot.{key}")
            inputs(table, step.line, where)
        for e in step.expectations:
            check(e.check, e.line, "expect")
            if e.guard:
                check(e.guard[1], e.line, "expect.while")


def _priorities(spec: TestSpec) -> dict[int, list[int]]:
    """The priorities each step sets, by the tick it starts at."""
    found, start = {}, 0
    for step in spec.steps:
        if step.priorities is not None:
            found[start] = step.priorities
        start += step.ticks
    return found


def _set_priorities(robots: list[Any], priorities: list[int] | None) -> None:
    if priorities is not None:
        for (engine, _), priority in zip(robots, priorities, strict=True):
            engine.priority = priority


def _ticks(spec: TestSpec, names: _Names) -> list[dict[str, Any]]:
    ticks: list[dict[str, Any]] = []
    for step in spec.steps:
        for n in range(step.ticks):
            tick: dict[str, Any] = {"time": round(len(ticks) * spec.tick_ms), "drop": step.drop}
            if n == 0 and step.inputs:  # inputs keep their values until a step changes them
                tick["inputs"] = {
                    key: {name: names.value(name, v) for name, v in table.items()}
                    for key, table in step.inputs.items()
                }
            ticks.append(tick)
    return ticks


def holds(check: Check, record: TickRecord) -> bool:
    """True when ``check`` holds for the robot and tick of ``record``."""
    tree = record.activation.tree
    active = {e.option for e in tree if isinstance(e, OptionEntry)}
    active |= {f"{e.option}.{e.state}" for e in tree if isinstance(e, OptionEntry)}
    if not all(p in active for p in check.paths) or any(p in active for p in check.not_paths):
        return False
    values = {**record.outputs, **record.internal}
    if not all(c.holds(values.get(name)) for name, c in check.outputs):
        return False
    behaviors = [e for e in tree if isinstance(e, BehaviorEntry)]
    if any(e.behavior in check.not_called for e in behaviors):
        return False
    if check.called:
        return any(e.behavior == check.called and _arguments_hold(check, e) for e in behaviors)
    return True


def _arguments_hold(check: Check, entry: BehaviorEntry) -> bool:
    for name, c in check.arguments:
        value = entry.params.get(name, entry.params.get(f"{entry.behavior}.{name}"))
        if not c.holds(value):
            return False
    return True


def _verify(spec: TestSpec, e: Expectation, records: list[list[TickRecord]]) -> Failure | None:
    satisfied_any = False
    last_seen = e.first
    for n in range(e.first, e.last + 1):
        team_records = records[n]
        if e.guard and not holds(e.guard[1], team_records[e.guard[0] - 1]):
            continue
        last_seen = n
        ok = _subject_holds(e, team_records)
        if e.when == "at" and not ok:
            return _failure(spec, e, records, n, "")
        if e.when == "always" and not ok:
            return _failure(spec, e, records, n, "at every tick: ")
        if e.when == "never" and ok:
            return _failure(spec, e, records, n, "at no tick: ")
        satisfied_any = satisfied_any or ok
        if e.when == "at":
            break
    if e.when == "eventually" and not satisfied_any:
        return _failure(spec, e, records, last_seen, "at some tick up to here: ")
    return None


def _subject_holds(e: Expectation, team_records: list[TickRecord]) -> bool:
    if e.count is not None:
        return e.count.holds(float(sum(holds(e.check, r) for r in team_records)))
    if e.robot == "any":
        return any(holds(e.check, r) for r in team_records)
    if e.robot == "all":
        return all(holds(e.check, r) for r in team_records)
    assert isinstance(e.robot, int)
    return holds(e.check, team_records[e.robot - 1])


def _failure(
    spec: TestSpec, e: Expectation, records: list[list[TickRecord]], n: int, when: str
) -> Failure:
    if e.count is not None:
        whose = f"the number of robots for which {e.check.describe()} to be {e.count}"
        shown = list(range(1, spec.robots + 1))
    elif isinstance(e.robot, int):
        whose = f"robot {e.robot}: {e.check.describe()}"
        shown = [e.robot]
    else:
        whose = f"{e.robot} robots: {e.check.describe()}"
        shown = list(range(1, spec.robots + 1))
    if e.guard:
        whose += f" (while robot {e.guard[0]}: {e.guard[1].describe()})"
        shown = sorted({*shown, e.guard[0]})
    named = [name for name, _ in e.check.outputs]
    if e.guard:
        named += [name for name, _ in e.guard[1].outputs]
    trees = [(f"robot {r}", _tree(records[n][r - 1], named)) for r in shown]
    return Failure(spec.path, e.line, n, records[n][0].time, when + whose, trees)


def _tree(record: TickRecord, outputs: list[str]) -> str:
    """The activation tree, and the values of the outputs an expectation names."""
    tree = record.activation.pretty() or "(nothing ran)"
    values = {**record.outputs, **record.internal}
    shown = ", ".join(f"{name} = {_value(values.get(name))}" for name in dict.fromkeys(outputs))
    return f"{tree}\noutputs: {shown}" if shown else tree


def _value(value: object) -> str:
    return str(Comparison("==", value)) if isinstance(value, bool | float | str) else str(value)


__all__ = ["Failure", "TestResult", "find_test_files", "holds", "run_test"]
