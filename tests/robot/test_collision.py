"""The whole arm's clearance: the collision model, the sweep between waypoints, collision-aware IK.

The oracles share nothing with the code under test where they can: gelato's own primitives (numba
kernels) against coal's shapes, pinocchio's forward kinematics against the batched numpy chain, the
URDF's STL meshes read by trimesh against coal's convex hulls, and dense sampling of a motion against
the bisection's bound.
"""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import InputError
from gelato.geometry import Pose
from gelato.geometry.primitives import Capsule, Cone, Cuboid, Cylinder, Plane, Sphere
from gelato.robot import load_robot, plan_path, solve_path
from gelato.robot.arm_geometry import arm_geometry
from gelato.robot.collision import ArmCollision, CollisionConfig, _coal_primitive
from gelato.scene import scene_from_dict

coal = pytest.importorskip("coal")
pin = pytest.importorskip("pinocchio")

TABLE = {"name": "table", "shape": "cuboid", "position": [0.5, 0.0, -0.02], "size": [1.2, 1.2, 0.04]}


def _scene(*objects: dict) -> object:
    return scene_from_dict({"objects": [TABLE, *objects]})


def _line(n: int, z: float, y: float = 0.0) -> np.ndarray:
    return np.column_stack([np.linspace(0.3, 0.65, n), np.full(n, y), np.full(n, z)])


