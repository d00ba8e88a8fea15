"""Joint limits of the robots gelato knows: one table per robot, with its source named.

The Franka Emika Panda's numbers are those of its datasheet, as Franka Emika publishes them in the
Franka Control Interface documentation, "Robot and interface specifications" (section "Limits for
Panda"). The URDF that :mod:`gelato.robot.model` loads carries the same position and velocity limits;
a test checks that the two agree.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import ValidationError

__all__ = ["PANDA_LIMITS", "JointLimits"]


def _row(values: ArrayLike, what: str, dof: int) -> NDArray[np.float64]:
    array = np.array(values, dtype=np.float64)
    if array.shape != (dof,) or not np.all(np.isfinite(array)):
        raise ValidationError(f"{what} must be {dof} finite numbers, got {values!r}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits of an arm, in joint order.

    Attributes:
        names: the joints' names, as a ``JointTrajectory`` lists them.
        lower_rad: ``(dof,)`` lowest joint positions, radians.
        upper_rad: ``(dof,)`` highest joint positions, radians.
        velocity_radps: ``(dof,)`` largest joint speeds, rad/s (symmetric).
        acceleration_radps2: ``(dof,)`` largest joint accelerations, rad/s² (symmetric).
        jerk_radps3: ``(dof,)`` largest joint jerks, rad/s³ (reported, not enforced by the timing).
        source: where the numbers come from.
    """

    names: tuple[str, ...]
    lower_rad: NDArray[np.float64]
    upper_rad: NDArray[np.float64]
    velocity_radps: NDArray[np.float64]
    acceleration_radps2: NDArray[np.float64]
    jerk_radps3: NDArray[np.float64]
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        dof = len(self.names)
        for name in ("lower_rad", "upper_rad", "velocity_radps", "acceleration_radps2", "jerk_radps3"):
            object.__setattr__(self, name, _row(getattr(self, name), name, dof))
        if np.any(self.lower_rad >= self.upper_rad):
            raise ValidationError("every joint's lower limit must be below its upper limit")
        for name in ("velocity_radps", "acceleration_radps2", "jerk_radps3"):
            if np.any(getattr(self, name) <= 0.0):
                raise ValidationError(f"{name} must be positive")

    @property
    def dof(self) -> int:
        return len(self.names)

    @property
    def middle_rad(self) -> NDArray[np.float64]:
        """``(dof,)`` the middle of each joint's range, radians."""
        return 0.5 * (self.lower_rad + self.upper_rad)

    def margin_rad(self, q: ArrayLike) -> NDArray[np.float64]:
        """Distance of each configuration to its nearest position limit, radians (negative outside).

        Args:
            q: ``(..., dof)`` joint positions, radians.

        Returns:
            ``(...,)`` the smallest distance over the joints.
        """
        q = np.asarray(q, dtype=np.float64)
        return np.minimum(q - self.lower_rad, self.upper_rad - q).min(axis=-1)

    def table(self) -> list[dict[str, float | str]]:
        """One row per joint (the table of ``docs/robot.md``)."""
        return [
            {
                "joint": self.names[j],
                "lower_rad": float(self.lower_rad[j]),
                "upper_rad": float(self.upper_rad[j]),
                "velocity_radps": float(self.velocity_radps[j]),
                "acceleration_radps2": float(self.acceleration_radps2[j]),
                "jerk_radps3": float(self.jerk_radps3[j]),
            }
            for j in range(self.dof)
        ]


#: The Panda's datasheet limits (Franka Control Interface documentation, "Robot and interface
#: specifications", limits for Panda: q_min, q_max, dq_max, ddq_max, dddq_max).
PANDA_LIMITS = JointLimits(
    names=tuple(f"panda_joint{j}" for j in range(1, 8)),
    lower_rad=np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]),
    upper_rad=np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]),
    velocity_radps=np.array([2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100]),
    acceleration_radps2=np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]),
    jerk_radps3=np.array([7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]),
    source="Franka Emika, Franka Control Interface documentation, 'Robot and interface specifications' "
    "(limits for Panda)",
)
