"""gelato.robot.ik: after a stretch out of reach the path IK reaches again whatever can be reached."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import gelato.robot.ik as ik_module
from gelato.robot import IKConfig, Robot, solve_path
from gelato.robot.ik import _Solver
from tests.robot.conftest import arc

DOWN_XYZW = [1.0, 0.0, 0.0, 0.0]  # half a turn about x: the TCP's z axis along the base's -z


def out_and_back(n: int = 40, out_m: float = 1.2, back_m: float = 0.65, z: float = 0.3) -> np.ndarray:
    """``(n, 3)``: from 0.5 m in front of the base out to ``out_m`` (out of reach), back to ``back_m``."""
    s = np.linspace(0.0, 1.0, n)
    r = np.interp(s, [0.0, 0.3, 0.5, 0.7, 1.0], [0.5, out_m, out_m, back_m, back_m])
    yaw = 0.6 * s - 0.3
    return np.column_stack([r * np.cos(yaw), r * np.sin(yaw), np.full(n, z)])


def random_out_and_back(rng: np.random.Generator, spacing_m: float = 0.02) -> np.ndarray:
    """A polyline sampled every ``spacing_m``: in reach, 1.0-1.3 m out, back to 0.58-0.66 m, and on."""
    yaw = rng.uniform(-1.2, 1.2) + np.cumsum([0.0, *rng.uniform(-0.3, 0.3, 4)])
    r = [rng.uniform(0.4, 0.55), *[rng.uniform(1.0, 1.3)] * 2, *[rng.uniform(0.58, 0.66)] * 2]
    corners = np.column_stack([r * np.cos(yaw), r * np.sin(yaw), np.full(5, rng.uniform(0.15, 0.5))])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(corners, axis=0), axis=1))])
    t = np.linspace(0.0, s[-1], int(s[-1] / spacing_m) + 1)
    return np.column_stack([np.interp(t, s, corners[:, k]) for k in range(3)])


def reachable_alone(panda: Robot, positions: np.ndarray, quats: np.ndarray | None = None) -> np.ndarray:
    """``(N,)`` whether a fresh single-point IK (from the seeds alone) reaches each waypoint."""
    return np.array(
        [
            solve_path(panda, positions[i : i + 1], None if quats is None else quats[i : i + 1]).all_reached
            for i in range(len(positions))
        ]
    )


def assert_recovered(panda: Robot, positions: np.ndarray, quats: np.ndarray | None = None) -> None:
    ik = solve_path(panda, positions, quats)
    alone = reachable_alone(panda, positions, quats)
    missed = np.flatnonzero(alone & ~ik.reached)
    assert missed.size == 0, f"waypoints {missed.tolist()} are reachable alone but not in the path"
    cfg = IKConfig()
    assert ik.max_joint_step_rad <= cfg.max_joint_step_rad + 1e-9  # between every pair of neighbours
    assert ik.min_joint_margin_rad >= cfg.joint_margin_rad - 1e-9
    p, _ = panda.fk(ik.q_rad)
    np.testing.assert_array_less(np.linalg.norm(p - positions, axis=1)[ik.reached], cfg.reach_tolerance_m)


@pytest.mark.parametrize(("n", "back_m", "z"), [(40, 0.65, 0.3), (40, 0.62, 0.4), (60, 0.65, 0.4)])
def test_the_way_back_from_out_of_reach_is_reached(panda: Robot, n: int, back_m: float, z: float) -> None:
    # 1.2 m out, then back to 0.65 m: following on from the stretched-out arm left waypoints 26-27
    # (n = 40) or 40 (n = 60) missed, though each is reachable alone
    positions = out_and_back(n, back_m=back_m, z=z)
    assert_recovered(panda, positions)
    ik = solve_path(panda, positions)
    assert ik.reached[int(0.75 * n) :].all() and not ik.reached[int(0.35 * n) : int(0.65 * n)].any()


def test_random_paths_out_of_reach_and_back(panda: Robot) -> None:
    # sampled every 2 cm; before: 183 waypoints over these 20 paths were reachable alone but missed
    rng = np.random.default_rng(2)
    for _ in range(20):
        assert_recovered(panda, random_out_and_back(rng))


@pytest.mark.parametrize("tilt_rad", [0.0, 0.3])
def test_given_orientations_recover_too(panda: Robot, tilt_rad: float) -> None:
    # before: waypoints 26-27 (pointing down, given as quaternions) or 27 (tilted 0.3 rad) missed
    positions = out_and_back(40, back_m=0.62, z=0.3)
    tool = Rotation.from_euler("y", tilt_rad) * Rotation.from_quat(DOWN_XYZW)
    assert_recovered(panda, positions, np.tile(tool.as_quat(), (len(positions), 1)))


def test_a_path_reached_everywhere_never_runs_the_recovery(
    panda: Robot, monkeypatch: pytest.MonkeyPatch
) -> None:
    def fail(*args: object) -> None:
        raise AssertionError("the recovery ran for a path reached everywhere")

    monkeypatch.setattr(ik_module, "_recover", fail)
    assert solve_path(panda, arc(100)[:, :3]).all_reached


def test_the_reach_bound_never_excludes_a_reachable_pose(panda: Robot) -> None:
    solver = _Solver(panda, IKConfig())
    rng = np.random.default_rng(0)
    q = rng.uniform(panda.limits.lower_rad, panda.limits.upper_rad, (2000, 7))
    p, R = panda.fk(q)  # the base is at the scene origin: scene = base frame
    assert not any(solver.out_of_reach(p[i], R[i]) for i in range(len(q)))
    # pointing down, the yaw free: whatever a single-point IK reaches
    targets = rng.uniform([-0.9, -0.9, 0.0], [0.9, 0.9, 1.0], (150, 3))
    reached = [x for x in targets if solve_path(panda, x[None]).all_reached]
    assert len(reached) > 30
    assert not any(solver.out_of_reach(x, None) for x in reached)
    # and it does prune: 1.2 m out is beyond any wrist, pointing down or not
    assert solver.out_of_reach(np.array([1.2, 0.0, 0.3]), None)
    assert solver.out_of_reach(np.array([1.2, 0.0, 0.3]), np.diag([1.0, -1.0, -1.0]))
    assert not solver.out_of_reach(np.array([0.65, 0.0, 0.3]), None)
