"""How fast the language server answers after an edit, in a corpus the size of a real team.

The corpus is made from the soccer team's files: eight copies of its namespaces and options
(every declared name given the copy's suffix, each option's states once more as `<name>_w`),
one agents file including them all: about 10,000 lines in 113 files. The copied states are
reached from no initial state, so the corpus has that warning for each of them.

``xabslc lsp`` is started as an editor starts it and driven through the protocol
(xabslc.lsp.client): one option file is opened, then edited again and again (every fifth edit
an error and its fix), and the time from sending the change to receiving that file's
diagnostics is measured; then completion requests in an action block. Baseline, measured in
the same run: a fresh check of the whole corpus in this process (``compile_file(...,
code=False)``), what a server without its session would redo.

Prints a table and, as the last line, JSON with the keys diagnostics_ms_p50, diagnostics_ms_p95,
completion_ms_p50 (and the corpus size, the baseline and the server's CPU time per edit, read
from /proc: the wall clock on a busy shared machine says more about the machine).
"""

from __future__ import annotations

import json
import os
import re
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from xabslc import compile_file  # noqa: E402
from xabslc.lexer import tokenize  # noqa: E402
from xabslc.lsp.client import Client  # noqa: E402

SOCCER = ROOT / "behaviors" / "soccer"
COPIES = 8
EDITS = 60
COMPLETIONS = 30
TARGET_MS = 100.0
_STATE = re.compile(r"^  (initial )?(target )?state (\w+)", re.MULTILINE)


def _renamed(text: str, names: dict[str, str], suffix: str) -> str:
    """The text with every declared name (and enumeration prefix) given ``suffix``."""
    out, last = [], 0
    for kind, value, pos in tokenize(text):
        new = None
        if kind == "IDENT":
            head = value.rpartition(".")[0]
            if value in names:
                new = value + suffix
            elif names.get(head) == "enum":
                new = f"{head}{suffix}{value[len(head) :]}"
        if new is not None:
            out += [text[last:pos], new]
            last = pos + len(value)
    return "".join([*out, text[last:]])


def _widened(text: str) -> str:
    """An option with each state once more as `<name>_w` (not initial), its gotos kept among
    the copies: the option's size doubled, as a larger team's options are."""
    blocks = []
    for found in _STATE.finditer(text):
        end = text.index("\n  }\n", found.start()) + 5
        block = text[found.start() : end]
        if found.group(1):
            block = block.replace("initial ", "", 1)
        block = re.sub(r"\bstate (\w+)", r"state \1_w", block, count=1)
        blocks.append(re.sub(r"goto (\w+);", r"goto \1_w;", block))
    close = text.rindex("}")
    return text[:close] + "\n" + "\n".join(blocks) + text[close:]


def make_corpus(folder: Path) -> Path:
    """Write the corpus into ``folder``; returns its agents file."""
    program = compile_file(SOCCER / "agents.xabsl").model
    assert program is not None
    names = {
        **{s.name: "symbol" for s in program.symbols},
        **dict.fromkeys(program.constants, "constant"),
        **dict.fromkeys(program.enumerations, "enum"),
        **dict.fromkeys(program.behaviors, "behavior"),
        **dict.fromkeys(program.options, "option"),
    }
    sources = [p for p in sorted(SOCCER.rglob("*.xabsl")) if p.name != "agents.xabsl"]
    includes, agents = [], []
    for k in range(COPIES):
        for path in sources:
            text = _renamed(path.read_text(), names, f"_{k}")
            if path.parent.name == "options":
                text = _widened(text)
            target = folder / f"team{k}" / path.relative_to(SOCCER)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text)
            includes.append(f'include "{target.relative_to(folder).as_posix()}";')
        agents.append(f'agent player_{k}("Player {k}", play_soccer_{k});')
    head = "/***\n  Title: a team of the size of a real one\n*/"
    (folder / "agents.xabsl").write_text("\n".join([head, *includes, "", *agents]) + "\n")
    return folder / "agents.xabsl"


