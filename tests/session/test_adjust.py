"""The words of a session (commands, adjustments) and what "more", "less" and holds do to records."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from gelato.agents import ObserverConfig, observe
from gelato.constraints import parse_constraints
from gelato.scene import scene_from_dict
from gelato.session import ADJUSTMENTS, COMMANDS
from gelato.session.adjust import CARRIED_KEY, adjustment, command, hold_from, normalise, scaled

from .session_scene import ball_scene, straight_path

SLACK = 0.005


# -- words ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("more", ("more", 1.0)),
        ("More!", ("more", 1.0)),
        ("a bit more", ("more", 0.5)),
        ("A BIT MORE.", ("more", 0.5)),
        ("ok, a bit more please", ("more", 0.5)),
        ("hmm, just a bit more", ("more", 0.5)),
        ("do it again", ("more", 1.0)),
        ("much more", ("more", 1.5)),
        ("less", ("less", 0.5)),
        ("too much", ("less", 0.5)),
        ("That's too much!", ("less", 0.5)),
        ("no, that's too much", ("less", 0.5)),
        ("a bit too much", ("less", 0.25)),
        ("okay a bit less please", ("less", 0.25)),
        ("way too much", ("less", 0.75)),
    ],
)
def test_adjustment_words(text: str, expected: tuple[str, float]) -> None:
    assert adjustment(text) == expected


@pytest.mark.parametrize(
    "text",
    [
        "a bit more to the left",
        "more to the left",
        "move a bit more",  # a verb: the parser's, not a repeat
        "move closer to the red bowl",
        "less speed near the vase",
        "too much speed",
        "please",
        "",
        "undo",
    ],
)
def test_an_adjustment_is_only_the_whole_text(text: str) -> None:
    assert adjustment(text) is None


def test_no_more_is_not_more() -> None:
    assert adjustment("no more") is None


def test_every_adjustment_phrase_is_normalised_and_well_formed() -> None:
    assert len(ADJUSTMENTS) >= 10
    for phrase, (kind, fraction) in ADJUSTMENTS.items():
        assert normalise(phrase) == phrase
        assert kind in ("more", "less")
        assert fraction > 0.0
        if kind == "less":  # Session.less refuses anything else
            assert 0.0 < fraction < 1.0, phrase


def test_a_bit_is_a_smaller_step_than_plain_and_plain_than_much() -> None:
    assert ADJUSTMENTS["a bit more"][1] < ADJUSTMENTS["more"][1] < ADJUSTMENTS["much more"][1]
    assert ADJUSTMENTS["a bit too much"][1] < ADJUSTMENTS["too much"][1] < ADJUSTMENTS["way too much"][1]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("undo", "undo"),
        ("Undo!", "undo"),
        ("no, undo that", "undo"),
        ("please undo", "undo"),
        ("go back", "undo"),
        ("redo", "redo"),
        ("reset", "reset"),
        ("start over", "reset"),
        ("quit", "quit"),
        ("exit", "quit"),
        ("help", "help"),
        ("?", "help"),
        ("move back", None),
        ("undo the last two turns", None),
        ("go higher", None),
        ("more", None),
        ("", None),
    ],
)
def test_command_words(text: str, expected: str | None) -> None:
    assert command(text) == expected


def test_no_phrase_is_both_a_command_and_an_adjustment() -> None:
    for spellings in COMMANDS.values():
        for spelling in spellings:
            assert adjustment(spelling) is None, spelling
    for phrase in ADJUSTMENTS:
        assert command(phrase) is None, phrase


def test_every_command_spelling_is_its_command() -> None:
    for name, spellings in COMMANDS.items():
        for spelling in spellings:
            assert command(spelling) == name
            assert command(spelling.upper() + ".") == name


def test_normalise() -> None:
    assert normalise("  That's   TOO much!! ") == "thats too much"
    assert normalise("ok, a bit more, please.") == "ok a bit more please"


# -- scaled -----------------------------------------------------------------------------------------
def test_scaled_multiplies_the_relative_parts() -> None:
    c = {"type": "cartesian", "direction": "up", "intensity": 1.0, "amount": 0.04, "text": "go up"}
    out = scaled(c, 0.5, 0.75)
    assert out is not None
    assert out["intensity"] == pytest.approx(0.5) and out["amount"] == pytest.approx(0.02)
    assert out["text"] == "go up" and out["type"] == "cartesian"
    assert c["intensity"] == 1.0 and c["amount"] == 0.04  # the input is not changed


def test_scaled_takes_a_power_of_the_speed_factor() -> None:
    c = {"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0, "factor": 0.5}
    more, less = scaled(c, 1.0, 1.5), scaled(c, 0.5, 0.75)
    assert more is not None and less is not None
    assert more["factor"] == pytest.approx(0.5)  # repeated on the current result: 0.25 in all
    assert less["factor"] == pytest.approx(0.5**0.5)  # half the change, in ratio
    assert 0.5 < less["factor"] < 1.0


def test_scaled_moves_absolute_targets_the_asked_way() -> None:
    farther = {"type": "distance", "direction": "farther", "target": "ball", "min_distance": 0.2}
    closer = {"type": "distance", "direction": "closer", "target": "ball", "max_distance": 0.1}
    more_f, less_f = scaled(farther, 1.0, 1.5), scaled(farther, 0.5, 0.75)
    more_c, less_c = scaled(closer, 1.0, 1.5), scaled(closer, 0.5, 0.75)
    assert more_f is not None and less_f is not None and more_c is not None and less_c is not None
    assert more_f["min_distance"] == pytest.approx(0.3) and less_f["min_distance"] == pytest.approx(0.15)
    assert more_c["max_distance"] == pytest.approx(0.1 / 1.5) and less_c["max_distance"] == pytest.approx(
        0.1 / 0.75
    )


def test_scaled_above_grows_its_clearance() -> None:
    c = {"type": "above", "target": "table", "intensity": 1.0, "clearance": 0.04}
    out = scaled(c, 1.0, 1.5)
    assert out is not None
    assert out["clearance"] == pytest.approx(0.06) and out["intensity"] == pytest.approx(1.5)


def test_scaled_caps_the_intensity_at_the_schemas_limit() -> None:
    out = scaled({"type": "distance", "direction": "closer", "target": "ball", "intensity": 8.0}, 1.5, 1.5)
    assert out is not None and out["intensity"] == 10.0
    parse_constraints([out], ["ball"])  # still a valid record


@pytest.mark.parametrize(
    "c",
    [
        {"type": "endpoint", "end": "goal", "target": "ball", "relation": "at"},
        {"type": "profile", "kind": "constant"},
    ],
)
def test_scaled_has_nothing_to_scale_in_an_end_at_an_object_or_a_constant_speed(c: dict[str, Any]) -> None:
    assert scaled(c, 1.0, 1.5) is None and scaled(c, 0.5, 0.75) is None


def test_scaled_drops_the_carried_mark() -> None:
    c = {"type": "distance", "direction": "closer", "target": "ball", "intensity": 0.0, CARRIED_KEY: 2}
    out = scaled(c, 1.0, 1.5)
    assert out is not None and CARRIED_KEY not in out


def test_every_scaled_record_is_valid() -> None:
    records = [
        {
            "type": "distance",
            "direction": "closer",
            "target": "ball",
            "max_distance": 0.1,
            "min_distance": 0.02,
        },
        {"type": "distance", "direction": "farther", "target": "ball", "min_distance": 0.2},
        {"type": "cartesian", "direction": "left", "amount": 0.05},
        {"type": "speed", "direction": "faster", "factor": 1.5},
        {"type": "below", "target": "table", "clearance": 0.03},
        {"type": "endpoint", "end": "start", "direction": "up", "amount": 0.05},
        {"type": "profile", "kind": "decelerate", "stop": True},
    ]
    for c in records:
        for k, k_abs in ((1.0, 1.5), (0.5, 0.75), (1.5, 1.75), (0.25, 0.875)):
            out = scaled(c, k, k_abs)
            assert out is not None
            parse_constraints([out], ["ball", "table"])


# -- holds ------------------------------------------------------------------------------------------
def _closer_path() -> np.ndarray:
    p = straight_path()
    p[:, 1] = 0.03 + 0.04 * np.exp(-(p[:, 0] ** 2) / 0.02)  # bends towards the ball: 3 cm from it at x = 0
    return p


def test_a_closer_hold_is_a_max_distance_with_slack() -> None:
    scene, path = ball_scene(), _closer_path()
    c = {"type": "distance", "direction": "closer", "target": "ball", "intensity": 1.0, "text": "closer"}
    hold = hold_from(c, 3, path, scene, nearest=5, slack_m=SLACK)
    assert hold is not None
    d = scene.object("ball").primitive.signed_distance(np.ascontiguousarray(path[:, :3]))
    assert hold["max_distance"] == pytest.approx(np.sort(d)[:5].max() + SLACK, abs=1e-12)
    assert hold["intensity"] == 0.0 and hold[CARRIED_KEY] == 3 and "turn 3" in hold["text"]
    assert hold["direction"] == "closer" and hold["target"] == "ball" and "min_distance" not in hold


def test_a_closer_hold_keeps_the_turn_it_comes_from() -> None:
    """With the path the turn started from, a closer hold lets the mean give back no more than the turn's
    own check leaves: a later path that meets the hold still keeps the turn (without it, the 5 mm slack
    is more than a small turn's room and a path that meets the hold can undo it)."""
    scene = scene_from_dict(
        {
            "objects": [
                {"name": "wall", "shape": "cuboid", "position": [0, 0.15, 1.0], "size": [1.4, 0.02, 0.3]}
            ]
        }
    )

    def beside(gap: float) -> np.ndarray:  # every waypoint ``gap`` from the wall's face at y = 0.14
        p = straight_path()
        p[:, 1] = 0.14 - gap
        return p

    start, result = beside(0.042), beside(0.03)  # the turn came 12 mm closer
    c = {"type": "distance", "direction": "closer", "target": "wall", "intensity": 1.0}
    limit = 0.042 - min(0.02, 0.25 * (0.042 - 0.01))  # its check accepts a mean up to 3.4 cm
    cfg = ObserverConfig()
    loose = hold_from(c, 0, result, scene, nearest=cfg, slack_m=SLACK)
    held = hold_from(c, 0, result, scene, nearest=cfg, slack_m=SLACK, start=start)
    assert loose is not None and loose["max_distance"] == pytest.approx(0.03 + SLACK, abs=1e-9)
    assert held is not None and held["max_distance"] == pytest.approx(limit, abs=1e-9)
    for hold, keeps in ((loose, False), (held, True)):
        assert all(k.passed for k in observe(result, result, scene, [hold]).checks)  # the turn meets it
        later = beside(hold["max_distance"])
        assert all(k.passed for k in observe(result, later, scene, [hold]).checks)
        assert all(k.passed for k in observe(start, later, scene, [c]).checks) is keeps


def test_a_closer_hold_never_loosens_the_turns_own_bound() -> None:
    scene, path = ball_scene(), _closer_path()
    c = {
        "type": "distance",
        "direction": "closer",
        "target": "ball",
        "max_distance": 0.02,
        "min_distance": 0.01,
    }
    hold = hold_from(c, 0, path, scene, nearest=5, slack_m=SLACK)
    assert hold is not None and hold["max_distance"] == 0.02 and hold["min_distance"] == 0.01


def test_a_farther_hold_is_a_min_distance_with_slack() -> None:
    scene, path = ball_scene(), straight_path()
    c = {"type": "distance", "direction": "farther", "target": "ball"}
    hold = hold_from(c, 1, path, scene, nearest=5, slack_m=SLACK)
    assert hold is not None
    d = scene.object("ball").primitive.signed_distance(np.ascontiguousarray(path[:, :3]))
    assert hold["min_distance"] == pytest.approx(d.min() - SLACK, abs=1e-12)
    own_bound = hold_from({**c, "min_distance": 0.5}, 1, path, scene, nearest=5, slack_m=SLACK)
    assert own_bound is not None and own_bound["min_distance"] == 0.5
    touching = hold_from(c, 1, path, scene, nearest=5, slack_m=1.0)
    assert touching is not None and touching["min_distance"] == 0.0


@pytest.mark.parametrize(
    "c",
    [
        {"type": "distance", "direction": "closer", "target": "ball"},
        {"type": "distance", "direction": "farther", "target": "ball"},
        {"type": "distance", "direction": "closer", "target": "ball", "max_distance": 0.5},
    ],
)
def test_a_hold_is_met_by_the_path_it_came_from(c: dict[str, Any]) -> None:
    scene, path = ball_scene(), _closer_path()
    hold = hold_from(c, 0, path, scene, nearest=5, slack_m=SLACK)
    assert hold is not None
    verdict = observe(path, path, scene, parse_constraints([hold], scene.names), ObserverConfig())
    assert all(check.passed for check in verdict.checks), [ch.to_dict() for ch in verdict.checks]


def test_a_hold_fails_on_a_path_that_gave_back_more_than_the_slack() -> None:
    scene, path = ball_scene(), _closer_path()
    c = {"type": "distance", "direction": "closer", "target": "ball"}
    hold = hold_from(c, 0, path, scene, nearest=5, slack_m=SLACK)
    assert hold is not None
    back = path.copy()
    back[:, 1] -= 0.02  # 2 cm farther from the ball everywhere
    verdict = observe(path, back, scene, parse_constraints([hold], scene.names), ObserverConfig())
    assert not all(check.passed for check in verdict.checks)


@pytest.mark.parametrize(
    "c",
    [
        {"type": "above", "target": "table", "clearance": 0.05, "order": 1, "importance": 2.0},
        {"type": "endpoint", "end": "goal", "target": "ball", "relation": "next_to", "order": 0},
    ],
)
def test_absolute_constraints_are_their_own_hold(c: dict[str, Any]) -> None:
    hold = hold_from(c, 4, straight_path(), ball_scene(), nearest=5, slack_m=SLACK)
    assert hold is not None
    assert {k: v for k, v in hold.items() if k not in (CARRIED_KEY, "text")} == {
        k: v for k, v in c.items() if k not in ("order", "importance")
    }
    assert hold[CARRIED_KEY] == 4


@pytest.mark.parametrize(
    "c",
    [
        {"type": "cartesian", "direction": "up"},
        {"type": "speed", "direction": "slower", "target": "ball"},
        {"type": "profile", "kind": "decelerate"},
        {"type": "endpoint", "end": "goal", "direction": "left", "amount": 0.05},
    ],
)
def test_relative_constraints_have_no_hold(c: dict[str, Any]) -> None:
    assert hold_from(c, 0, straight_path(), ball_scene(), nearest=5, slack_m=SLACK) is None


def test_every_hold_is_a_valid_record() -> None:
    scene, path = ball_scene(), _closer_path()
    for c in (
        {"type": "distance", "direction": "closer", "target": "ball", "min_distance": 0.01},
        {"type": "distance", "direction": "farther", "target": "ball", "max_distance": 0.4},
        {"type": "below", "target": "table"},
    ):
        hold = hold_from(c, 0, path, scene, nearest=5, slack_m=SLACK)
        assert hold is not None
        (record,) = parse_constraints([hold], scene.names)
        assert record.intensity == (0.0 if c["type"] == "distance" else 1.0)
