"""Microseconds per agent tick of the engine, against a plain tree-walking evaluator.

The generated behaviour's active path is 8 options deep; each option evaluates 10 conditions
(an else-if chain none of whose branches fires) and makes 5 assignments before calling the
next option. The tree walker below runs the same graph by interpreting its nodes; it is the
baseline the ratio refers to. With behaviors/soccer present, the soccer behaviour is timed too
(a playing striker that sees the ball). Times are CPU time of this process (the machine may
be shared). Targets: untraced <= 6 us, traced <= 9 us. Last line: one JSON object.

    .venv/bin/python benchmarks/engine_tick.py
"""

from __future__ import annotations

import json
import math
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from runtime import Engine, Host  # noqa: E402
from runtime import graph as g  # noqa: E402
from runtime.reader import read_code  # noqa: E402

DEPTH, CONDITIONS, ASSIGNMENTS = 8, 10, 5


def deep_code() -> str:
    """The 8-deep behaviour as intermediate code."""
    lines = ["// Intermediate code for the agents of Benchmark", "", "0", "0", "", str(DEPTH)]
    lines += [f"o{k} 1 d o{k}.p" for k in range(DEPTH)]
    for k in range(DEPTH):
        lines += ["3", "busy n", "calm n", "done n", "busy"]
        for state in ("busy", "calm", "done"):
            lines += ["0", str(ASSIGNMENTS + 1)]
            for j in range(ASSIGNMENTS):
                lines += [f"d out{j}", "+", "*", f"i in{j} 0", "v 2", f"p o{k}.p"]
            if k < DEPTH - 1:
                lines += [f"o o{k + 1}", "1", f"d o{k + 1}.p", "+", f"p o{k}.p", "v 1"]
            else:
                lines += ["a act", "1", "d act.speed", f"p o{k}.p"]
            for c in range(CONDITIONS):
                lines += ["i"]
                if c % 3 == 0:
                    lines += [">", f"i in{c % 5} 0", "v 1000"]
                elif c % 3 == 1:
                    lines += ["&", "2", "i flag 0", "<", "s", "v 0"]
                else:
                    lines += ["c", "i mode 0", "v mode.c "]
                lines += ["t calm" if c % 2 else "t done"]
            lines += [f"t {state}"]
        lines += ["", "", ""]
    lines += ["1", "bench o0"]
    return "\r\n".join(lines) + "\r\n"


def deep_host() -> Host:
    host = Host()
    host.enumeration("mode", ["a", "b", "c"])
    for j in range(ASSIGNMENTS):
        host.input(f"in{j}", float, float(j))
        host.output(f"out{j}", float)
    host.input("flag", bool, True)
    host.input("mode", "mode", "mode.a")
    host.behavior("act", lambda speed: None, params={"speed": float})
    return host


class TreeWalker:
    """A plain interpreter of the option graph: the baseline (no cooperative states)."""

    def __init__(self, graph: g.Graph, host: Host) -> None:
        self.graph, self.host = graph, host
        self.options = {o.name: o for o in graph.options}
        self.inputs = {n: s.initial for n, s in host.inputs.items()}
        self.enum_values = {e: v for en in host.enumerations.values() for e, v in en.values.items()}
        self.values: dict[str, object] = {n: 0.0 for n in host.outputs}
        self.active: dict[str, list] = {}  # option -> [last cycle, t0, state, st0]
        self.params: dict[str, dict[str, object]] = {o: {} for o in self.options}
        self.cycle = 0

    def tick(self, now: float) -> None:
        self.cycle += 1
        self.run(self.options[self.graph.agents[0].root], now)

    def run(self, option: g.Option, now: float) -> None:
        record = self.active.get(option.name)
        if record is None or record[0] != self.cycle - 1:
            record = [self.cycle, now, option.state(option.initial), now]
            self.active[option.name] = record
        record[0] = self.cycle
        state = record[2]
        ctx = (option, record, now)
        target = option.state(self.decide(state.decision, ctx))
        if target is not state:
            record[2], record[3] = target, now
        for action in target.actions:
            if isinstance(action, g.Assignment):
                self.values[action.symbol] = self.value(action.value, ctx)
            else:
                values = {a.name: self.value(a.value, ctx) for a in action.args}
                if action.option:
                    self.params[action.name] = values
                    self.run(self.options[action.name], now)
                else:
                    self.host.behaviors[action.name].function(*values.values())

    def decide(self, node: g.Statement, ctx: tuple) -> str:
        while isinstance(node, g.If):
            node = node.then if self.value(node.condition, ctx) else node.otherwise
        return node.state

    def value(self, e: g.Expr, ctx: tuple) -> object:
        option, record, now = ctx
        match e:
            case g.Number(value=v) | g.BoolConst(value=v):
                return v
            case g.EnumValue(element=name):
                return self.enum_values[name]
            case g.InputRef(name=name):
                v = self.inputs[name]
                return self.enum_values.get(v, v) if isinstance(v, str) else v
            case g.SymbolRef(name=name):
                return self.values[name]
            case g.ParamRef(name=name):
                return self.params[option.name].get(name, 0.0)
            case g.StateTime():
                return now - record[3]
            case g.OptionTime():
                return now - record[1]
            case g.Arith(op=op, left=left, right=right):
                a, b = self.value(left, ctx), self.value(right, ctx)
                if op == "+":
                    return a + b
                if op == "-":
                    return a - b
                if op == "*":
                    return a * b
                if op == "/":
                    return a / (b or 1e-07)
                return math.fmod(math.trunc(a), math.trunc(b))
            case g.Compare(op=op, left=left, right=right):
                a, b = self.value(left, ctx), self.value(right, ctx)
                return {"==": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b}.get(
                    op, a >= b
                )
            case g.EnumEquals(left=left, right=right):
                return self.value(left, ctx) == self.value(right, ctx)
            case g.Not(operand=operand):
                return not self.value(operand, ctx)
            case g.Logic(op="and", operands=operands):
                return all(self.value(o, ctx) for o in operands)
            case g.Logic(operands=operands):
                return any(self.value(o, ctx) for o in operands)
            case g.Ternary(condition=c, then=a, otherwise=b):
                return self.value(a if self.value(c, ctx) else b, ctx)
        return False


