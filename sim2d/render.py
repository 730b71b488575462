"""Top-down pictures of a match (OpenCV): PNG frames, MP4 or animated GIF.

Frames are drawn from match-log frames (:mod:`sim2d.log`), so a live match and its replay look
the same. Ground truth is drawn solid; a controller's overlay (``Command.overlay``) is drawn
hollow in a lighter team colour. Overlay keys understood:

- ``"pose": [x, y, theta]`` the robot's estimated pose;
- ``"ball": [x, y]`` or ``"balls": [[x, y], ...]`` ball estimate(s) or hypotheses;
- ``"points": [[x, y], ...]`` small dots (e.g. particles);
- ``"text": "..."`` a short label under the robot.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from sim2d.config import MatchConfig
from sim2d.log import LoggedMatch

BGR = {
    "carpet": (40, 130, 40),
    "line": (245, 245, 245),
    "yellow": (0, 220, 240),
    "skyblue": (235, 190, 90),
    "red": (40, 40, 220),
    "blue": (200, 80, 20),
    "ball": (0, 120, 255),
    "penalized": (120, 120, 120),
    "text": (255, 255, 255),
    "border": (25, 90, 25),
}
_LIGHT = {"red": (140, 140, 255), "blue": (255, 180, 120)}


GIF_MEMORY = 512 * 2**20  # bytes of frames an animated GIF may hold before it is written


class RenderError(ValueError):
    """A picture or video cannot be written (names the path)."""


class Renderer:
    """Draws one log frame as a BGR image; ``scale`` is pixels per metre."""

    def __init__(self, config: MatchConfig, robots: list[str], scale: float = 100.0) -> None:
        self.config = config
        self.robots = robots
        self.scale = scale
        geo = config.field
        self.ox = geo.half_length + max(geo.border, geo.goal_depth) + 0.1
        self.oy = geo.half_width + geo.border + geo.beacon_offset + 0.35
        self.width = int(round(2 * self.ox * scale))
        self.height = int(round(2 * self.oy * scale)) + 30  # a text band at the top
        self._background = self._draw_field()

    def px(self, x: float, y: float) -> tuple[int, int]:
        """Field coordinates (metres) to pixel coordinates (y up on screen)."""
        return int(round((x + self.ox) * self.scale)), int(round((self.oy - y) * self.scale)) + 30

    def _draw_field(self) -> np.ndarray:
        geo, s = self.config.field, self.scale
        img = np.zeros((self.height, self.width, 3), np.uint8)
        img[:] = BGR["border"]
        hl, hw, b = geo.half_length, geo.half_width, geo.border
        cv2.rectangle(img, self.px(-hl - b, hw + b), self.px(hl + b, -hw - b), BGR["carpet"], -1)
        lw = max(1, int(round(geo.line_width * s)))
        for a, c in geo.lines:
            cv2.line(img, self.px(*a), self.px(*c), BGR["line"], lw, cv2.LINE_AA)
        for centre, radius in geo.circles:
            cv2.circle(img, self.px(*centre), int(round(radius * s)), BGR["line"], lw, cv2.LINE_AA)
        for color in ("yellow", "skyblue"):
            gx = geo.goal_x(color)
            sign = 1.0 if gx > 0 else -1.0
            top = self.px(gx, geo.goal_width / 2)
            bottom = self.px(gx + sign * geo.goal_depth, -geo.goal_width / 2)
            cv2.rectangle(img, top, bottom, BGR[color], -1)
        for mark in geo.landmarks:
            r = int(round(max(geo.post_radius, geo.beacon_radius) * s))
            if mark.kind == "post":
                cv2.circle(img, self.px(*mark.position), r, BGR["line"], -1, cv2.LINE_AA)
            elif mark.kind == "beacon":
                centre = self.px(*mark.position)
                cv2.circle(img, centre, r + 2, BGR[mark.color], -1, cv2.LINE_AA)
                cv2.circle(img, centre, max(1, r - 3), BGR[mark.second_color or "line"], -1)
        return img

    def draw(self, frame: dict[str, Any], caption: str = "") -> np.ndarray:
        img = self._background.copy()
        cfg, s = self.config, self.scale
        overlays = frame.get("overlays", {})
        for key, (x, y, theta, pan, penalized) in zip(self.robots, frame["robots"], strict=True):
            team = key.rstrip("0123456789")
            color = BGR["penalized"] if penalized else BGR.get(team, BGR["text"])
            self._box(img, x, y, theta, color, filled=True)
            hx, hy = x + 0.25 * math.cos(theta + pan), y + 0.25 * math.sin(theta + pan)
            cv2.line(img, self.px(x, y), self.px(hx, hy), BGR["text"], 1, cv2.LINE_AA)
            label = key[len(team) :]
            cv2.putText(
                img, label, self.px(x - 0.04, y - 0.05), cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                BGR["text"], 1, cv2.LINE_AA,
            )  # fmt: skip
            if key in overlays:
                self._overlay(img, overlays[key], _LIGHT.get(team, BGR["text"]), x, y)
        bx, by = frame["ball"]
        r = max(2, int(round(cfg.field.ball_radius * s)))
        cv2.circle(img, self.px(bx, by), r, BGR["ball"], -1, cv2.LINE_AA)
        teams = cfg.teams
        score = frame["score"]
        text = (
            f"{teams[0]} {score[0]} : {score[1]} {teams[1]}   half {frame['half']}   "
            f"{frame['state']}   t={frame['time']:.1f}s"
        )
        if caption:
            text += f"   {caption}"
        cv2.putText(img, text, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, BGR["text"], 1, cv2.LINE_AA)
        return img

    def _box(
        self,
        img: np.ndarray,
        x: float,
        y: float,
        theta: float,
        color: tuple[Any, ...],
        filled: bool,
    ) -> None:
        rc = self.config.robot
        c, sn = math.cos(theta), math.sin(theta)
        hl, hw = rc.length / 2, rc.width / 2
        corners = [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)]
        pts = np.array(
            [self.px(x + u * c - v * sn, y + u * sn + v * c) for u, v in corners], np.int32
        )
        if filled:
            cv2.fillPoly(img, [pts], color, cv2.LINE_AA)
            nose = self.px(x + hl * c, y + hl * sn)
            cv2.circle(img, nose, 3, BGR["text"], -1)
        else:
            cv2.polylines(img, [pts], True, color, 1, cv2.LINE_AA)

    def _overlay(
        self, img: np.ndarray, overlay: Any, color: tuple[Any, ...], x: float, y: float
    ) -> None:
        if not isinstance(overlay, dict):
            return
        s = self.scale
        pose = overlay.get("pose")
        if pose is not None and _is_point(pose, 3):
            self._box(img, pose[0], pose[1], pose[2], color, filled=False)
        balls = overlay.get("balls", [])
        if _is_point(overlay.get("ball"), 2):
            balls = [overlay["ball"], *balls]
        for ball in balls if isinstance(balls, list) else []:
            if _is_point(ball, 2):
                r = max(2, int(round(self.config.field.ball_radius * s)))
                cv2.circle(img, self.px(ball[0], ball[1]), r, color, 1, cv2.LINE_AA)
        for point in overlay.get("points", []) if isinstance(overlay.get("points"), list) else []:
            if _is_point(point, 2):
                cv2.circle(img, self.px(point[0], point[1]), 1, color, -1)
        text = overlay.get("text")
        if isinstance(text, str):
            cv2.putText(
                img, text[:40], self.px(x - 0.15, y - 0.2), cv2.FONT_HERSHEY_SIMPLEX, 0.35,
                color, 1, cv2.LINE_AA,
            )  # fmt: skip


def _is_point(value: Any, n: int) -> bool:
    return (
        isinstance(value, list | tuple)
        and len(value) >= n
        and all(isinstance(v, int | float) and math.isfinite(v) for v in value[:n])
    )


def write_png(path: str | Path, image: np.ndarray) -> None:
    if not cv2.imwrite(str(path), image):
        raise RenderError(f"{path}: cannot write the PNG image")


def write_video(images: Iterable[np.ndarray], path: str | Path, fps: float) -> int:
    """Write ``.mp4`` (mp4v) or ``.gif`` (animated); returns the number of frames."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise RenderError(f"{path}: the video must end in .mp4 or .gif")
    count = 0
    if suffix == ".gif":
        frames = list(images)
        if not frames:
            raise RenderError(f"{path}: no frames to write")
        animation = cv2.Animation()
        animation.frames = frames
        animation.durations = [max(10, int(round(1000 / fps)))] * len(frames)
        # a small fixed palette keeps long animations small (the field has few colours)
        if not cv2.imwriteanimation(str(path), animation, [cv2.IMWRITE_GIF_QUALITY, 1]):
            raise RenderError(f"{path}: cannot write the animated GIF")
        return len(frames)
    writer: cv2.VideoWriter | None = None
    for image in images:
        if writer is None:
            h, w = image.shape[:2]
            writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"mp4v"), fps, (w, h))
            if not writer.isOpened():
                raise RenderError(f"{path}: cannot open the MP4 writer")
        writer.write(image)
        count += 1
    if writer is None:
        raise RenderError(f"{path}: no frames to write")
    writer.release()
    return count


