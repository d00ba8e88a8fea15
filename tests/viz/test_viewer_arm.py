"""The arm on the viewer's page, without a browser: the URDF drawn where the plan puts it, the contact
highlight (object colour, link solid, label), Play, re-planning when the shown path changes, the CLI."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gelato.cli.main import main
from gelato.demo import bottle_sample, demo_sample
from gelato.session import Session

pytest.importorskip("viser", reason="the web viewer needs viser (pip install 'gelato[view]')")
pytest.importorskip("yourdfpy", reason="drawing the arm needs yourdfpy (pip install 'gelato[view]')")
pytest.importorskip("pinocchio", reason="the arm needs gelato[robot]")

from gelato.robot import load_robot
from gelato.robot.arm_geometry import arm_geometry
from gelato.viz.viewer import Viewer
from gelato.viz.viewer_arm import (
    ROBOT_NODE,
    contact_color_for,
    link_solids,
    load_urdf,
    urdf_configuration,
)
from gelato.viz.viewer_scene import ViewerStyle, rgb255

TIMEOUT_S = 60.0


@pytest.fixture(scope="module")
def urdf() -> Any:
    return load_urdf("panda")


def test_every_visual_mesh_of_the_urdf_is_found(urdf: Any) -> None:
    """The package:// paths resolve: every link with a <visual> in the URDF has its meshes."""
    with_visuals = {link.name for link in urdf.robot.links if link.visuals}
    parents = urdf.scene.graph.transforms.parents
    drawn = {parents[name] for name in urdf.scene.geometry}
    assert with_visuals == drawn and len(with_visuals) == 11  # link0-7, hand, two fingers
    assert sum(len(m.faces) for m in urdf.scene.geometry.values()) > 50_000  # the .dae meshes, not boxes


def test_the_drawn_arm_is_where_the_plan_and_the_clearance_check_put_it(urdf: Any) -> None:
    """At random configurations, the URDF's link frames (what viser draws) equal the frames the
    collision check places the link solids in, and its TCP frame is the plan's TCP."""
    robot, geometry = load_robot("panda"), arm_geometry("panda")
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = rng.uniform(robot.limits.lower_rad, robot.limits.upper_rad)
        cfg = urdf_configuration(urdf, robot, q)
        assert cfg[-1] == 0.04  # the fingers open, as the planning locks them
        urdf.update_cfg(cfg)
        frames = geometry.joint_frames(q[None])[0]
        for solid in link_solids("panda").values():
            link = "panda_link0" if solid.joint == 0 else f"panda_link{solid.joint}"
            assert np.allclose(urdf.get_transform(link, "panda_link0"), frames[solid.joint], atol=1e-9)
        p, R = robot.fk_base(q)
        T_tcp = urdf.get_transform("panda_hand_tcp", "panda_link0")
        assert np.allclose(T_tcp[:3, 3], p, atol=1e-9) and np.allclose(T_tcp[:3, :3], R, atol=1e-9)


