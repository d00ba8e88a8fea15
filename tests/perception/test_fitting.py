"""Primitive fitting: one-sided views, contact with the support, automatic shape choice."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.geometry import Capsule, Cone, Cuboid, Cylinder, Pose, Primitive, Sphere  # noqa: E402
from gelato.perception.clouds import Cloud  # noqa: E402
from gelato.perception.compare import compare_scenes  # noqa: E402
from gelato.perception.fitting import FittingConfig, fit_best, fit_shape, rotation_from_rotvec  # noqa: E402
from gelato.perception.obb import OrientedBox  # noqa: E402
from gelato.perception.segmentation import SupportPlane  # noqa: E402
from gelato.scene import Scene, SceneObject  # noqa: E402

from .surface import visible_surface_points  # noqa: E402

TABLE = SupportPlane(
    np.array([0.0, 0.0, 1.0]), 0.0, OrientedBox(np.zeros(3), np.eye(3), np.array([2, 2, 0.0])), Cloud.empty()
)
#: a camera on the +x side, 45 degrees up, looking at the object
ONE_SIDE = [np.array([-1.0, 0.0, -1.0])]
TWO_SIDES = [np.array([-1.0, 0.2, -1.0]), np.array([1.0, -0.2, -1.0])]


def _yaw(deg: float) -> np.ndarray:
    h = np.radians(deg) / 2
    return np.array([0.0, 0.0, np.sin(h), np.cos(h)])


def resting(shape: str, rng: np.random.Generator) -> Primitive:
    r, h = rng.uniform(0.03, 0.06), rng.uniform(0.06, 0.16)
    xy = rng.uniform(-0.2, 0.2, 2)
    if shape == "sphere":
        return Sphere(radius=r, pose=Pose(position=np.array([*xy, r])))
    if shape == "cuboid":
        size = rng.uniform(0.04, 0.14, 3)
        return Cuboid(
            size=tuple(size),
            pose=Pose(position=np.array([*xy, size[2] / 2]), quaternion_xyzw=_yaw(rng.uniform(5, 85))),
        )
    cls = {"cylinder": Cylinder, "cone": Cone, "capsule": Capsule}[shape]
    total = h + 2 * r if shape == "capsule" else h
    return cls(radius=r, height=h, pose=Pose(position=np.array([*xy, total / 2])))


def _error(true: Primitive, est: Primitive) -> tuple[float, float]:
    cmp = compare_scenes(
        Scene((SceneObject("a", true),)), Scene((SceneObject("b", est),)), max_center_distance_m=1
    )
    (m,) = cmp.matches
    return m.center_error_m, m.size_error_m


@pytest.mark.parametrize("shape", ["sphere", "cylinder", "cone", "cuboid", "capsule"])
@pytest.mark.parametrize("seed", [0, 1])
def test_one_sided_view_of_a_resting_object_is_recovered(shape: str, seed: int) -> None:
    """Seen from one camera only, the signed-distance fit with contact recovers centre and size."""
    rng = np.random.default_rng(seed)
    true = resting(shape, rng)
    points = visible_surface_points(true, ONE_SIDE, 1500, rng, noise_m=0.001, min_z=0.008)
    fit = fit_shape(points, shape, TABLE, rng=rng)
    assert fit.resting and fit.primitive.shape == shape
    center_error, size_error = _error(true, fit.primitive)
    assert center_error < 0.004 and size_error < 0.004, (center_error, size_error)
    assert fit.rms_m < 0.002


@pytest.mark.parametrize("shape", ["sphere", "cylinder"])
def test_bounding_box_alone_is_biased_by_one_sided_views(shape: str) -> None:
    """The baseline (primitive read off the box of the seen points) misses the hidden half."""
    rng = np.random.default_rng(3)
    true = resting(shape, rng)
    points = visible_surface_points(true, ONE_SIDE, 1500, rng, noise_m=0.001, min_z=0.008)
    obb_only = fit_shape(points, shape, None, FittingConfig(refine=False), rng=rng)
    refined = fit_shape(points, shape, TABLE, rng=rng)
    assert _error(true, obb_only.primitive)[0] > 0.008
    assert _error(true, refined.primitive)[0] < 0.3 * _error(true, obb_only.primitive)[0]


@pytest.mark.parametrize("shape", ["sphere", "cylinder", "cone", "cuboid"])
@pytest.mark.parametrize("seed", [4, 5, 6])
def test_automatic_choice_finds_the_true_shape(shape: str, seed: int) -> None:
    rng = np.random.default_rng(seed)
    true = resting(shape, rng)
    points = visible_surface_points(true, TWO_SIDES, 1500, rng, noise_m=0.0015, min_z=0.008)
    best, fits = fit_best(points, TABLE, rng=rng)
    assert best.primitive.shape == shape, {k: round(f.score * 1000, 3) for k, f in fits.items()}


def test_free_object_without_support_is_fitted_in_any_orientation() -> None:
    rng = np.random.default_rng(7)
    q = rng.normal(size=4)
    true = Cylinder(
        radius=0.04,
        height=0.15,
        pose=Pose(position=np.array([0.1, 0.2, 0.5]), quaternion_xyzw=q / np.linalg.norm(q)),
    )
    points = visible_surface_points(true, TWO_SIDES, 2000, rng, noise_m=0.0005)
    fit = fit_shape(points, "cylinder", None, rng=rng)
    assert not fit.resting
    center_error, size_error = _error(true, fit.primitive)
    assert center_error < 0.004 and size_error < 0.004
    axis_cos = abs(fit.primitive.pose.R_world_local[:, 2] @ true.pose.R_world_local[:, 2])
    assert axis_cos > np.cos(np.radians(3))


def test_upright_axial_fits_have_the_identity_orientation() -> None:
    rng = np.random.default_rng(8)
    true = resting("cylinder", rng)
    points = visible_surface_points(true, TWO_SIDES, 1500, rng, noise_m=0.001, min_z=0.008)
    q = fit_shape(points, "cylinder", TABLE, rng=rng).primitive.pose.quaternion_xyzw
    assert abs(q[3]) > np.cos(np.radians(2) / 2)


def test_rotation_from_rotvec_matches_scipy() -> None:
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(9)
    for omega in [*rng.normal(size=(5, 3)), np.zeros(3), np.array([1e-13, 0, 0])]:
        np.testing.assert_allclose(
            rotation_from_rotvec(omega), Rotation.from_rotvec(omega).as_matrix(), atol=1e-12
        )


def test_too_few_points_or_unknown_shape_is_a_clear_error() -> None:
    from gelato.errors import InputError

    with pytest.raises(InputError, match="at least 10 points"):
        fit_shape(np.zeros((3, 3)), "sphere")
    with pytest.raises(InputError, match="fittable shapes: sphere"):
        fit_shape(np.zeros((30, 3)), "torus")
