"""06 — Whole-path edits, and a request that cannot hold: the proved conflict instead of a guess."""

from __future__ import annotations

import numpy as np

import gelato
from gelato.scene import scene_from_dict

scene = scene_from_dict(
    {
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.7], "size": [1.4, 0.8, 0.04]},
            {"name": "mug", "shape": "cylinder", "position": [0.3, 0.3, 0.77], "radius": 0.04, "height": 0.1},
        ]
    }
)
s = np.linspace(0.0, 1.0, 50)
path = np.column_stack([-0.5 + s, np.zeros_like(s), np.full_like(s, 0.95), 0.05 + 0.2 * np.sin(np.pi * s)])

# end next to the mug and come to a stop there: the goal moves, the start stays, speeds fall to zero
done = gelato.reshape(
    path,
    scene,
    [
        {"type": "endpoint", "end": "goal", "target": "mug", "relation": "next_to"},
        {"type": "profile", "kind": "decelerate", "stop": True},
    ],
)
goal = done.trajectory[-1]
print(f"success {done.success}: goal {np.round(goal[:3], 3)} at {goal[3]:.2f} m/s, "
      f"{scene.signed_distances(goal[None, :3])[0, 1]:.3f} m from the mug")  # fmt: skip

# "move left" and "move right" at once cannot both hold: the solver's certificate says which
clash = gelato.reshape(path, scene, ["move to the left", "move to the right"])
print(f"success {clash.success}")
for conflict in clash.conflicts:
    print(f"conflict {conflict['constraints']} ({conflict['rule']}): {conflict['reason'][:100]}...")
