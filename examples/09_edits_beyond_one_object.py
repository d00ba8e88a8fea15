"""09 — Edits OVITA writes code for, as checked constraints: a bound, a section, a stop, a pattern, turns."""

from __future__ import annotations

import numpy as np

import gelato
from gelato.scene import scene_from_dict

scene = scene_from_dict(
    {
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.7], "size": [1.4, 0.8, 0.04]},
            {"name": "red bowl", "shape": "cylinder", "position": [0.1, 0.05, 0.76], "radius": 0.07,
             "height": 0.08},
            {"name": "vase", "shape": "cylinder", "position": [0.35, 0.3, 0.86], "radius": 0.04,
             "height": 0.28},
        ]
    }
)  # fmt: skip
# a path across the table with a corner and a rise: 0.95 m -> 1.05 m high
s = np.linspace(0.0, 1.0, 80)
x = np.where(s < 0.5, -0.5 + 1.4 * s, 0.2 + 0.4 * (s - 0.5))
y = np.where(s < 0.5, 0.0, 0.6 * (s - 0.5))
path = np.column_stack([x, y, 0.95 + 0.1 * s, np.full_like(s, 0.15)])


def show(text: str) -> None:
    """Parse ``text`` with the embedded parser, reshape, and print the records and the observer's verdict."""
    result = gelato.reshape(path, scene, text)
    records = ", ".join(
        c["type"] + (f" {c['direction']}" if c.get("direction") else "") for c in result.constraints
    )
    print(f"{text!r}: [{records}] success {result.success}")
    for check in result.verdict.checks:
        print(f"    {check.kind}: {check.measure}: {check.before:.4g} -> {check.after:.4g} ({check.rule})")
    for conflict in result.conflicts:
        print(f"    conflict ({conflict['rule']}): {conflict['reason'][:100]}")
    for part in result.unsupported:
        print(f"    unsupported: {part['text']!r}: {part['reason']}")


show("never go higher than 1 m")  # a bound: the least change, not a metre down
show("keep 0.1 m/s after passing the red bowl")  # a section of the path by an event
show("stop when you get near the vase")  # the path ends there, its waypoint count kept
show("stop when you get near the red bowl")  # never that near: a proved conflict, not a guess
show("zigzag with 2 cm amplitude")  # a pattern, checked half period by half period
show("slow down in the sharp turns")  # turns measured on the course, per length
show("circle around the vase twice")  # not a record gelato has: said so, exit status 3 on the CLI
