"""gelato.Session on the real pipeline: turn semantics, more/less, undo/redo/reset, files, errors, threads.

No solver is mocked: every turn runs the parser, the agents and the observer on the built-in dinner
table (40 waypoints). The numbers the session reports are checked against numbers computed here from
the primitives (``session_scene``). One module-scoped session plays a typical conversation; tests that
change a session work on a copy of it (``Session.from_dict``, no solve) or on a fresh one.
"""

from __future__ import annotations

import json
import math
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gelato.agents import observe
from gelato.errors import (
    AmbiguousObjectError,
    ConstraintError,
    GelatoError,
    InputError,
    SessionError,
    UnknownObjectError,
)
from gelato.session import Reply, Session, Turn
from gelato.session.adjust import CARRIED_KEY

from .session_scene import (
    MARGIN_M,
    clearance,
    copy_session,
    demo_session,
    displacement,
    near,
    snapshot,
)

BOWL = "red bowl"
#: the conversation of the module fixture, turn by turn
PLAY = (
    "move closer to the red bowl",  # 0: instruction
    "more",  # 1: more of 0, on 0's path
    "ok, a bit more please",  # 2: more of 0 at half intensity, on 1's path
    "that's too much",  # 3: less of 2, from 1's path
    "go higher",  # 4: instruction, keeps 0, 1 and 3
    "slow down near the vase",  # 5: speed only
)


@pytest.fixture(scope="module")
def played() -> Session:
    session = demo_session()
    for text in PLAY:
        session.apply(text)
    return session


@pytest.fixture(scope="module")
def closer_then_farther() -> Session:
    session = demo_session()
    session.apply("move closer to the red bowl")
    session.apply("move farther from the red bowl")
    return session


@pytest.fixture()
def session(played: Session) -> Session:
    """A copy of the played conversation that a test may change."""
    return copy_session(played)


# -- turn semantics ---------------------------------------------------------------------------------
def test_the_conversation_makes_one_turn_per_line_and_each_succeeds(played: Session) -> None:
    turns = played.turns
    assert [t.instruction for t in turns] == [p.strip() for p in PLAY]
    assert [t.kind for t in turns] == ["instruction", "more", "more", "less", "instruction", "instruction"]
    assert [t.index for t in turns] == list(range(len(PLAY)))
    assert all(t.success for t in turns), [t.summary for t in turns if not t.success]
    assert played.current == len(PLAY) - 1 and played.lineage == list(range(len(PLAY)))
    assert played.history == played.turns


def test_each_turn_reshapes_the_shown_path(played: Session) -> None:
    turns = played.turns
    for t in turns:
        assert t.parent == t.index - 1
    # "too much" solves the last change again from where it started: the path before turn 2
    assert [t.base for t in turns] == [-1, 0, 1, 1, 3, 4]
    for t in turns:
        start = played.original if t.base < 0 else turns[t.base].trajectory
        assert len(t.trajectory) == len(start)
        assert np.array_equal(t.trajectory[0], start[0])  # the robot is where it is


def test_checks_measure_before_on_the_path_the_turn_started_from(played: Session) -> None:
    turns, scene = played.turns, played.scene
    for t in turns[:4]:  # closer, more, a bit more, too much: the first check is the bowl distance
        start = played.original if t.base < 0 else turns[t.base].trajectory
        first = t.checks[0]
        assert first["kind"] == "distance" and first["constraint"] == 0
        assert first["before"] == pytest.approx(near(scene, BOWL, start), abs=1e-12)
        # the nearest 20 cm of the turn's path, counted along the path it started from
        assert first["after"] == pytest.approx(near(scene, BOWL, t.trajectory, along=start), abs=1e-12)
    higher = turns[4].checks[0]
    assert higher["kind"] == "cartesian"
    # "go higher" is judged away from the bowl the carried hold keeps (the more specific words win
    # there): the waypoints after the start beyond 0.15 m of it, or 0.15 m past the nearest approach
    start = turns[3].trajectory
    d = scene.signed_distances(start[:, :3])[:, scene.index(BOWL)]
    part = d > max(0.15, d.min() + 0.15)
    part[0] = False
    assert part.sum() >= 10
    assert higher["before"] == pytest.approx(start[part, 2].mean(), abs=1e-12)
    assert higher["after"] == pytest.approx(turns[4].trajectory[part, 2].mean(), abs=1e-12)


