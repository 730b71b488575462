"""`--diagnostics sarif`: a SARIF 2.1.0 log, valid against the standard's schema."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema  # type: ignore[import-untyped]
import pytest

from xabslc.cli import main
from xabslc.codes import BASE, CODES, Code

SCHEMA = json.loads((Path(__file__).parent / "data" / "sarif-2.1.0.schema.json").read_text())


def write(folder: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        (folder / name).write_text(text)


def sarif_of(
    folder: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> tuple[int, dict[str, Any]]:
    monkeypatch.chdir(folder)
    status = main(["agents.xabsl", "--diagnostics", "sarif"])
    log = json.loads(capsys.readouterr().out)
    jsonschema.validate(log, SCHEMA, format_checker=jsonschema.FormatChecker())
    return status, log


def test_a_clean_program_gives_a_valid_log_without_results(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    write(tmp_path, BASE)
    status, log = sarif_of(tmp_path, capsys, monkeypatch)
    assert status == 0
    (run,) = log["runs"]
    assert log["version"] == "2.1.0" and run["results"] == []
    rules = run["tool"]["driver"]["rules"]
    assert [r["id"] for r in rules] == [c.code for c in CODES]
    assert run["tool"]["driver"]["name"] == "xabslc"


def test_an_error_names_its_rule_place_and_fix(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    main_xabsl = BASE["main.xabsl"].replace("if (ball.distance < 500)", "if (ball.distanse < 500)")
    write(tmp_path, {**BASE, "main.xabsl": main_xabsl})
    status, log = sarif_of(tmp_path, capsys, monkeypatch)
    assert status == 1
    (run,) = log["runs"]
    (result,) = run["results"]
    assert result["ruleId"] == "XABSL0301" and result["level"] == "error"
    assert run["tool"]["driver"]["rules"][result["ruleIndex"]]["id"] == "XABSL0301"
    assert result["message"]["text"].startswith("no matching symbol `ball.distanse`")
    place = result["locations"][0]["physicalLocation"]
    assert place["artifactLocation"] == {"uri": "main.xabsl", "uriBaseId": "SRCROOT"}
    assert place["region"]["startLine"] == 4 and place["region"]["startColumn"] == 11
    assert place["region"]["endColumn"] == 11 + len("ball.distanse")
    assert run["originalUriBaseIds"]["SRCROOT"]["uri"] == tmp_path.resolve().as_uri() + "/"
    (fix,) = result["fixes"]
    (change,) = fix["artifactChanges"]
    (replacement,) = change["replacements"]
    assert replacement["insertedContent"]["text"] == "ball.distance"


@pytest.mark.parametrize("entry", CODES, ids=[c.code for c in CODES])
def test_every_example_fault_gives_a_valid_log(
    entry: Code, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    write(tmp_path, entry.fault_files())
    _, log = sarif_of(tmp_path, capsys, monkeypatch)
    assert entry.code in {r.get("ruleId") for r in log["runs"][0]["results"]}


def test_the_schema_rejects_what_the_standard_forbids() -> None:
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"version": "2.0.0", "runs": []}, SCHEMA)
    bad_region = {
        "version": "2.1.0",
        "runs": [
            {
                "tool": {"driver": {"name": "x"}},
                "results": [
                    {
                        "message": {"text": "m"},
                        "locations": [{"physicalLocation": {"region": {"startLine": 0}}}],
                    }
                ],
            }
        ],
    }
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad_region, SCHEMA)


def test_a_file_outside_the_working_folder_gets_an_absolute_uri(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    team, elsewhere = tmp_path / "team", tmp_path / "elsewhere"
    team.mkdir()
    elsewhere.mkdir()
    main_xabsl = BASE["main.xabsl"].replace("goto near;", "goto neer;")
    write(team, {**BASE, "main.xabsl": main_xabsl})
    monkeypatch.chdir(elsewhere)
    assert main([str(team / "agents.xabsl"), "--diagnostics", "sarif"]) == 1
    log = json.loads(capsys.readouterr().out)
    jsonschema.validate(log, SCHEMA, format_checker=jsonschema.FormatChecker())
    (result,) = log["runs"][0]["results"]
    place = result["locations"][0]["physicalLocation"]["artifactLocation"]
    assert place == {"uri": (team / "main.xabsl").resolve().as_uri()}
