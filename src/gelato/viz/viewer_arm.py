"""The arm on the viewer's page (``gelato view --robot panda``): the robot's URDF drawn by viser at the
shown path's configurations, a time slider and **Play**, and its contacts highlighted.

- The arm is the URDF gelato plans with (``example-robot-data``'s ``panda.urdf``, found by
  :mod:`gelato.robot.model`), its visual meshes (``.dae``, read by trimesh through yourdfpy) drawn by
  :class:`viser.extras.ViserUrdf` under a frame at the robot's base pose, ``T_scene_base``; the fingers
  at the open width the planning locks them at.
- **Time (s)** runs over the JointTrajectory's time stamps; **Play** moves the arm along them in real
  time (it reads **Pause** meanwhile, and stops at the end); dragging the slider pauses.
- A contact (:attr:`ArmMotion.contacts`) is shown while the waypoint nearest in time is one of its
  waypoints: the object turns amber (red when it is amber itself), and the link's collision solid —
  the convex hull the clearance check measures (:mod:`gelato.robot.arm_geometry`), placed by the same
  forward kinematics — is drawn over the link in translucent red, with "link ↔ object, clearance" in
  the panel.

Threads: viser calls the controls' callbacks from its pool, the viewer's worker re-plans after a turn,
and a player thread of this class advances the time; one lock keeps the three from interleaving their
updates, and every update goes out as one batch (``atomic()``).
"""

from __future__ import annotations

import functools
import logging
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.errors import GelatoError, InputError
from gelato.geometry import quaternion_xyzw_from_matrix
from gelato.viz.viewer_panel import message_markdown
from gelato.viz.viewer_robot import ArmMotion, ArmPlanner, arm_now_markdown, arm_summary_markdown
from gelato.viz.viewer_scene import ViewerStyle, rgb255

__all__ = ["ArmView", "LinkSolid", "contact_color_for", "link_solids", "load_urdf", "urdf_configuration"]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: the scene node the arm hangs from: the robot's base frame.
ROBOT_NODE = "/robot"
#: seconds between the player's steps (20 updates a second).
_PLAY_TICK_S = 0.05


def load_urdf(robot_name: str) -> Any:
    """The ``yourdfpy.URDF`` of ``robot_name`` with its visual meshes, from the file gelato plans with.

    Its ``package://PKG/...`` mesh paths are resolved against the folder called ``PKG`` that holds the
    URDF (``share/example-robot-data`` in the wheel); other paths are relative to the URDF's folder.

    Raises:
        InputError: yourdfpy is not installed, or the robot is unknown.
    """
    try:
        import yourdfpy
    except ImportError:
        raise InputError(
            "drawing the arm needs yourdfpy; install it with: pip install 'gelato[view]'"
        ) from None
    from gelato.robot.model import ROBOTS, urdf_path

    if robot_name not in ROBOTS:
        raise InputError(f"unknown robot {robot_name!r}; robots: {', '.join(ROBOTS)}")
    urdf = urdf_path(ROBOTS[robot_name])

    def resolve(fname: str) -> str:  # yourdfpy passes the keyword `fname`
        filename = fname
        if filename.startswith("package://"):
            package, _, rest = filename[len("package://") :].partition("/")
            for folder in urdf.parents:
                if folder.name == package:
                    return str(folder / rest)
            return str(urdf.parent / rest)
        return filename if Path(filename).is_absolute() else str(urdf.parent / filename)

    return yourdfpy.URDF.load(
        str(urdf),
        filename_handler=resolve,
        build_collision_scene_graph=False,
        load_collision_meshes=False,
    )


def urdf_configuration(urdf: Any, robot: Any, q_rad: Array) -> Array:
    """The URDF's actuated joints (``urdf.actuated_joint_names``) for the arm's ``q_rad (dof,)``: the arm's
    joints by name, the joints the planning locks (the fingers) at their locked values."""
    from gelato.robot.model import ROBOTS

    locked = dict(ROBOTS[robot.name].locked_joints)
    index = {name: i for i, name in enumerate(robot.joint_names)}
    return np.array(
        [
            q_rad[index[name]] if name in index else locked.get(name, 0.0)
            for name in urdf.actuated_joint_names
        ],
        dtype=np.float64,
    )