def test_a_turns_checks_pass_against_the_path_before_it(played: Session) -> None:
    turns = played.turns
    for t in turns:
        start = played.original if t.base < 0 else turns[t.base].trajectory
        verdict = observe(start, t.trajectory, played.scene, t.constraints)
        assert [c.passed for c in verdict.checks] == [c["passed"] for c in t.checks]
        assert all(c.passed for c in verdict.checks)
        # the same checks against the session's original would read other numbers from turn 1 on
    assert turns[1].checks[0]["before"] < turns[0].checks[0]["before"] - 0.05


def test_closer_gets_closer_and_more_gets_closer_again(played: Session) -> None:
    scene, turns = played.scene, played.turns
    d = [near(scene, BOWL, played.original)] + [near(scene, BOWL, t.trajectory) for t in turns[:3]]
    assert d[1] < d[0] - 0.02  # closer, by the observer's 2 cm at least
    assert d[2] < d[1] - 1e-3  # more: closer again than the turn before it
    assert d[3] < d[2] - 1e-4  # a bit more: closer still
    assert turns[1].source == 0 and turns[2].source == 0
    assert turns[1].own_constraints[0]["intensity"] == pytest.approx(1.0)
    assert turns[2].own_constraints[0]["intensity"] == pytest.approx(0.5)


def test_a_bit_more_moves_less_than_more(played: Session) -> None:
    s = copy_session(played)
    s.show(0)
    more = s.apply("more")
    s.show(0)
    bit = s.apply("a bit more")
    start = played.turns[0].trajectory
    assert more.parent == bit.parent == 0
    assert 0.0 < displacement(bit.trajectory, start) < displacement(more.trajectory, start)
    assert (
        near(s.scene, BOWL, more.trajectory)
        < near(s.scene, BOWL, bit.trajectory)
        < near(s.scene, BOWL, start)
    )


def test_too_much_backs_off_but_keeps_the_direction(played: Session) -> None:
    scene, turns = played.scene, played.turns
    less, too_far, base = turns[3], turns[2], turns[1]
    assert less.kind == "less" and less.replaces == 2 and less.source == 0 and less.parent == 2
    moved = displacement(too_far.trajectory, base.trajectory)
    backed = displacement(less.trajectory, base.trajectory)
    assert 0.0 < backed < moved
    # still closer than where the change started, no longer as close as the too-much turn
    assert near(scene, BOWL, too_far.trajectory) < near(scene, BOWL, less.trajectory)
    assert near(scene, BOWL, less.trajectory) < near(scene, BOWL, base.trajectory)
    check = next(c for c in less.sanity if c["kind"] == "backs_off")
    assert check["passed"]
    assert check["before"] == pytest.approx(moved, abs=1e-12)
    assert check["after"] == pytest.approx(backed, abs=1e-12)


def test_too_much_is_the_blend_the_observer_accepted(played: Session) -> None:
    base, too_far, less = (played.turns[i].trajectory for i in (1, 2, 3))
    assert np.allclose(less, base + 0.5 * (too_far - base), rtol=0.0, atol=1e-12)


def test_a_bit_too_much_backs_off_less_than_too_much(played: Session) -> None:
    s = copy_session(played)
    s.show(2)
    a_bit = s.apply("a bit too much")
    base, too_far = played.turns[1].trajectory, played.turns[2].trajectory
    assert a_bit.kind == "less" and a_bit.replaces == 2 and a_bit.success
    assert (
        displacement(played.turns[3].trajectory, base)
        < displacement(a_bit.trajectory, base)
        < displacement(too_far, base)
    )


