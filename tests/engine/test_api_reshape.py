"""``gelato.reshape`` with constraint dicts (no parsing) gives the contract's result shape."""

from __future__ import annotations

import json

import pytest

import gelato
from gelato.errors import ConstraintError, UnknownObjectError

from .conftest import dinner_scene, straight_pass

SLOWER = [{"type": "speed", "direction": "slower", "target": "table", "intensity": 1.0}]


def test_reshape_takes_constraint_dicts_and_returns_the_contract_shape() -> None:
    traj = straight_pass()
    result = gelato.reshape(traj, dinner_scene(), SLOWER)
    assert result.success and len(result.trajectory) == len(traj)
    out = json.loads(json.dumps(result.to_dict()))
    assert {"trajectory", "original", "constraints", "checks", "safety", "unsupported", "success"} <= set(out)
    assert {"agent", "rounds", "agents"} <= set(out)
    assert out["original"] == traj.to_list() and out["constraints"][0]["target"] == "table"
    assert out["safety"]["penetrating_waypoints"] == 0


def test_bad_input_is_one_clear_error() -> None:
    with pytest.raises(UnknownObjectError, match="objects: table, bowl, vase"):
        gelato.reshape(
            straight_pass(), dinner_scene(), [{"type": "distance", "direction": "closer", "target": "x"}]
        )
    with pytest.raises(ConstraintError, match="constraint 0"):
        gelato.reshape(straight_pass(), dinner_scene(), [{"type": "speed", "direction": "up"}])
