"""Scene files: the contract's JSON, OVITA point objects, axes, and errors that name what is wrong."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import gelato
from gelato.errors import InputError
from gelato.geometry import Cuboid, Cylinder, Plane
from gelato.scene import load_scene, save_scene, scene_from_dict, scene_to_dict

CONTRACT_SAMPLE = {
    "objects": [
        {
            "name": "red bowl",
            "shape": "cylinder",
            "position": [0.10, 0.25, 0.78],
            "quaternion_xyzw": [0, 0, 0, 1],
            "radius": 0.08,
            "height": 0.06,
            "attributes": {"color": "red", "fragile": False},
        },
        {"name": "table", "shape": "cuboid", "position": [0, 0.2, 0.72], "size": [1.2, 0.8, 0.04]},
    ],
    "trajectory": [[-0.5, 0.0, 0.95, 0.2], [-0.45, 0.01, 0.95, 0.2]],
    "instruction": "move closer to the red bowl but stay above the table",
    "axes": {"right": [1, 0, 0], "front": [0, 1, 0], "up": [0, 0, 1]},
}


def write(tmp_path: Path, data: object, name: str = "scene.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


def test_contract_sample_loads_in_file_order(tmp_path: Path) -> None:
    scene = gelato.load_scene(write(tmp_path, CONTRACT_SAMPLE))
    assert scene.names == ["red bowl", "table"]
    bowl = scene.object("red bowl")
    assert isinstance(bowl.primitive, Cylinder) and bowl.primitive.radius == 0.08
    assert bowl.attributes == {"color": "red", "fragile": False}
    assert isinstance(scene.object("table").primitive, Cuboid)
    traj = gelato.load_trajectory(write(tmp_path, CONTRACT_SAMPLE))
    assert traj.shape == (2, 4)


def test_ovita_point_objects(tmp_path: Path) -> None:
    data = {
        "trajectory": [[0, 0, 0, 0.1], [1, 0, 0, 0.1]],
        "instruction": "go left",
        "objects": [
            {"name": "cup", "x": 0.1, "y": 0.2, "z": 0.3},
            {"name": "box", "x": 0, "y": 0, "z": 0, "dimensions": [0.1, 0.2, 0.3]},
        ],
        "constraints": "free text",
    }
    scene = load_scene(write(tmp_path, data))
    cup = scene.object("cup").primitive
    assert isinstance(cup, Cuboid) and cup.size == (0.05, 0.05, 0.05)
    np.testing.assert_array_equal(cup.position, [0.1, 0.2, 0.3])
    assert scene.object("box").primitive.size == (0.1, 0.2, 0.3)  # type: ignore[attr-defined]


def test_round_trip_keeps_everything(tmp_path: Path) -> None:
    data = dict(CONTRACT_SAMPLE)
    data["objects"] = [
        *CONTRACT_SAMPLE["objects"],  # type: ignore[list-item]
        {"name": "floor", "shape": "plane", "position": [0, 0, 0]},
        {
            "name": "mat",
            "shape": "plane",
            "position": [0, 0, 0.74],
            "size": [0.3, 0.2],
            "quaternion_xyzw": [0, 0, 0.38268343, 0.92387953],
        },
        {"name": "ball", "shape": "sphere", "position": [0.3, 0.1, 0.8], "radius": 0.03},
        {"name": "cone", "shape": "cone", "position": [0.3, 0.3, 0.8], "radius": 0.03, "height": 0.1},
        {"name": "bottle", "shape": "capsule", "position": [0.3, 0.5, 0.8], "radius": 0.03, "height": 0.1},
    ]
    data["axes"] = {"right": [0, -1, 0], "front": [1, 0, 0], "up": [0, 0, 1]}
    scene = load_scene(write(tmp_path, data))
    assert isinstance(scene.object("floor").primitive, Plane) and scene.object("floor").primitive.infinite  # type: ignore[attr-defined]
    out = tmp_path / "out" / "again.json"
    save_scene(scene, out)
    again = load_scene(out)
    assert again == scene
    assert scene_to_dict(again) == scene_to_dict(scene)


def test_axes_override_and_completion() -> None:
    scene = scene_from_dict({"objects": [], "axes": {"right": [0, -1, 0], "front": [1, 0, 0]}})
    np.testing.assert_allclose(scene.axes.direction("left"), [0, 1, 0])
    np.testing.assert_allclose(scene.axes.direction("up"), [0, 0, 1])  # right x front
    np.testing.assert_allclose(scene.axes.direction("back"), [-1, 0, 0])
    default = scene_from_dict({"objects": []}).axes
    np.testing.assert_array_equal(default.direction("bottom"), [0, 0, -1])


@pytest.mark.parametrize(
    ("objects", "expected"),
    [
        (
            [{"name": "bowl", "shape": "cylinder", "position": [0, 0, 0], "radius": -0.1, "height": 0.1}],
            "object 0 ('bowl'): cylinder 'bowl': radius",
        ),
        (
            [
                {"name": "a", "shape": "sphere", "position": [0, 0, 0], "radius": 0.1},
                {"name": "box", "shape": "cuboid", "position": [0, 0], "size": [1, 1, 1]},
            ],
            "object 1 ('box')",
        ),
        ([{"name": "x", "shape": "torus", "position": [0, 0, 0]}], "unknown shape 'torus'; shapes: sphere"),
        ([{"name": "x", "shape": "sphere", "position": [0, 0, 0]}], "needs 'radius'"),
        (
            [{"shape": "sphere", "position": [0, 0, 0], "radius": 1}],
            "object 0 needs a non-empty string 'name'",
        ),
        (
            [
                {
                    "name": "q",
                    "shape": "sphere",
                    "position": [0, 0, 0],
                    "radius": 1,
                    "quaternion": [0, 0, 0, 1],
                }
            ],
            "quaternion_xyzw",
        ),
        (
            [
                {
                    "name": "q",
                    "shape": "sphere",
                    "position": [0, 0, 0],
                    "radius": 1,
                    "quaternion_xyzw": [0, 0, 0, 3],
                }
            ],
            "unit quaternion",
        ),
        (
            [
                {"name": "d", "shape": "sphere", "position": [0, 0, 0], "radius": 1},
                {"name": "d", "shape": "sphere", "position": [1, 0, 0], "radius": 1},
            ],
            "two objects are named 'd'",
        ),
    ],
)
def test_errors_name_file_object_and_field(tmp_path: Path, objects: list, expected: str) -> None:
    path = write(tmp_path, {"objects": objects})
    with pytest.raises(InputError) as info:
        load_scene(path)
    assert str(path) in str(info.value)
    assert expected in str(info.value)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("{", "malformed JSON at line 1"),
        ('{"objects": [NaN]}', "NaN is not a number JSON allows"),
        ("[1, 2]", "object 0 must be a JSON object"),
        ('{"no": 1}', "no 'objects' list"),
    ],
)
def test_malformed_files(tmp_path: Path, text: str, expected: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(InputError, match=expected):
        load_scene(path)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        load_scene(tmp_path / "nope.json")