def test_an_adjustment_inside_an_instruction_is_an_instruction(played: Session) -> None:
    s = copy_session(played)
    turn = s.apply("a bit more to the left")
    assert turn.kind == "instruction" and turn.source is None
    own = turn.own_constraints
    assert [(c["type"], c["direction"]) for c in own] == [("cartesian", "left")]
    assert turn.parent == len(PLAY) - 1 and turn.success


def test_less_of_a_more_replaces_the_more(played: Session) -> None:
    s = copy_session(played)
    s.show(1)
    less = s.apply("less")
    assert less.kind == "less" and less.replaces == 1 and less.base == 0 and less.source == 0
    assert [c[CARRIED_KEY] for c in less.carried] == [0]  # the replaced turn is not carried


# -- earlier constraints ----------------------------------------------------------------------------
def test_go_higher_keeps_the_path_closer_to_the_bowl(played: Session) -> None:
    scene, higher = played.scene, played.turns[4]
    assert higher.trajectory[1:, 2].mean() > played.turns[3].trajectory[1:, 2].mean() + 0.02
    assert near(scene, BOWL, higher.trajectory) < near(scene, BOWL, played.original) - 0.02
    carried = higher.carried
    assert carried and all(c["type"] == "distance" and c["target"] == BOWL for c in carried)
    assert {c[CARRIED_KEY] for c in carried} == {0, 1, 3}  # turn 2 is replaced by its "too much"
    assert all(c["intensity"] == 0.0 and c.get("max_distance") is not None for c in carried)
    assert [k["turn"] for k in higher.kept] == [0, 1, 3] and all(k["passed"] for k in higher.kept)
    assert higher.undoes == () and higher.dropped == ()
    assert "keeps turn 0, 1, 3" in higher.summary


def test_kept_judges_each_earlier_turn_against_the_path_it_started_from(played: Session) -> None:
    turns, scene = played.turns, played.scene
    higher = turns[4]
    for k in higher.kept:
        earlier = turns[k["turn"]]
        start = played.original if earlier.base < 0 else turns[earlier.base].trajectory
        first = k["checks"][0]
        assert first["before"] == pytest.approx(near(scene, BOWL, start), abs=1e-12)
        assert first["after"] == pytest.approx(near(scene, BOWL, higher.trajectory, along=start), abs=1e-12)


def test_a_speed_only_turn_keeps_every_position(played: Session) -> None:
    higher, slow = played.turns[4], played.turns[5]
    assert [c["type"] for c in slow.own_constraints] == ["speed"]
    assert np.array_equal(slow.trajectory[:, :3], higher.trajectory[:, :3])
    vase = played.scene.object("vase").primitive.signed_distance(np.ascontiguousarray(slow.trajectory[:, :3]))
    nearest = np.argsort(vase)[:5]
    assert np.all(slow.trajectory[nearest, 3] < higher.trajectory[nearest, 3])


def test_farther_after_closer_undoes_the_first_turn(closer_then_farther: Session) -> None:
    closer, farther = closer_then_farther.turns
    scene = closer_then_farther.scene
    assert closer.success and farther.success
    assert near(scene, BOWL, farther.trajectory) > near(scene, BOWL, closer.trajectory) + 0.02
    assert farther.undoes == (0,) and farther.dropped == (0,)
    assert farther.carried == ()  # the contradicted hold was left out of the solve
    assert farther.kept[0]["turn"] == 0 and not farther.kept[0]["passed"]
    assert "undoes turn 0" in farther.summary


def test_a_dropped_hold_is_not_carried_again(closer_then_farther: Session) -> None:
    s = copy_session(closer_then_farther)
    higher = s.apply("go higher")
    # turn 1 dropped turn 0's hold ("within 8 cm of the bowl"), which the path no longer meets: carrying
    # it again made every later solve fail, run the certified stage, and drop turn 1's hold with it
    assert higher.success and higher.dropped == () and higher.undoes == ()
    assert {c[CARRIED_KEY] for c in higher.carried} == {1}
    assert [c["type"] for c in higher.carried] == ["distance"] and higher.carried[0].get("min_distance")
    assert [k["turn"] for k in higher.kept] == [1] and higher.kept[0]["passed"]
    slow = s.apply("slow down near the vase")
    assert slow.success and slow.dropped == () and {c[CARRIED_KEY] for c in slow.carried} == {1}
    assert np.array_equal(slow.trajectory[:, :3], higher.trajectory[:, :3])


