"""The coarse stage: a long path the rounds cannot reshape, reshaped on a resampled copy and lifted back.

The case it exists for: on 1,000 waypoints, "go higher" while an earlier "closer to the red bowl" is held
(the session's hold: the 5 nearest waypoints stay within the distance reached + 5 mm) leaves a narrow dip
that the smoothness check refuses, in every agent, round and the certified stage; the coarse copy bends
over a longer stretch. Every number the tests accept is recomputed here from the geometry, not read off
the observer.
"""

from __future__ import annotations

import numpy as np
import pytest

from gelato.agents import AgentContext, ObserverConfig, RefinementConfig, bending_energy, orchestrate
from gelato.agents import orchestrator as orch
from gelato.agents.coarse import arc_parameter, lift, resample
from gelato.constraints import parse_constraints
from gelato.demo import demo_trajectory
from gelato.engine import EngineConfig
from gelato.errors import ValidationError
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

TOP = 0.75
SCENE = scene_from_dict(
    {
        "objects": [
            {
                "name": "table",
                "shape": "cuboid",
                "position": [0.0, 0.3, TOP - 0.02],
                "size": [1.5, 1.0, 0.04],
            },
            {
                "name": "red bowl",
                "shape": "cylinder",
                "position": [0.12, 0.22, TOP + 0.03],
                "radius": 0.08,
                "height": 0.06,
            },
            {
                "name": "vase",
                "shape": "cylinder",
                "position": [0.0, 0.58, TOP + 0.125],
                "radius": 0.05,
                "height": 0.25,
            },
        ]
    }
)
BOWL = SCENE.object("red bowl").primitive


def _nearest5(waypoints: np.ndarray) -> np.ndarray:
    d = BOWL.signed_distance(waypoints[:, :3])
    return np.sort(d)[:5]


def _held_case(n: int) -> tuple[Trajectory, list[dict]]:
    """The path after "move closer to the red bowl", and "go higher" with that turn's hold."""
    first = orchestrate(
        AgentContext(
            demo_trajectory(n),
            SCENE,
            tuple(
                parse_constraints(
                    [{"type": "distance", "direction": "closer", "target": "red bowl"}], SCENE.names
                )
            ),
            EngineConfig(),
        )
    )
    assert first.success
    start = first.chosen.trajectory
    reached = float(_nearest5(start.waypoints).max())
    constraints = [
        {"type": "cartesian", "direction": "up"},
        {
            "type": "distance",
            "direction": "closer",
            "target": "red bowl",
            "max_distance": reached + 0.005,
            "intensity": 0.0,
        },
    ]
    return start, constraints


def _run(
    start: Trajectory, constraints: list[dict], observer: ObserverConfig | None = None, **refinement: int
):  # type: ignore[no-untyped-def]
    ctx = AgentContext(
        start,
        SCENE,
        tuple(parse_constraints(constraints, SCENE.names)),
        EngineConfig(),
        observer or ObserverConfig(),
    )
    return orchestrate(ctx, refinement=RefinementConfig(**refinement))


@pytest.fixture(scope="module")
def long_case() -> tuple[Trajectory, list[dict]]:
    return _held_case(1000)


def test_a_long_path_keeps_the_hold_through_the_coarse_stage(long_case) -> None:  # type: ignore[no-untyped-def]
    start, constraints = long_case
    # the full-resolution stages fail here (a narrow dip, or the certified stage's kink beside the start at
    # 1,000 waypoints); the coarse copy, which goes first on a long path, bends over a longer length

    out = _run(start, constraints)
    assert out.success and out.chosen.agent.startswith("coarse-")
    path = out.chosen.trajectory.waypoints
    assert len(path) == 1000
    # recomputed: higher on average, the 5 nearest still within the hold, smooth, the start in place
    assert path[:, 2].mean() - start.waypoints[:, 2].mean() >= 0.02
    assert _nearest5(path).max() <= constraints[1]["max_distance"] + 1e-12
    assert bending_energy(path[:, :3]) <= 3 * bending_energy(start.waypoints[:, :3]) + 200
    np.testing.assert_array_equal(path[0], start.waypoints[0])
    assert SCENE.min_clearance(path[:, :3]) > 0.0
    # the lifted attempts are in the record, judged at the full resolution
    lifted = [a for a in out.attempts if a.agent.startswith("coarse-")]
    assert lifted and all(len(a.trajectory) == 1000 for a in lifted)


