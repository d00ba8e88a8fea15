"""Line intervals through every primitive agree with dense sampling of its signed distance."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.agents import line_interval
from gelato.errors import ValidationError
from gelato.geometry import Capsule, Cone, Cuboid, Cylinder, Plane, Pose, Primitive, Sphere

SHAPES = {
    "sphere": Sphere(radius=0.11),
    "cuboid": Cuboid(size=(0.3, 0.12, 0.05)),
    "cylinder": Cylinder(radius=0.08, height=0.2),
    "cone": Cone(radius=0.07, height=0.25),
    "wide_cone": Cone(radius=0.3, height=0.05),
    "capsule": Capsule(radius=0.04, height=0.2),
}
STEP_M = 2e-4


def _pose(seed: int) -> Pose:
    if seed == 0:
        return Pose()
    rng = np.random.default_rng(seed)
    q = rng.normal(size=4)
    return Pose(position=rng.uniform(-1.0, 1.0, 3), quaternion_xyzw=q / np.linalg.norm(q))


def _brute_force(prim: Primitive, point: np.ndarray, u: np.ndarray) -> tuple[bool, float, float]:
    t = np.arange(-2.0, 2.0, STEP_M)
    inside = prim.signed_distance(point + t[:, None] * u) <= 0.0
    if not inside.any():
        return False, np.nan, np.nan
    return True, float(t[inside][0]), float(t[inside][-1])


@pytest.mark.parametrize("name", list(SHAPES))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_interval_matches_dense_sampling(name: str, seed: int) -> None:
    pose = _pose(seed)
    prim = SHAPES[name].with_pose(pose)
    rng = np.random.default_rng(100 + seed)
    u = rng.normal(size=3) if seed == 2 else np.array([0.0, 0.0, 1.0])
    u /= np.linalg.norm(u)
    # points near the primitive, so that about half of the lines hit it
    points = pose.position + rng.uniform(-0.25, 0.25, (60, 3))
    got = line_interval(prim, points, u)
    assert got.hit.shape == got.t_enter.shape == (60,)
    for i, p in enumerate(points):
        hit, t0, t1 = _brute_force(prim, p, u)
        if hit and t1 - t0 > 4 * STEP_M:  # lines that graze the surface may be missed by either
            assert got.hit[i], (i, t0, t1)
            assert got.t_enter[i] == pytest.approx(t0, abs=STEP_M)
            assert got.t_exit[i] == pytest.approx(t1, abs=STEP_M)
        elif not hit:
            assert not got.hit[i]
    assert np.all(got.t_enter[got.hit] <= got.t_exit[got.hit])
    assert np.all(np.isnan(got.t_enter[~got.hit]))


@pytest.mark.parametrize("name", list(SHAPES))
def test_interval_ends_lie_on_the_surface(name: str) -> None:
    prim = SHAPES[name].with_pose(_pose(3))
    rng = np.random.default_rng(5)
    points = prim.position + rng.uniform(-0.2, 0.2, (200, 3))
    u = np.array([0.0, 0.0, 1.0])
    got = line_interval(prim, points, u)
    hit = got.hit
    assert hit.sum() > 10
    for t in (got.t_enter[hit], got.t_exit[hit]):
        ends = points[hit] + t[:, None] * u
        np.testing.assert_allclose(prim.signed_distance(ends), 0.0, atol=1e-9)


def test_upright_cylinder_top_and_footprint() -> None:
    mug = Cylinder(radius=0.05, height=0.1, pose=Pose(position=np.array([0.2, 0.0, 0.05])))
    points = np.array([[0.2, 0.0, 0.5], [0.24, 0.0, -0.3], [0.26, 0.0, 0.5], [0.2, 0.0, 0.05]])
    got = line_interval(mug, points, [0.0, 0.0, 2.0])  # direction need not be unit length
    np.testing.assert_array_equal(got.hit, [True, True, False, True])
    np.testing.assert_allclose(got.t_exit[[0, 1, 3]], [0.1 - 0.5, 0.1 + 0.3, 0.05])
    np.testing.assert_allclose(got.t_enter[[0, 1, 3]], [-0.5, 0.3, -0.05])


def test_planes() -> None:
    mat = Plane(size=(0.4, 0.2), pose=Pose(position=np.array([0.0, 0.0, 0.7])))
    got = line_interval(mat, [[0.1, 0.05, 1.0], [0.3, 0.0, 1.0]], [0, 0, 1])
    np.testing.assert_array_equal(got.hit, [True, False])
    assert got.t_enter[0] == pytest.approx(-0.3) and got.t_exit[0] == pytest.approx(-0.3)
    floor = Plane(pose=Pose(position=np.array([0.0, 0.0, 0.1])))
    got = line_interval(floor, [[5.0, -3.0, 1.0], [0.0, 0.0, -2.0]], [0, 0, 1])
    assert got.hit.all()
    np.testing.assert_allclose(got.t_exit, [-0.9, 2.1])
    assert np.all(got.t_enter < -2.0)  # the half-space below is cut far away


def test_empty_input_and_unknown_shape() -> None:
    assert line_interval(SHAPES["sphere"], np.zeros((0, 3)), [0, 0, 1]).hit.shape == (0,)

    class Blob(Sphere):
        pass

    with pytest.raises(ValidationError, match="Sphere"):
        line_interval(Blob(radius=0.1), np.zeros((1, 3)), [0, 0, 1])
