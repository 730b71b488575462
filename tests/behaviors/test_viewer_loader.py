"""The viewer's log loader, its files and its command line, without a browser."""

from __future__ import annotations

import gzip
import json
import re
from pathlib import Path

import pytest
from viewer_logs import ROBOTS, handmade_log

from behaviors.__main__ import main
from behaviors.build import DEFAULT_BEHAVIOR, agents_file
from behaviors.viewer.docs import find_sites, write_sites
from behaviors.viewer.loader import LogFollower, load, to_json
from behaviors.viewer.page import standalone_page
from sim2d.log import LogError

RED2 = str(ROBOTS.index("red2"))


def test_a_log_becomes_the_match_its_frames_marks_and_behaviour_records(tmp_path: Path) -> None:
    lines = handmade_log(tmp_path / "m.jsonl")
    loaded = load(tmp_path / "m.jsonl")
    data = loaded.take()
    match = data["match"]
    assert [r["key"] for r in match["robots"]] == ROBOTS
    assert [r["team"] for r in match["robots"]] == [0] * 4 + [1] * 4
    assert match["field"]["length"] == 6.0 and len(match["field"]["beacons"]) == 2
    frames = [json.loads(line) for line in lines if '"type":"frame"' in line]
    columns = data["frames"]
    assert columns["time"] == [f["time"] for f in frames]
    assert columns["state"] == [f["state"] for f in frames]
    assert columns["score"] == [v for f in frames for v in f["score"]]
    assert columns["robots"] == [v for f in frames for row in f["robots"] for v in row]
    assert len(columns["estimates"]) == 5 * len(ROBOTS) * len(frames)
    red2 = data["behaviour"][RED2]
    records = [line.strip() for line in lines if '"type":"record",' in line]
    assert red2["records"] == len(records) and loaded.records(1) == records
    assert [m[1:] for m in data["marks"]] == [["kick", "red2 kicks forward", 1]]
    assert data["end"]["score"] == {"red": 0, "blue": 0}
    assert red2["tables"]["team"] == "handmade" and [t[0] for t in red2["trees"]] == [0, 1]
    assert red2["shape"] == [[0.0, 0], [1.0, 1]]  # when the tree changed
    assert [c[0] for c in red2["coop"]] == [0.0, 1.0]
    assert [1, 1.0, "execute_pass"] in data["roles"]
    page = json.loads(to_json([data]))  # the record lines spliced in as they are
    assert page[0]["frames"]["time"][30] == 3.0


def test_a_frames_overlays_give_the_estimates_the_page_draws(tmp_path: Path) -> None:
    lines = handmade_log(tmp_path / "m.jsonl")
    at = [i for i, line in enumerate(lines) if '"type":"frame"' in line][3]
    frame = json.loads(lines[at])
    frame["overlays"] = {"red2": {"pose": [1.0, 2.0, 0.5], "ball": "far", "text": "striker"}}
    lines[at] = json.dumps(frame) + "\n"
    (tmp_path / "o.jsonl").write_text("".join(lines), encoding="utf-8")
    estimates = load(tmp_path / "o.jsonl").take()["frames"]["estimates"]
    per_frame = 5 * len(ROBOTS)
    fourth = estimates[3 * per_frame : 4 * per_frame]
    red2 = ROBOTS.index("red2")
    assert fourth[5 * red2 : 5 * red2 + 5] == [1.0, 2.0, 0.5, None, None]  # no ball: not a point
    assert fourth[:5] == [None] * 5 and set(estimates[:per_frame]) == {None}


def test_other_controllers_records_stay_out_of_the_page(tmp_path: Path) -> None:
    lines = handmade_log(tmp_path / "m.jsonl")
    other = '{"type":"record","tick":0,"time":0.0,"robot":"blue1","data":{"kind":"debug","x":1}}\n'
    (tmp_path / "o.jsonl").write_text("".join([lines[0], other, *lines[1:]]), encoding="utf-8")
    assert (
        load(tmp_path / "o.jsonl").take()["behaviour"]
        == load(tmp_path / "m.jsonl").take()["behaviour"]
    )
    assert load(tmp_path / "o.jsonl").records(ROBOTS.index("blue1")) == []