def test_a_lifted_path_that_fails_at_full_resolution_is_not_taken(long_case, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    start, constraints = long_case
    monkeypatch.setattr(orch, "lift", lambda original, *args: original)  # "lifts" to the unchanged path
    out = _run(start, constraints, coarse_waypoints=100)
    lifted = [a for a in out.attempts if a.agent.startswith("coarse-") and a.agent != "coarse-polished"]
    assert lifted and not any(a.success for a in lifted)
    assert out.chosen not in lifted
    # the polish starts from the lifted path and is judged at full resolution like any attempt
    polished = [a for a in out.attempts if a.agent == "coarse-polished"]
    assert len(polished) == 1 and len(polished[0].trajectory) == len(start)


def test_a_path_no_longer_than_coarse_above_never_runs_the_stage(long_case) -> None:  # type: ignore[no-untyped-def]
    start, constraints = long_case
    out = _run(start, constraints, coarse_above=1000)  # 1,000 waypoints: not more than 1,000
    assert not any(a.agent.startswith("coarse-") for a in out.attempts)


def test_resample_spaces_the_copy_evenly_and_keeps_the_ends() -> None:
    fine = demo_trajectory(1000)
    coarse, u_fine, _ = resample(fine, 100)
    assert len(coarse) == 100 and len(u_fine) == 1000
    np.testing.assert_allclose(coarse.waypoints[[0, -1]], fine.waypoints[[0, -1]], atol=1e-12)
    steps = np.linalg.norm(np.diff(coarse.waypoints[:, :3], axis=0), axis=1)
    assert steps.max() / steps.min() < 1.01  # chords of equal arcs on a smooth curve
    assert u_fine[0] == 0.0 and u_fine[-1] == 1.0 and np.all(np.diff(u_fine) > 0)
    still = Trajectory(np.tile([0.1, 0.2, 0.9, 0.2], (7, 1)))
    np.testing.assert_array_equal(arc_parameter(still.waypoints), np.linspace(0, 1, 7))
    with pytest.raises(ValueError, match="at least 3"):
        resample(fine, 2)


def test_lift_reproduces_the_coarse_change_and_never_overshoots() -> None:
    fine = demo_trajectory(1000)
    coarse, u_fine, u_coarse = resample(fine, 50)
    assert lift(fine, coarse, coarse, u_fine, u_coarse).waypoints.tobytes() == fine.waypoints.tobytes()

    rng = np.random.default_rng(3)
    after = coarse.waypoints.copy()
    after[:, 2] += rng.uniform(-0.05, 0.05, len(after))  # only z changes, and the speed by a factor
    after[:, 3] *= rng.uniform(0.3, 1.5, len(after))
    lifted = lift(fine, coarse, Trajectory(after), u_fine, u_coarse).waypoints
    np.testing.assert_array_equal(lifted[:, :2], fine.waypoints[:, :2])  # x and y bitwise untouched
    # at the coarse waypoints' arc positions the change is the coarse change
    at = np.interp(u_coarse, u_fine, lifted[:, 2] - fine.waypoints[:, 2])
    np.testing.assert_allclose(at[[0, -1]], (after[:, 2] - coarse.waypoints[:, 2])[[0, -1]], atol=1e-12)
    change = after[:, 2] - coarse.waypoints[:, 2]
    dz = lifted[:, 2] - fine.waypoints[:, 2]
    k = np.clip(np.searchsorted(u_coarse, u_fine, side="right") - 1, 0, len(u_coarse) - 2)
    lo, hi = np.minimum(change[k], change[k + 1]), np.maximum(change[k], change[k + 1])
    assert np.all(dz >= lo - 1e-12) and np.all(dz <= hi + 1e-12)  # between its two coarse neighbours
    assert np.all(lifted[:, 3] > 0.0)


def test_the_stage_options_are_checked() -> None:
    with pytest.raises(ValidationError, match="coarse_waypoints must be 0"):
        RefinementConfig(coarse_waypoints=300, coarse_above=250)
    with pytest.raises(ValidationError, match="whole number"):
        RefinementConfig(coarse_waypoints=-1)
    assert RefinementConfig(coarse_waypoints=0).coarse_waypoints == 0


def test_extra_checks_judge_the_lifted_paths_at_full_resolution(long_case) -> None:  # type: ignore[no-untyped-def]
    """An outside check sized per waypoint (the arm's, with one orientation per waypoint) never sees the
    coarse copy: it judges the lifted paths, which it can fail like any other."""
    start, constraints = long_case
    seen: list[int] = []

    def per_waypoint(original: np.ndarray, modified: np.ndarray) -> list[dict]:
        if len(modified) != len(start):
            raise ValueError(f"sized for {len(start)} waypoints, got {len(modified)}")
        seen.append(len(modified))
        top = float(modified[:, 2].max())
        return [{"kind": "ceiling", "passed": top <= 1.5, "measure": "highest waypoint (m)",
                 "before": float(original[:, 2].max()), "after": top, "threshold": 1.5,
                 "rule": "after <= threshold"}]  # fmt: skip

    out = _run(start, constraints, ObserverConfig(extra_checks=(per_waypoint,)))
    assert out.success and out.chosen.agent.startswith("coarse-") and out.coarse_s > 0
    assert seen and set(seen) == {len(start)}
    assert any(c.kind == "ceiling" and c.passed for c in out.chosen.verdict.sanity)


def test_lift_keeps_a_path_that_starts_at_rest_moving_where_it_moved() -> None:
    """A coarse "halve every speed" on a path that starts at rest: each waypoint's speed is halved (0
    stays 0), never zeroed where the path was moving."""
    fine = demo_trajectory(1000).waypoints.copy()
    fine[:, 3] = 0.2
    fine[0, 3] = 0.0  # at rest at the start
    fine[503, 3] = 0.05  # one slow waypoint
    fine = Trajectory(fine)
    coarse, u_fine, u_coarse = resample(fine, 100)
    halved = coarse.waypoints.copy()
    halved[:, 3] *= 0.5
    lifted = lift(fine, coarse, Trajectory(halved), u_fine, u_coarse).waypoints
    np.testing.assert_array_equal(lifted[:, :3], fine.waypoints[:, :3])
    assert lifted[0, 3] == 0.0
    np.testing.assert_allclose(lifted[1:, 3], 0.5 * fine.waypoints[1:, 3], rtol=1e-9)


def test_the_copy_is_taken_from_the_course_not_the_jitter() -> None:
    """1 mm of noise on a 500-point path: the copy's waypoints are the course's (a running mean over
    about 2 cm), within a fraction of the noise of the clean path; the ends are exact; a path sparser
    than the window is copied as it is."""
    from gelato.agents.coarse import course_average

    clean = demo_trajectory(500).waypoints
    noisy = clean.copy()
    noisy[1:, :3] += np.random.default_rng(7).normal(0.0, 0.001, (len(clean) - 1, 3))
    copy_clean, _, _ = resample(Trajectory(clean), 100)
    copy_noisy, _, _ = resample(Trajectory(noisy), 100)
    off = np.linalg.norm(copy_noisy.waypoints[:, :3] - copy_clean.waypoints[:, :3], axis=1)
    assert float(np.sqrt(np.mean(off**2))) < 0.0006  # 1 mm per axis is 1.7 mm of 3-D noise
    np.testing.assert_array_equal(copy_noisy.waypoints[[0, -1]], noisy[[0, -1]])
    # the course keeps the clean path: the running mean moves a smooth curve by well under a millimetre
    assert float(np.abs(course_average(clean[:, :3]) - clean[:, :3]).max()) < 5e-4
    sparse = demo_trajectory(30).waypoints[:, :3]
    np.testing.assert_array_equal(course_average(sparse), sparse)