def test_every_successful_turn_keeps_the_margin_to_every_object(
    played: Session, closer_then_farther: Session
) -> None:
    assert clearance(played.scene, played.original) >= MARGIN_M  # nothing inherited from the original
    for s in (played, closer_then_farther):
        for t in s.turns:
            assert t.success
            assert clearance(s.scene, t.trajectory) >= MARGIN_M - 1e-4, t.summary
            assert t.safety["passed"] and t.safety["penetrating_waypoints"] == 0
            assert t.safety["margin"] == MARGIN_M
            # the observer samples segments every 5 mm, this file every 2 mm
            assert t.safety["min_clearance"] == pytest.approx(clearance(s.scene, t.trajectory), abs=1e-3)


def test_a_turn_the_table_blocks_fails_and_names_it() -> None:
    """30 cm down would cross the table top 23 cm below: not a success that stops at the margin (issue
    #19), but a failure whose conflict names the table and the room left; 15 cm down is done."""
    s = demo_session()
    turn = s.apply("go lower by 30 cm")
    assert not turn.success
    (conflict,) = [c for c in turn.conflicts if c["rule"] == "blocked_shift"]
    assert conflict["object"] == "table" and 0.1 < conflict["room_m"] < 0.3
    s = demo_session()
    done = s.apply("go lower by 15 cm")
    assert done.success, done.failures()
    assert clearance(s.scene, done.trajectory) >= MARGIN_M - 1e-4
    assert done.trajectory[1:, 2].mean() < s.original[1:, 2].mean() - 0.1


def test_a_failed_turn_is_shown_says_why_and_is_never_carried() -> None:
    s = demo_session()
    s.apply("move closer to the red bowl")
    failed = s.apply("go below the table")  # the path would have to pass through the table
    assert not failed.success and not failed.complete
    assert failed.failures() and "not done" in failed.summary
    assert s.current == failed.index == 1
    later = s.apply("go higher")
    assert {c[CARRIED_KEY] for c in later.carried} == {0}  # only the turn that succeeded
    assert [k["turn"] for k in later.kept] == [0]


# -- undo / redo / reset / show ---------------------------------------------------------------------
def test_undo_and_redo_walk_the_lineage(session: Session, played: Session) -> None:
    last = len(PLAY) - 1
    assert session.undo() == last - 1
    assert np.array_equal(session.trajectory, played.turns[last - 1].trajectory)
    assert session.undo() == last - 2 and session.can_redo
    assert session.redo() == last - 1
    assert session.redo() == last and not session.can_redo
    assert np.array_equal(session.trajectory, played.turns[last].trajectory)
    with pytest.raises(SessionError, match="nothing to redo"):
        session.redo()


def test_undo_after_less_shows_the_too_much_turn(session: Session) -> None:
    session.show(3)
    assert session.undo() == 2  # the parent is the turn that was shown, not the less's base


def test_undo_to_the_original_then_nothing_to_undo(session: Session, played: Session) -> None:
    for expected in range(len(PLAY) - 2, -2, -1):
        assert session.undo() == expected
    assert session.current == -1 and session.current_turn is None and not session.can_undo
    assert np.array_equal(session.trajectory, played.original)
    with pytest.raises(SessionError, match="nothing to undo"):
        session.undo()


def test_reset_then_redo_replays_turn_by_turn(session: Session, played: Session) -> None:
    assert session.reset() == -1
    assert np.array_equal(session.trajectory, played.original)
    replayed = [session.redo() for _ in range(len(PLAY))]
    assert replayed == list(range(len(PLAY)))
    assert not session.can_redo and session.lineage == list(range(len(PLAY)))


