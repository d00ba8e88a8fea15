"""Constraint records (pydantic models) and their JSON Schema."""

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
)

__all__ = [
    "CONSTRAINT_TYPES",
    "DIRECTIONS",
    "INTENSITY_WORDS",
    "AboveBelowConstraint",
    "CartesianConstraint",
    "Constraint",
    "ConstraintRecord",
    "DistanceConstraint",
    "EndpointConstraint",
    "ProfileConstraint",
    "SpeedConstraint",
    "constraint_json_schema",
    "constraints_to_dicts",
    "parse_constraints",
]
