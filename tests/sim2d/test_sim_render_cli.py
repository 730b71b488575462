"""Renderer and command line: PNG, GIF and MP4 from a match and from its log."""

from __future__ import annotations

import cv2
import pytest

from sim2d.__main__ import main
from sim2d.config import MatchConfig
from sim2d.labels import place_labels
from sim2d.log import parse_log
from sim2d.match import Match
from sim2d.render import (
    CAPTION_SECONDS,
    Renderer,
    RenderError,
    captioned_frames,
    render_log,
    write_video,
)


def short_log(sim) -> str:
    return Match(sim.config(), seed=3).run(1.0).log.text()


def test_frame_shows_field_robots_ball_and_overlay(sim) -> None:
    cfg = MatchConfig()
    logged = parse_log(short_log(sim))
    renderer = Renderer(cfg, logged.robots, scale=50)
    frame = dict(logged.frames[-1])
    plain = renderer.draw(frame)
    assert plain.shape == (renderer.height, renderer.width, 3)
    frame["overlays"] = {"red2": {"pose": [1.0, 1.0, 0.5], "balls": [[0.5, -0.5]], "text": "hi"}}
    drawn = renderer.draw(frame)
    assert (drawn != plain).any()
    bx, by = renderer.px(*frame["ball"])
    assert tuple(plain[by, bx]) == (0, 120, 255)  # the ball is orange


def test_render_log_writes_gif_mp4_and_png_frames(sim, tmp_path) -> None:
    logged = parse_log(short_log(sim))
    n = render_log(logged, tmp_path / "m.gif", tmp_path / "frames", every=2, scale=30)
    assert n == (len(logged.frames) + 1) // 2
    assert (tmp_path / "m.gif").stat().st_size > 0
    assert len(list((tmp_path / "frames").glob("frame_*.png"))) == n
    assert render_log(logged, tmp_path / "m.mp4", scale=30) == len(logged.frames)
    capture = cv2.VideoCapture(str(tmp_path / "m.mp4"))
    assert capture.isOpened() and capture.read()[0]


def test_unknown_video_type_is_rejected(tmp_path) -> None:
    with pytest.raises(RenderError, match="must end in .mp4 or .gif"):
        write_video([], tmp_path / "m.avi", 10)


def test_command_line_plays_writes_the_log_and_replays_it(tmp_path, capsys) -> None:
    log = tmp_path / "m.jsonl"
    assert main(["--seed", "2", "--duration", "3", "--log", str(log)]) == 0
    out = capsys.readouterr().out
    assert "log sha256" in out and log.exists()
    video = tmp_path / "r.gif"
    assert main(["replay", str(log), "--video", str(video), "--every", "3", "--scale", "20"]) == 0
    assert video.exists()


def test_command_line_reports_user_mistakes_without_traceback(tmp_path, capsys) -> None:
    assert main(["--half-duration", "-5"]) == 2
    assert "rules.half_duration" in capsys.readouterr().err
    bad = tmp_path / "bad.jsonl"
    bad.write_text("not json\n")
    assert main(["replay", str(bad)]) == 2
    assert "bad.jsonl:1" in capsys.readouterr().err


def test_replay_verify_plays_the_match_again(tmp_path, capsys) -> None:
    log = tmp_path / "m.jsonl"
    assert main(["--seed", "4", "--duration", "4", "--log", str(log)]) == 0
    capsys.readouterr()
    assert main(["replay", str(log), "--verify"]) == 0
    assert "replays identically" in capsys.readouterr().out
    lines = log.read_text().splitlines()
    lines[5] = lines[5].replace('"tick":', '"tick": ', 1)  # same JSON, other bytes
    log.write_text("\n".join(lines) + "\n")
    assert main(["replay", str(log), "--verify"]) == 1
    assert "differs from line 6" in capsys.readouterr().out


