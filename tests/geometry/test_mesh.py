"""Tessellation: vertices on the surface, closed meshes, outward winding."""

from __future__ import annotations

import numpy as np

from gelato.geometry import Primitive
from gelato.geometry.mesh import tessellate, tessellation_error


def test_vertices_lie_on_the_surface(primitive: Primitive) -> None:
    verts, tris = tessellate(primitive, 32)
    assert tris.min() >= 0 and tris.max() < len(verts)
    assert np.abs(primitive.signed_distance(verts)).max() < 1e-9


def test_solid_meshes_are_closed_and_outward(primitive: Primitive) -> None:
    if not primitive.solid or primitive.shape == "plane":
        return
    verts, tris = tessellate(primitive, 32)
    edges = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)  # every edge shared by exactly two triangles
    a, b, c = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    # divergence theorem: the signed volume is positive for outward winding
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
    assert volume > 0


def test_error_bound_shrinks_with_resolution(primitive: Primitive) -> None:
    assert tessellation_error(primitive, 64) <= tessellation_error(primitive, 16)
