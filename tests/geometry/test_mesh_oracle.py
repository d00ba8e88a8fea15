"""gelato's exact distances against Open3D's on a fine tessellation, within the tessellation error."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.geometry import Primitive
from gelato.geometry.mesh import tessellate, tessellation_error

from .conftest import FACTORIES, POSES, query_points

o3d = pytest.importorskip("open3d")

SEGMENTS = 96
FLOAT32 = 2e-6  # Open3D computes in single precision


def _raycasting_scene(prim: Primitive):
    verts, tris = tessellate(prim, SEGMENTS)
    mesh = o3d.t.geometry.TriangleMesh(
        o3d.core.Tensor(verts.astype(np.float32)), o3d.core.Tensor(tris.astype(np.int32))
    )
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(mesh)
    return scene


def test_signed_distance_matches_the_mesh(primitive: Primitive) -> None:
    if primitive.shape == "plane" and primitive.size is None:  # type: ignore[attr-defined]
        pytest.skip("an infinite plane has no finite mesh")
    rng = np.random.default_rng(20)
    p = query_points(primitive, rng, n=2000)
    scene = _raycasting_scene(primitive)
    tensor = o3d.core.Tensor(p.astype(np.float32))
    if primitive.solid:
        d_mesh = scene.compute_signed_distance(tensor).numpy()
    else:
        d_mesh = scene.compute_distance(tensor).numpy()
    bound = tessellation_error(primitive, SEGMENTS) + FLOAT32 * (1 + np.abs(p).max())
    assert np.abs(primitive.signed_distance(p) - d_mesh).max() <= bound


FLAT = (
    [("cuboid", i) for i in range(len(POSES))]
    + [("cube", i) for i in range(len(POSES))]
    + [("plane", i) for i in range(len(POSES))]
)


@pytest.mark.parametrize(("shape", "pose_index"), FLAT, ids=[f"{s}-pose{i}" for s, i in FLAT])
def test_closest_points_match_the_mesh_on_flat_shapes(shape: str, pose_index: int) -> None:
    # only flat shapes have an exact mesh, so only they can be compared point for point
    primitive = FACTORIES[shape](POSES[pose_index])
    rng = np.random.default_rng(21)
    p = query_points(primitive, rng, n=2000)
    scene = _raycasting_scene(primitive)
    q_mesh = scene.compute_closest_points(o3d.core.Tensor(p.astype(np.float32)))["points"].numpy()
    q = primitive.closest_point(p)
    # inside points of a solid: Open3D also answers the nearest surface point
    assert np.abs(q - q_mesh).max() <= 1e-4  # Open3D works in float32 near edges
