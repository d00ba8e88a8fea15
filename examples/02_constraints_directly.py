"""02 — Skip the parser: give constraint records with metric targets, inspect the fields, then solve."""

from __future__ import annotations

import gelato
from gelato.demo import demo_sample
from gelato.engine import EngineConfig, build_fields, solve

sample = demo_sample()
constraints = [
    {
        "type": "distance",
        "direction": "farther",
        "target": "blue bowl",
        "intensity": 1.0,
        "min_distance": 0.4,
    },
    {"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0, "factor": 0.5},
]

# Build, then solve: the fields are an inspectable step of their own.
fields = build_fields(sample.scene, constraints, EngineConfig())
for f in fields.describe():
    print("field:", f)
one_pass = solve(sample.trajectory, fields)
print(
    f"one optimiser pass: {one_pass.iterations} iterations, converged={one_pass.converged}, "
    f"min clearance {one_pass.min_clearance:.3f} m"
)

# The whole pipeline (agents, observer, refinement) checks the metric targets exactly.
result = gelato.reshape(sample.trajectory, sample.scene, constraints)
print("success:", result.success)
for line in result.failures():
    print("  failed:", line)
