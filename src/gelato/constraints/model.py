"""Constraint records: the language layer's output and the optimiser's input (``shared/contracts.md``).

Each record has a ``type`` (the discriminator), a ``direction``, an ``intensity`` and, where an object
is involved, a ``target`` — the exact name of a scene object. Optional metric fields are targets the
observer checks exactly. Extra keys (``text``, the span the constraint came from) are kept.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Annotated, Any, Literal

from pydantic import Field, TypeAdapter, model_validator
from pydantic import ValidationError as PydanticValidationError

from gelato.constraints.base import DIRECTION_WORDS, Base
from gelato.constraints.edits import (
    BoundConstraint,
    ClimbConstraint,
    ExtendConstraint,
    NotOverConstraint,
    PatternConstraint,
    SectionConstraint,
    SmoothCornersConstraint,
    StopConstraint,
    TurnSpeedConstraint,
)
from gelato.errors import ConstraintError, UnknownObjectError

__all__ = [
    "CONSTRAINT_TYPES",
    "DIRECTIONS",
    "INTENSITY_WORDS",
    "AboveBelowConstraint",
    "CartesianConstraint",
    "Constraint",
    "DistanceConstraint",
    "EndpointConstraint",
    "ProfileConstraint",
    "SpeedConstraint",
    "constraint_json_schema",
    "constraints_to_dicts",
    "parse_constraints",
]

#: LaTTe's intensity weights: "a bit / a little / slightly" 0.7, plain 1.0, "much / a lot / very" 1.5.
INTENSITY_WORDS: dict[str, float] = {"slight": 0.7, "normal": 1.0, "strong": 1.5}

#: the valid ``direction`` values of each constraint type (None: may be omitted).
DIRECTIONS: dict[str, tuple[str | None, ...]] = {
    "distance": ("closer", "farther"),
    "cartesian": ("left", "right", "front", "back", "up", "down"),
    "speed": ("faster", "slower"),
    "above": ("up", None),
    "below": ("down", None),
    "endpoint": ("left", "right", "front", "back", "up", "down", None),
    "profile": ("faster", "slower", None),
    "extend": ("left", "right", "front", "back", "up", "down", None),
    "stop": (None,),
    "section": ("faster", "slower", None),
    "not_over": (None,),
    "bound": ("left", "right", "front", "back", "up", "down", None),
    "turn_speed": ("faster", "slower"),
    "smooth_corners": (None,),
    "climb": ("faster", "slower"),
    "pattern": (None,),
}


class DistanceConstraint(Base):
    """Go closer to / farther from an object's surface."""

    type: Literal["distance"] = "distance"
    direction: Literal["closer", "farther"]
    target: str = Field(min_length=1, description="exact name of a scene object")
    min_distance: float | None = Field(None, ge=0.0, description="metres from the surface, at least")
    max_distance: float | None = Field(None, ge=0.0, description="metres from the surface, at most")

    @model_validator(mode="after")
    def _range(self) -> DistanceConstraint:
        lo, hi = self.min_distance, self.max_distance
        if lo is not None and hi is not None and hi < lo:
            raise ValueError("max_distance must not be smaller than min_distance")
        return self

    def describe(self) -> str:
        s = f"go {self.direction} {'to' if self.direction == 'closer' else 'from'} {self.target!r}"
        if self.min_distance is not None:
            s += f", at least {self.min_distance:g} m from its surface"
        if self.max_distance is not None:
            s += f", within {self.max_distance:g} m of its surface"
        return s + self._suffix()


class CartesianConstraint(Base):
    """Shift the path along a direction word (resolved through the scene's ``axes``)."""

    type: Literal["cartesian"] = "cartesian"
    direction: Literal["left", "right", "front", "back", "up", "down"]
    target: str | None = Field(None, description="restricts the change to near this object")
    amount: float | None = Field(None, gt=0.0, description="metres of displacement")

    def describe(self) -> str:
        s = f"move {self.direction}"
        if self.amount is not None:
            s += f" by {self.amount:g} m"
        if self.target:
            s += f" near {self.target!r}"
        return s + self._suffix()


class SpeedConstraint(Base):
    """Go faster / slower, near an object or (without a target) along the whole path."""

    type: Literal["speed"] = "speed"
    direction: Literal["faster", "slower"]
    target: str | None = Field(None, description="near this object; global without")
    factor: float | None = Field(None, gt=0.0, description="speed multiplier, e.g. 0.5 = half")
    within: float | None = Field(None, gt=0.0, description="metres from the target's surface")

    @model_validator(mode="after")
    def _factor_agrees(self) -> SpeedConstraint:
        f = self.factor
        if f is not None and f != 1.0 and (f < 1.0) != (self.direction == "slower"):
            raise ValueError(
                f"factor {f:g} contradicts direction {self.direction!r} "
                "(slower needs a factor below 1, faster above 1)"
            )
        if self.within is not None and not self.target:
            raise ValueError("'within' needs a target")
        return self

    def describe(self) -> str:
        s = f"go {self.direction}"
        if self.factor is not None:
            s += f" (x{self.factor:g} speed)"
        if self.target:
            s += f" near {self.target!r}"
            if self.within is not None:
                s += f" (within {self.within:g} m)"
        else:
            s += " along the whole path"
        return s + self._suffix()