def test_reset_after_undo_replays_the_undone_turns_too(session: Session) -> None:
    session.undo()
    session.undo()
    session.reset()
    assert [session.redo() for _ in range(len(PLAY))] == list(range(len(PLAY)))


def test_a_new_turn_after_undo_clears_redo_and_keeps_the_old_turns(session: Session, played: Session) -> None:
    session.undo()
    session.undo()  # shows turn 3
    turn = session.apply("move left")
    n = len(PLAY)
    assert turn.index == n and turn.parent == 3 and turn.base == 3
    assert not session.can_redo
    assert len(session.turns) == n + 1
    assert session.turns[4].parent == 3 and session.turns[5].parent == 4  # the old branch is kept
    assert np.array_equal(session.turns[5].trajectory, played.turns[5].trajectory)
    assert session.lineage == [0, 1, 2, 3, n]
    assert session.show(5) == 5 and session.lineage == [0, 1, 2, 3, 4, 5]
    assert session.undo() == 4


def test_a_turn_on_another_branch_carries_only_its_own_lineage(session: Session) -> None:
    session.show(0)
    turn = session.apply("go higher")
    assert turn.parent == 0
    assert {c[CARRIED_KEY] for c in turn.carried} == {0}
    assert [k["turn"] for k in turn.kept] == [0]


def test_show_moves_to_any_turn_and_clears_redo(session: Session, played: Session) -> None:
    session.undo()
    assert session.can_redo
    assert session.show(2) == 2 and not session.can_redo
    assert np.array_equal(session.trajectory, played.turns[2].trajectory)
    assert session.lineage == [0, 1, 2]
    assert session.show(-1) == -1 and np.array_equal(session.trajectory, played.original)


def test_show_of_the_shown_turn_keeps_redo(session: Session) -> None:
    session.undo()
    session.show(session.current)
    assert session.can_redo


@pytest.mark.parametrize("index", [-2, len(PLAY), 99])
def test_show_of_no_turn_is_an_error_and_changes_nothing(session: Session, index: int) -> None:
    session.undo()
    before = snapshot(session)
    with pytest.raises(SessionError, match="no turn"):
        session.show(index)
    assert snapshot(session) == before


def test_trajectories_are_read_only(played: Session) -> None:
    for path in (played.original, played.trajectory, played.turns[0].trajectory):
        with pytest.raises(ValueError):
            path[0, 0] = 1.0


# -- errors mid-session -----------------------------------------------------------------------------
BAD_REQUESTS: list[tuple[Any, type[GelatoError], str]] = [
    ("move closer to the piano", UnknownObjectError, "piano"),
    ("move closer to the bowl", AmbiguousObjectError, "ambiguous"),
    ("execute a spiral", SessionError, "can be done"),
    ("", SessionError, "empty"),
    ("   ", SessionError, "empty"),
    ([{"type": "distance"}], ConstraintError, "direction"),
    ([{"type": "warp", "target": "vase"}], ConstraintError, "unknown type"),
    ([{"type": "distance", "direction": "closer", "target": "piano"}], UnknownObjectError, "piano"),
    (
        [{"type": "distance", "direction": "closer", "target": "vase", "intensity": -1}],
        ConstraintError,
        "intensity",
    ),
    ([42], ConstraintError, "JSON object"),
]


@pytest.mark.parametrize(("request_", "error", "words"), BAD_REQUESTS)
def test_a_request_that_cannot_be_done_leaves_the_session_unchanged(
    session: Session, request_: Any, error: type[GelatoError], words: str
) -> None:
    session.undo()  # something on the redo stack that a failed request must not clear
    before = snapshot(session)
    with pytest.raises(error, match=words):
        session.apply(request_)
    assert snapshot(session) == before


@pytest.mark.parametrize("word", ["more", "a bit more", "less", "too much"])
def test_adjusting_before_any_instruction_is_an_error(word: str) -> None:
    s = demo_session()
    with pytest.raises(SessionError, match="nothing to"):
        s.apply(word)
    assert s.turns == () and s.current == -1


