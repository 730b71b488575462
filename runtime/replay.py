"""Replaying a conformance run case: ``expected.dat`` driven by ``scenario.json``.

Formats: ``../shared/xabsl/conformance/run/README.md``. The team loop is ENGINE.md section 5:
per tick and robot, the teammates' messages of the previous tick (minus the dropped ones) are
processed, the inputs set, ``execute`` run and the outgoing message generated.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from runtime.coop import TeamMessage
from runtime.declarations import Declarations, InputDecl, load_declarations
from runtime.engine import Engine
from runtime.errors import FileError, LoadError
from runtime.files import MAX_SCENARIO_BYTES, read_bounded
from runtime.graph import Graph, Kind, Type
from runtime.host import Host
from runtime.reader import read_file
from runtime.trace import TickRecord, trace_header, trace_lines

MAX_TEAM_SIZE = 64  # robots of one replayed team
MAX_TIME_MS = 1e15  # |tick time| in ms; about 30,000 years


class ScenarioError(LoadError):
    """A scenario.json or trace.jsonl that does not describe a run; names the field."""


@dataclass
class Scenario:
    team_size: int
    synchronization_ticks: int
    priorities: list[int]
    agent: str | None
    ticks: list[dict]

    @classmethod
    def read(cls, path: Path) -> Scenario:
        data = _load_json(path, read_bounded(path, MAX_SCENARIO_BYTES))
        if not isinstance(data, dict):
            raise ScenarioError(f"{path}: expected a JSON object")

        def field(name: str, kind: type, default: Any) -> Any:
            value = data.get(name, default)
            if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
                raise ScenarioError(f"{path}: field {name!r} must be {kind.__name__}")
            return value

        size = field("team_size", int, 1)
        if not 1 <= size <= MAX_TEAM_SIZE:
            raise ScenarioError(f"{path}: field 'team_size' must be 1 to {MAX_TEAM_SIZE}")
        priorities = field("priorities", list, list(range(1, size + 1)))
        if len(priorities) != size or not all(isinstance(p, int) for p in priorities):
            raise ScenarioError(f"{path}: field 'priorities' must list {size} integers")
        ticks = field("ticks", list, [])
        for index, tick in enumerate(ticks):
            time = tick.get("time") if isinstance(tick, dict) else None
            if not isinstance(time, int | float) or isinstance(time, bool):
                raise ScenarioError(f"{path}: ticks[{index}] needs a numeric 'time'")
            if not math.isfinite(time) or abs(time) > MAX_TIME_MS:
                raise ScenarioError(f"{path}: ticks[{index}].time {time} is out of range")
        agent = data.get("agent")
        if agent is not None and not isinstance(agent, str):
            raise ScenarioError(f"{path}: field 'agent' must be a string")
        return cls(size, field("synchronization_ticks", int, 0), priorities, agent, ticks)


def _load_json(path: Path, data: bytes) -> Any:
    """One JSON document; ScenarioError for text that is not JSON or nests too deeply."""
    try:
        return json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as error:
        raise ScenarioError(f"{path}: not UTF-8 text (byte {error.start})") from None
    except json.JSONDecodeError as error:
        raise ScenarioError(f"{path}:{error.lineno}:{error.colno}: {error.msg}") from None
    except RecursionError:
        raise ScenarioError(f"{path}: the JSON nests too deeply") from None


class _Table:
    """The value of a parameterised input: a plain value or cases matched on the arguments."""

    def __init__(self, decl: InputDecl, default: Any) -> None:
        self.decl, self.spec, self.default = decl, default, default

    def __call__(self, *args: Any) -> Any:
        spec = self.spec
        if not isinstance(spec, dict):
            return spec
        named = {p.name: a for p, a in zip(self.decl.params, args, strict=True)}
        for case in spec.get("cases", []):
            if all(_same(named.get(k), v) for k, v in case.get("args", {}).items()):
                return case["value"]
        return spec.get("default", self.default)


def _same(actual: Any, wanted: Any) -> bool:
    if isinstance(actual, bool) or isinstance(wanted, bool):
        return actual is wanted
    return actual == wanted


def _default(type_: Type, enumerations: dict[str, list[str]]) -> Any:
    if type_.kind is Kind.DECIMAL:
        return 0.0
    if type_.kind is Kind.BOOLEAN:
        return False
    return enumerations[type_.enum][0] if type_.enum in enumerations else None


def _host(decls: Declarations, code_enums: dict[str, list[str]]) -> tuple[Host, dict]:
    host = Host()
    for name, elements in decls.enumerations.items():
        host.enumeration(name, elements)
    everything = {**decls.enumerations, **code_enums}
    tables: dict[str, _Table] = {}
    for decl in decls.inputs:
        if decl.params:
            table = _Table(decl, _default(decl.type, everything))
            tables[decl.name] = table
            host.input(decl.name, decl.type, table, params=[(p.name, p.type) for p in decl.params])
        else:
            host.input(decl.name, decl.type)
    for name, type_ in decls.outputs:
        host.output(name, type_)
    for name, params in decls.behaviors.items():
        host.behavior(name, _ignore, params=[(p.name, p.type) for p in params])
    return host, tables


CASE_FILES = ("scenario.json", "expected.dat", "agents.xabsl")


def check_case(case: Path) -> None:
    """FileError unless ``case`` is a folder holding the files of a run case."""
    if not case.is_dir():
        what = "is not a folder" if case.exists() else "does not exist"
        raise FileError(f"{case}: {what} (a run case folder holds {', '.join(CASE_FILES)})")
    missing = [name for name in CASE_FILES if not (case / name).exists()]
    if missing:
        raise FileError(f"{case}: not a run case, {', '.join(missing)} missing")


def declared_host(agents_file: Path | str) -> Host:
    """A host registering everything ``agents_file`` declares: inputs at their defaults,
    engine-held outputs and basic behaviours that do nothing."""
    return _host(load_declarations(agents_file), {})[0]


def _ignore(*args: Any) -> None:
    """Basic behaviours of a replay do nothing; the trace shows their calls."""


def replay(case: Path | str, explaining: bool = False) -> tuple[dict, Iterator[TickRecord]]:
    """Header and tick records of a run case, produced lazily tick by tick (``explaining``:
    by explaining engines, whose activations also say which branches fired)."""
    case = Path(case)
    check_case(case)
    scenario = Scenario.read(case / "scenario.json")
    code = read_file(case / "expected.dat")
    decls = load_declarations(case / "agents.xabsl")
    robots = team(code, decls, scenario, explaining)
    first = robots[0][0]
    header = trace_header(
        case.name, first, scenario.team_size, scenario.synchronization_ticks, scenario.priorities
    )
    return header, run_ticks(scenario, robots, decls)


def team(
    code: str | Graph, decls: Declarations, scenario: Scenario, explaining: bool = False
) -> list:
    """One traced engine (with its parameterised inputs' tables) per robot of ``scenario``;
    ``explaining`` records the decision branches taken as well."""
    robots = []
    for r in range(scenario.team_size):
        host, tables = _host(decls, {})
        engine = Engine(code, host, agent=scenario.agent)
        engine.priority = scenario.priorities[r]
        engine.synchronization_ticks = scenario.synchronization_ticks
        engine.tracing = True
        engine.explaining = explaining
        robots.append((engine, tables))
    return robots


def run_ticks(scenario: Scenario, robots: list, decls: Declarations) -> Iterator[TickRecord]:
    """The team loop of ENGINE.md section 5 over ``scenario.ticks``, one record per robot per
    tick. The tick list is read as the run goes, so a tick not yet run may still be changed."""
    size = scenario.team_size
    previous: list[TeamMessage | None] = [None] * size
    inputs = {d.name: d for d in decls.inputs}
    for number, tick in enumerate(scenario.ticks):
        dropped_all, dropped = set(), set()
        for item in tick.get("drop", []):
            if isinstance(item, list) and len(item) == 2:
                dropped.add((item[0], item[1]))
            elif isinstance(item, int):
                dropped_all.add(item)
            else:
                raise ScenarioError(f"ticks[{number}].drop: {item!r} is not a robot or a pair")
        sent: list[TeamMessage | None] = [None] * size
        for r, (engine, tables) in enumerate(robots, start=1):
            received, messages = [], []
            for other in range(1, size + 1):
                message = previous[other - 1]
                if other == r or message is None:
                    continue
                if other in dropped_all or (other, r) in dropped:
                    continue
                received.append(other)
                messages.append(message)
            given = tick.get("inputs", {})
            for key in ("*", str(r)):
                for name, value in given.get(key, {}).items():
                    if name not in inputs:
                        raise ScenarioError(f"ticks[{number}].inputs: no input symbol {name}")
                    if name in tables:
                        tables[name].spec = value
                    else:
                        engine.set_input(name, value)
            engine.execute(tick["time"], messages)
            sent[r - 1] = engine.message
            yield engine.tick_record(number, tick["time"], r, received)
        previous = sent


def first_difference(expected: Any, actual: Any, path: str = "") -> str | None:
    """The first place where two parsed JSON values differ, or None."""
    if isinstance(expected, dict) and isinstance(actual, dict):
        for key in expected:
            if key not in actual:
                return f"{path}.{key}: missing (expected {expected[key]!r})".lstrip(".")
            found = first_difference(expected[key], actual[key], f"{path}.{key}")
            if found:
                return found
        for key in actual:
            if key not in expected:
                return f"{path}.{key}: unexpected (got {actual[key]!r})".lstrip(".")
        return None
    if isinstance(expected, list) and isinstance(actual, list):
        for i, (a, b) in enumerate(zip(expected, actual, strict=False)):
            found = first_difference(a, b, f"{path}[{i}]")
            if found:
                return found
        if len(expected) != len(actual):
            return f"{path}: {len(expected)} items expected, got {len(actual)}".lstrip(".")
        return None
    numbers = (int, float)
    if (
        isinstance(expected, numbers)
        and isinstance(actual, numbers)
        and not isinstance(expected, bool)
        and not isinstance(actual, bool)
    ):
        if expected == actual or math.isclose(expected, actual, rel_tol=1e-9, abs_tol=0.0):
            return None
    elif type(expected) is type(actual) and expected == actual:
        return None
    return f"{path}: expected {expected!r}, got {actual!r}".lstrip(".")


def _without_name(header: dict) -> dict:
    return {key: value for key, value in header.items() if key != "case"}


def compare_case(case: Path | str) -> list[str]:
    """Replay a case and compare it with its ``trace.jsonl``; the mismatches, first per line."""
    case = Path(case)
    trace = case / "trace.jsonl"
    expected = [data for _, data in trace_lines(trace)]
    header, records = replay(case)
    problems = []
    # a copied case folder is the same case: the name in the header is only a label
    difference = first_difference(_without_name(expected[0]), _without_name(header))
    if difference:
        problems.append(f"header: {difference}")
    produced = 0
    for want, record in zip(expected[1:], records, strict=False):
        produced += 1
        got = json.loads(json.dumps(record.to_json()))
        difference = first_difference(want, got)
        if difference:
            problems.append(f"tick {want.get('tick')}, agent {want.get('agent')}: {difference}")
            break
    if not problems and produced != len(expected) - 1:
        problems.append(f"{len(expected) - 1} tick lines expected, {produced} produced")
    return problems