def _quaternion(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


@pytest.mark.parametrize("kind", ["sphere", "cuboid", "cylinder", "cone", "capsule", "plane", "rectangle"])
def test_coal_shapes_are_gelato_primitives(kind: str) -> None:
    """coal's distance from a point to the mapped shape equals gelato's exact signed distance outside."""
    rng = np.random.default_rng(7)
    pose = Pose(position=rng.normal(size=3) * 0.1, quaternion_xyzw=_quaternion(rng))
    primitive = {
        "sphere": Sphere(radius=0.1, pose=pose),
        "cuboid": Cuboid(size=(0.1, 0.2, 0.3), pose=pose),
        "cylinder": Cylinder(radius=0.05, height=0.3, pose=pose),
        "cone": Cone(radius=0.1, height=0.3, pose=pose),
        "capsule": Capsule(radius=0.05, height=0.3, pose=pose),
        "plane": Plane(pose=pose),
        "rectangle": Plane(size=(0.3, 0.2), pose=pose),
    }[kind]
    solid, tf = _coal_primitive(coal, primitive)
    points = rng.normal(size=(200, 3)) * 0.3
    ours = primitive.signed_distance(points)
    req, res, dot = coal.DistanceRequest(), coal.DistanceResult(), coal.Sphere(1e-9)
    theirs = []
    for p in points:
        res.clear()
        theirs.append(coal.distance(dot, coal.Transform3s(np.eye(3), p), solid, tf, req, res))
    outside = ours > 0
    tolerance = 6e-5 if kind == "rectangle" else 2e-6  # the rectangle is a 0.1 mm thin box for coal
    np.testing.assert_allclose(np.array(theirs)[outside], ours[outside], atol=tolerance)
    if kind in ("sphere", "cuboid", "capsule", "plane"):  # coal's EPA is exact inside these too
        np.testing.assert_allclose(np.array(theirs)[~outside], ours[~outside], atol=1e-5)


def test_batched_chain_is_pinocchio() -> None:
    panda = load_robot("panda")
    geometry = arm_geometry("panda")
    rng = np.random.default_rng(3)
    q = rng.uniform(panda.limits.lower_rad, panda.limits.upper_rad, (20, 7))
    frames = geometry.joint_frames(q)
    data = panda.new_data()
    for i in range(len(q)):
        pin.forwardKinematics(panda._model, data, q[i])
        for j in range(1, 8):
            np.testing.assert_allclose(frames[i, j], data.oMi[j].homogeneous, atol=1e-12)


def test_spheres_cover_every_solid_and_bound_it_from_below() -> None:
    geometry = arm_geometry("panda")
    for k, shape in enumerate(geometry.shapes):
        mine = geometry.sphere_shape == k
        gaps = (
            np.linalg.norm(shape.vertices_joint[:, None] - geometry.sphere_centre_joint[mine][None], axis=2)
            - geometry.sphere_radius[mine]
        )
        assert (gaps.min(axis=1) <= 1e-9).all(), shape.name
    panda = load_robot("panda")
    scene = _scene({"name": "ball", "shape": "sphere", "position": [0.45, 0.05, 0.25], "radius": 0.06})
    collision = ArmCollision(panda, scene)
    q = solve_path(panda, _line(15, 0.2)).q_rad
    bounds = collision.sphere_bounds(collision.frames(q))
    frames = collision.frames(q)
    for i in range(len(q)):
        for p in range(len(collision.pair_a)):
            if bounds[i, p] < 0.2:
                assert bounds[i, p] <= collision.exact(frames[i], p)[0] + 1e-9


def test_exact_distance_agrees_with_the_urdf_meshes() -> None:
    """coal on the convex hull against trimesh's own reading of the STL mesh, placed by pinocchio."""
    trimesh = pytest.importorskip("trimesh")
    import importlib.metadata

    panda = load_robot("panda")
    urdf = next(
        f.locate()
        for f in importlib.metadata.files("example-robot-data") or []
        if str(f).endswith("panda_description/urdf/panda.urdf")
    )
    meshes = urdf.parent.parent / "meshes" / "collision"
    geometry = arm_geometry("panda")
    ball = Sphere(radius=0.05, pose=Pose(position=[0.5, 0.1, 0.2]))
    scene = scene_from_dict(
        {"objects": [{"name": "ball", "shape": "sphere", "position": [0.5, 0.1, 0.2], "radius": 0.05}]}
    )
    collision = ArmCollision(panda, scene, CollisionConfig(self_collision=False))
    q = solve_path(panda, _line(5, 0.15, y=0.05)).q_rad
    frames = collision.frames(q)
    compared = 0
    for p in range(len(collision.pair_a)):
        shape = geometry.shapes[collision.pair_a[p]]
        stl = meshes / f"{shape.link.removeprefix('panda_')}.stl"
        if not stl.is_file():
            continue  # the fingers are boxes in the URDF
        mesh = trimesh.load(stl, force="mesh")
        samples = np.concatenate([mesh.vertices, mesh.sample(3000, seed=1)])
        for i in range(len(q)):
            T = frames[i, shape.joint] @ shape.T_joint_shape
            d_hull = collision.exact(frames[i], p)[0]
            d_mesh = float(ball.signed_distance(samples @ T[:3, :3].T + T[:3, 3]).min())
            assert d_hull <= d_mesh + 1e-6  # the hull holds the mesh
            if d_mesh < 0.15:
                assert d_mesh - d_hull < 0.012, (shape.name, d_mesh, d_hull)
                compared += 1
    assert compared >= 5


def _dense_min(collision: ArmCollision, qa: np.ndarray, qb: np.ndarray, steps: int = 400) -> np.ndarray:
    qs = qa + np.linspace(0.0, 1.0, steps)[:, None] * (qb - qa)
    frames = collision.frames(qs)
    out = np.full(len(collision.pair_a), np.inf)
    for i in range(steps):
        for p in range(len(collision.pair_a)):
            if not collision.pair_self[p]:
                out[p] = min(out[p], collision.exact(frames[i], p)[0])
    return out


def test_a_contact_between_two_clear_waypoints_is_found() -> None:
    """Adversarial: both waypoints clear, the swing between them through a post. A check at the
    waypoints alone would pass it."""
    panda = load_robot("panda")
    qa = np.array([-0.7, -0.3, 0.0, -2.2, 0.0, 1.9, 0.8])
    qb = qa.copy()
    qb[0] = 0.7
    mid = qa.copy()
    mid[0] = 0.0
    tcp_mid = panda.fk(mid)[0]
    post = {
        "name": "post",
        "shape": "cylinder",
        "position": [tcp_mid[0], tcp_mid[1], tcp_mid[2] + 0.05],
        "radius": 0.02,
        "height": 0.1,
    }
    scene = scene_from_dict({"objects": [post]})
    collision = ArmCollision(panda, scene)
    result = collision.check(np.stack([qa, qb]))
    ends = result.waypoint_clearance_m[:, :, 0]
    assert (ends[np.isfinite(ends)] > 0.01).all()  # both waypoints clear...
    assert not result.collision_free  # ...the motion is not
    contact = result.contacts[0]
    assert contact.object == "post" and contact.waypoints == (0, 1)
    dense = _dense_min(collision, qa, qb)
    assert result.min_link_clearance_m <= dense.min() + 1e-9


def test_the_motion_bound_is_a_lower_bound_and_tight() -> None:
    panda = load_robot("panda")
    scene = _scene(
        {
            "name": "bottle",
            "shape": "cylinder",
            "position": [0.5, 0.12, 0.12],
            "radius": 0.035,
            "height": 0.24,
        }
    )
    collision = ArmCollision(panda, scene, CollisionConfig(self_collision=False))
    q = solve_path(panda, _line(6, 0.12, y=0.02)).q_rad
    result = collision.check(q)
    dense = np.full(len(collision.pair_a), np.inf)
    for a in range(len(q) - 1):
        dense = np.minimum(dense, _dense_min(collision, q[a], q[a + 1], 120))
    per_link = np.full(result.motion_clearance_m.shape, np.inf)
    np.minimum.at(per_link, (collision.pair_row, collision.pair_col), dense)
    reported = result.motion_clearance_m
    clear = reported >= 0.01
    assert clear.any() and (~clear).any()
    # "clear" is certified: a lower bound of the sampled truth (refined only until it certifies)
    assert (reported[clear] <= per_link[clear] + 1e-9).all()
    # a contact is a contact for the dense samples too: bounded below, and its measured depth near theirs
    assert (per_link[~clear] < 0.01).all()
    assert (reported[~clear] <= per_link[~clear] + 1e-9).all()
    measured = result.measured_clearance_m
    assert (np.abs(per_link[~clear] - measured[~clear]) <= 0.01).all()


def test_clear_high_path_and_colliding_low_path() -> None:
    panda = load_robot("panda")
    bottle = {
        "name": "bottle",
        "shape": "cylinder",
        "position": [0.5, 0.1, 0.12],
        "radius": 0.035,
        "height": 0.24,
    }
    scene = _scene(bottle)
    high = np.column_stack([_line(30, 0.45), np.full(30, 0.1)])
    low = np.column_stack([_line(30, 0.08, y=0.02), np.full(30, 0.1)])
    clear = plan_path(panda, high, scene=scene)
    assert clear.collision is not None and clear.collision.collision_free and clear.success
    report = clear.report()
    assert report["collision_free"] is True and report["contacts"] == []
    assert report["min_link_clearance_m"] > 0.01
    hit = plan_path(panda, low, scene=scene)
    assert hit.reachable and not hit.collision_free and not hit.success
    contact = hit.report()["contacts"][0]
    assert set(contact) == {"link", "object", "waypoints", "clearance_m"}
    assert contact["object"] == "bottle" and contact["clearance_m"] < 0.01 and contact["waypoints"]
    assert "bottle" in hit.sentence()


def test_the_table_under_the_base_is_its_mount_not_a_contact() -> None:
    panda = load_robot("panda")
    scene = _scene()
    result = ArmCollision(panda, scene).check(solve_path(panda, _line(10, 0.3)).q_rad)
    assert result.collision_free and "panda_link0" not in result.links


@pytest.mark.parametrize(
    ("obj", "words"),
    [
        (
            {"name": "crate", "shape": "cuboid", "position": [0.0, 0.0, 0.0], "size": [0.6, 0.6, 0.6]},
            "contains",
        ),
        (
            {"name": "slab", "shape": "cuboid", "position": [0.25, 0.0, 0.1], "size": [0.6, 1.0, 0.25]},
            "inside",
        ),
    ],
)
def test_a_base_inside_an_object_is_bad_input(obj: dict, words: str) -> None:
    panda = load_robot("panda")
    with pytest.raises(InputError, match=words):
        ArmCollision(panda, scene_from_dict({"objects": [obj]})).validate_base()
    with pytest.raises(InputError):
        plan_path(
            panda,
            np.column_stack([_line(5, 0.3), np.full(5, 0.1)]),
            scene=scene_from_dict({"objects": [obj]}),
        )


def test_collision_aware_ik_swings_the_elbow_away() -> None:
    """A ball touching the elbow of the plain IK's arm: the redundancy moves the elbow off it while the
    TCP still follows the path."""
    panda = load_robot("panda")
    path = _line(20, 0.35)
    plain = solve_path(panda, path)
    frames = arm_geometry("panda").joint_frames(plain.q_rad)
    elbow = frames[10, 4, :3, 3]  # joint 4's origin, the elbow
    ball = {
        "name": "ball",
        "shape": "sphere",
        "position": (elbow + np.array([0.0, 0.0, 0.09])).tolist(),
        "radius": 0.04,
    }
    scene = scene_from_dict({"objects": [ball]})
    collision = ArmCollision(panda, scene)
    before = collision.check(plain.q_rad)
    assert not before.collision_free
    aware = solve_path(panda, path, collision=collision)
    after = collision.check(aware.q_rad)
    assert aware.all_reached and aware.max_joint_step_rad <= 0.5 + 1e-9
    assert after.collision_free, after.sentence()
    tcp = panda.fk(aware.q_rad)[0]
    assert np.abs(tcp - path).max() < 1e-3


def test_distance_gradients_match_finite_differences() -> None:
    """Along the joints that turn about vertical axes (1, 3, 5, 7 pointing down) the nearest features of a
    hull and a cylinder side stay unique, so the distance is differentiable there; compare to central
    differences of the exact distance."""
    panda = load_robot("panda")
    scene = _scene(
        {"name": "bottle", "shape": "cylinder", "position": [0.5, 0.1, 0.12], "radius": 0.035, "height": 0.24}
    )
    collision = ArmCollision(panda, scene, CollisionConfig(self_collision=False))
    q = solve_path(panda, _line(21, 0.08, y=0.02)).q_rad[10]
    d, grads, which = collision.distance_gradients(q, 0.05)
    assert len(d) >= 3
    for k in range(len(d)):
        for j in (0, 2, 4, 6):
            step = np.zeros(7)
            step[j] = 1e-6
            plus = dict(zip(*collision.distance_gradients(q + step, 0.2)[::2], strict=True))
            minus = dict(zip(*collision.distance_gradients(q - step, 0.2)[::2], strict=True))
            if which[k] in plus and which[k] in minus and which.count(which[k]) == 1:
                numeric = (plus[which[k]] - minus[which[k]]) / 2e-6
                assert abs(numeric - grads[k, j]) < 2e-3, (which[k], j, numeric, grads[k, j])


def test_a_self_contact_with_the_fixed_base_is_filed_under_the_moving_link() -> None:
    panda = load_robot("panda")
    collision = ArmCollision(panda, scene_from_dict({"objects": []}))
    q = np.array([[0.794, -0.812, -2.66, -3.022, 1.815, 3.424, 0.618]])
    result = collision.check(q)
    pairs = {(c.link, c.object) for c in result.contacts}
    assert ("panda_hand", "panda_link0") in pairs
    assert all(link != partner and link != "panda_link0" for link, partner in pairs)


def test_a_contact_motion_is_bounded_below_and_names_both_ends() -> None:
    """A motion whose first end touches a ball and whose middle goes deeper: the bound holds the dense
    truth from below, the reported depth is a sample near it, and both waypoints are named."""
    panda = load_robot("panda")
    qa = np.array(panda.home_rad)
    qb = qa.copy()
    qb[0] += 0.8
    at = panda.fk(qa + 0.06 * (qb - qa))[0]
    ball = {"name": "ball", "shape": "sphere", "position": at.tolist(), "radius": 0.12}
    collision = ArmCollision(
        panda, scene_from_dict({"objects": [ball]}), CollisionConfig(self_collision=False)
    )
    result = collision.check(np.stack([qa, qb]))
    dense = _dense_min(collision, qa, qb, 801)
    truth = float(dense.min())
    assert truth < -0.05 and not result.collision_free
    assert result.lower_bound_m <= truth + 1e-9
    assert result.min_link_clearance_m >= truth - 1e-9
    deepest = result.contacts[0]
    assert deepest.waypoints == (0, 1) and deepest.clearance_m - truth < 0.03


def test_exact_distances_are_the_same_from_two_threads() -> None:
    import threading

    panda = load_robot("panda")
    scene = _scene(
        {"name": "bottle", "shape": "cylinder", "position": [0.5, 0.1, 0.12], "radius": 0.035, "height": 0.24}
    )
    collision = ArmCollision(panda, scene)
    q = solve_path(panda, _line(40, 0.1, y=0.05)).q_rad
    frames = collision.frames(q)
    pairs = np.arange(len(q)) % len(collision.pair_a)
    serial = collision.exact_many(frames, pairs)[0]
    results: list[np.ndarray] = []

    def work() -> None:
        for _ in range(30):
            results.append(collision.exact_many(frames, pairs)[0])

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(r, serial) for r in results)