def test_less_after_undo_to_the_original_is_an_error(session: Session) -> None:
    session.reset()
    before = snapshot(session)
    with pytest.raises(SessionError, match="nothing to back off"):
        session.less()
    with pytest.raises(SessionError, match="nothing to repeat"):
        session.more()
    assert snapshot(session) == before


@pytest.mark.parametrize("fraction", [0.0, 1.0, -0.5, 2.0])
def test_less_backs_off_a_fraction_strictly_between_0_and_1(session: Session, fraction: float) -> None:
    before = snapshot(session)
    with pytest.raises(SessionError, match="between 0 and 1"):
        session.less(fraction)
    assert snapshot(session) == before


def test_more_of_an_end_at_an_object_has_nothing_to_increase() -> None:
    s = demo_session()
    s.apply([{"type": "endpoint", "end": "goal", "target": "blue bowl", "relation": "next_to"}])
    before = snapshot(s)
    with pytest.raises(SessionError, match="nothing to increase"):
        s.more()
    assert snapshot(s) == before


# -- say --------------------------------------------------------------------------------------------
def test_say_never_raises_and_answers_errors_as_replies(session: Session) -> None:
    shown = session.current_turn
    for text in ("move closer to the piano", "move closer to the bowl", "execute a spiral", "redo"):
        reply = session.say(text)
        assert isinstance(reply, Reply) and reply.kind == "error" and reply.error
        assert reply.turn is shown and reply.message and "\n" not in reply.message
    assert session.say("move closer to the piano").message.startswith("no object 'piano'")


def test_say_does_commands_turns_and_help(session: Session) -> None:
    n = len(session.turns)
    assert session.say("").kind == "empty"
    assert session.say("help").kind == "help"
    assert session.say("quit").kind == "quit" and len(session.turns) == n
    undo = session.say("no, undo that")
    assert undo.kind == "undo" and undo.turn is session.turns[n - 2] and not undo.error
    assert "showing turn" in undo.message
    assert session.say("redo").kind == "redo" and session.current == n - 1
    reply = session.say("a bit more")
    assert reply.kind == "turn" and reply.turn is session.turns[n] and reply.turn.kind == "more"
    assert reply.message == reply.turn.summary
    reset = session.say("start over")
    assert reset.kind == "reset" and reset.turn is None and reset.message == "showing the original path"


def test_say_of_more_on_a_fresh_session_is_an_error_reply() -> None:
    reply = demo_session().say("more")
    assert reply.error and reply.kind == "error" and "nothing to repeat" in reply.message


# -- SESSION.json -----------------------------------------------------------------------------------
def _fields(turn: Turn) -> dict[str, Any]:
    return {k: getattr(turn, k) for k in Turn.__dataclass_fields__ if k not in ("trajectory", "elapsed_s")}


def test_save_and_load_round_trip(played: Session, tmp_path: Path) -> None:
    s = copy_session(played)
    s.undo()
    s.undo()  # current 3, redo [5, 4]
    path = tmp_path / "SESSION.json"
    s.save(path)
    loaded = Session.load(path)
    assert loaded.current == 3 and loaded.to_dict()["redo"] == [5, 4]
    assert loaded.sample == s.sample
    assert loaded.original.tobytes() == played.original.tobytes()
    assert len(loaded.turns) == len(played.turns)
    for a, b in zip(loaded.turns, played.turns, strict=True):
        assert a.trajectory.tobytes() == b.trajectory.tobytes()  # bitwise
        assert _fields(a) == _fields(b)
        assert a.elapsed_s == pytest.approx(b.elapsed_s, abs=1e-6)
        assert a.summary == b.summary
    assert loaded.to_dict() == json.loads(path.read_text())


