"""Property harness: every primitive x several poses x batch shapes, against independent oracles."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import ValidationError
from gelato.geometry import SHAPES, Pose, Primitive, Sphere

from .conftest import query_points
from .surface_sampling import sample_surface

EXACT = 1e-9


def test_closest_point_lies_on_the_surface(primitive: Primitive) -> None:
    rng = np.random.default_rng(10)
    q = primitive.closest_point(query_points(primitive, rng))
    assert np.abs(primitive.signed_distance(q)).max() <= EXACT


def test_closest_point_is_a_fixed_point(primitive: Primitive) -> None:
    rng = np.random.default_rng(11)
    q = primitive.closest_point(query_points(primitive, rng))
    np.testing.assert_allclose(primitive.closest_point(q), q, atol=EXACT, rtol=0)


def test_distance_is_the_length_to_the_closest_point(primitive: Primitive) -> None:
    rng = np.random.default_rng(12)
    p = query_points(primitive, rng)
    res = primitive.query(p)
    np.testing.assert_allclose(
        np.linalg.norm(p - res.closest_point, axis=1), np.abs(res.signed_distance), atol=EXACT, rtol=0
    )


def test_no_sampled_surface_point_is_nearer(primitive: Primitive) -> None:
    rng = np.random.default_rng(13)
    p = query_points(primitive, rng, n=300)
    surface = sample_surface(primitive, 4000, rng)
    d_gelato = np.abs(primitive.signed_distance(p))
    d_samples = np.linalg.norm(p[:, None, :] - surface[None, :, :], axis=2).min(axis=1)
    assert np.all(d_gelato <= d_samples + EXACT)
    # and the samples are dense enough that the bound is tight (the oracle can fail)
    assert np.median(d_samples - d_gelato) < 0.02


def test_sign_agrees_with_containment(primitive: Primitive) -> None:
    rng = np.random.default_rng(14)
    p = query_points(primitive, rng)
    sd = primitive.signed_distance(p)
    inside = primitive.contains(p)
    if primitive.solid:
        assert np.array_equal(inside, sd <= 0)
        assert inside.any() and (~inside).any()
    else:
        assert not inside.any() and np.all(sd >= 0)


def test_normals_are_unit_and_outward(primitive: Primitive) -> None:
    rng = np.random.default_rng(15)
    p = query_points(primitive, rng)
    q, n, sd = primitive.query(p)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    away = np.abs(sd) > 1e-6
    direction = (p - q)[away] / sd[away, None]  # unit vector pointing outward at q
    np.testing.assert_allclose(n[away], direction, atol=1e-9)


@pytest.mark.parametrize("batch", [(), (1,), (7,), (2, 5), (3, 1, 4), (0,)])
def test_batch_shapes(primitive: Primitive, batch: tuple[int, ...]) -> None:
    rng = np.random.default_rng(16)
    p = rng.uniform(-1, 1, (*batch, 3))
    q, n, sd = primitive.query(p)
    assert q.shape == (*batch, 3) and n.shape == (*batch, 3) and sd.shape == batch
    flat = primitive.query(p.reshape(-1, 3))
    np.testing.assert_array_equal(q.reshape(-1, 3), flat.closest_point)
    np.testing.assert_array_equal(primitive.signed_distance(p).reshape(-1), flat.signed_distance)


def test_large_batches_take_the_parallel_path_with_the_same_answers(primitive: Primitive) -> None:
    rng = np.random.default_rng(17)
    p = query_points(primitive, rng, n=30_000)
    big = primitive.query(p)
    small = [primitive.query(chunk) for chunk in np.array_split(p, 10)]
    np.testing.assert_array_equal(big.closest_point, np.vstack([s.closest_point for s in small]))
    np.testing.assert_array_equal(big.signed_distance, np.concatenate([s.signed_distance for s in small]))


def test_rigid_motion_equivariance(shape_name: str) -> None:
    from .conftest import FACTORIES, random_pose

    rng = np.random.default_rng(18)
    pose = random_pose(rng)
    at_origin = FACTORIES[shape_name](Pose())
    moved = FACTORIES[shape_name](pose)
    p_local = rng.uniform(-0.5, 0.5, (200, 3))
    p_world = pose.world_from_local(p_local)
    np.testing.assert_allclose(moved.signed_distance(p_world), at_origin.signed_distance(p_local), atol=1e-12)
    np.testing.assert_allclose(
        moved.closest_point(p_world), pose.world_from_local(at_origin.closest_point(p_local)), atol=1e-12
    )


def test_rejects_non_finite_points() -> None:
    with pytest.raises(ValidationError, match="finite"):
        Sphere(radius=1.0).signed_distance([[0.0, np.nan, 0.0]])
    with pytest.raises(ValidationError, match=r"\(\.\.\., 3\)"):
        Sphere(radius=1.0).signed_distance([[0.0, 1.0]])


def test_shape_table_lists_every_primitive() -> None:
    assert set(SHAPES) == {"sphere", "cuboid", "cylinder", "cone", "capsule", "plane"}
    for name, cls in SHAPES.items():
        assert cls.shape == name
