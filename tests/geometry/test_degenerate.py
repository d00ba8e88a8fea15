"""Exact known answers at the degenerate points: centres, axes, apexes, edges, corners, faces, caps."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import ValidationError
from gelato.geometry import Capsule, Cone, Cuboid, Cylinder, Plane, Pose, Sphere


def one(prim, point):
    q, n, sd = prim.query(np.asarray(point, dtype=float))
    return q, n, float(sd)


def test_sphere_centre_is_deterministic_and_finite() -> None:
    q, n, sd = one(Sphere(radius=0.5), [0, 0, 0])
    np.testing.assert_array_equal(q, [0.5, 0, 0])
    np.testing.assert_array_equal(n, [1, 0, 0])
    assert sd == -0.5


@pytest.mark.parametrize("z", [0.0, 0.05, -0.05])
def test_cylinder_axis_picks_local_x(z: float) -> None:
    cyl = Cylinder(radius=0.1, height=0.4)
    q, n, sd = one(cyl, [0, 0, z])
    np.testing.assert_allclose(q, [0.1, 0, z])
    np.testing.assert_allclose(n, [1, 0, 0])
    assert sd == pytest.approx(-0.1)


def test_cylinder_inside_near_a_cap_answers_the_cap() -> None:
    # the classic bug answers the side here; the cap is 0.001 m away, the side 0.09 m
    cyl = Cylinder(radius=0.1, height=0.2)
    q, n, sd = one(cyl, [0.01, 0.0, 0.099])
    np.testing.assert_allclose(q, [0.01, 0, 0.1])
    np.testing.assert_allclose(n, [0, 0, 1])
    assert sd == pytest.approx(-0.001)
    q, n, sd = one(cyl, [0.0, 0.0, -0.0995])
    np.testing.assert_allclose(q, [0, 0, -0.1])
    np.testing.assert_allclose(n, [0, 0, -1])


def test_cylinder_rim_from_outside() -> None:
    q, n, sd = one(Cylinder(radius=0.1, height=0.2), [0.2, 0, 0.2])
    np.testing.assert_allclose(q, [0.1, 0, 0.1])
    np.testing.assert_allclose(n, np.array([1, 0, 1]) / np.sqrt(2))
    assert sd == pytest.approx(np.sqrt(2) * 0.1)


def test_cone_apex_and_above() -> None:
    cone = Cone(radius=0.1, height=0.2)
    q, n, sd = one(cone, [0, 0, 0.1])
    np.testing.assert_allclose(q, [0, 0, 0.1])
    assert sd == 0.0 and np.isfinite(n).all() and np.linalg.norm(n) == pytest.approx(1)
    q, n, sd = one(cone, [0, 0, 0.3])
    np.testing.assert_allclose(q, [0, 0, 0.1])
    np.testing.assert_allclose(n, [0, 0, 1])
    assert sd == pytest.approx(0.2)


def test_cone_below_base_and_at_centre() -> None:
    cone = Cone(radius=0.1, height=0.2)
    q, n, sd = one(cone, [0.02, 0, -0.3])
    np.testing.assert_allclose(q, [0.02, 0, -0.1])
    np.testing.assert_allclose(n, [0, 0, -1])
    assert sd == pytest.approx(0.2)
    # inside on the axis near the base: the base is nearer than the slant
    q, n, sd = one(cone, [0, 0, -0.09])
    np.testing.assert_allclose(q, [0, 0, -0.1])
    assert sd == pytest.approx(-0.01)
    # the slant's distance from the centre: |(0 - R) * 2h + (0 + h/2... )| in closed form
    R, H = 0.1, 0.2
    slant = (R * H / 2) / np.hypot(R, H)
    q, n, sd = one(cone, [0, 0, 0])
    assert sd == pytest.approx(-min(H / 2, slant))


def test_cuboid_faces_edges_corners() -> None:
    box = Cuboid(size=(0.2, 0.4, 0.6))
    # exactly on a face
    q, n, sd = one(box, [0.1, 0.05, 0.0])
    np.testing.assert_array_equal(q, [0.1, 0.05, 0.0])
    np.testing.assert_array_equal(n, [1, 0, 0])
    assert sd == 0.0
    # exactly on an edge: deterministic (x face first)
    q, n, sd = one(box, [0.1, 0.2, 0.0])
    np.testing.assert_array_equal(q, [0.1, 0.2, 0.0])
    np.testing.assert_array_equal(n, [1, 0, 0])
    # exactly on a corner
    q, n, sd = one(box, [-0.1, -0.2, -0.3])
    np.testing.assert_array_equal(q, [-0.1, -0.2, -0.3])
    np.testing.assert_array_equal(n, [-1, 0, 0])
    # outside a corner
    q, n, sd = one(box, [0.2, 0.3, 0.4])
    np.testing.assert_allclose(q, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(n, np.ones(3) / np.sqrt(3))
    assert sd == pytest.approx(np.sqrt(3) * 0.1)
    # the centre of a cube: equal gaps, x face first, + side
    q, n, sd = one(Cuboid(size=(1, 1, 1)), [0, 0, 0])
    np.testing.assert_array_equal(q, [0.5, 0, 0])
    np.testing.assert_array_equal(n, [1, 0, 0])
    assert sd == -0.5


def test_capsule_segment_points() -> None:
    cap = Capsule(radius=0.05, height=0.2)
    q, n, sd = one(cap, [0, 0, 0.1])
    np.testing.assert_allclose(q, [0.05, 0, 0.1])
    assert sd == pytest.approx(-0.05)
    q, n, sd = one(cap, [0, 0, 0.3])
    np.testing.assert_allclose(q, [0, 0, 0.15])
    np.testing.assert_allclose(n, [0, 0, 1])


def test_planes() -> None:
    mat = Plane(size=(1.0, 0.5))
    q, n, sd = one(mat, [0.2, 0.1, -0.3])
    np.testing.assert_allclose(q, [0.2, 0.1, 0])
    np.testing.assert_allclose(n, [0, 0, -1])
    assert sd == pytest.approx(0.3)  # a thin surface: never negative
    q, n, sd = one(mat, [0.2, 0.1, 0.0])
    assert sd == 0.0 and n.tolist() == [0, 0, 1]
    floor = Plane()
    q, n, sd = one(floor, [3.0, -2.0, -0.25])
    np.testing.assert_allclose(q, [3, -2, 0])
    assert sd == -0.25 and floor.contains([3.0, -2.0, -0.25])


def test_rotated_pose_is_applied() -> None:
    # a 0.2 m cylinder lying along world x (90 degrees about y)
    s = np.sqrt(0.5)
    cyl = Cylinder(
        radius=0.05,
        height=0.2,
        pose=Pose(position=np.array([1.0, 0, 0]), quaternion_xyzw=np.array([0, s, 0, s])),
    )
    assert float(cyl.signed_distance([1.3, 0, 0])) == pytest.approx(0.2)
    assert float(cyl.signed_distance([1.0, 0, 0.3])) == pytest.approx(0.25)


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: Sphere(radius=-1.0, name="ball"), "radius"),
        (lambda: Sphere(radius=float("nan"), name="ball"), "radius"),
        (lambda: Cuboid(size=(0.1, 0.0, 0.1), name="box"), "size along y"),
        (lambda: Cuboid(size=(0.1, 0.1), name="box"), "size"),  # type: ignore[arg-type]
        (lambda: Cylinder(radius=0.1, height=0.0, name="mug"), "height"),
        (lambda: Cone(radius=0.0, height=0.1, name="cone"), "radius"),
        (lambda: Capsule(radius=0.1, height=-2.0, name="bottle"), "height"),
        (lambda: Plane(size=(1.0, -1.0), name="mat"), "size along y"),
    ],
)
def test_invalid_parameters_name_the_object_and_field(make, field: str) -> None:
    with pytest.raises(ValidationError) as info:
        make()
    assert field in str(info.value)
    assert "'" in str(info.value)  # the object's name is quoted in the message


@pytest.mark.parametrize("q", [[0, 0, 0, 2.0], [0, 0, 0, 0], [np.nan, 0, 0, 1], [0, 0, 1]])
def test_invalid_quaternions(q) -> None:
    with pytest.raises(ValidationError, match="quaternion_xyzw"):
        Pose(quaternion_xyzw=np.asarray(q, dtype=float))


def test_rounded_quaternion_is_accepted_and_normalised() -> None:
    pose = Pose(quaternion_xyzw=np.array([0, 0, 0.7071, 0.7071]))
    assert np.linalg.norm(pose.quaternion_xyzw) == pytest.approx(1.0, abs=1e-15)
    R = pose.R_world_local
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)


def test_pose_matrix_round_trip() -> None:
    rng = np.random.default_rng(3)
    q = rng.normal(size=4)
    pose = Pose(position=np.array([0.1, 0.2, 0.3]), quaternion_xyzw=q / np.linalg.norm(q))
    again = Pose.from_matrix(pose.as_matrix())
    np.testing.assert_allclose(again.as_matrix(), pose.as_matrix(), atol=1e-12)


def test_cone_kernel_without_the_precomputed_slant_gives_the_same_answers() -> None:
    from gelato.geometry import kernels

    cone = Cone(radius=0.07, height=0.25)
    a, b, c = cone.kernel_params
    rng = np.random.default_rng(5)
    for x, y, z in rng.uniform(-0.3, 0.3, (200, 3)):
        with_c = kernels.local_query(kernels.CODE_CONE, a, b, c, x, y, z)
        without = kernels.local_query(kernels.CODE_CONE, a, b, 0.0, x, y, z)
        np.testing.assert_allclose(with_c, without, rtol=0, atol=1e-15)
