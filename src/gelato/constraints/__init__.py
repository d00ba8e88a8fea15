"""Constraint records (pydantic models) and their JSON Schema."""

from gelato.constraints.model import (
    CONSTRAINT_TYPES,
    DIRECTIONS,
    INTENSITY_WORDS,
    AboveBelowConstraint,
    CartesianConstraint,
    Constraint,
    DistanceConstraint,
    SpeedConstraint,
    constraint_json_schema,
    constraints_to_dicts,
    parse_constraints,
)

ConstraintRecord = DistanceConstraint | CartesianConstraint | SpeedConstraint | AboveBelowConstraint

__all__ = [
    "CONSTRAINT_TYPES",
    "DIRECTIONS",
    "INTENSITY_WORDS",
    "AboveBelowConstraint",
    "CartesianConstraint",
    "Constraint",
    "ConstraintRecord",
    "DistanceConstraint",
    "SpeedConstraint",
    "constraint_json_schema",
    "constraints_to_dicts",
    "parse_constraints",
]
