"""The records of the edits beyond one constraint per object (issue #21; docs/edits.md).

``extend`` (after the goal), ``stop`` (stop early near an object), ``section`` (speeds after / until
passing an object), ``not_over``, ``bound`` (half-spaces), ``turn_speed``, ``smooth_corners``, ``climb``
(speeds on rising / falling segments) and ``pattern`` (a zigzag or a sine across the direction of
motion). The new profile kinds (``trapezoidal``, ``constant_acceleration``) extend
:class:`~gelato.constraints.model.ProfileConstraint`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from gelato.constraints.base import DIRECTION_WORDS, Base

__all__ = [
    "BoundConstraint",
    "ClimbConstraint",
    "ExtendConstraint",
    "NotOverConstraint",
    "PatternConstraint",
    "SectionConstraint",
    "SmoothCornersConstraint",
    "StopConstraint",
    "TurnSpeedConstraint",
]


def _speed_factor_agrees(direction: str | None, factor: float | None) -> None:
    if (
        factor is not None
        and direction is not None
        and factor != 1.0
        and (factor < 1.0) != (direction == "slower")
    ):
        raise ValueError(
            f"factor {factor:g} contradicts direction {direction!r} "
            "(slower needs a factor below 1, faster above 1)"
        )


def _angle(value: float | None) -> None:
    if value is not None and not 0.0 < value < 180.0:
        raise ValueError(f"a turning angle is between 0 and 180 degrees, got {value:g}")


class ExtendConstraint(Base):
    """After the goal, go on: by ``amount`` along a direction word, or along the direction of motion."""

    type: Literal["extend"] = "extend"
    direction: DIRECTION_WORDS | None = Field(None, description="direction word; none: keep going")
    amount: float | None = Field(None, gt=0.0, description="metres beyond the goal (default 0.1)")

    def describe(self) -> str:
        way = f"{self.direction}" if self.direction else "on"
        s = f"after the goal, go {way}"
        if self.amount is not None:
            s += f" by {self.amount:g} m"
        return s + self._suffix()


class StopConstraint(Base):
    """Stop early: the original cut where it first comes within ``within`` of the target."""

    type: Literal["stop"] = "stop"
    direction: None = None
    target: str = Field(min_length=1, description="exact name of a scene object")
    within: float | None = Field(None, gt=0.0, description="metres from its surface (default 0.1)")

    def describe(self) -> str:
        s = f"stop when near {self.target!r}"
        if self.within is not None:
            s += f" (within {self.within:g} m)"
        return s + self._suffix()


class SectionConstraint(Base):
    """Speeds on the part of the path after (until) its closest approach to an object; positions stay."""

    type: Literal["section"] = "section"
    event: Literal["after", "until"]
    target: str = Field(min_length=1, description="exact name of a scene object")
    direction: Literal["faster", "slower"] | None = None
    factor: float | None = Field(None, gt=0.0, description="speed multiplier on the section")
    speed: float | None = Field(None, gt=0.0, description="m/s on the section")

    @model_validator(mode="after")
    def _what_changes(self) -> SectionConstraint:
        if self.factor is not None and self.speed is not None:
            raise ValueError("a section takes a factor or a speed, not both")
        if self.direction is None and self.factor is None and self.speed is None:
            raise ValueError("a section needs a direction, a factor or a speed")
        _speed_factor_agrees(self.direction, self.factor)
        return self

    def describe(self) -> str:
        what = (
            f"{self.speed:g} m/s" if self.speed is not None
            else f"x{self.factor:g} speed" if self.factor is not None
            else f"go {self.direction}"
        )  # fmt: skip
        when = "after passing" if self.event == "after" else "until passing"
        return f"{what} {when} {self.target!r}" + self._suffix()


class NotOverConstraint(Base):
    """No waypoint over the target's footprint (widened by the safety margin)."""

    type: Literal["not_over"] = "not_over"
    direction: None = None
    target: str = Field(min_length=1, description="exact name of a scene object")

    def describe(self) -> str:
        return f"never pass over {self.target!r}" + self._suffix()