class AboveBelowConstraint(Base):
    """Keep the path above (below) an object's surface over its footprint."""

    type: Literal["above", "below"]
    direction: Literal["up", "down"] | None = None
    target: str = Field(min_length=1, description="exact name of a scene object")
    clearance: float | None = Field(None, ge=0.0, description="metres above (below) the surface")

    @model_validator(mode="after")
    def _direction_agrees(self) -> AboveBelowConstraint:
        expected = "up" if self.type == "above" else "down"
        if self.direction is not None and self.direction != expected:
            raise ValueError(f"an {self.type!r} constraint takes direction {expected!r} or none")
        return self

    def describe(self) -> str:
        s = f"stay {self.type} {self.target!r}"
        if self.clearance is not None:
            s += f" by at least {self.clearance:g} m"
        return s + self._suffix()


_DIRECTION_WORDS = DIRECTION_WORDS


class EndpointConstraint(Base):
    """Move one end of the path: by an amount along a direction word, or onto / next to an object.

    The named end moves (outside the object), the other end stays, and the path in between follows
    smoothly ("move the goal 10 cm to the left", "end higher", "start further right", "end at the mug").
    """

    type: Literal["endpoint"] = "endpoint"
    end: Literal["start", "goal"]
    direction: _DIRECTION_WORDS | None = Field(None, description="direction word the end moves along")
    amount: float | None = Field(None, gt=0.0, description="metres the end moves")
    target: str | None = Field(None, description="the object the end moves onto / next to")
    relation: Literal["at", "next_to"] | None = Field(
        None, description="with a target: 'at' as close as is safe, 'next_to' beside it"
    )

    @model_validator(mode="after")
    def _what_moves(self) -> EndpointConstraint:
        if self.target is None and self.direction is None:
            raise ValueError("an endpoint edit needs a direction or a target")
        if self.target is not None and (self.direction is not None or self.amount is not None):
            raise ValueError(
                "an endpoint edit takes either a target or a direction (with an amount), not both"
            )
        if self.relation is not None and self.target is None:
            raise ValueError("'relation' needs a target")
        return self

    def describe(self) -> str:
        if self.target is not None:
            where = "next to" if self.relation == "next_to" else "at"
            s = f"{'start' if self.end == 'start' else 'end'} {where} {self.target!r}"
        else:
            s = f"move the {self.end} {self.direction}"
            if self.amount is not None:
                s += f" by {self.amount:g} m"
        return s + self._suffix()


class ProfileConstraint(Base):
    """A speed profile over the whole path: constant, faster towards the end, slower at the end, slow
    at the start. Speeds only; positions stay."""

    type: Literal["profile"] = "profile"
    kind: Literal[
        "constant", "accelerate", "decelerate", "start_slow", "trapezoidal", "constant_acceleration"
    ]
    direction: Literal["faster", "slower"] | None = None
    speed: float | None = Field(None, gt=0.0, description="m/s: the constant (trapezoidal: cruise) speed")
    stop: bool = Field(False, description="decelerate: come to a stop at the end")
    acceleration: float | None = Field(
        None, gt=0.0, description="m/s^2, constant_acceleration: its size (the direction gives the sign)"
    )

    @model_validator(mode="after")
    def _consistent(self) -> ProfileConstraint:
        if self.speed is not None and self.kind not in ("constant", "trapezoidal"):
            raise ValueError("'speed' belongs to a constant or a trapezoidal profile")
        if self.stop and self.kind != "decelerate":
            raise ValueError("'stop' belongs to a decelerate profile")
        if self.acceleration is not None and self.kind != "constant_acceleration":
            raise ValueError("'acceleration' belongs to a constant_acceleration profile")
        if self.kind == "constant_acceleration":
            return self  # faster (speeding up), slower (slowing down) or either
        implied = {"accelerate": "faster", "decelerate": "slower", "start_slow": "slower"}.get(self.kind)
        if self.direction is not None and self.direction != implied:
            raise ValueError(f"a {self.kind!r} profile takes direction {implied!r} or none")
        return self

    def describe(self) -> str:
        words = {
            "constant": "keep the speed constant",
            "accelerate": "speed up towards the end",
            "decelerate": "slow down to a stop at the end" if self.stop else "slow down towards the end",
            "start_slow": "start slowly",
            "trapezoidal": "ramp up, cruise, ramp down (trapezoidal)",
            "constant_acceleration": (
                "keep a constant deceleration"
                if self.direction == "slower"
                else "keep a constant acceleration"
            ),
        }
        s = words[self.kind]
        if self.speed is not None:
            s += f" at {self.speed:g} m/s"
        if self.acceleration is not None:
            s += f" of {self.acceleration:g} m/s^2"
        return s + self._suffix()