@dataclass(frozen=True)
class LinkSolid:
    """One link's collision solids as one mesh, in the frame of the joint that carries it.

    Attributes:
        link: the link's name (``panda_hand``), as contacts name it.
        joint: index into :meth:`ArmGeometry.joint_frames`' frames (0: the base).
        vertices_joint: ``(V, 3)`` metres, the joint's frame.
        faces: ``(F, 3)`` vertex indices, wound outwards.
    """

    link: str
    joint: int
    vertices_joint: Array
    faces: NDArray[np.int64]


@functools.cache
def link_solids(robot_name: str) -> dict[str, LinkSolid]:
    """Every link's collision solids — the convex hulls and finger boxes the arm's clearance is measured
    on (:func:`gelato.robot.arm_geometry.arm_geometry`) — meshed per link."""
    import trimesh

    from gelato.robot.arm_geometry import arm_geometry

    parts: dict[str, list[Any]] = {}
    joints: dict[str, int] = {}
    for shape in arm_geometry(robot_name).shapes:
        parts.setdefault(shape.link, []).append(trimesh.convex.convex_hull(shape.vertices_joint))
        joints[shape.link] = shape.joint
    out = {}
    for link, meshes in parts.items():
        merged: Any = trimesh.util.concatenate(meshes) if len(meshes) > 1 else meshes[0]
        out[link] = LinkSolid(
            link,
            joints[link],
            np.asarray(merged.vertices, dtype=np.float64),
            np.asarray(merged.faces, dtype=np.int64),
        )
    return out


def _wxyz(rotation: Array) -> tuple[float, float, float, float]:
    x, y, z, w = (float(v) for v in quaternion_xyzw_from_matrix(rotation))
    return (w, x, y, z)