def per_tick(steps: dict[str, tuple], rounds: int = 15) -> dict[str, float]:
    """Median CPU microseconds per call of each ``step(now)``, measured in interleaved rounds.

    ``steps`` maps a name to ``(step, ticks per round)``; CPU time leaves out the time other
    processes of a shared machine hold the core, and interleaving spreads what load remains
    (caches, the core's clock) evenly over the variants, so their ratios stay meaningful."""
    samples: dict[str, list[float]] = {name: [] for name in steps}
    now = 0.0
    for _ in range(rounds):
        for name, (step, ticks) in steps.items():
            start = time.process_time()
            for _ in range(ticks):
                now += 10.0
                step(now)
            samples[name].append((time.process_time() - start) / ticks * 1e6)
    return {name: statistics.median(values) for name, values in samples.items()}


def soccer_engine() -> Engine | None:
    """The team's behaviour with every input at its default (None when it does not exist)."""
    agents = ROOT / "behaviors" / "soccer" / "agents.xabsl"
    if not agents.is_file():
        return None
    try:
        from runtime.replay import declared_host
        from xabslc import compile_file

        result = compile_file(agents, lint=False)
        if not result.ok:
            print(f"(soccer behaviour not timed: {len(result.errors)} compile errors)")
            return None
        host = declared_host(agents)
        engine = Engine(result.code, host, source=str(agents))
        _set_soccer_inputs(engine, host)
        return engine
    except Exception as error:  # the soccer figure is optional; say why it is missing
        print(f"(soccer behaviour not timed: {error})")
        return None


def _set_soccer_inputs(engine: Engine, host: Host) -> None:
    """A striker that is playing and sees the ball 900 mm ahead: a realistic active path."""
    playing = host.inputs.get("game.state")
    if playing is not None:
        values = host.enumerations[playing.type.enum].values
        engine.set_input("game.state", next((v for v in values if "play" in v), next(iter(values))))
    wanted = {
        "ball.seen": True,
        "ball.distance": 900.0,
        "ball.angle": 0.2,
        "ball.x": 500.0,
        "team_ball.valid": True,
        "team.ball_distance_rank": 1.0,
    }
    for name, value in wanted.items():
        symbol = host.inputs.get(name)
        if symbol is not None and symbol.function is None:
            engine.set_input(name, value)


def main() -> None:
    code = deep_code()
    engine = Engine(code, deep_host())
    traced_engine = Engine(code, deep_host())
    traced_engine.tracing = True
    walker = TreeWalker(read_code(code), deep_host())
    steps = {
        "untraced": (engine.execute, 1000),
        "traced": (traced_engine.execute, 1000),
        "treewalk": (walker.tick, 50),
    }
    soccer = soccer_engine()
    if soccer is not None:
        steps["soccer"] = (soccer.execute, 500)
    us = per_tick(steps)
    assert len(traced_engine.activation.tree) == DEPTH + 1
    untraced, traced, treewalk = us["untraced"], us["traced"], us["treewalk"]
    rows = [
        ("8 deep, untraced", untraced),
        ("8 deep, traced", traced),
        ("8 deep, tree walker (baseline)", treewalk),
    ]
    result = {
        "us_per_tick_8deep": round(untraced, 2),
        "us_per_tick_8deep_traced": round(traced, 2),
        "us_per_tick_treewalk": round(treewalk, 2),
    }
    if soccer is not None:
        soccer.tracing = True
        size = len(soccer.execute(0).tree)
        rows.append((f"soccer behaviour ({size} in tree)", us["soccer"]))
        result["us_per_tick_soccer"] = round(us["soccer"], 2)
    print(f"{'path':34} {'us/tick':>9} {'vs tree walker':>15}")
    for name, us in rows:
        print(f"{name:34} {us:9.2f} {us / treewalk:14.3f}x")
    speedup = treewalk / untraced
    print(f"targets: untraced <= 6 us, traced <= 9 us; tree walker / untraced = {speedup:.1f}")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
