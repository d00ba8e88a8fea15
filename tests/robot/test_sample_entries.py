"""The sample format's robot entries (gelato.sample, gelato.scene.io): orientations_xyzw and robot."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from gelato.errors import InputError
from gelato.sample import sample_from_dict
from gelato.scene.io import robot_entry_from_dict

OBJECTS = [{"name": "table", "shape": "cuboid", "position": [0.5, 0.0, 0.0], "size": [0.6, 0.8, 0.04]}]
PATH = [[0.4, -0.1, 0.3, 0.1], [0.5, 0.0, 0.3, 0.1], [0.6, 0.1, 0.3, 0.1]]


def sample(**extra: Any) -> dict[str, Any]:
    return {"objects": OBJECTS, "trajectory": PATH, **extra}


def test_samples_without_the_entries_read_as_before() -> None:
    s = sample_from_dict(sample())
    assert s.orientations_xyzw is None and s.robot is None
    # only the objects are carried over (so that `gelato robot OUT.json` knows the scene)
    assert set(s.carried_over()) == {"objects"}
    assert [o["name"] for o in s.carried_over()["objects"]] == s.scene.names


def test_orientations_are_read_normalised_and_carried_over() -> None:
    rows = [[1, 0, 0, 0], [0, 0, 0.7071, 0.7071], [0, 1, 0, 0]]
    s = sample_from_dict(sample(orientations_xyzw=rows))
    assert s.orientations_xyzw is not None and s.orientations_xyzw.shape == (3, 4)
    np.testing.assert_allclose(np.linalg.norm(s.orientations_xyzw, axis=1), 1.0)
    assert not s.orientations_xyzw.flags.writeable
    assert s.carried_over()["orientations_xyzw"] == s.orientations_xyzw.tolist()


@pytest.mark.parametrize(
    ("rows", "message"),
    [
        ([[0, 0, 0, 1]] * 2, "has 2 rows for 3 waypoints"),
        ([[0, 0, 1]] * 3, r"list of \[x, y, z, w\] rows"),
        ("down", r"list of \[x, y, z, w\] rows"),
        ([[0, 0, 0, 1], [0, 0, 0, 2], [0, 0, 0, 1]], "row 1 is not a unit quaternion"),
        ([[0, 0, 0, 1], [0, 0, 0, True], [0, 0, 0, 1]], r"list of \[x, y, z, w\] rows"),
    ],
)
def test_malformed_orientations_are_one_sentence(rows: Any, message: str) -> None:
    with pytest.raises(InputError, match=message):
        sample_from_dict(sample(orientations_xyzw=rows), "s.json")


def test_robot_entry_is_read_with_its_defaults() -> None:
    s = sample_from_dict(sample(robot={"model": "panda", "base_position": [0, -0.4, 0.7]}))
    assert s.robot == {
        "model": "panda",
        "base_position": [0.0, -0.4, 0.7],
        "base_quaternion_xyzw": [0.0, 0.0, 0.0, 1.0],
    }
    assert s.carried_over()["robot"] == s.robot
    assert robot_entry_from_dict({"objects": []}) is None


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("panda", "must be a JSON object"),
        ({"base_position": [0, 0, 0]}, "needs a 'model' string"),
        ({"model": "panda", "base_orientation": [0, 0, 0, 1]}, r"unknown keys \['base_orientation'\]"),
        ({"model": "panda", "base_quaternion_xyzw": [0, 0, 0, 2]}, "base_quaternion_xyzw must be a unit"),
        ({"model": "panda", "base_quaternion_xyzw": [0, 0, 1]}, "base_quaternion_xyzw must be 4 numbers"),
        ({"model": "panda", "base_position": [0, 0]}, "base_position must be 3 numbers"),
    ],
)
def test_bad_robot_entries_are_one_sentence(entry: Any, message: str) -> None:
    with pytest.raises(InputError, match=message):
        sample_from_dict(sample(robot=entry), "s.json")