def test_a_log_still_being_written_is_read_line_by_line(tmp_path: Path) -> None:
    lines = handmade_log(tmp_path / "whole.jsonl")
    for name in ("m.jsonl", "m.jsonl.gz"):
        path = tmp_path / name
        follower = LogFollower(path, wait=True)
        assert follower.poll() == {}  # not there yet
        text = "".join(lines).encode()
        cut = text.index(b'"type":"frame"', len(text) // 2) + 5  # in the middle of a frame line
        with open(path, "wb") as raw:
            out = gzip.GzipFile(fileobj=raw, mode="wb") if name.endswith(".gz") else raw
            out.write(text[:cut])
            out.flush()
            first = follower.poll()
            out.write(text[cut:])
            out.flush()
            second = follower.poll()
            if out is not raw:
                out.close()
        assert first["match"]["source"] == str(path)
        whole = load(tmp_path / "whole.jsonl")
        columns = whole.take()["frames"]
        assert {k: first["frames"][k] + second["frames"][k] for k in columns} == columns
        assert second["behaviour"][RED2]["records"] == len(whole.records(1))
        assert follower.data.records(1) == whole.records(1)
        assert "end" in second and "match" not in second


def test_following_stops_at_a_damaged_line_and_says_where(tmp_path: Path) -> None:
    lines = handmade_log(tmp_path / "m.jsonl")
    path = tmp_path / "live.jsonl"
    path.write_text("".join(lines[:20]) + "{not json\n", encoding="utf-8")
    chunk = LogFollower(path).poll()
    assert chunk["error"].startswith(f"{path}:21:")
    assert len(chunk["frames"]["time"]) > 0


def _damaged(tmp_path: Path, kind: str) -> tuple[Path, int]:
    lines = handmade_log(tmp_path / "m.jsonl")
    path = tmp_path / f"{kind}.jsonl"
    if kind == "truncated":
        lines[40] = lines[40][: len(lines[40]) // 2] + "\n"
        bad = 41
    elif kind == "unknown-tree":
        record = json.loads(lines[5])
        record["data"]["tree"] = 99
        lines[5] = json.dumps(record) + "\n"
        bad = 6
    elif kind == "unknown-branch":
        record = json.loads(lines[5])
        record["data"]["transitions"] = [{"option": "a", "from": "b", "to": "c", "branch": 99}]
        lines[5] = json.dumps(record) + "\n"
        bad = 6
    else:  # foreign: some other JSON lines file
        lines = ['{"event": "login", "user": "x"}\n']
        bad = 1
    path.write_text("".join(lines), encoding="utf-8")
    return path, bad


@pytest.mark.parametrize("kind", ["truncated", "unknown-tree", "unknown-branch", "foreign"])
def test_a_bad_log_is_one_line_naming_file_and_line(
    tmp_path: Path, kind: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path, bad = _damaged(tmp_path, kind)
    out = tmp_path / "page.html"
    assert main(["view", str(path), "--html", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"error: {path}:{bad}")
    assert "Traceback" not in err and not out.exists()
    with pytest.raises(LogError, match=re.escape(f"{path}:{bad}")):
        load(path)


def test_a_missing_log_or_docs_folder_is_misuse(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["view", str(tmp_path / "none.jsonl"), "--no-browser"]) == 2
    assert "none.jsonl: cannot read the match log" in capsys.readouterr().err
    handmade_log(tmp_path / "m.jsonl")
    assert main(["view", str(tmp_path / "m.jsonl"), "--docs", str(tmp_path), "--no-browser"]) == 2
    assert "no xabslc --doc site here" in capsys.readouterr().err


def test_the_page_file_holds_everything_and_log_text_stays_text(tmp_path: Path) -> None:
    hostile = "<script>window.pwned=1</script><img src=x onerror=alert(1)>"
    handmade_log(tmp_path / "m.jsonl", option=hostile)
    out = tmp_path / "page.html"
    assert main(["view", str(tmp_path / "m.jsonl"), "--html", str(out)]) == 0
    page = out.read_text(encoding="utf-8")
    assert "<script>window.pwned" not in page and "<img src=x" not in page
    assert len(re.findall(r"<script\b", page)) == 3  # the match, red2's records, the viewer
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", page)  # no CDN, no network
    data = json.loads(re.search(r'id="match-data">(.*?)</script>', page, re.S).group(1))  # type: ignore[union-attr]
    assert data[0]["behaviour"][RED2]["tables"]["coop"][0]["option"] == hostile
    records = re.search(r'id="records-1">(.*?)</script>', page, re.S).group(1)  # type: ignore[union-attr]
    assert json.loads(records)[0]["data"]["behaviour"]["coop"][0]["option"] == hostile


def test_doc_links_point_at_existing_pages_of_the_teams_sites(tmp_path: Path) -> None:
    write_sites(tmp_path / "docs", {"red": agents_file(DEFAULT_BEHAVIOR)})
    handmade_log(tmp_path / "m.jsonl")
    sites = find_sites(tmp_path / "docs", ["red", "blue"], "docs/")
    links = {
        (kind, name): href
        for _, kind, name, href in load(tmp_path / "m.jsonl", sites).take()["links"]
    }
    assert links[("option", "pass_play")] == "docs/red/option-pass_play.html"
    assert (
        links[("state", "pass_play.execute_pass")]
        == "docs/red/option-pass_play.html#state-execute_pass"
    )
    assert ("behavior", "walk_to") in links
    for href in links.values():
        assert (tmp_path / href.split("#")[0]).is_file()
    page = standalone_page(load(tmp_path / "m.jsonl", sites))
    assert "option-pass_play.html" in page
