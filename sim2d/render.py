"""Top-down pictures of a match (OpenCV): PNG frames, MP4 (H.264) or animated GIF.

Frames are drawn from match-log frames (:mod:`sim2d.log`), so a live match and its replay look
the same: one video frame per log frame by default (10 a second). Ground truth is drawn solid;
a controller's overlay (``Command.overlay``) is drawn hollow in a lighter team colour. Each
robot's label (its number and the overlay's text) is placed beside it where it overlaps no
other label (:mod:`sim2d.labels`); the band at the top shows the team names, score, half, game
state and clock, and an event caption for a few seconds. MP4 files are H.264 (yuv420p, the
``moov`` atom first) written with PyAV (``pip install 'xabsl-soccer[sim]'``), which browsers
play. Overlay keys understood:

- ``"pose": [x, y, theta]`` the robot's estimated pose;
- ``"ball": [x, y]`` or ``"balls": [[x, y], ...]`` ball estimate(s) or hypotheses;
- ``"points": [[x, y], ...]`` small dots (e.g. particles);
- ``"text": "..."`` a short label under the robot.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from fractions import Fraction
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from sim2d.config import MatchConfig
from sim2d.labels import Box, place_labels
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
CAPTION_SECONDS = 4.0  # match seconds an event caption stays in the band
VIDEO_SUFFIXES = (".mp4", ".gif")
H264_QUALITY = "23"  # x264 constant rate factor (lower: better and larger)
LABEL_FONT = cv2.FONT_HERSHEY_SIMPLEX
LABEL_SCALE = 0.4


class RenderError(ValueError):
    """A picture or video cannot be written (names the path)."""


class Renderer:
    """Draws one log frame as a BGR image; ``scale`` is pixels per metre."""

    def __init__(
        self,
        config: MatchConfig,
        robots: list[str],
        scale: float = 100.0,
        team_names: dict[str, str] | None = None,
    ) -> None:
        self.config = config
        self.robots = robots
        self.scale = scale
        self.team_names = team_names or {}
        geo = config.field
        self.ox = geo.half_length + max(geo.border, geo.goal_depth) + 0.1
        self.oy = geo.half_width + geo.border + geo.beacon_offset + 0.35
        # even sizes: H.264's colour planes are half the width and height
        self.width = 2 * int(round(self.ox * scale))
        self.height = 2 * int(round(self.oy * scale)) + 30  # a text band at the top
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
        anchors, texts, colors, obstacles = [], [], [], []
        reach = int(round(0.5 * math.hypot(cfg.robot.length, cfg.robot.width) * s))
        for key, (x, y, theta, pan, penalized) in zip(self.robots, frame["robots"], strict=True):
            team = key.rstrip("0123456789")
            color = BGR["penalized"] if penalized else BGR.get(team, BGR["text"])
            self._box(img, x, y, theta, color, filled=True)
            hx, hy = x + 0.25 * math.cos(theta + pan), y + 0.25 * math.sin(theta + pan)
            cv2.line(img, self.px(x, y), self.px(hx, hy), BGR["text"], 1, cv2.LINE_AA)
            text = key[len(team) :]
            overlay = overlays.get(key)
            if isinstance(overlay, dict):
                self._overlay(img, overlay, _LIGHT.get(team, BGR["text"]))
                if isinstance(overlay.get("text"), str) and overlay["text"]:
                    text += " " + overlay["text"][:24]
            px, py = self.px(x, y)
            anchors.append((px, py))
            obstacles.append(Box(px - reach, py - reach, px + reach, py + reach))
            texts.append(text)
            colors.append(_LIGHT.get(team, BGR["text"]) if not penalized else BGR["penalized"])
        bx, by = frame["ball"]
        r = max(2, int(round(cfg.field.ball_radius * s)))
        cv2.circle(img, self.px(bx, by), r, BGR["ball"], -1, cv2.LINE_AA)
        self._labels(img, anchors, texts, colors, obstacles, reach)
        self._band(img, frame, caption)
        return img

    def _labels(
        self,
        img: np.ndarray,
        anchors: list[tuple[int, int]],
        texts: list[str],
        colors: list[tuple[int, int, int]],
        obstacles: list[Box],
        reach: int,
    ) -> None:
        """Every robot's label beside it, none over another, each on a dark plate."""
        sizes = []
        for text in texts:
            (w, h), base = cv2.getTextSize(text, LABEL_FONT, LABEL_SCALE, 1)
            sizes.append((w + 4, h + base + 4))
        picture = Box(0, 30, self.width, self.height)  # below the band
        boxes = place_labels(anchors, sizes, obstacles, clearance=reach, picture=picture)
        for box, text, color in zip(boxes, texts, colors, strict=True):
            left, top = int(round(box.left)), int(round(box.top))
            right, bottom = int(round(box.right)), int(round(box.bottom))
            cv2.rectangle(img, (left, top), (right, bottom), (30, 30, 30), -1)
            cv2.putText(
                img, text, (left + 2, bottom - 5), LABEL_FONT, LABEL_SCALE, color, 1, cv2.LINE_AA
            )

    def _band(self, img: np.ndarray, frame: dict[str, Any], caption: str) -> None:
        """Team names and score, half, game state, clock and the caption of a recent event."""
        teams = self.config.teams
        score = frame["score"]
        names = [self.team_names.get(t, t) for t in teams]
        first = f"{names[0]} ({teams[0]})" if names[0] != teams[0] else teams[0]
        second = f"({teams[1]}) {names[1]}" if names[1] != teams[1] else teams[1]
        minutes, seconds = divmod(float(frame["time"]), 60.0)
        text = (
            f"{first} {score[0]} : {score[1]} {second}   half {frame['half']}   "
            f"{frame['state']}   {int(minutes)}:{seconds:04.1f}"
        )
        if caption:
            text += f"   {caption}"
        cv2.putText(img, text, (8, 20), LABEL_FONT, 0.5, BGR["text"], 1, cv2.LINE_AA)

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

    def _overlay(self, img: np.ndarray, overlay: dict[str, Any], color: tuple[int, ...]) -> None:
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