def test_a_loaded_session_goes_on_as_the_one_it_was_saved_from(played: Session, tmp_path: Path) -> None:
    path = tmp_path / "SESSION.json"
    played.save(path)
    loaded = Session.load(path)
    assert loaded.undo() == len(PLAY) - 2 and loaded.redo() == len(PLAY) - 1
    here = loaded.apply("move closer to the blue bowl")
    there = copy_session(played).apply("move closer to the blue bowl")  # no file in between
    assert here.index == len(PLAY) and here.parent == len(PLAY) - 1
    assert here.trajectory.tobytes() == there.trajectory.tobytes()
    assert here.constraints == there.constraints and {c[CARRIED_KEY] for c in here.carried} == {0, 1, 3}
    more = loaded.apply("more")
    assert more.source == len(PLAY) and more.success


def test_session_json_has_the_contract_layout(played: Session, tmp_path: Path) -> None:
    path = tmp_path / "SESSION.json"
    played.save(path)
    data = json.loads(path.read_text())
    assert {"sample", "turns", "current"} <= set(data)
    assert data["current"] == len(PLAY) - 1
    assert {"objects", "trajectory"} <= set(data["sample"])
    assert data["sample"]["trajectory"] == played.original.tolist()
    assert len(data["turns"]) == len(PLAY)
    for raw, turn in zip(data["turns"], played.turns, strict=True):
        assert {"instruction", "constraints", "success", "checks", "trajectory"} <= set(raw)
        assert raw["instruction"] == turn.instruction and raw["success"] is True
        assert isinstance(raw["constraints"], list) and all("type" in c for c in raw["constraints"])
        for check in raw["checks"]:
            assert {"constraint", "passed", "measure", "before", "after", "threshold"} <= set(check)
        assert np.array(raw["trajectory"]).shape == (len(played.original), 4)


def test_the_original_shown_is_saved_as_current_minus_one(played: Session, tmp_path: Path) -> None:
    s = copy_session(played)
    s.reset()
    s.save(tmp_path / "S.json")
    loaded = Session.load(tmp_path / "S.json")
    assert loaded.current == -1 and loaded.redo() == 0


def _saved(played: Session) -> dict[str, Any]:
    return json.loads(json.dumps(played.to_dict()))


def _malformed(played: Session) -> dict[str, str]:
    """Name -> text of a SESSION.json that must not load."""
    good = _saved(played)

    def edit(change: Any) -> str:
        data = json.loads(json.dumps(good))
        change(data)
        return json.dumps(data)

    nan = edit(lambda d: None).replace(str(good["turns"][1]["trajectory"][3][1]), "NaN", 1)
    return {
        "not JSON": "{'sample': ",
        "a list": "[]",
        "no sample": edit(lambda d: d.pop("sample")),
        "a sample without trajectory": edit(lambda d: d["sample"].pop("trajectory")),
        "turns not a list": edit(lambda d: d.__setitem__("turns", {"0": {}})),
        "current past the turns": edit(lambda d: d.__setitem__("current", len(PLAY))),
        "current a string": edit(lambda d: d.__setitem__("current", "2")),
        "current below -1": edit(lambda d: d.__setitem__("current", -2)),
        "a turn not an object": edit(lambda d: d["turns"].__setitem__(1, "turn")),
        "a turn without trajectory": edit(lambda d: d["turns"][1].pop("trajectory")),
        "a turn with one waypoint less": edit(lambda d: d["turns"][1]["trajectory"].pop()),
        "a turn with 3 columns": edit(
            lambda d: d["turns"][1].__setitem__("trajectory", [w[:3] for w in d["turns"][1]["trajectory"]])
        ),
        "NaN in a trajectory": nan,
        "parent out of range": edit(lambda d: d["turns"][2].__setitem__("parent", 7)),
        "parent itself": edit(lambda d: d["turns"][2].__setitem__("parent", 2)),
        "an unknown kind": edit(lambda d: d["turns"][2].__setitem__("kind", "magic")),
        "redo past the turns": edit(lambda d: d.__setitem__("redo", [len(PLAY)])),
        "checks not a list": edit(lambda d: d["turns"][2].__setitem__("checks", "all passed")),
    }


def test_malformed_session_files_are_one_sentence_input_errors(played: Session, tmp_path: Path) -> None:
    for name, text in _malformed(played).items():
        path = tmp_path / f"{name.replace(' ', '_')}.json"
        path.write_text(text)
        with pytest.raises(InputError) as caught:
            Session.load(path)
        message = str(caught.value)
        assert message and "\n" not in message, name
        assert "Traceback" not in message, name