class BoundConstraint(Base):
    """Stay inside a half-space (or a slab): a direction word and a limit, or an axis with min / max.

    ``direction`` + ``limit``: the scene coordinate along that word's axis may not go beyond ``limit``
    ("up" 1.25: z <= 1.25; "down" 0.8: z >= 0.8). ``axis`` + ``min`` / ``max``: world coordinates.
    """

    type: Literal["bound"] = "bound"
    direction: DIRECTION_WORDS | None = Field(None, description="the word the path may not go beyond")
    limit: float | None = Field(None, description="the scene coordinate along that word's axis, metres")
    axis: Literal["x", "y", "z"] | None = Field(None, description="a world axis")
    min: float | None = Field(None, description="metres, the axis's lowest value")
    max: float | None = Field(None, description="metres, the axis's highest value")

    @model_validator(mode="after")
    def _one_form(self) -> BoundConstraint:
        worded = self.direction is not None or self.limit is not None
        axial = self.axis is not None or self.min is not None or self.max is not None
        if worded == axial:
            raise ValueError("a bound is either a direction with a limit or an axis with min / max")
        if worded and (self.direction is None or self.limit is None):
            raise ValueError("a bound by direction needs both 'direction' and 'limit'")
        if axial:
            if self.axis is None or (self.min is None and self.max is None):
                raise ValueError("a bound by axis needs 'axis' and 'min' and/or 'max'")
            if self.min is not None and self.max is not None and self.min > self.max:
                raise ValueError(f"min {self.min:g} is above max {self.max:g}")
        return self

    def describe(self) -> str:
        if self.direction is not None:
            return f"never beyond {self.limit:g} m {self.direction}" + self._suffix()
        parts = []
        if self.min is not None:
            parts.append(f"{self.axis} >= {self.min:g}")
        if self.max is not None:
            parts.append(f"{self.axis} <= {self.max:g}")
        return "stay where " + " and ".join(parts) + self._suffix()


class TurnSpeedConstraint(Base):
    """Speeds where the path turns by more than ``angle_deg`` (default 30)."""

    type: Literal["turn_speed"] = "turn_speed"
    direction: Literal["faster", "slower"]
    angle_deg: float | None = Field(None, description="degrees; turns sharper than this (default 30)")
    factor: float | None = Field(None, gt=0.0, description="speed multiplier in the turns")

    @model_validator(mode="after")
    def _valid(self) -> TurnSpeedConstraint:
        _angle(self.angle_deg)
        _speed_factor_agrees(self.direction, self.factor)
        return self

    def describe(self) -> str:
        s = f"go {self.direction} in turns over {self.angle_deg if self.angle_deg is not None else 30:g} deg"
        if self.factor is not None:
            s += f" (x{self.factor:g} speed)"
        return s + self._suffix()


class SmoothCornersConstraint(Base):
    """Round the corners sharper than ``angle_deg`` (default 30); the ends stay."""

    type: Literal["smooth_corners"] = "smooth_corners"
    direction: None = None
    angle_deg: float | None = Field(None, description="degrees; corners sharper than this (default 30)")

    @model_validator(mode="after")
    def _valid(self) -> SmoothCornersConstraint:
        _angle(self.angle_deg)
        return self

    def describe(self) -> str:
        return (
            f"smooth corners over {self.angle_deg if self.angle_deg is not None else 30:g} deg"
            + self._suffix()
        )


class ClimbConstraint(Base):
    """Speeds on rising (falling) segments: by ``delta`` m/s, by a factor, or by the direction's default."""

    type: Literal["climb"] = "climb"
    slope: Literal["rising", "falling"]
    direction: Literal["faster", "slower"]
    delta: float | None = Field(None, gt=0.0, description="m/s added (faster) or taken (slower)")
    factor: float | None = Field(None, gt=0.0, description="speed multiplier on those segments")

    @model_validator(mode="after")
    def _valid(self) -> ClimbConstraint:
        if self.delta is not None and self.factor is not None:
            raise ValueError("a climb takes a delta or a factor, not both")
        _speed_factor_agrees(self.direction, self.factor)
        return self

    def describe(self) -> str:
        s = f"go {self.direction} when {self.slope}"
        if self.delta is not None:
            s += f" by {self.delta:g} m/s"
        if self.factor is not None:
            s += f" (x{self.factor:g} speed)"
        return s + self._suffix()


class PatternConstraint(Base):
    """A zigzag or sine offset across the direction of motion, changing sides ``periods`` times."""

    type: Literal["pattern"] = "pattern"
    direction: None = None
    kind: Literal["zigzag", "sine"]
    amplitude: float | None = Field(None, gt=0.0, description="metres to either side (default 0.02)")
    periods: float | None = Field(None, gt=0.0, description="whole waves over the path (default: per 20 cm)")

    def describe(self) -> str:
        s = f"{self.kind} pattern"
        if self.amplitude is not None:
            s += f" of {self.amplitude:g} m"
        return s + self._suffix()
