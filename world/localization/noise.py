"""Expected sensor noise: how wide a constraint (or how flat a likelihood) a percept gives.

Two forms: a linear model (sigma = abs + rel * distance, no bias), the default; or per-kind
error tables by distance bin (relative bias and spread, bearing spread), as perception fits
them for its camera modes. A percept's distance is first corrected by the expected bias.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

KINDS = ("goal", "post", "beacon", "line_point", "crossing", "ball")


@dataclass(frozen=True)
class ErrorTable:
    """Errors of one percept kind by bin of distance (``edges`` has one more entry)."""

    edges: tuple[float, ...]
    bias: tuple[float, ...]  # relative distance error mean
    sigma: tuple[float, ...]  # relative distance error spread
    bearing: tuple[float, ...]  # radians

    def __post_init__(self) -> None:
        n = len(self.edges) - 1
        if n < 1 or any(len(v) != n for v in (self.bias, self.sigma, self.bearing)):
            raise ValueError(f"error table: {n} bins need as many bias, sigma, bearing values")

    def row(self, distance: float) -> tuple[float, float, float]:
        i = bisect.bisect_right(self.edges, distance) - 1
        last = len(self.bias) - 1
        i = 0 if i < 0 else (last if i > last else i)
        return self.bias[i], self.sigma[i], self.bearing[i]


@dataclass(frozen=True)
class SensorNoise:
    """Standard deviations of the percepts; distance noise grows with the distance.

    ``sigmas`` is the half-width of a constraint in standard deviations: the constraints must
    be conservative, so that the true pose stays inside the box.
    """

    landmark_distance_abs: float = 0.05
    landmark_distance_rel: float = 0.08
    landmark_bearing: float = math.radians(1.5)
    line_distance_abs: float = 0.015
    line_distance_rel: float = 0.04
    line_bearing: float = math.radians(1.0)
    line_tolerance: float = 0.02  # half the line width plus map error
    ball_distance_abs: float = 0.03
    ball_distance_rel: float = 0.08
    ball_bearing: float = math.radians(2.0)
    acoustic_distance: float = 0.15
    acoustic_bearing: float = math.radians(5.0)
    sigmas: float = 3.0
    tables: tuple[tuple[str, ErrorTable], ...] = ()  # (kind, table): replaces the linear model
    distance_floor: float = 0.01  # m: no table spread is trusted below these
    bearing_floor: float = math.radians(0.5)

    @classmethod
    def from_error_model(cls, model: object, sigmas: float = 5.0) -> SensorNoise:
        """From a fitted error model such as perception's: anything with ``bins`` (distance
        edges) and ``tables(kind)`` giving per-bin (detection rate, bias, spread, bearing
        spread). The fits are Gaussian, the errors' tails are heavier: hence 5 sigmas."""
        bins = tuple(float(b) for b in model.bins)  # type: ignore[attr-defined]
        tables = []
        for kind in KINDS:
            _, bias, sigma, bearing = model.tables(kind)  # type: ignore[attr-defined]
            row = ErrorTable(bins, *(tuple(float(v) for v in a) for a in (bias, sigma, bearing)))
            tables.append((kind, row))
        return cls(sigmas=sigmas, tables=tuple(tables))

    def __post_init__(self) -> None:
        object.__setattr__(self, "_by_kind", dict(self.tables))
        # the linear model's (abs, rel, bearing) by kind: landmarks for any other kind
        line = (self.line_distance_abs, self.line_distance_rel, self.line_bearing)
        linear = {"line_point": line, "crossing": line}
        linear["ball"] = (self.ball_distance_abs, self.ball_distance_rel, self.ball_bearing)
        landmark = (self.landmark_distance_abs, self.landmark_distance_rel, self.landmark_bearing)
        object.__setattr__(self, "_linear", linear)
        object.__setattr__(self, "_landmark", landmark)

    def _table(self, kind: str) -> ErrorTable | None:
        return self._by_kind.get(kind)  # type: ignore[attr-defined, no-any-return]

    def widths(self, kind: str, distance: float) -> tuple[float, float, float]:
        """For a percept of ``kind`` seen at ``distance``: the bias-corrected distance and the
        half-widths of its distance and bearing constraints (``sigmas`` standard deviations)."""
        k = self.sigmas
        table = self._by_kind.get(kind)  # type: ignore[attr-defined]
        if table is None:
            a, rel, bearing = self._linear.get(kind, self._landmark)  # type: ignore[attr-defined]
            return distance, k * (a + rel * distance), k * bearing
        bias, sigma, bearing = table.row(distance)
        d = distance / (1.0 + bias)
        sd = sigma * d
        if sd < self.distance_floor:
            sd = self.distance_floor
        if bearing < self.bearing_floor:
            bearing = self.bearing_floor
        return d, k * sd, k * bearing

    def correct(self, kind: str, distance: float) -> float:
        """The distance with the expected bias of its kind removed."""
        table = self._table(kind)
        if table is None:
            return distance
        return distance / (1.0 + table.row(distance)[0])

    def distance_sigma(self, kind: str, distance: float) -> float:
        table = self._table(kind)
        if table is not None:
            return max(self.distance_floor, table.row(distance)[1] * distance)
        a, rel, _ = self._linear.get(kind, self._landmark)  # type: ignore[attr-defined]
        return float(a + rel * distance)

    def bearing_sigma(self, kind: str, distance: float) -> float:
        table = self._table(kind)
        if table is not None:
            return max(self.bearing_floor, table.row(distance)[2])
        return self._linear.get(kind, self._landmark)[2]  # type: ignore[attr-defined, no-any-return]

    def landmark_distance(self, d: float) -> float:
        return self.landmark_distance_abs + self.landmark_distance_rel * d

    def line_distance(self, d: float) -> float:
        return self.line_distance_abs + self.line_distance_rel * d

    def ball_distance(self, d: float) -> float:
        return self.ball_distance_abs + self.ball_distance_rel * d
