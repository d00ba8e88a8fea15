"""TurnSolver on the real pipeline: holds, the newer words winning, the "less" blend, kept/undoes."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.agents import ObserverConfig, observe
from gelato.session import Session, Turn
from gelato.session.adjust import CARRIED_KEY
from gelato.session.solve import HOLD_SLACK_M, TurnSolver, backs_off

from .session_scene import demo_session, displacement, near, nearest_count, straight_path

BOWL = "red bowl"
HIGHER = [{"type": "cartesian", "direction": "up", "intensity": 1.0}]
FARTHER = [{"type": "distance", "direction": "farther", "target": BOWL, "intensity": 1.0}]
CLOSER = [{"type": "distance", "direction": "closer", "target": BOWL, "intensity": 1.0}]


@pytest.fixture(scope="module")
def closer() -> Session:
    """The dinner table after one turn, "move closer to the red bowl"."""
    session = demo_session()
    session.apply("move closer to the red bowl")
    return session


@pytest.fixture(scope="module")
def solver(closer: Session) -> TurnSolver:
    cfg = ObserverConfig()
    return TurnSolver(closer.scene, cfg, closer.original, {"observer": cfg})


def _first(closer: Session) -> tuple[Turn, np.ndarray]:
    return closer.turns[0], closer.original


def test_holds_keep_what_the_earlier_turn_achieved(closer: Session, solver: TurnSolver) -> None:
    turn, _ = _first(closer)
    (hold,) = solver.holds([_first(closer)])
    assert hold[CARRIED_KEY] == 0 and hold["intensity"] == 0.0 and hold["target"] == BOWL
    bowl = closer.scene.object(BOWL).primitive
    d = bowl.signed_distance(np.ascontiguousarray(turn.trajectory[:, :3]))
    # the farthest of the turn's nearest 20 cm, as the next turn's observer counts them along its start
    k = nearest_count(d, turn.trajectory)
    assert 3 <= k < len(d)
    assert hold["max_distance"] == pytest.approx(np.sort(d)[:k].max() + HOLD_SLACK_M, abs=1e-12)


def test_without_the_hold_go_higher_would_undo_closer(closer: Session, solver: TurnSolver) -> None:
    turn, original = _first(closer)
    scene = closer.scene
    bare = solver.reshape(turn.trajectory, list(HIGHER))
    assert bare.success  # going higher alone is done ...
    judged = observe(original, bare.trajectory, scene, turn.own_constraints)
    assert not all(c.passed for c in judged.checks)  # ... and gives back the approach to the bowl
    assert near(scene, BOWL, bare.trajectory) > near(scene, BOWL, original) - 0.02

    _, fields = solver.judge(turn.trajectory, list(HIGHER), [_first(closer)])
    assert fields["success"] and fields["undoes"] == () and fields["kept"][0]["passed"]
    assert near(scene, BOWL, fields["trajectory"]) < near(scene, BOWL, original) - 0.02
    assert fields["trajectory"][1:, 2].mean() > turn.trajectory[1:, 2].mean() + 0.02
    assert [c.get(CARRIED_KEY) for c in fields["constraints"]] == [None, 0]


def test_a_hold_the_new_words_contradict_is_found_from_geometry(closer: Session, solver: TurnSolver) -> None:
    turn, _ = _first(closer)
    holds = solver.holds([_first(closer)])
    assert solver.contradicted(turn.trajectory, list(FARTHER), holds) == {0}
    assert solver.contradicted(turn.trajectory, list(HIGHER), holds) == set()
    assert solver.contradicted(turn.trajectory, list(FARTHER), []) == set()


def test_the_newer_words_win(closer: Session, solver: TurnSolver) -> None:
    turn, _ = _first(closer)
    result, dropped = solver.solve(turn.trajectory, list(FARTHER), solver.holds([_first(closer)]))
    assert result.success and dropped == (0,)
    assert all(CARRIED_KEY not in c for c in result.constraints)
    scene = closer.scene
    assert near(scene, BOWL, result.trajectory) > near(scene, BOWL, turn.trajectory) + 0.02

    _, fields = solver.judge(turn.trajectory, list(FARTHER), [_first(closer)])
    assert fields["dropped"] == (0,) and fields["undoes"] == (0,) and not fields["kept"][0]["passed"]


def test_judge_decides_every_field_a_turn_needs(closer: Session, solver: TurnSolver) -> None:
    turn, _ = _first(closer)
    _, fields = solver.judge(turn.trajectory, list(HIGHER), [_first(closer)])
    made = Turn(index=1, instruction="go higher", kind="instruction", parent=0, base=0, **fields)
    assert made.success and made.complete and made.agent is not None
    assert made.safety["passed"] and made.safety["min_clearance"] >= 0.01
    assert made.checks[0]["constraint"] == 0 and made.checks[0]["kind"] == "cartesian"


def test_the_blend_is_taken_when_the_observer_accepts_it(closer: Session, solver: TurnSolver) -> None:
    turn, original = _first(closer)
    half = [{**CLOSER[0], "intensity": 0.5}]
    result = solver.blend(original, turn.trajectory, 0.5, half, [])
    assert result is not None and result.success
    assert np.array_equal(result.trajectory, original + 0.5 * (turn.trajectory - original))
    assert result.verdict.checks[0].before == pytest.approx(near(closer.scene, BOWL, original), abs=1e-12)


def test_the_blend_is_refused_when_it_falls_short(closer: Session, solver: TurnSolver) -> None:
    turn, original = _first(closer)
    # 5 % of a ~10 cm approach is ~5 mm, short of the 2 cm a full-intensity "closer" needs
    assert solver.blend(original, turn.trajectory, 0.05, list(CLOSER), []) is None


def test_a_re_solve_that_does_not_back_off_fails_the_turn(closer: Session, solver: TurnSolver) -> None:
    turn, original = _first(closer)
    # a full-intensity record at keep 0.05: the blend is refused, and solving "closer" again from the
    # same start ends where the too-much turn ended, which is no backing off
    _, fields = solver.judge(original, list(CLOSER), [], turn.trajectory, 0.05, 0)
    blended = original + 0.05 * (turn.trajectory - original)
    assert not np.allclose(fields["trajectory"], blended)  # solved, not blended
    check = next(c for c in fields["sanity"] if c["kind"] == "backs_off")
    assert check["before"] == pytest.approx(displacement(turn.trajectory, original), abs=1e-12)
    assert check["after"] == pytest.approx(displacement(fields["trajectory"], original), abs=1e-12)
    assert not check["passed"] and not fields["success"]


def test_less_after_a_turn_that_dropped_a_hold_is_solved_again_and_backs_off() -> None:
    s = demo_session()
    s.apply("move closer to the red bowl")
    farther = s.apply("move farther from the red bowl")
    less = s.apply("less")
    base, too_far = s.turns[0].trajectory, farther.trajectory
    assert less.success and less.replaces == 1 and less.dropped == (0,)
    assert 0.0 < displacement(less.trajectory, base) < displacement(too_far, base)
    assert near(s.scene, BOWL, base) < near(s.scene, BOWL, less.trajectory) < near(s.scene, BOWL, too_far)


def test_kept_judges_each_earlier_turn_against_its_own_start(closer: Session, solver: TurnSolver) -> None:
    turn, original = _first(closer)
    kept, undoes = solver.kept([_first(closer)], turn.trajectory)
    assert undoes == () and kept[0]["passed"] and kept[0]["turn"] == 0
    assert kept[0]["checks"][0]["before"] == pytest.approx(near(closer.scene, BOWL, original), abs=1e-12)
    kept, undoes = solver.kept([_first(closer)], original)  # back where it started: undone
    assert undoes == (0,) and not kept[0]["passed"]


# -- backs_off --------------------------------------------------------------------------------------
def _moved(path: np.ndarray, dx: float) -> np.ndarray:
    out = path.copy()
    out[1:, 0] += dx
    return out


def test_backs_off_measures_the_mean_displacement() -> None:
    start = straight_path(20)
    too_far = _moved(start, 0.10)
    check = backs_off(start, too_far, _moved(start, 0.04), 3)
    assert check["kind"] == "backs_off" and check["passed"]
    assert check["before"] == pytest.approx(0.10 * 19 / 20) and check["after"] == pytest.approx(
        0.04 * 19 / 20
    )
    assert "turn 3" in check["measure"] and "displacement" in check["measure"]


@pytest.mark.parametrize("dx", [0.10, 0.15, -0.12])
def test_backs_off_fails_when_the_change_is_not_smaller(dx: float) -> None:
    start = straight_path(20)
    assert not backs_off(start, _moved(start, 0.10), _moved(start, dx), 0)["passed"]


def test_backs_off_of_a_speed_only_turn_measures_speeds() -> None:
    start = straight_path(20)
    too_far, now = start.copy(), start.copy()
    too_far[:, 3] *= 0.5
    now[:, 3] *= 0.75
    check = backs_off(start, too_far, now, 1)
    assert check["passed"] and "speed" in check["measure"]
    assert check["before"] == pytest.approx(0.1) and check["after"] == pytest.approx(0.05)
    assert not backs_off(start, too_far, too_far, 1)["passed"]