def render_log(
    logged: LoggedMatch,
    video: str | Path | None = None,
    frames_dir: str | Path | None = None,
    every: int = 1,
    scale: float = 100.0,
) -> int:
    """Draw a logged match into a video and/or numbered PNG frames; returns the frame count.

    An animated GIF is built in memory, so a long match is thinned (``every`` raised) to keep
    it under :data:`GIF_MEMORY` bytes; an MP4 is written frame by frame.
    """
    config = MatchConfig.from_dict(logged.header["config"])
    renderer = Renderer(config, logged.robots, scale)
    if video is not None and Path(video).suffix.lower() == ".gif":
        frame_bytes = renderer.width * renderer.height * 3
        needed = math.ceil(len(logged.frames) * frame_bytes / GIF_MEMORY)
        every = max(every, needed)
    fps = config.timing.log_rate_hz / max(1, every)
    if frames_dir is not None:
        Path(frames_dir).mkdir(parents=True, exist_ok=True)

    def images() -> Iterable[np.ndarray]:
        caption = ""
        for i, replayed in enumerate(logged.replay()):
            for event in replayed.events:
                if event["kind"] in ("goal", "penalty", "ball_out"):
                    caption = _describe(event)
            if i % every:
                continue
            image = renderer.draw(replayed.frame, caption)
            if frames_dir is not None:
                write_png(Path(frames_dir) / f"frame_{i:06d}.png", image)
            yield image

    if video is not None:
        return write_video(images(), video, fps)
    return sum(1 for _ in images())


def _describe(event: dict[str, Any]) -> str:
    kind = event["kind"]
    if kind == "goal":
        return f"goal {event['team']}"
    if kind == "penalty":
        return f"penalty {event['robot']} ({event['reason']})"
    return f"ball out ({event['line']})"
