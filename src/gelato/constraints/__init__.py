"""Constraint records (pydantic models) and their JSON Schema."""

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
from gelato.constraints.model import (
    CONSTRAINT_TYPES,
    DIRECTIONS,
    INTENSITY_WORDS,
    AboveBelowConstraint,
    CartesianConstraint,
    Constraint,
    DistanceConstraint,
    EndpointConstraint,
    ProfileConstraint,
    SpeedConstraint,
    constraint_json_schema,
    constraints_to_dicts,
    parse_constraints,
)

ConstraintRecord = (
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
    | PatternConstraint
)

__all__ = [
    "CONSTRAINT_TYPES",
    "DIRECTIONS",
    "INTENSITY_WORDS",
    "AboveBelowConstraint",
    "BoundConstraint",
    "CartesianConstraint",
    "ClimbConstraint",
    "Constraint",
    "ConstraintRecord",
    "DistanceConstraint",
    "EndpointConstraint",
    "ExtendConstraint",
    "NotOverConstraint",
    "PatternConstraint",
    "ProfileConstraint",
    "SectionConstraint",
    "SmoothCornersConstraint",
    "SpeedConstraint",
    "StopConstraint",
    "TurnSpeedConstraint",
    "constraint_json_schema",
    "constraints_to_dicts",
    "parse_constraints",
]
