"""gelato.robot.limits: the datasheet table, its source, and margins."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import ValidationError
from gelato.robot import PANDA_LIMITS, JointLimits, Robot


def test_the_table_holds_the_datasheet_numbers() -> None:
    lim = PANDA_LIMITS
    assert lim.names == tuple(f"panda_joint{j}" for j in range(1, 8))
    np.testing.assert_array_equal(lim.upper_rad, [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
    np.testing.assert_array_equal(
        lim.lower_rad, [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    )
    np.testing.assert_array_equal(lim.velocity_radps, [2.175] * 4 + [2.61] * 3)
    np.testing.assert_array_equal(lim.acceleration_radps2, [15, 7.5, 10, 12.5, 15, 20, 20])
    np.testing.assert_array_equal(lim.jerk_radps3, [7500, 3750, 5000, 6250, 7500, 10000, 10000])
    assert "Franka" in lim.source
    assert [row["joint"] for row in lim.table()] == list(lim.names)


def test_the_urdf_agrees_with_the_table(panda: Robot) -> None:
    np.testing.assert_allclose(panda._model.lowerPositionLimit, PANDA_LIMITS.lower_rad)
    np.testing.assert_allclose(panda._model.upperPositionLimit, PANDA_LIMITS.upper_rad)
    np.testing.assert_allclose(panda._model.velocityLimit, PANDA_LIMITS.velocity_radps)


def test_margin_is_the_distance_to_the_nearest_limit() -> None:
    q = PANDA_LIMITS.middle_rad.copy()
    q[3] = PANDA_LIMITS.upper_rad[3] - 0.01
    assert PANDA_LIMITS.margin_rad(q) == pytest.approx(0.01)
    q[5] = PANDA_LIMITS.lower_rad[5] - 0.02
    assert PANDA_LIMITS.margin_rad(q) == pytest.approx(-0.02)
    assert PANDA_LIMITS.margin_rad(np.stack([q, PANDA_LIMITS.middle_rad])).shape == (2,)


def test_bad_tables_are_refused() -> None:
    with pytest.raises(ValidationError, match="lower limit"):
        JointLimits(("a",), [1.0], [0.0], [1.0], [1.0], [1.0])
    with pytest.raises(ValidationError, match="positive"):
        JointLimits(("a",), [0.0], [1.0], [0.0], [1.0], [1.0])
    with pytest.raises(ValidationError, match="1 finite numbers"):
        JointLimits(("a",), [0.0, 1.0], [1.0], [1.0], [1.0], [1.0])