def test_a_nan_in_a_dict_is_an_input_error_naming_the_turn(played: Session) -> None:
    data = _saved(played)
    data["turns"][1]["trajectory"][3][1] = math.nan
    with pytest.raises(InputError, match="turn 1"):
        Session.from_dict(data, source="S.json")


def test_a_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        Session.load(tmp_path / "nowhere.json")


# -- OUT.json ---------------------------------------------------------------------------------------
OUT_KEYS = {
    "trajectory",
    "original",
    "constraints",
    "checks",
    "safety",
    "unsupported",
    "success",
    "agent",
    "rounds",
    "agents",
}


def _valid_out(out: dict[str, Any], n: int) -> None:
    assert set(out) >= OUT_KEYS, OUT_KEYS - set(out)
    if not out["success"]:
        assert "conflicts" in out and isinstance(out["conflicts"], list)
    assert np.array(out["trajectory"]).shape == (n, 4) and np.array(out["original"]).shape == (n, 4)
    assert {"min_clearance", "penetrating_waypoints"} <= set(out["safety"])
    for check in out["checks"]:
        assert {"constraint", "passed", "measure", "before", "after", "threshold"} <= set(check)
        assert 0 <= check["constraint"] < len(out["constraints"])
    json.loads(json.dumps(out, allow_nan=False))  # valid JSON, no NaN or infinity


def test_out_dict_of_a_turn_is_an_out_json(played: Session) -> None:
    out = played.to_out_dict()
    _valid_out(out, len(played.original))
    last = played.turns[-1]
    assert out["trajectory"] == last.trajectory.tolist()
    assert out["original"] == played.turns[last.base].trajectory.tolist()
    assert out["success"] is True and out["constraints"] == [dict(c) for c in last.constraints]
    assert out["session"]["lineage"] == list(range(len(PLAY)))
    assert out["session"]["original"] == played.original.tolist()


def test_out_dict_of_the_original_is_an_out_json(played: Session) -> None:
    s = copy_session(played)
    s.reset()
    out = s.to_out_dict()
    _valid_out(out, len(played.original))
    assert out["trajectory"] == out["original"] == played.original.tolist()
    assert out["constraints"] == [] and out["success"] is False
    assert out["session"]["lineage"] == []


def test_out_dict_after_load_is_an_out_json(played: Session) -> None:
    out = copy_session(played).to_out_dict()
    _valid_out(out, len(played.original))
    assert out["agent"] == played.turns[-1].agent


# -- threads ----------------------------------------------------------------------------------------
def test_two_threads_applying_at_once_both_make_turns_on_one_lineage() -> None:
    s = demo_session()
    s.apply("move closer to the red bowl")
    barrier = threading.Barrier(2)
    made: dict[str, Turn] = {}
    errors: list[BaseException] = []

    def worker(text: str) -> None:
        try:
            barrier.wait()
            made[text] = s.apply(text)
        except BaseException as exc:  # surfaced below
            errors.append(exc)

    threads = [threading.Thread(target=worker, args=(t,)) for t in ("go higher", "slow down near the vase")]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert not errors and len(made) == 2
    first, second = sorted(made.values(), key=lambda t: t.index)
    assert (first.index, second.index) == (1, 2)
    assert first.parent == 0 and second.parent == 1 and second.base == 1  # one after the other
    assert s.current == 2 and s.lineage == [0, 1, 2]
    assert [t.index for t in s.turns] == [0, 1, 2]
    assert first.success and second.success


def test_more_twice_moves_an_absolute_target_twice() -> None:
    s = demo_session()
    s.apply("keep at least 20 cm from the vase")
    first, second = s.apply("more"), s.apply("more")
    assert first.own_constraints[0]["min_distance"] > 0.2
    assert second.own_constraints[0]["min_distance"] > first.own_constraints[0]["min_distance"] + 1e-6
