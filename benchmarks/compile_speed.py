"""Compile speed of a whole command-line run (start-up included) on a generated corpus.

Prints a table and, as the last line, JSON with the keys lines, seconds, lines_per_s, peak_mib
(seconds: best wall-clock time of three runs; the table also shows CPU time, which depends less
on what else the machine runs). Baselines measured in the same run: the interpreter start-up
alone; lark's own lexer-plus-LALR parse of the same files (a parse tree, no checks); and the
project's parse (its lexer, stored tables and driver) against lark's public API doing the same
job (LALR with the project's lexer as a custom lexer and the rule methods as an embedded
transformer), both in process and by CPU time. The original compiler's quoted speed (about
2,000 lines/s: 9,400 lines in 4 to 5 s) is listed for reference. The corpus is dense code:
every line holds code, no comment or blank lines.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

OPTIONS = 120
STATES = 6
TARGET_LINES_PER_S = 20_000
ORIGINAL_LINES_PER_S = 2_000


def _symbols(n: int) -> tuple[str, str]:
    lines = ['namespace bench_symbols("Benchmark symbols") {']
    lines.append("  enum mode { idle, walk, run, jump };")
    lines.append("  enum phase internal { one, two, three };")
    for i in range(n):
        lines.append(f'  float input sensor{i}.value [0..1000] "mm";')
        lines.append(f"  bool input sensor{i}.ok;")
        lines.append(f"  float output actuator{i}.speed;")
        lines.append(f"  float internal memo{i};")
    lines.append("  enum mode input mode.now;")
    lines.append("  enum mode output mode.wanted;")
    lines.append("  enum phase internal phase.now;")
    lines.append("  float input distance.to(float x; float y;);")
    lines.append("  const limit = 250;")
    lines.append("}")
    behaviors = ['namespace bench_behaviors("Benchmark behaviours") {']
    behaviors += ["  behavior walk { float speed; bool careful; enum mode style; }"]
    behaviors += ["  behavior stand { }", "}"]
    return "\n".join(lines) + "\n", "\n".join(behaviors) + "\n"


def _option(i: int, n_symbols: int) -> str:
    name = f"opt{i:03d}"
    child = f"opt{i + 1:03d}" if i + 1 < OPTIONS and i % 10 != 9 else None
    k = i % n_symbols
    out = [
        f"/** option number {i} */",
        f"option {name} {{",
        "  float @gain [0..10];",
        "  bool @fast;",
    ]
    out += ["  common decision {", f"    if (!sensor{k}.ok && @fast)", "      goto s0;", "  }"]
    for s in range(STATES):
        head = "initial state" if s == 0 else ("target state" if s == STATES - 1 else "state")
        coop = " capacity 2" if s == 2 else (" synchronized" if s == 3 else "")
        nxt = f"s{(s + 1) % STATES}"
        out += [f"  {head} s{s}{coop} {{", "    decision {"]
        out += [f"      else if (sensor{k}.value * @gain > limit + {s}.5 && state_time > 1000)"]
        out += [f"        goto {nxt};", f"      else if (mode.now == run || sensor{k}.value < -3)"]
        out += ["        stay;", "      else", f"        goto {nxt};", "    }", "    action {"]
        out += [f"      actuator{k}.speed = @fast ? distance.to(x = 1, y = -2) : 10 - @gain;"]
        out += [f"      memo{k} = memo{k} + 1;", "      mode.wanted = @fast ? run : walk;"]
        out += ["      phase.now = mode.now == idle ? one : two;"]
        if child and s % 2 == 0:
            out += [f"      {child}(gain = @gain * 2, fast = !@fast);"]
        elif s == 1:
            out += ["      walk(speed = 100, careful = true, style = jump);"]
        out += ["    }", "  }"]
    out.append("}")
    return "\n".join(out) + "\n"


def make_corpus(folder: Path) -> tuple[Path, int]:
    n_symbols = 40
    symbols, behaviors = _symbols(n_symbols)
    files = {"symbols.xabsl": symbols, "behaviors.xabsl": behaviors}
    for i in range(OPTIONS):
        files[f"options/opt{i:03d}.xabsl"] = _option(i, n_symbols)
    includes = "".join(f'include "{f}";\n' for f in files)
    agents = [f'agent a{i}("Agent {i}", opt{i:03d});' for i in range(0, OPTIONS, 10)]
    files["agents.xabsl"] = "/***\nTitle: Benchmark\n*/\n" + includes + "\n".join(agents) + "\n"
    (folder / "options").mkdir()
    for name, text in files.items():
        (folder / name).write_text(text)
    return folder / "agents.xabsl", sum(t.count("\n") for t in files.values())


def _best(command: list[str], cwd: Path) -> tuple[float, float]:
    """Best wall-clock and best CPU seconds (user + system) of three runs."""
    best, best_cpu = float("inf"), float("inf")
    for _ in range(3):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
        best = min(best, time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
        best_cpu = min(best_cpu, cpu)
        if done.returncode != 0:
            sys.exit(f"benchmark command failed: {' '.join(command)}\n{done.stderr[-2000:]}")
    return best, best_cpu


def _lark_parse_seconds(folder: Path) -> float:
    """lark's standard lexer + LALR building a parse tree for every file (in process)."""
    from lark import Lark

    grammar = _plain_grammar()
    parser = Lark(grammar, parser="lalr", start="file")
    texts = [p.read_text() for p in sorted(folder.rglob("*.xabsl"))]
    start = time.perf_counter()
    for t in texts:
        parser.parse(t)
    return time.perf_counter() - start