def _cpu_ms(pid: int) -> float | None:
    """The CPU time (user and system) a process has used, where /proc tells it."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) * 1000 / os.sysconf("SC_CLK_TCK")


def _percentile(values: list[float], fraction: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(fraction * (len(ordered) - 1)))]


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        agents = make_corpus(folder)
        files = sorted(folder.rglob("*.xabsl"))
        lines = sum(len(p.read_text().splitlines()) for p in files)
        full = compile_file(agents, code=False)
        assert full.ok, [d.render() for d in full.errors][:3]
        baseline = []
        for _ in range(5):
            start = time.perf_counter()
            compile_file(agents, code=False)
            baseline.append((time.perf_counter() - start) * 1000)
        edited = folder / "team3" / "options" / "striker.xabsl"
        text = edited.read_text()
        diagnostics, completion = [], []
        with Client(folder) as client:
            start = time.perf_counter()
            client.open(edited, text)
            client.diagnostics(edited)
            first_ms = (time.perf_counter() - start) * 1000
            cpu_before = _cpu_ms(client.process.pid)
            for i in range(EDITS):
                if i % 5 == 4:
                    new = text.replace("goto approach;", "goto aproach;", 1)
                else:
                    new = text.replace("ball.angle > -25", f"ball.angle > -{25 + i}", 1)
                client.settle()
                start = time.perf_counter()
                client.change(edited, new, settle=False)
                found = client.diagnostics(edited)
                diagnostics.append((time.perf_counter() - start) * 1000)
                errors = [d for d in found if d["severity"] == 1]
                assert len(errors) == (i % 5 == 4), found
            cpu_after = _cpu_ms(client.process.pid)
            client.change(edited, text)
            client.diagnostics(edited)
            line = text.splitlines().index("      pass.intent_3 = true;")
            for _ in range(COMPLETIONS):
                start = time.perf_counter()
                items = client.at("textDocument/completion", edited, line, 6)["items"]
                completion.append((time.perf_counter() - start) * 1000)
                assert any(item["label"] == "walk_to_3" for item in items)
    p50, p95 = statistics.median(diagnostics), _percentile(diagnostics, 0.95)
    completion_p50 = statistics.median(completion)
    full_ms = statistics.median(baseline)
    print(f"corpus: {len(files)} files, {lines} lines ({COPIES} copies of behaviors/soccer)")
    print(f"first diagnostics after opening (every program checked): {first_ms:8.1f} ms")
    print(f"{'':44} {'p50 ms':>8} {'p95 ms':>8} {'target':>8}")
    print(f"{'diagnostics of the file after an edit':44} {p50:8.1f} {p95:8.1f} {TARGET_MS:8.0f}")
    print(
        f"{'completion in an action block':44} {completion_p50:8.1f} "
        f"{_percentile(completion, 0.95):8.1f}"
    )
    print(f"{'baseline: the whole corpus checked afresh':44} {full_ms:8.1f}")
    print(f"edit-to-diagnostics p50 / fresh check: {p50 / full_ms:.2f}")
    cpu = None
    if cpu_before is not None and cpu_after is not None:
        cpu = (cpu_after - cpu_before) / EDITS  # settle requests included: next to nothing
        print(f"the server's CPU time per edit (mean, load-independent): {cpu:.1f} ms")
    print(
        json.dumps(
            {
                "diagnostics_ms_p50": round(p50, 1),
                "diagnostics_ms_p95": round(p95, 1),
                "completion_ms_p50": round(completion_p50, 1),
                "files": len(files),
                "lines": lines,
                "fresh_check_ms": round(full_ms, 1),
                "server_cpu_ms_per_edit": None if cpu is None else round(cpu, 1),
            }
        )
    )


if __name__ == "__main__":
    main()
