"""Edits of the path as a whole: the observer's endpoint and profile checks, end to end and by hand."""

from __future__ import annotations

import numpy as np
import pytest

import gelato
from gelato.agents import observe
from gelato.engine.whole_path import arc_fraction
from gelato.scene import scene_from_dict

SCENE = scene_from_dict(
    {
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.7], "size": [1.4, 0.8, 0.04]},
            {"name": "mug", "shape": "cylinder", "position": [0.3, 0.3, 0.77], "radius": 0.04, "height": 0.1},
        ]
    }
)


def path(n: int = 50) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack([-0.5 + s, np.zeros(n), np.full(n, 0.95), 0.05 + 0.2 * np.sin(np.pi * s)])


@pytest.mark.parametrize(
    "constraint",
    [
        {"type": "endpoint", "end": "goal", "direction": "left", "amount": 0.1},
        {"type": "endpoint", "end": "start", "direction": "up", "amount": 0.1},
        {"type": "endpoint", "end": "goal", "direction": "up"},
        {"type": "endpoint", "end": "goal", "target": "mug"},
        {"type": "endpoint", "end": "start", "target": "mug", "relation": "next_to"},
        {"type": "profile", "kind": "constant", "speed": 0.2},
        {"type": "profile", "kind": "constant"},
        {"type": "profile", "kind": "accelerate"},
        {"type": "profile", "kind": "decelerate", "stop": True},
        {"type": "profile", "kind": "start_slow"},
    ],
)
def test_each_edit_is_done_and_the_rest_stays(constraint: dict) -> None:
    original = path()
    result = gelato.reshape(original, SCENE, [constraint], concurrent=False)
    assert result.success, result.failures()
    out = result.trajectory
    if constraint["type"] == "profile":  # speeds only
        np.testing.assert_array_equal(out[:, :3], original[:, :3])
        return
    moved, kept = (0, -1) if constraint["end"] == "start" else (-1, 0)
    assert np.linalg.norm(out[kept, :3] - original[kept, :3]) <= 0.005
    if "amount" in constraint:
        shift = out[moved, :3] - original[moved, :3]
        u = SCENE.axes.direction(constraint["direction"])
        assert shift @ u == pytest.approx(constraint["amount"], abs=0.01)
    if "target" in constraint:
        d = SCENE.signed_distances(out[moved : moved + 1, :3] if moved == 0 else out[-1:, :3])[0, 1]
        assert 0.01 - 1e-9 <= d <= 0.1


def test_the_profiles_have_their_shape() -> None:
    original = path()
    s = arc_fraction(original[:, :3])
    stop = gelato.reshape(
        original, SCENE, [{"type": "profile", "kind": "decelerate", "stop": True}]
    ).trajectory
    tail = stop[s >= 2.0 / 3.0, 3]
    assert tail[-1] == 0.0 and np.all(np.diff(tail) <= 1e-12)
    const = gelato.reshape(
        original, SCENE, [{"type": "profile", "kind": "constant", "speed": 0.12}]
    ).trajectory
    np.testing.assert_allclose(const[:, 3], 0.12)
    slow = gelato.reshape(original, SCENE, [{"type": "profile", "kind": "start_slow"}]).trajectory
    assert np.mean(slow[s <= 1.0 / 3.0, 3]) < 0.85 * np.mean(original[s <= 1.0 / 3.0, 3])
    np.testing.assert_allclose(slow[s >= 0.5, 3], original[s >= 0.5, 3])


def test_the_observer_rejects_edits_not_done() -> None:
    original = path()
    goal_left = [{"type": "endpoint", "end": "goal", "direction": "left", "amount": 0.1}]
    assert not observe(original, original, SCENE, goal_left).success  # nothing moved
    whole = original.copy()
    whole[:, 0] -= 0.1  # the whole path shifted: the start moved too
    verdict = observe(original, whole, SCENE, goal_left)
    assert not verdict.success and "fixed_start" in verdict.failed_sanity
    start_up = [{"type": "endpoint", "end": "start", "direction": "up", "amount": 0.1}]
    lifted = original.copy()
    lifted[:, 2] += 0.1  # the goal moved as well
    failing = {c.kind for c in observe(original, lifted, SCENE, start_up).checks if not c.passed}
    assert failing == {"other_end"}
    steady = [{"type": "profile", "kind": "constant", "speed": 0.2}]
    assert not observe(original, original, SCENE, steady).success
    stop = [{"type": "profile", "kind": "decelerate", "stop": True}]
    slower = original.copy()
    slower[:, 3] *= 0.5  # slower, but not to a stop
    slower[-1, 3] = 0.05
    failing = {c.kind for c in observe(original, slower, SCENE, stop).checks if not c.passed}
    assert failing == {"stop"}


def test_schema_rejects_incomplete_edits() -> None:
    from gelato.errors import ConstraintError

    for bad in (
        {"type": "endpoint", "end": "goal"},
        {"type": "endpoint", "end": "goal", "target": "mug", "direction": "left"},
        {"type": "endpoint", "direction": "left"},
        {"type": "profile", "kind": "accelerate", "speed": 0.2},
        {"type": "profile", "kind": "constant", "stop": True},
        {"type": "profile", "kind": "wobble"},
    ):
        with pytest.raises(ConstraintError):
            gelato.reshape(path(), SCENE, [bad])


def test_a_moved_start_with_another_command_keeps_the_goal() -> None:
    original = path()
    both = [
        {"type": "endpoint", "end": "start", "direction": "up", "amount": 0.05},
        {"type": "distance", "direction": "closer", "target": "mug"},
    ]
    result = gelato.reshape(original, SCENE, both, concurrent=False)
    assert result.success, result.failures()
    assert np.linalg.norm(result.trajectory[-1, :3] - original[-1, :3]) <= 0.005


def test_both_ends_moved_at_once() -> None:
    original = path()
    both = [
        {"type": "endpoint", "end": "goal", "direction": "down", "amount": 0.03},
        {"type": "endpoint", "end": "start", "direction": "up", "amount": 0.03},
    ]
    result = gelato.reshape(original, SCENE, both, concurrent=False)
    assert result.success, result.failures()
    np.testing.assert_allclose(result.trajectory[0, :3] - original[0, :3], [0.0, 0.0, 0.03], atol=1e-9)
    np.testing.assert_allclose(result.trajectory[-1, :3] - original[-1, :3], [0.0, 0.0, -0.03], atol=0.01)
