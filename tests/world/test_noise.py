"""Expected noise: linear model, per-kind tables with bias correction, perception's format."""

from __future__ import annotations

import math

import numpy as np
import pytest

from world.localization.noise import ErrorTable, SensorNoise


class FakeModel:
    """Shaped like perception's fitted noise model."""

    bins = [0.0, 1.0, 3.0, 8.0]

    def tables(self, kind: str) -> tuple[np.ndarray, ...]:
        return (
            np.array([0.9, 0.9, 0.9]),
            np.array([-0.02, -0.04, -0.06]),
            np.array([0.01, 0.02, 0.03]),
            np.array([0.001, 0.02, 0.01]),
        )


def test_table_rows_are_found_by_distance() -> None:
    table = ErrorTable((0.0, 1.0, 3.0), (0.0, 0.1), (0.01, 0.02), (0.1, 0.2))
    assert table.row(0.5) == (0.0, 0.01, 0.1)
    assert table.row(2.0) == (0.1, 0.02, 0.2)
    assert table.row(99.0) == (0.1, 0.02, 0.2) and table.row(-1.0) == (0.0, 0.01, 0.1)


def test_table_with_wrong_lengths_is_rejected() -> None:
    with pytest.raises(ValueError, match="bins"):
        ErrorTable((0.0, 1.0, 2.0), (0.0,), (0.1, 0.1), (0.1, 0.1))


def test_widths_correct_the_bias_and_respect_floors() -> None:
    noise = SensorNoise.from_error_model(FakeModel(), sigmas=5.0)
    d, d_half, b_half = noise.widths("line_point", 2.0)
    assert d == pytest.approx(2.0 / 0.96)
    assert d_half == pytest.approx(5.0 * 0.02 * d)
    assert b_half == pytest.approx(5.0 * 0.02)
    _, _, b_near = noise.widths("ball", 0.5)  # 0.001 rad is below the floor
    assert b_near == pytest.approx(5.0 * noise.bearing_floor)


def test_linear_model_without_tables() -> None:
    noise = SensorNoise()
    d, d_half, b_half = noise.widths("beacon", 2.0)
    assert d == 2.0
    assert d_half == pytest.approx(3.0 * (0.05 + 0.08 * 2.0))
    assert b_half == pytest.approx(3.0 * math.radians(1.5))
