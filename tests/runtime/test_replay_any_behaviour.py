"""The replayer runs any behaviour, with declarations from all the sources it includes."""

from __future__ import annotations

import json
import shutil

import pytest
from conftest import conformance_cases

from runtime.declarations import load_declarations
from runtime.graph import Kind
from runtime.replay import replay

CASES = conformance_cases("compile")


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_every_compile_case_replays(case, tmp_path):
    folder = tmp_path / case.name
    shutil.copytree(case, folder)
    decls = load_declarations(folder / "agents.xabsl")
    inputs = {d.name: 3.0 for d in decls.inputs if d.type.kind is Kind.DECIMAL}
    ticks = [{"time": 0, "inputs": {"*": inputs}}, {"time": 100}, {"time": 250}]
    (folder / "scenario.json").write_text(json.dumps({"team_size": 2, "ticks": ticks}))
    header, records = replay(folder)
    records = list(records)
    assert len(records) == 6 and header["team_size"] == 2
    assert all(r.activation.tree[0].depth == 0 for r in records)
