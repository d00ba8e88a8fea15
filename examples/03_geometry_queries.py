"""03 — Exact, batched closest points and signed distances on the primitives and a whole scene."""

from __future__ import annotations

import numpy as np

from gelato.geometry import Cone, Cuboid, Pose
from gelato.scene import Scene, SceneObject

table = Cuboid.from_center_size(center=[0.0, 0.3, 0.73], size=[1.2, 0.8, 0.04], name="table")
cone = Cone(radius=0.05, height=0.2, pose=Pose(position=np.array([0.3, 0.3, 0.85])), name="cone")

points = np.array([[0.0, 0.3, 1.0], [0.3, 0.3, 0.9], [2.0, 0.3, 0.73]])
print("closest points on the table:\n", table.closest_point(points))
print("signed distances to the cone (negative inside):", cone.signed_distance(points))

scene = Scene((SceneObject("table", table), SceneObject("cone", cone)))
closest, normals, distances = scene.query(points)  # (N, M, 3), (N, M, 3), (N, M)
nearest, clearance = scene.nearest_object(points)
for p, i, d in zip(points, nearest, clearance, strict=True):
    print(f"{p} is nearest to {scene.objects[i].name!r} at {d:.3f} m")