class ArmView:
    """The arm of one viewer: its panel controls, its scene nodes and its player.

    Args:
        planner: plans the shown path (:class:`~gelato.viz.viewer_robot.ArmPlanner`).
        style: the viewer's style (``contact_color``, ``contact_object_color``, ``contact_opacity``).

    Raises:
        InputError: yourdfpy is missing (the URDF is read here, before the page exists).
    """

    def __init__(self, planner: ArmPlanner, style: ViewerStyle) -> None:
        from gelato.robot.arm_geometry import arm_geometry

        self.planner = planner
        self.style = style
        self.robot = planner.robot
        self.urdf = load_urdf(self.robot.name)
        self.geometry = arm_geometry(self.robot.name)
        self.solids = link_solids(self.robot.name)
        self.motion: ArmMotion | None = None
        self.error = ""  # why the shown path has no arm (a planning error), else ""
        self.time_s = 0.0  #: the time shown, seconds along the path
        self.playing = False
        self._server: Any = None
        self._urdf_view: Any = None
        self._base_frame: Any = None
        self._solid_nodes: dict[str, Any] = {}
        self._shown_links: set[str] = set()
        # object name -> (its mesh, its own colour, its colour while touched)
        self._object_meshes: dict[str, tuple[Any, tuple[int, ...], tuple[int, int, int]]] = {}
        self._touched_objects: set[str] = set()
        self._lock = threading.RLock()
        self._wake = threading.Event()
        self._stopping = threading.Event()
        self._player: threading.Thread | None = None
        self._play_from: tuple[float, float] = (0.0, 0.0)  # (wall clock, time shown) when Play was pressed

    # -- the page -----------------------------------------------------------------------------------
    def build_panel(self, server: Any) -> None:
        """The **Arm** folder: the **Time (s)** slider, **Play**, the line of the time shown, the summary."""
        viser = _viser()
        gui = server.gui
        self._server = server
        with gui.add_folder("Arm"):
            self.slider = gui.add_slider("Time (s)", min=0.0, max=1.0, step=0.01, initial_value=0.0)
            self.play_button = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
            self.now_md = gui.add_markdown("")
            self.summary_md = gui.add_markdown("planning the arm…")
        self.slider.on_update(self._on_slider)
        self.play_button.on_click(lambda _event: self.toggle())

    def draw(self, object_meshes: dict[str, Any]) -> None:
        """The arm at its base (URDF meshes, fingers open) and its hidden contact solids.

        Args:
            object_meshes: scene object name -> the mesh handle that draws it (its colour is restored
                after a contact).
        """
        from viser.extras import ViserUrdf

        server, base = self._server, self.robot.base
        self._base_frame = server.scene.add_frame(
            ROBOT_NODE,
            show_axes=False,
            position=tuple(float(v) for v in base.position),
            wxyz=_wxyz(np.asarray(base.R_world_local)),
        )
        self._urdf_view = ViserUrdf(server, self.urdf, root_node_name=ROBOT_NODE)
        color = rgb255(self.style.contact_color)
        for link, solid in self.solids.items():
            self._solid_nodes[link] = server.scene.add_mesh_simple(
                f"{ROBOT_NODE}/contacts/{link}",
                vertices=solid.vertices_joint.astype(np.float32),
                faces=solid.faces.astype(np.uint32),
                color=color,
                opacity=self.style.contact_opacity,
                flat_shading=True,
                cast_shadow=False,
                receive_shadow=False,
                visible=False,
            )
        self._object_meshes = {
            name: (mesh, tuple(mesh.color), contact_color_for(mesh.color, self.style))
            for name, mesh in object_meshes.items()
        }
        self._show_time_locked(0.0)

    def extent_points(self) -> Array:
        """``(2, 3)`` the base and a point 0.9 m above it along the base's z axis (scene frame): the room
        the arm takes up, for the camera."""
        base = self.robot.base
        return np.array([base.position, base.world_from_local(np.array([0.0, 0.0, 0.9]))], dtype=np.float64)

    def start(self) -> None:
        """Start the player thread (it sleeps until **Play**)."""
        self._stopping.clear()
        self._player = threading.Thread(target=self._play_loop, name="gelato-viewer-player", daemon=True)
        self._player.start()

    def stop(self, timeout_s: float = 5.0) -> None:
        """Stop the player thread."""
        self._stopping.set()
        self._wake.set()
        if self._player is not None:
            self._player.join(timeout=timeout_s)
            self._player = None

    # -- the shown path -----------------------------------------------------------------------------
    def show_path(self, waypoints: Any) -> None:
        """Draw the arm for the shown path ``(N, 4)``: planned anew when it changed (undo and redo find
        their plan cached), shown from time 0. A planning error is said in the panel; the arm is hidden."""
        w = np.asarray(waypoints, dtype=np.float64)
        with self._lock:
            if self.motion is not None and np.array_equal(self.motion.waypoints, w):
                return
        motion, error = None, ""
        try:  # outside the lock: the player and the slider go on while the arm is planned
            motion = self.planner.plan(w)
        except GelatoError as exc:
            error = str(exc)
        with self._lock, self._server.atomic():
            self._pause_locked()
            self.motion, self.error = motion, error
            self.slider.disabled = self.play_button.disabled = motion is None
            if self._base_frame is not None:
                self._base_frame.visible = motion is not None
            if motion is None:
                said = f"the arm could not be planned: {error}"
                self.summary_md.content = message_markdown(said, error=True)
                self.now_md.content = ""
            else:
                self.slider.max = max(motion.duration_s, 0.01)
                self.slider.step = _slider_step(motion.duration_s)
                self.summary_md.content = arm_summary_markdown(motion)
            self._show_time_locked(0.0)

    # -- time ---------------------------------------------------------------------------------------
    def show_time(self, t_s: float) -> None:
        """Draw the arm at ``t_s`` seconds along the path (clipped to it), its contacts highlighted."""
        with self._lock, self._server.atomic():
            self._show_time_locked(t_s)

    def toggle(self) -> None:
        """**Play** / **Pause**: Play from the time shown (from the start when at the end)."""
        with self._lock, self._server.atomic():
            if self.playing:
                self._pause_locked()
                return
            motion = self.motion
            if motion is None:
                return
            if self.time_s >= motion.duration_s - 1e-9:
                self._show_time_locked(0.0)
            self.playing = True
            self._play_from = (time.perf_counter(), self.time_s)
            self.play_button.label = "Pause"
            self.play_button.icon = _viser().Icon.PLAYER_PAUSE
        self._wake.set()

    def _pause_locked(self) -> None:
        if self.playing:
            self.playing = False
            self.play_button.label = "Play"
            self.play_button.icon = _viser().Icon.PLAYER_PLAY

    def _on_slider(self, event: Any) -> None:
        if event.client is None:  # set by the player or a redraw: already drawn
            return
        with self._lock, self._server.atomic():
            self._pause_locked()  # a drag takes over from the player
            self._show_time_locked(float(self.slider.value))

    def _play_loop(self) -> None:
        while not self._stopping.is_set():
            self._wake.wait()
            self._wake.clear()
            while not self._stopping.wait(_PLAY_TICK_S):
                with self._lock:
                    motion = self.motion
                    if not self.playing or motion is None:
                        break
                    started, t0 = self._play_from
                    t = t0 + time.perf_counter() - started
                    with self._server.atomic():
                        if t >= motion.duration_s:
                            t = motion.duration_s
                            self._pause_locked()
                        self._show_time_locked(t)

    def _show_time_locked(self, t_s: float) -> None:
        """Everything of the time shown: slider, URDF joints, contact solids, touched objects, the line."""
        motion = self.motion
        if motion is None or self._urdf_view is None:
            return
        t = float(np.clip(t_s, 0.0, motion.duration_s))
        self.time_s = t
        if abs(float(self.slider.value) - t) > 1e-9:
            self.slider.value = min(t, float(self.slider.max))
        q = motion.configuration_at(t)
        self._urdf_view.update_cfg(urdf_configuration(self.urdf, self.robot, q))
        contacts = motion.contacts_at(t)
        links = {c.link for c in contacts} | {c.object for c in contacts if c.object in self.solids}
        objects = {c.object for c in contacts if c.object in self._object_meshes}
        if links:
            frames = self.geometry.joint_frames(q[None])[0]  # (dof + 1, 4, 4) in the base frame
            for link in links:
                node, T = self._solid_nodes[link], frames[self.solids[link].joint]
                node.position = tuple(float(v) for v in T[:3, 3])
                node.wxyz = _wxyz(T[:3, :3])
        for link in links ^ self._shown_links:
            self._solid_nodes[link].visible = link in links
        self._shown_links = links
        for name in objects ^ self._touched_objects:
            mesh, own, touched = self._object_meshes[name]
            mesh.color = touched if name in objects else own
        self._touched_objects = objects
        self.now_md.content = arm_now_markdown(motion, t)


def contact_color_for(own: Any, style: ViewerStyle) -> tuple[int, int, int]:
    """The colour of a touched object of colour ``own`` (0-255 RGB): ``style.contact_object_color``, or
    ``style.contact_color`` when the object's own colour is near it (the change must show)."""
    touched = rgb255(style.contact_object_color)
    near = float(np.linalg.norm(np.subtract(own[:3], touched, dtype=np.float64))) < 120.0
    return rgb255(style.contact_color) if near else touched


def _slider_step(duration_s: float) -> float:
    """A slider step of about a thousandth of the motion, at least 0.01 s."""
    return float(max(0.01, 10.0 ** np.floor(np.log10(max(duration_s, 1e-3) / 1000.0))))


def _viser() -> Any:
    from gelato.viz.viewer_viser import import_viser

    return import_viser()
