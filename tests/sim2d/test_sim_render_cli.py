"""Renderer and command line: PNG, GIF and MP4 from a match and from its log."""

from __future__ import annotations

import cv2
import pytest

from sim2d.__main__ import main
from sim2d.config import MatchConfig
from sim2d.log import parse_log
from sim2d.match import Match
from sim2d.render import Renderer, RenderError, render_log, write_video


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
