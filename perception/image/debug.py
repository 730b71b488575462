"""Debug images: the camera image with scan lines, colour segments and percepts drawn on."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from perception.camera import Camera
from perception.image.colors import ColorClass
from perception.image.pipeline import VisionResult

# BGR of each colour class when segments are drawn
CLASS_BGR = {
    ColorClass.GREEN: (0, 140, 0),
    ColorClass.WHITE: (255, 255, 255),
    ColorClass.ORANGE: (0, 128, 255),
    ColorClass.YELLOW: (0, 230, 230),
    ColorClass.SKYBLUE: (230, 180, 60),
    ColorClass.RED: (40, 30, 220),
    ColorClass.BLUE: (200, 40, 30),
    ColorClass.GREY: (90, 90, 90),
}


def yuv_to_bgr(image: np.ndarray) -> np.ndarray:
    """OpenCV's YCrCb wants (Y, V, U); our images are (Y, U, V)."""
    return cv2.cvtColor(image[:, :, [0, 2, 1]], cv2.COLOR_YCrCb2BGR)


def annotate(result: VisionResult, camera: Camera, scale: int = 4) -> np.ndarray:
    """A BGR picture ``scale`` times the image size: left the camera image with horizon,
    scan lines and percepts, right the colour segments along the scan lines."""
    img = cv2.resize(yuv_to_bgr(result.image), None, fx=scale, fy=scale,
                     interpolation=cv2.INTER_NEAREST)  # fmt: skip
    seg = np.zeros_like(img)
    lines = result.lines
    for li in range(len(lines.u)):
        u = lines.u[li] * scale + scale // 2
        v = lines.v[li] * scale
        for cls, bgr in CLASS_BGR.items():
            mask = (result.classes[li] == cls) & lines.valid[li]
            for s in np.nonzero(mask)[0]:
                cv2.line(seg, (int(u[s]), int(v[s])), (int(u[s]), int(v[s]) + scale - 1), bgr, 2)
        cv2.line(img, (int(u[0]), int(v[0])), (int(u[-1]), int(v[-1]) + scale), (70, 70, 70), 1)
    hz = camera.horizon()
    if hz is not None:
        (u0, v0), (u1, v1) = hz
        p0, p1 = (int(u0 * scale), int(v0 * scale)), (int(u1 * scale), int(v1 * scale))
        for pic in (img, seg):
            cv2.line(pic, p0, p1, (255, 0, 255), 1)
    _draw_percepts(img, result, camera, scale)
    return np.hstack([img, seg])


def _draw_percepts(img: np.ndarray, result: VisionResult, camera: Camera, scale: int) -> None:
    def at(x: float, y: float, z: float = 0.0) -> tuple[int, int] | None:
        p = camera.project_point((x, y, z))
        return None if p is None else (int(p[0] * scale), int(p[1] * scale))

    for x, y in result.line_points:
        p = at(x, y)
        if p is not None:
            cv2.circle(img, p, 3, (0, 0, 255), -1)
    pc = result.percepts
    for c in pc.crossings:
        p = at(c.x, c.y)
        if p is not None:
            cv2.drawMarker(img, p, (255, 0, 255), cv2.MARKER_CROSS, 18, 2)
            cv2.putText(img, c.kind, (p[0] + 6, p[1] - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.6,
                        (255, 0, 255), 2)  # fmt: skip
    if pc.ball is not None:
        b = pc.ball
        p = at(b.distance * math.cos(b.bearing), b.distance * math.sin(b.bearing), 0.04)
        if p is not None:
            cv2.drawMarker(img, p, (255, 255, 0), cv2.MARKER_TILTED_CROSS, 20, 2)
            cv2.putText(img, f"ball {b.distance:.2f}m", (p[0] + 8, p[1] + 20),
                        cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 0), 1)  # fmt: skip
    for m in pc.landmarks:
        p = at(m.distance * math.cos(m.bearing), m.distance * math.sin(m.bearing))
        if p is not None:
            cv2.line(img, (p[0], 0), (p[0], img.shape[0]), (0, 255, 255), 1)
            row = 14 + 16 * (m.kind == "post")
            cv2.putText(img, f"{m.name} {m.distance:.1f}m", (p[0] + 3, row),
                        cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 255, 255), 1)  # fmt: skip
    for r in pc.robots:
        p = at(r.distance * math.cos(r.bearing), r.distance * math.sin(r.bearing))
        if p is not None:
            cv2.drawMarker(img, p, (255, 255, 255), cv2.MARKER_TRIANGLE_UP, 18, 2)
            cv2.putText(img, f"{r.team} {r.distance:.2f}m", (p[0] - 30, p[1] + 22),
                        cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1)  # fmt: skip


def save_debug_image(
    path: str | Path, result: VisionResult, camera: Camera, scale: int = 4
) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), annotate(result, camera, scale)):
        raise OSError(f"{path}: could not write the debug image")
    return path