def _is_point(value: Any, n: int) -> bool:
    return (
        isinstance(value, list | tuple)
        and len(value) >= n
        and all(isinstance(v, int | float) and math.isfinite(v) for v in value[:n])
    )


def write_png(path: str | Path, image: np.ndarray) -> None:
    if not cv2.imwrite(str(path), image):
        raise RenderError(f"{path}: cannot write the PNG image")


def check_video_path(path: str | Path) -> Path:
    """``path`` as a video to write, checked before a match is played: a known type, a
    folder that exists, and PyAV for MP4 (RenderError naming what is wrong)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in VIDEO_SUFFIXES:
        raise RenderError(f"{path}: the video must end in .mp4 or .gif")
    if suffix == ".mp4":
        _av()
    return path


def _av() -> Any:
    try:
        import av
    except ImportError:
        raise RenderError(
            "writing MP4 (H.264) needs PyAV: pip install 'xabsl-soccer[sim]' (or write a .gif)"
        ) from None
    return av


def write_video(images: Iterable[np.ndarray], path: str | Path, fps: float) -> int:
    """Write ``.mp4`` (H.264) or ``.gif`` (animated); returns the number of frames."""
    path = check_video_path(path)
    suffix = path.suffix.lower()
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
    return _write_h264(images, path, fps)


def _write_h264(images: Iterable[np.ndarray], path: Path, fps: float) -> int:
    av = _av()
    count = 0
    try:
        container = av.open(str(path), "w", options={"movflags": "+faststart"})
    except (OSError, av.FFmpegError) as exc:
        raise RenderError(f"{path}: cannot write the MP4 video ({exc})") from None
    try:
        stream = None
        for image in images:
            if stream is None:
                h, w = image.shape[:2]
                stream = container.add_stream("libx264", rate=Fraction(fps).limit_denominator(1000))
                stream.width, stream.height, stream.pix_fmt = w, h, "yuv420p"
                stream.options = {"crf": H264_QUALITY, "preset": "veryfast"}
            frame = av.VideoFrame.from_ndarray(image, format="bgr24")
            container.mux(stream.encode(frame))
            count += 1
        if stream is None:
            raise RenderError(f"{path}: no frames to write")
        container.mux(stream.encode(None))
    except av.FFmpegError as exc:
        raise RenderError(f"{path}: cannot write the MP4 video ({exc})") from None
    finally:
        container.close()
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
    names = logged.header.get("team_names")
    renderer = Renderer(config, logged.robots, scale, names if isinstance(names, dict) else None)
    if video is not None and Path(video).suffix.lower() == ".gif":
        frame_bytes = renderer.width * renderer.height * 3
        needed = math.ceil(len(logged.frames) * frame_bytes / GIF_MEMORY)
        every = max(every, needed)
    fps = config.timing.log_rate_hz / max(1, every)
    if frames_dir is not None:
        Path(frames_dir).mkdir(parents=True, exist_ok=True)

    def images() -> Iterable[np.ndarray]:
        for i, (frame, caption) in enumerate(captioned_frames(logged)):
            if i % every:
                continue
            image = renderer.draw(frame, caption)
            if frames_dir is not None:
                write_png(Path(frames_dir) / f"frame_{i:06d}.png", image)
            yield image

    if video is not None:
        return write_video(images(), video, fps)
    return sum(1 for _ in images())


def captioned_frames(logged: LoggedMatch) -> Iterator[tuple[dict[str, Any], str]]:
    """Every frame with the caption it shows: the last goal, penalty or ball out, for
    :data:`CAPTION_SECONDS` after it happened, else ``""``."""
    caption, since = "", -math.inf
    for replayed in logged.replay():
        for event in replayed.events:
            if event["kind"] in ("goal", "penalty", "ball_out"):
                caption, since = _describe(event), float(event["time"])
        now = float(replayed.frame["time"])
        yield replayed.frame, caption if now - since <= CAPTION_SECONDS else ""


def _describe(event: dict[str, Any]) -> str:
    kind = event["kind"]
    if kind == "goal":
        return f"goal {event.get('team', '?')}"
    if kind == "penalty":
        return f"penalty {event.get('robot', '?')} ({event.get('reason', '?')})"
    return f"ball out ({event.get('line', '?')})"
