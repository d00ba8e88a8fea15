"""Turn: a frozen, self-contained record that round-trips through SESSION.json (no solver here)."""

from __future__ import annotations

import dataclasses
import json
from typing import Any

import numpy as np
import pytest

from gelato.errors import InputError
from gelato.session import TURN_KINDS, Turn
from gelato.session.adjust import CARRIED_KEY

from .session_scene import straight_path

N = 30


def _check(constraint: int, passed: bool, kind: str = "distance") -> dict[str, Any]:
    return {
        "constraint": constraint,
        "kind": kind,
        "passed": passed,
        "measure": "mean distance of the 5 waypoints nearest the surface of 'ball' (m)",
        "before": 0.2,
        "after": 0.1 if passed else 0.19,
        "threshold": 0.02,
        "rule": "before - after >= threshold",
    }


def make_turn(**changes: Any) -> Turn:
    fields: dict[str, Any] = {
        "index": 2,
        "instruction": "go higher",
        "kind": "instruction",
        "parent": 1,
        "base": 1,
        "trajectory": straight_path(N),
        "constraints": (
            {"type": "cartesian", "direction": "up", "intensity": 1.0},
            {
                "type": "distance",
                "direction": "closer",
                "target": "ball",
                "intensity": 0.0,
                "max_distance": 0.08,
                CARRIED_KEY: 0,
            },
        ),
        "success": True,
        "checks": (_check(0, True, "cartesian"), _check(1, True)),
        "safety": {"passed": True, "min_clearance": 0.05, "penetrating_waypoints": 0, "margin": 0.01},
        "sanity": (
            {
                "kind": "fixed_start",
                "passed": True,
                "measure": "m",
                "before": 0.0,
                "after": 0.0,
                "threshold": 0.0,
                "rule": "after <= threshold",
            },
        ),
        "kept": ({"turn": 0, "instruction": "closer to the ball", "passed": True, "checks": []},),
        "agent": "parallel",
        "elapsed_s": 0.0421234567,
    }
    fields.update(changes)
    return Turn(**fields)


def _same(a: Turn, b: Turn) -> None:
    for f in dataclasses.fields(Turn):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name == "trajectory":
            assert x.tobytes() == y.tobytes()
        elif f.name == "elapsed_s":
            assert x == pytest.approx(y, abs=1e-6)
        else:
            assert x == y, f.name


def test_a_turn_is_frozen_and_its_path_read_only() -> None:
    turn = make_turn()
    with pytest.raises(dataclasses.FrozenInstanceError):
        turn.success = False
    with pytest.raises(ValueError):
        turn.trajectory[0, 0] = 9.0


def test_own_and_carried_constraints_split_by_the_carried_mark() -> None:
    turn = make_turn()
    assert [c["type"] for c in turn.own_constraints] == ["cartesian"]
    assert [c[CARRIED_KEY] for c in turn.carried] == [0]
    assert len(turn.own_constraints) + len(turn.carried) == len(turn.constraints)


def test_complete_is_success_with_nothing_unsupported() -> None:
    assert make_turn().complete
    assert not make_turn(unsupported=({"text": "spiral", "reason": "no type"},)).complete
    assert not make_turn(success=False).complete


def test_summary_counts_only_the_turns_own_checks() -> None:
    turn = make_turn(checks=(_check(0, True, "cartesian"), _check(1, False)))
    assert "1/1 checks" in turn.summary  # the failing hold is not one of the turn's own checks
    assert turn.summary.startswith("turn 2 (instruction) 'go higher': done")
    assert "keeps turn 0" in turn.summary


@pytest.mark.parametrize(
    ("changes", "words"),
    [
        ({"success": False}, "not done"),
        ({"unsupported": ({"text": "x", "reason": "y"},)}, "done in part, 1/1 checks, 1 part(s) unsupported"),
        ({"undoes": (0,)}, "undoes turn 0"),
        ({"conflicts": ({"constraints": [0, 1], "reason": "r"},), "success": False}, "1 conflict(s) proved"),
    ],
)
def test_summary_words(changes: dict[str, Any], words: str) -> None:
    assert words in make_turn(**changes).summary


def test_failures_name_each_failing_check_and_unsafe_paths() -> None:
    assert make_turn().failures() == []
    bad = make_turn(
        success=False,
        checks=(_check(0, False, "cartesian"), _check(1, True)),
        safety={"passed": False, "min_clearance": -0.002, "nearest_object": "ball", "margin": 0.01},
    )
    failures = bad.failures()
    assert len(failures) == 2
    assert failures[0].startswith("cartesian: ") and "0.2 -> 0.19" in failures[0]
    assert "'ball'" in failures[1] and "-0.002" in failures[1]