Constraint = Annotated[
    DistanceConstraint
    | CartesianConstraint
    | SpeedConstraint
    | AboveBelowConstraint
    | EndpointConstraint
    | ProfileConstraint
    | ExtendConstraint
    | StopConstraint
    | SectionConstraint
    | NotOverConstraint
    | BoundConstraint
    | TurnSpeedConstraint
    | SmoothCornersConstraint
    | ClimbConstraint
    | PatternConstraint,
    Field(discriminator="type"),
]

#: constraint ``type`` -> record class: the one table of that dispatch.
CONSTRAINT_TYPES: dict[str, type[Base]] = {
    "distance": DistanceConstraint,
    "cartesian": CartesianConstraint,
    "speed": SpeedConstraint,
    "above": AboveBelowConstraint,
    "below": AboveBelowConstraint,
    "endpoint": EndpointConstraint,
    "profile": ProfileConstraint,
    "extend": ExtendConstraint,
    "stop": StopConstraint,
    "section": SectionConstraint,
    "not_over": NotOverConstraint,
    "bound": BoundConstraint,
    "turn_speed": TurnSpeedConstraint,
    "smooth_corners": SmoothCornersConstraint,
    "climb": ClimbConstraint,
    "pattern": PatternConstraint,
}

_ADAPTER: TypeAdapter[Any] = TypeAdapter(Constraint)
_LIST_ADAPTER: TypeAdapter[Any] = TypeAdapter(list[Constraint])


def _format_error(index: int, exc: PydanticValidationError, raw: Mapping[str, Any]) -> str:
    parts = []
    for err in exc.errors():
        loc = [str(p) for p in err["loc"] if str(p) not in CONSTRAINT_TYPES]
        field = ".".join(loc)
        msg = err["msg"]
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, ") :]
        if err["type"] == "literal_error" and loc and loc[-1] == "direction":
            allowed = [d for d in DIRECTIONS.get(str(raw.get("type")), ()) if d]
            msg = f"got {raw.get('direction')!r}; valid directions: {', '.join(allowed)}"
        parts.append(f"field '{field}': {msg}" if field else msg)
    return f"constraint {index}: " + "; ".join(parts)


def parse_constraints(
    raw: Iterable[Mapping[str, Any] | Base], target_names: Sequence[str] | None = None
) -> list[Base]:
    """Validate constraint dicts into records, and check every target against ``target_names``.

    Raises:
        ConstraintError: a record is malformed (the message names the constraint and the field).
        UnknownObjectError: a target is not one of ``target_names`` (all names are listed).
    """
    records: list[Base] = []
    for i, item in enumerate(raw):
        if isinstance(item, Base):
            records.append(item)
            continue
        if not isinstance(item, Mapping):
            raise ConstraintError(f"constraint {i}: must be a JSON object, got {type(item).__name__}")
        ctype = item.get("type")
        if ctype not in CONSTRAINT_TYPES:
            raise ConstraintError(
                f"constraint {i}: unknown type {ctype!r}; types: {', '.join(CONSTRAINT_TYPES)}"
            )
        try:
            records.append(_ADAPTER.validate_python(dict(item)))
        except PydanticValidationError as exc:
            raise ConstraintError(_format_error(i, exc, item)) from None
    if target_names is not None:
        names = list(target_names)
        for rec in records:
            target = getattr(rec, "target", None)
            if target is not None and target not in names:
                raise UnknownObjectError(target, names)
    return records


def constraints_to_dicts(records: Iterable[Base]) -> list[dict[str, Any]]:
    """JSON-ready dicts of records (unset optional fields left out, extra keys kept)."""
    return [rec.model_dump(mode="json", exclude_none=True) for rec in records]


def constraint_json_schema(*, as_list: bool = True) -> dict[str, Any]:
    """JSON Schema of one constraint record, or (default) of ``{"constraints": [...]}``.

    This is what the LLM backend sends as its structured-output format.
    """
    item = _ADAPTER.json_schema()
    if not as_list:
        return item
    defs = item.pop("$defs", {})
    schema: dict[str, Any] = {
        "title": "GelatoConstraints",
        "type": "object",
        "properties": {"constraints": {"type": "array", "items": item}},
        "required": ["constraints"],
    }
    if defs:
        schema["$defs"] = defs
    return schema
