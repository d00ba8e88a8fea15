"""05 — Geometry-aware vs point-based: "move closer to the table" with the real box and with its centre."""

from __future__ import annotations

import numpy as np

from gelato.engine import EngineConfig, reshape_once
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

scene = scene_from_dict(
    {
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.0, 0.7], "size": [1.2, 0.8, 0.04]},
        ]
    }
)
x = np.linspace(-0.8, 0.8, 60)
path = Trajectory(np.column_stack([x, np.zeros_like(x), np.full_like(x, 1.0), np.full_like(x, 0.2)]))
closer = [{"type": "distance", "direction": "closer", "target": "table", "intensity": 1.0}]

for label, config in (("geometry-aware", EngineConfig()), ("point-based", EngineConfig(point_based=True))):
    result = reshape_once(path, scene, closer, config)
    clearance = scene.signed_distances(result.trajectory.positions)[:, 0]
    print(
        f"{label:>15}: lowest point {result.trajectory.positions[:, 2].min():.3f} m, "
        f"min clearance {clearance.min():+.3f} m, waypoints inside the table: {(clearance < 0).sum()}"
    )
