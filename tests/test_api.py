"""The top-level API of the contract: load, parse, reshape in its three input forms."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import gelato
from gelato.demo import demo_sample
from gelato.errors import AmbiguousObjectError, UnknownObjectError, ValidationError


@pytest.fixture(scope="module")
def sample():  # type: ignore[no-untyped-def]
    return demo_sample()


def test_text_list_and_constraints_forms(sample) -> None:  # type: ignore[no-untyped-def]
    traj, scene = sample.trajectory, sample.scene
    one = gelato.reshape(traj, scene, "slow down near the vase")
    assert one.success and one.constraints[0]["type"] == "speed"
    assert one.trajectory.shape == traj.shape
    many = gelato.reshape(traj, scene, ["slow down near the vase", "go higher"])
    assert [c["order"] for c in many.constraints] == [0, 1]
    direct = gelato.reshape(
        traj, scene, [{"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}]
    )
    assert direct.constraints[0]["target"] == "vase"
    out = direct.to_dict()
    json.dumps(out)  # strict JSON
    assert out["success"] == direct.success and len(out["trajectory"]) == len(traj)


def test_nothing_to_do_and_nothing_supported(sample) -> None:  # type: ignore[no-untyped-def]
    same = gelato.reshape(sample.trajectory, sample.scene, [])
    np.testing.assert_array_equal(same.trajectory, np.asarray(sample.trajectory))
    assert same.success and same.agent is None
    spiral = gelato.reshape(sample.trajectory, sample.scene, "execute a spiral")
    assert not spiral.success and spiral.unsupported
    np.testing.assert_array_equal(spiral.trajectory, np.asarray(sample.trajectory))


def test_errors_say_what_is_valid(sample) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(UnknownObjectError, match="objects: table, red bowl"):
        gelato.reshape(sample.trajectory, sample.scene, "move closer to the piano")
    with pytest.raises(AmbiguousObjectError, match="red bowl, blue bowl"):
        gelato.reshape(sample.trajectory, sample.scene, "move closer to the bowl")
    with pytest.raises(ValidationError, match="not a mix"):
        gelato.reshape(sample.trajectory, sample.scene, ["go left", {"type": "cartesian", "direction": "up"}])
    with pytest.raises(ValidationError, match="at least 2 waypoints"):
        gelato.reshape([[0, 0, 0, 1.0]], sample.scene, "go left")


def test_parse_instruction_matches_the_cli_shape(sample) -> None:  # type: ignore[no-untyped-def]
    parsed = gelato.parse_instruction("go left and avoid the vase", sample.scene)
    assert set(parsed) == {"constraints", "unsupported"}
    assert parsed["constraints"][1]["target"] == "vase"


def test_scene_file_path_is_accepted(sample, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from gelato.scene import save_scene

    save_scene(sample.scene, tmp_path / "scene.json")
    result = gelato.reshape(sample.trajectory, tmp_path / "scene.json", "go higher")
    assert result.success
