"""The error model of the geometric camera mode, fitted from the image mode and kept as JSON.

For each percept kind the model holds, per bin of true distance, the detection rate, the
relative distance bias and spread, and the bearing spread (radians). The geometric mode draws
errors from it so that its percepts err as the image mode's do; world models may read it too.

JSON layout (``noise_model.json``)::

    {"bins": [0.0, 0.5, ...],             # distance bin edges, metres (n + 1 values)
     "line_min_width_px": 0.03,            # thinner lines are not looked for
     "frames": 2500,                       # image-mode frames of the fit
     "false_rates": {"crossing": 0.2},     # spurious percepts per frame (crossings:
                                           # per frame with line points)
     "line_point_shared": 0.4,             # of a line's points' error variance, shared
     "persistence": {"objects": {"slow": 0.4, "view_change": 0.3}, "lines": {...}},
     "kinds": {"ball": {"detect": [...], "dist_bias": [...], "dist_sigma": [...],
                        "bearing_sigma": [...]}, ...}}   # n values each

Kinds: ball, goal, post, beacon, robot, crossing, line_point. A measured distance is
``d * (1 + bias + sigma * N(0, 1))``; spreads are robust (1.4826 x median absolute deviation).
The line points of one field line in one frame err together in part: ``line_point_shared``
is the share of their error variance they have in common (one normal draw per line and
frame; the image mode finds all of a line's points on the same blurred edges). Errors also
last from frame to frame while the view changes little, since they depend on the view: of an
object's error variance (ball, landmarks, robots), and of a line's shared error, a ``slow``
share is remembered, correlated by exp(-c / ``view_change``) between two frames whose
camera turned and tilted by c rad and walked c m in all (``Persistence``).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

MODEL_FILE = Path(__file__).with_name("noise_model.json")
KINDS = ("ball", "goal", "post", "beacon", "robot", "crossing", "line_point")
DEFAULT_BINS = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 8.0)


class NoiseModelError(ValueError):
    pass


@dataclass
class Persistence:
    """How errors last: a ``slow`` share of their variance is remembered between frames,
    correlated by exp(-c / ``view_change``) for a camera that turned and tilted by c rad
    and walked c m in all (0: drawn afresh every frame)."""

    slow: float = 0.0
    view_change: float = 0.0

    def check(self, name: str) -> None:
        if not 0.0 <= self.slow < 1.0:
            raise NoiseModelError(f"noise model {name}.slow={self.slow!r}: need a share in [0, 1)")
        if not 0.0 <= self.view_change < math.inf:
            raise NoiseModelError(
                f"noise model {name}.view_change={self.view_change!r}: need a change >= 0"
            )


@dataclass
class KindErrors:
    detect: list[float]  # probability of detection per distance bin
    dist_bias: list[float]  # relative distance error mean per bin
    dist_sigma: list[float]  # relative distance error spread per bin
    bearing_sigma: list[float]  # radians per bin

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        return tuple(  # type: ignore[return-value]
            np.asarray(v, dtype=float)
            for v in (self.detect, self.dist_bias, self.dist_sigma, self.bearing_sigma)
        )


@dataclass
class NoiseModel:
    bins: list[float] = field(default_factory=lambda: list(DEFAULT_BINS))
    kinds: dict[str, KindErrors] = field(default_factory=dict)
    line_min_width_px: float = 0.6  # thinner lines are not found by the image mode
    frames: int = 0  # how many image-mode frames the fit used (0: hand-set defaults)
    # spurious percepts per frame; crossings per frame with line points (lines must meet)
    false_rates: dict[str, float] = field(default_factory=dict)
    line_point_shared: float = 0.0  # of a line's points' error variance in one frame
    object_persistence: Persistence = field(default_factory=Persistence)
    line_persistence: Persistence = field(default_factory=Persistence)  # of the shared part

    def __post_init__(self) -> None:
        if not 0.0 <= self.line_point_shared < 1.0:
            raise NoiseModelError(
                f"noise model line_point_shared={self.line_point_shared!r}: need a share in [0, 1)"
            )
        self.object_persistence.check("persistence.objects")
        self.line_persistence.check("persistence.lines")
        n = len(self.bins) - 1
        if n < 1 or any(b1 <= b0 for b0, b1 in zip(self.bins, self.bins[1:], strict=False)):
            raise NoiseModelError(f"noise model bins={self.bins}: need increasing edges")
        for kind in KINDS:
            errs = self.kinds.setdefault(kind, default_errors(n))
            for name, values in asdict(errs).items():
                if len(values) != n:
                    raise NoiseModelError(
                        f"noise model {kind}.{name} has {len(values)} values, bins need {n}"
                    )
        self._tables = {kind: self.kinds[kind].arrays() for kind in KINDS}
        # (kind, bin, [detect, bias, sigma, bearing sigma]) in the order of KINDS
        self.matrix = np.stack([np.stack(self._tables[k], axis=1) for k in KINDS])

    def tables(self, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        return self._tables[kind]

    def to_json(self) -> str:
        data = {
            "bins": self.bins,
            "line_min_width_px": self.line_min_width_px,
            "frames": self.frames,
            "false_rates": self.false_rates,
            "line_point_shared": self.line_point_shared,
            "persistence": {
                "objects": asdict(self.object_persistence),
                "lines": asdict(self.line_persistence),
            },
            "kinds": {k: asdict(v) for k, v in self.kinds.items()},
        }
        return json.dumps(data, indent=1)

    def save(self, path: Path = MODEL_FILE) -> None:
        Path(path).write_text(self.to_json() + "\n")

    @classmethod
    def load(cls, path: Path = MODEL_FILE) -> NoiseModel:
        path = Path(path)
        try:
            data = json.loads(path.read_text())
            kinds = {k: KindErrors(**v) for k, v in data["kinds"].items()}
            persistence = data.get("persistence", {})
            return cls(
                bins=[float(b) for b in data["bins"]],
                kinds=kinds,
                line_min_width_px=float(data.get("line_min_width_px", 0.6)),
                frames=int(data.get("frames", 0)),
                false_rates={k: float(v) for k, v in data.get("false_rates", {}).items()},
                line_point_shared=float(data.get("line_point_shared", 0.0)),
                object_persistence=Persistence(**persistence.get("objects", {})),
                line_persistence=Persistence(**persistence.get("lines", {})),
            )
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise NoiseModelError(f"{path}: not a noise model ({exc})") from exc


def default_errors(n: int) -> KindErrors:
    return KindErrors([0.9] * n, [0.0] * n, [0.08] * n, [0.03] * n)


@lru_cache(maxsize=1)
def default_model() -> NoiseModel:
    """The fitted model shipped with the package (hand-set defaults if the file is missing)."""
    return NoiseModel.load() if MODEL_FILE.exists() else NoiseModel()
