"""Shared pieces of the robot tests: the extra is required (skipped without it), one Panda per session."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pinocchio")
pytest.importorskip("toppra")
pytest.importorskip("rosbags")

from gelato.robot import Robot, load_robot


@pytest.fixture(scope="session")
def panda() -> Robot:
    return load_robot("panda")


def arc(n: int, speed: float = 0.1, z: float = 0.3) -> np.ndarray:
    """An arc in front of the base, well inside the Panda's reach: ``(n, 4)`` ``[x, y, z, v]``."""
    s = np.linspace(0.0, 1.0, n)
    positions = np.column_stack(
        [0.45 + 0.15 * np.cos(2 * np.pi * s), 0.3 * np.sin(2 * np.pi * s), z + 0.15 * s]
    )
    return np.column_stack([positions, np.full(n, speed)])