def test_replay_verify_refuses_logs_of_other_controllers(sim, tmp_path, capsys) -> None:
    class Custom:
        def step(self, observation):
            from sim2d.controller import Command

            return Command()

    log = tmp_path / "c.jsonl"
    Match(sim.config(), seed=1, controllers={"red1": Custom()}).run(0.5).log.write(log)
    assert main(["replay", str(log), "--verify"]) == 2
    assert "non-scripted controllers" in capsys.readouterr().err


def test_replay_verify_only_builds_registered_scripts(tmp_path, capsys) -> None:
    import json

    log = tmp_path / "m.jsonl"
    assert main(["--seed", "4", "--duration", "1", "--log", str(log)]) == 0
    lines = log.read_text().splitlines()
    header = json.loads(lines[0])
    header["scripted"]["red1"] = {"class": "__import__('os').system", "talk": True}
    header["scripted"]["red2"]["kick"] = ["list"]
    log.write_text("\n".join([json.dumps(header), *lines[1:]]) + "\n")
    capsys.readouterr()
    assert main(["replay", str(log), "--verify"]) == 2
    assert "not a known scripted controller" in capsys.readouterr().err


def test_mp4_is_h264_at_the_log_rate(sim, tmp_path) -> None:
    import av

    logged = parse_log(short_log(sim))
    path = tmp_path / "m.mp4"
    assert render_log(logged, path, scale=30) == len(logged.frames)
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.name == "h264"
        assert stream.codec_context.pix_fmt == "yuv420p"  # what browsers decode
        assert stream.average_rate == 10  # one frame a log frame
        assert stream.frames == len(logged.frames)


def test_labels_of_bunched_robots_do_not_overlap(sim) -> None:
    cfg = MatchConfig()
    logged = parse_log(short_log(sim))
    renderer = Renderer(cfg, logged.robots, scale=60)
    anchors = [renderer.px(0.1 * i, 0.05 * (i % 3)) for i in range(8)]  # a crowd of eight
    sizes = [(70, 16)] * 8
    boxes = place_labels(anchors, sizes, clearance=10)
    for i, a in enumerate(boxes):
        assert a.right - a.left == 70 and a.bottom - a.top == 16
        for b in boxes[i + 1 :]:
            assert not a.meets(b)


def test_a_caption_shows_for_a_few_seconds_then_clears(sim) -> None:
    logged = parse_log(short_log(sim))
    goal = {"type": "event", "tick": 3, "time": 0.1, "kind": "goal", "team": "red"}
    logged.events.insert(0, goal)
    frames = [logged.frames[0]] + [
        dict(logged.frames[-1], tick=3 * k, time=0.1 * k) for k in range(1, 80)
    ]
    logged.frames = frames
    shown = {round(frame["time"], 1): caption for frame, caption in captioned_frames(logged)}
    assert shown[0.0] == "" and shown[0.1] == "goal red" and shown[4.0] == "goal red"
    assert shown[4.2] == "" and shown[7.9] == ""
    assert CAPTION_SECONDS == 4.0


def test_team_names_from_the_header_are_drawn(sim) -> None:
    cfg = MatchConfig()
    logged = parse_log(short_log(sim))
    plain = Renderer(cfg, logged.robots, scale=60).draw(logged.frames[-1])
    named = Renderer(cfg, logged.robots, 60, {"red": "soccer", "blue": "chase"})
    assert (named.draw(logged.frames[-1])[:30] != plain[:30]).any()  # the band differs
    assert (named.draw(logged.frames[-1])[30:] == plain[30:]).all()  # the field does not


def test_without_pyav_an_mp4_is_refused_before_the_match_with_the_extra_to_install(
    tmp_path, capsys, monkeypatch
) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "av", None)  # as if PyAV were not installed
    assert main(["--duration", "1", "--video", str(tmp_path / "m.mp4")]) == 2
    captured = capsys.readouterr()
    assert "pip install 'xabsl-soccer[sim]'" in captured.err
    assert "simulated" not in captured.out  # nothing was played
