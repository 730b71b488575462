"""The image camera mode: render the scene, then find the percepts in the pixels."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from perception.camera import Camera, CameraIntrinsics
from perception.image.colortable import ColorTable, classes_at, default_table
from perception.image.detect.ball import detect_ball
from perception.image.detect.context import VisionContext
from perception.image.detect.landmarks import detect_landmarks
from perception.image.detect.lines import detect_crossings, detect_line_points, to_line_points
from perception.image.detect.robots import detect_robots
from perception.image.detect.stripes import ray_map
from perception.image.render import Lighting, Renderer, SensorModel
from perception.image.scanlines import ScanLines, scan_lines
from perception.percepts import Percepts
from perception.visibility.features import RobotLook
from perception.visibility.scene import Scene
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry


@dataclass
class VisionResult:
    """Everything one image gave, for debugging: the image, scan lines and percepts."""

    image: np.ndarray
    lines: ScanLines
    classes: np.ndarray
    line_points: np.ndarray  # (N, 2) body frame
    percepts: Percepts = field(default_factory=lambda: Percepts(0.0))


class Vision:
    """The vision pipeline on a YUV image whose camera pose is known."""

    def __init__(
        self,
        table: ColorTable | None = None,
        field: FieldGeometry | None = None,
        look: RobotLook | None = None,
        scan_step: int = 4,
        seed: int = 0,
        crossings: bool = True,
        color_step: int | None = None,
    ) -> None:
        self.table = table or default_table()
        self.field = field or FieldGeometry()
        self.look = look or RobotLook()
        self.scan_step = scan_step
        # colours are scanned twice as densely: a far ball is only a few pixels wide
        self.color_step = max(1, scan_step // 2) if color_step is None else color_step
        self.rng = np.random.default_rng([seed, 3])
        self.crossings = crossings

    def process(self, image: np.ndarray, camera: Camera, time: float = 0.0) -> VisionResult:
        k = camera.intrinsics
        if image.shape != (k.height, k.width, 3) or image.dtype != np.uint8:
            raise ValueError(
                f"image shape={image.shape} dtype={image.dtype}: expected "
                f"({k.height}, {k.width}, 3) uint8 YUV for this camera"
            )
        image = np.ascontiguousarray(image)
        pixels = image.reshape(-1)
        lines = scan_lines(camera, self.color_step)
        classes = classes_at(self.table.flat, pixels, lines.pixel)
        ray = ray_map(camera)
        ctx = VisionContext(
            camera, image, pixels, lines, classes, self.table, self.field, self.look, ray
        )
        line_lines = (
            lines if self.color_step == self.scan_step else scan_lines(camera, self.scan_step)
        )
        # field lines are found on the (sparser) line scan; they read no colour classes
        uv, points = detect_line_points(ctx, line_lines)
        out = Percepts(time=time)
        out.ball = detect_ball(ctx)
        out.landmarks = detect_landmarks(ctx)
        out.robots = detect_robots(ctx)
        out.line_points = to_line_points(points)
        if self.crossings and len(points) >= 12:
            out.crossings = detect_crossings(uv, camera, self.rng, ray=ray)
        return VisionResult(image, lines, classes, points, out)


class ImagePerception:
    """``perceive(frame)``: render the camera image of a ``SensorFrame`` and run the vision.

    ``seed`` fixes the match's lighting and the sensor noise; ``last`` keeps the latest
    ``VisionResult`` for debug images.
    """

    def __init__(
        self,
        field: FieldGeometry | None = None,
        table: ColorTable | None = None,
        seed: int = 0,
        lighting: Lighting | None = None,
        sensor: SensorModel | None = None,
        intrinsics: CameraIntrinsics | None = None,
        look: RobotLook | None = None,
        scan_step: int = 4,
    ) -> None:
        self.field = field or FieldGeometry()
        self.look = look or RobotLook()
        self.intrinsics = intrinsics or CameraIntrinsics()
        self.renderer = Renderer(lighting, sensor, seed)
        self.vision = Vision(table, self.field, self.look, scan_step, seed)
        self.last: VisionResult | None = None

    def perceive(self, frame: SensorFrame) -> Percepts:
        camera = Camera.from_head(frame.head, self.intrinsics)
        scene = Scene(frame, self.field, camera, self.look)
        image = self.renderer.render(scene)
        self.last = self.vision.process(image, camera, frame.time)
        return self.last.percepts