def test_without_yourdfpy_drawing_the_arm_is_one_sentence(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from gelato.errors import InputError

    monkeypatch.setitem(sys.modules, "yourdfpy", None)  # `import yourdfpy` raises ImportError
    with pytest.raises(InputError, match=r"drawing the arm needs yourdfpy; install it with: pip install"):
        load_urdf("panda")


def test_a_touched_object_changes_colour_whatever_its_own() -> None:
    style = ViewerStyle()
    assert contact_color_for((40, 90, 200), style) == rgb255(style.contact_object_color)
    assert contact_color_for(rgb255("orange"), style) == rgb255(style.contact_color)


def _wait(v: Viewer) -> None:
    assert v.wait_idle(TIMEOUT_S), "the viewer's job did not finish"


@pytest.fixture()
def colliding_viewer() -> Any:
    session = Session.from_sample(bottle_sample(), robot="panda")
    with Viewer(session, port=0, robot="panda") as v:
        yield v


def test_a_contact_colours_the_object_and_the_link_and_is_labelled(colliding_viewer: Viewer) -> None:
    arm = colliding_viewer.arm
    motion = arm.motion
    assert motion is not None and np.array_equal(motion.waypoints, colliding_viewer.session.trajectory)
    bottle, own = arm._object_meshes["red bottle"][:2]
    hand = next(c for c in motion.contacts if c.link == "panda_hand")
    k = hand.waypoints[len(hand.waypoints) // 2]
    arm.show_time(float(motion.times_s[k]))
    assert tuple(bottle.color) == contact_color_for(own, arm.style) != tuple(own)
    solid = arm._solid_nodes["panda_hand"]
    assert solid.visible
    T = arm.geometry.joint_frames(motion.q_rad[k][None])[0][arm.solids["panda_hand"].joint]
    assert np.allclose(solid.position, T[:3, 3], atol=1e-6)  # on the hand, in the base frame
    assert "⚠ **panda\\_hand ↔ red bottle, −" in arm.now_md.content
    assert "panda\\_hand ↔ red bottle" in arm.summary_md.content
    touching = {c.link for c in motion.contacts_at(float(motion.times_s[k]))}
    assert {n for n, node in arm._solid_nodes.items() if node.visible} == touching

    arm.show_time(0.0)  # the start is clear: colours back, solids hidden, no label
    assert tuple(bottle.color) == tuple(own)
    assert not any(node.visible for node in arm._solid_nodes.values())
    assert "no contact" in arm.now_md.content and "⚠" not in arm.now_md.content
    assert arm._object_meshes["table"][0].color == arm._object_meshes["table"][1]


def test_play_moves_the_arm_along_its_time_stamps_and_stops_at_the_end(colliding_viewer: Viewer) -> None:
    arm = colliding_viewer.arm
    joints = list(arm._urdf_view._joint_frames)
    before = [tuple(j.wxyz) for j in joints]
    assert arm.play_button.label == "Play" and arm.slider.max == pytest.approx(arm.motion.duration_s)
    arm.toggle()
    assert arm.playing and arm.play_button.label == "Pause"
    time.sleep(0.6)
    t_half = arm.time_s
    assert 0.2 < t_half < arm.motion.duration_s and arm.slider.value == pytest.approx(t_half)
    assert [tuple(j.wxyz) for j in joints] != before  # the URDF's joints turned
    arm.toggle()  # Pause
    assert not arm.playing and arm.play_button.label == "Play"
    paused = arm.time_s
    time.sleep(0.3)
    assert arm.time_s == paused
    arm.toggle()
    deadline = time.monotonic() + arm.motion.duration_s + 10.0
    while arm.playing and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not arm.playing and arm.play_button.label == "Play"
    assert arm.time_s == arm.motion.duration_s and arm.slider.value == pytest.approx(arm.motion.duration_s)
    assert np.allclose(arm._urdf_view._urdf.cfg[:7], arm.motion.q_rad[-1])
    arm.toggle()  # Play at the end starts again from the start
    assert arm.playing and arm.time_s < 0.2
    arm.toggle()


def test_the_arm_is_planned_again_when_the_shown_path_changes() -> None:
    session = Session.from_sample(bottle_sample(), robot="panda")
    with Viewer(session, port=0, robot="panda") as v:
        first = v.arm.motion
        assert first.contacts
        assert v.submit("go higher")
        _wait(v)
        assert session.current == 0
        assert np.array_equal(v.arm.motion.waypoints, session.trajectory)
        assert v.arm.motion is not first and v.arm.time_s == 0.0
        assert v.press("Undo")
        _wait(v)
        assert v.arm.motion is first  # the original's plan again (cached)
        assert v.press("Redo")
        _wait(v)
        assert np.array_equal(v.arm.motion.waypoints, session.trajectory)
        assert v.press("Reset")
        _wait(v)
        assert v.arm.motion is first


def test_without_robot_nothing_of_the_arm_is_drawn() -> None:
    with Viewer(Session.from_sample(demo_sample()), port=0) as v:
        assert v.arm is None
        assert ROBOT_NODE not in v._server.scene._handle_from_node_name
        assert not any(t.name == "gelato-viewer-player" for t in threading.enumerate())


def test_the_player_thread_stops_with_the_viewer() -> None:
    v = Viewer(
        Session.from_sample(bottle_sample(height_m=0.42), robot="panda"), port=0, robot="panda"
    ).start()
    v.arm.toggle()
    v.stop()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(
        t.name == "gelato-viewer-player" for t in threading.enumerate()
    ):
        time.sleep(0.05)
    assert not any(t.name == "gelato-viewer-player" for t in threading.enumerate())


def test_cli_unknown_robot_is_one_sentence_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    sample = tmp_path / "bottle.json"
    data = bottle_sample()
    del data["robot"]
    sample.write_text(json.dumps(data))
    with pytest.raises(SystemExit) as info:
        main(["view", str(sample), "--robot", "ur5", "--port", "0"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "unknown robot 'ur5'; robots: panda" in err and err.strip().count("\n") == 0, err


def test_a_path_that_cannot_be_planned_is_a_message_and_hides_the_arm(
    colliding_viewer: Viewer, monkeypatch: pytest.MonkeyPatch
) -> None:
    from gelato.errors import InputError

    arm = colliding_viewer.arm

    def refuse(waypoints: Any) -> Any:
        raise InputError("no plan for this path")

    monkeypatch.setattr(arm.planner, "plan", refuse)
    assert colliding_viewer.submit("go higher")
    _wait(colliding_viewer)
    assert (
        arm.motion is None and "the arm could not be planned: no plan for this path" in arm.summary_md.content
    )
    assert not arm._base_frame.visible and arm.slider.disabled and arm.play_button.disabled
    arm.toggle()  # Play does nothing without a motion
    assert not arm.playing
    monkeypatch.undo()
    assert colliding_viewer.press("Undo")
    _wait(colliding_viewer)
    assert arm.motion is not None and arm._base_frame.visible and not arm.slider.disabled
