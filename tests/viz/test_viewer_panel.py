"""The viewer's panel text and 3-D content, without a browser: checks with numbers, history, markers."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.demo import demo_sample
from gelato.session import Session
from gelato.viz.viewer_panel import (
    check_line,
    history_label,
    message_markdown,
    shown_markdown,
    speed_legend_html,
)
from gelato.viz.viewer_scene import speed_colors, target_markers


@pytest.fixture(scope="module")
def session() -> Session:
    s = Session.from_sample(demo_sample())
    assert not s.say("move closer to the red bowl").error
    assert not s.say("go higher").error
    return s


def test_a_check_shows_its_verdict_measure_numbers_and_rule() -> None:
    check = {
        "constraint": 0,
        "passed": True,
        "measure": "mean distance of the 5 waypoints nearest the surface of 'red bowl' (m)",
        "before": 0.17532,
        "after": 0.07730,
        "threshold": 0.02,
        "kind": "distance",
        "rule": "before - after >= threshold",
    }
    line = check_line(
        check,
        [
            {
                "type": "distance",
                "direction": "closer",
                "target": "red bowl",
                "intensity": 1.0,
                "text": "move closer to the red bowl",
            }
        ],
    )
    assert line.startswith("- ✓ #0 “move closer to the red bowl”")
    assert "**0.175 → 0.0773**" in line and "(needs before − after ≥ 0.02)" in line
    failed = check_line({**check, "passed": False, "constraint": 5})
    assert failed.startswith("- ✗ #5:")


def test_markdown_special_characters_in_words_are_literal() -> None:
    line = check_line({"passed": True, "measure": "a *b* _c_ <d> |e|", "before": 1.0, "after": 2.0})
    assert "\\*b\\*" in line and "\\_c\\_" in line and "\\<d>" in line and "\\|e\\|" in line
    assert message_markdown("no object '**piano**'", error=True) == "⚠ **no object '\\*\\*piano\\*\\*'**"


def test_the_shown_turn_lists_every_check_safety_and_what_it_keeps(session: Session) -> None:
    turn = session.current_turn
    assert turn is not None and turn.index == 1
    text = shown_markdown(session)
    assert text.startswith("**Shown: turn 1** of 2")
    assert text.count("\n- ") >= len(turn.checks) + 1  # every check, then safety
    assert "safety: min clearance" in text
    assert "keep turn 0" in text  # the carried hold of turn 0, in words
    assert "turn 0 “move closer to the red bowl”" in text  # kept (or not), said


def test_the_original_is_said_when_shown(session: Session) -> None:
    session.show(-1)
    try:
        assert shown_markdown(session).startswith("**Shown: the original path** (2 turns in the history)")
    finally:
        session.show(1)


def test_history_labels_mark_the_shown_turn_and_its_lineage(session: Session) -> None:
    first, second = session.turns
    assert history_label(second, 1, [0, 1]).startswith("▶ 1: go higher")
    assert history_label(first, 1, [0, 1]).startswith("· 0: move closer to the red bowl")
    assert history_label(first, -1, []).startswith("  0:")


def test_the_speed_legend_names_its_ends() -> None:
    html = speed_legend_html(0.05, 0.25)
    assert "0.05 m/s" in html and "0.25 m/s" in html and "linear-gradient" in html


def test_speed_colors_span_the_colormap() -> None:
    colors = speed_colors(np.array([0.0, 0.5, 1.0, 2.0]), 0.0, 1.0, "viridis")
    assert colors.shape == (4, 3) and colors.dtype == np.uint8
    assert np.array_equal(colors[2], colors[3])  # clipped at the top
    assert not np.array_equal(colors[0], colors[2])


def test_markers_are_the_targets_surface_points_nearest_the_path(session: Session) -> None:
    path = session.trajectory
    (marker,) = target_markers(path, session.scene, ["red bowl", "red bowl", "no such object"])
    prim = session.scene.object("red bowl").primitive
    distances = prim.signed_distance(path[:, :3])
    assert marker.waypoint == int(np.argmin(distances))
    assert marker.distance_m == pytest.approx(float(distances.min()))
    assert abs(float(prim.signed_distance(marker.surface_point[None, :])[0])) < 1e-9  # on the surface
    assert np.linalg.norm(marker.surface_point - marker.path_point) == pytest.approx(
        abs(marker.distance_m), abs=1e-9
    )