def test_to_dict_and_from_dict_round_trip_through_json() -> None:
    turn = make_turn(undoes=(0,), dropped=(0,), source=None, replaces=None)
    raw = json.loads(json.dumps(turn.to_dict(), allow_nan=False))
    assert {"instruction", "constraints", "success", "checks", "trajectory"} <= set(raw)
    _same(Turn.from_dict(raw, 2, N, "S.json"), turn)


def test_a_less_turn_round_trips_its_links() -> None:
    turn = make_turn(index=3, kind="less", parent=2, base=0, source=0, replaces=2)
    back = Turn.from_dict(json.loads(json.dumps(turn.to_dict())), 3, N, "S.json")
    assert (back.kind, back.parent, back.base, back.source, back.replaces) == ("less", 2, 0, 0, 2)


def test_from_dict_fills_what_the_contract_leaves_out() -> None:
    raw = {
        "instruction": "go higher",
        "constraints": [],
        "success": True,
        "checks": [],
        "trajectory": straight_path(N).tolist(),
    }
    turn = Turn.from_dict(raw, 1, N, "S.json")
    assert (turn.kind, turn.parent, turn.base, turn.source) == ("instruction", 0, 0, None)
    assert turn.kind in TURN_KINDS


def _raw(**changes: Any) -> dict[str, Any]:
    raw = json.loads(json.dumps(make_turn().to_dict()))
    raw.update(changes)
    return raw


MALFORMED: dict[str, Any] = {
    "not an object": ["go higher"],
    "no trajectory": {k: v for k, v in _raw().items() if k != "trajectory"},
    "a trajectory of words": _raw(trajectory="up"),
    "one waypoint less": _raw(trajectory=straight_path(N - 1).tolist()),
    "a negative speed": _raw(trajectory=[[0.0, 0.0, 1.0, -0.1]] * N),
    "an unknown kind": _raw(kind="sideways"),
    "a parent after it": _raw(parent=2),
    "a parent below -1": _raw(parent=-2),
    "a parent that is a string": _raw(parent="1"),
    "a parent that is true": _raw(parent=True),
    "a base after it": _raw(base=5),
    "a source after it": _raw(source=3),
    "an instruction that is a number": _raw(instruction=7),
    "constraints that are a string": _raw(constraints="up"),
    "checks holding numbers": _raw(checks=[1, 2]),
}


@pytest.mark.parametrize("name", MALFORMED)
def test_a_malformed_entry_is_one_sentence_naming_the_turn(name: str) -> None:
    with pytest.raises(InputError) as caught:
        Turn.from_dict(MALFORMED[name], 2, N, "S.json")
    message = str(caught.value)
    assert message.startswith("S.json: turn 2") and "\n" not in message


def test_a_nan_waypoint_is_named_once() -> None:
    trajectory = straight_path(N).tolist()
    trajectory[4][2] = float("nan")
    with pytest.raises(InputError, match="waypoint 4") as caught:
        Turn.from_dict(_raw(trajectory=trajectory), 2, N, "S.json")
    assert str(caught.value).count("S.json") == 1, str(caught.value)


# Fields the contract does not name but SESSION.json carries; a wrong type must be an InputError too
# (it was a ValueError / TypeError, or silently true for the string "false").
WRONG_TYPES: dict[str, Any] = {
    "undoes holding a word": _raw(undoes=["first"]),
    "dropped as a string": _raw(dropped="0"),
    "safety as a list": _raw(safety=[1, 2]),
    "elapsed_s as a word": _raw(elapsed_s="slow"),
    "success as a string": _raw(success="false"),
    "agent as a number": _raw(agent=3),
}


@pytest.mark.parametrize("name", WRONG_TYPES)
def test_a_field_of_the_wrong_type_is_an_input_error(name: str) -> None:
    with pytest.raises(InputError, match="turn 2"):
        Turn.from_dict(WRONG_TYPES[name], 2, N, "S.json")


@pytest.mark.parametrize("key", ["source", "replaces"])
def test_a_source_or_replaced_turn_is_a_turn_not_the_original(key: str) -> None:
    # -1 ("the original") as a source made Session.more() loop for ever over turns[-1]
    with pytest.raises(InputError, match=key):
        Turn.from_dict(_raw(kind="more", **{key: -1}), 2, N, "S.json")


def test_numbers_survive_json_bitwise() -> None:
    rng = np.random.default_rng(7)
    path = straight_path(N)
    path[:, :3] += rng.normal(scale=1e-3, size=(N, 3))
    turn = make_turn(trajectory=path)
    back = Turn.from_dict(json.loads(json.dumps(turn.to_dict())), 2, N, "S.json")
    assert back.trajectory.tobytes() == path.tobytes()