def _parse_cpu_seconds(folder: Path) -> tuple[float, float]:
    """CPU seconds to parse every file into syntax objects: with the stored tables and the
    driver, and with lark's public API fed the same tokens (best of three each)."""
    from lark import Lark, Token
    from lark.lexer import Lexer

    from xabslc import parser as xparser
    from xabslc.lexer import tokenize
    from xabslc.tables import GRAMMAR, STARTS

    class Tok(Token):  # the rule methods read tokens as (kind, text, offset) tuples
        __slots__ = ()

        def __getitem__(self, i: int) -> object:  # type: ignore[override]
            return (self.type, self.value, self.start_pos)[i]

    class Given(Lexer):  # the project's tokens, handed to lark as they are
        def __init__(self, conf: object) -> None:
            pass

        def lex(self, data: list[tuple[str, str, int]]) -> Iterator[Token]:  # type: ignore[override]
            for kind, value, pos in data:
                yield Tok(kind, value, pos)

    public = Lark(
        Path(GRAMMAR).read_text(),
        start=list(STARTS),
        parser="lalr",
        lexer=Given,
        maybe_placeholders=True,
        transformer=xparser._Build(),
    )
    texts = [p.read_text() for p in sorted(folder.rglob("*.xabsl"))]
    xparser.parse_text(texts[0], "warm-up")
    driver = lark = float("inf")
    for _ in range(3):
        start = time.process_time()
        ours = [xparser.parse_text(t, "x") for t in texts]
        middle = time.process_time()
        theirs = [public.parse(tokenize(t), start="file") for t in texts]
        driver, lark = min(driver, middle - start), min(lark, time.process_time() - middle)
    if len(ours) != len(theirs):  # pragma: no cover
        sys.exit("lark's public API parsed a different number of files")
    return driver, lark


def _plain_grammar() -> str:
    """The project grammar with lark's own terminals instead of the hand-written lexer."""
    from xabslc.lexer import KEYWORDS, PUNCTUATION

    text = Path(__file__).resolve().parent.parent.joinpath("xabslc", "xabsl.lark").read_text()
    text = "\n".join(line for line in text.splitlines() if not line.startswith("%declare"))
    defs = [f'{word.upper()}.2: "{word}"' for word in sorted(KEYWORDS)]
    defs += [f'{name}: "{op}"' for op, name in PUNCTUATION.items()]
    defs += [
        r"IDENT: /@?[A-Za-z_][A-Za-z0-9_.]*/",
        r"NUMBER: /[0-9]+(\.[0-9]*)?/",
        r'STRING: /"[^"]*"/',
        r"RANGE: /\[[^\]]*\]/",
        r"DOC: /\/\*\*(?!\*).*?\*\//s",
        r"HEADER: /\/\*\*\*.*?\*\//s",
        r"%ignore /[ \t\r\n]+/",
        r"%ignore /\/\/[^\n]*\n/",
    ]
    return text + "\n" + "\n".join(defs) + "\n"


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        agents, lines = make_corpus(folder)
        startup, startup_cpu = _best([sys.executable, "-c", "pass"], folder)
        command = [sys.executable, "-m", "xabslc", agents.name, "-i", "out.dat"]
        seconds, cpu = _best(command, folder)
        lark_seconds = _lark_parse_seconds(folder)
        driver_cpu, public_cpu = _parse_cpu_seconds(folder)
    peak_mib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    rate = lines / seconds
    rows = [
        ("xabslc command line (best of 3)", seconds, cpu, rate),
        ("python start-up alone", startup, startup_cpu, None),
        ("lark lexer + LALR parse tree only", lark_seconds, None, lines / lark_seconds),
        ("parse: stored tables + driver", None, driver_cpu, lines / driver_cpu),
        ("parse: lark public API + transformer", None, public_cpu, lines / public_cpu),
        ("original compiler (quoted)", lines / ORIGINAL_LINES_PER_S, None, ORIGINAL_LINES_PER_S),
    ]
    print(f"corpus: {lines} lines, {OPTIONS} options, {OPTIONS * STATES} states")
    print(f"{'run':<36} {'wall s':>8} {'cpu s':>7} {'lines/s':>10} {'vs original':>12}")
    for label, secs, cpu_s, lps in rows:
        ratio = f"{lps / ORIGINAL_LINES_PER_S:.1f}x" if lps else ""
        cpu_text = f"{cpu_s:7.3f}" if cpu_s is not None else " " * 7
        secs_text = f"{secs:8.3f}" if secs is not None else " " * 8
        lps_text = f"{lps:10.0f}" if lps else " " * 10
        print(f"{label:<36} {secs_text} {cpu_text} {lps_text} {ratio:>12}")
    print(f"xabslc vs lark parse alone: {seconds / lark_seconds:.2f} of its time")
    print(
        f"parse with lark's public API: {public_cpu / driver_cpu:.2f} times the driver's CPU time"
    )
    verdict = "meets" if rate >= TARGET_LINES_PER_S else "MISSES"
    print(
        f"target {TARGET_LINES_PER_S} lines/s: {verdict} (by CPU time: "
        f"{lines / cpu:.0f} lines/s); peak memory {peak_mib:.1f} MiB"
    )
    print(
        json.dumps(
            {
                "lines": lines,
                "seconds": round(seconds, 4),
                "lines_per_s": round(rate),
                "peak_mib": round(peak_mib, 1),
            }
        )
    )


if __name__ == "__main__":
    main()
