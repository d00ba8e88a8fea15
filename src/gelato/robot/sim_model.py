"""The MuJoCo model of an arm placed in a scene, built as an ``MjSpec`` from what gelato already reads.

Where each part comes from:

* **the chain** — pinocchio's reduced model of the URDF (:func:`gelato.robot.model._pinocchio_model`:
  ``example-robot-data``'s ``panda.urdf``, the fingers locked open): one MuJoCo body per revolute
  joint at the joint's placement, with the joint's axis, position limits (the datasheet's) and the
  URDF's damping, and the link's mass, centre of mass and inertia as pinocchio merged them (the hand
  and the open fingers belong to joint 7's body, as in gelato's kinematics). The base link is a static
  body at the robot entry's ``T_scene_base``.
* **the collision solids** — those of gelato's whole-arm model (:func:`gelato.robot.arm_geometry.
  arm_geometry`): the URDF's STL meshes, as their convex hulls (MuJoCo collides any mesh as its hull,
  so this is the same solid either way), and the fingers' boxes. Each geom is named after its solid
  and remembers its link, so a contact names the link gelato's reports name. Self-collision is the
  SRDF's: the link pairs it leaves to each other are explicit contact pairs, every other robot pair
  is off (the bit masks below).
* **what is drawn** — the URDF's visual meshes (COLLADA ``.dae``, which MuJoCo cannot read) converted
  by trimesh (its COLLADA reader, pycollada) into vertex and face arrays, one mesh per link and colour,
  cached under ``~/.cache/gelato/mujoco-visual``. Without trimesh the collision solids are drawn.
  Visual geoms never collide.
* **the scene** — one static body per object (:data:`GEOM_BUILDERS`: sphere, cuboid, cylinder, capsule
  and infinite plane map to MuJoCo's own geoms; a cone is a convex mesh of gelato's tessellation; a
  finite plane a 0.1 mm thick box, as the whole-arm model has it).
* **the actuators** — one position actuator per joint, force ``kp (u − q) − kv q̇`` clamped at the
  URDF's effort limit; :mod:`gelato.robot.simulate` puts its feed-forward into the set point ``u``.

Contact bit masks: robot solids ``contype 1, conaffinity 0``, objects ``contype 0, conaffinity 1``: a
link meets an object, two links never by default, two objects never (they are static anyway).
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import logging
import os
import sys
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError
from gelato.geometry import Pose, quaternion_xyzw_from_matrix
from gelato.robot._deps import require
from gelato.robot.model import Robot

__all__ = ["GEOM_BUILDERS", "SimModel", "build_sim_model", "import_mujoco"]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: a finite plane is a box this thick (the whole-arm model's coal mapping does the same)
THIN_PLANE_M = 1e-4
#: segments of a cone's tessellation (its mesh lies within r (1 − cos(π/64)) = 0.12 % r of the cone)
CONE_SEGMENTS = 64
#: bump when the cached visual arrays change layout
_VISUAL_CACHE_VERSION = 1

ROBOT_CONTYPE, ROBOT_CONAFFINITY = 1, 0
OBJECT_CONTYPE, OBJECT_CONAFFINITY = 0, 1
#: geom groups: objects and drawn robot parts 0/2, hidden collision solids 3 (MuJoCo draws 0-2)
VISUAL_GROUP, HIDDEN_GROUP = 2, 3

_OBJECT_RGBA = (0.62, 0.66, 0.72, 1.0)
_TABLE_RGBA = (0.72, 0.60, 0.45, 1.0)
_ROBOT_RGBA = (0.85, 0.86, 0.88, 1.0)


def import_mujoco() -> Any:
    """Import mujoco, choosing EGL for off-screen rendering on Linux first when ``MUJOCO_GL`` is unset
    (mujoco reads it once, at its first import)."""
    if sys.platform.startswith("linux"):
        os.environ.setdefault("MUJOCO_GL", "egl")
    return require("mujoco", "the MuJoCo simulation")


@dataclass(frozen=True)
class SimModel:
    """A compiled MuJoCo model of the arm in its scene, and how to read it.

    Attributes:
        model: the ``mujoco.MjModel``.
        robot: the arm (its base placed as in the model).
        qpos_adr: ``(dof,)`` each arm joint's address in ``qpos`` (and ``qvel``: hinges, the same).
        kp_nm_per_rad, kv_nms_per_rad: ``(dof,)`` the position actuators' gains.
        torque_limit_nm: ``(dof,)`` the actuators' force limits (the URDF's efforts).
        geom_link: per geom, the robot link its solid belongs to (None: not a robot solid).
        geom_object: per geom, the scene object it is (None: not an object).
        tcp_site: id of the site at gelato's TCP (``gelato_tcp``), for checking the model's kinematics.
        drawn: what the robot's visible geoms are: ``"visual meshes"`` or ``"collision meshes"``.
        spec: the ``MjSpec`` it was compiled from (``spec.to_xml()`` writes the MJCF).
    """

    model: Any
    robot: Robot
    qpos_adr: NDArray[np.int64]
    kp_nm_per_rad: Array
    kv_nms_per_rad: Array
    torque_limit_nm: Array
    geom_link: tuple[str | None, ...]
    geom_object: tuple[str | None, ...]
    tcp_site: int
    drawn: str
    spec: Any = field(repr=False)

    def contact_names(self, geom1: int, geom2: int) -> tuple[str, str] | None:
        """``(link, object)`` of a contact between two geoms: a robot link and a scene object, or two
        links (the second is then the "object", as gelato's whole-arm reports name self-collisions);
        None for any other pair."""
        link1, link2 = self.geom_link[geom1], self.geom_link[geom2]
        if link1 is not None and link2 is not None:
            return (link1, link2)
        if link1 is not None and self.geom_object[geom2] is not None:
            return (link1, str(self.geom_object[geom2]))
        if link2 is not None and self.geom_object[geom1] is not None:
            return (link2, str(self.geom_object[geom1]))
        return None


def _quat_wxyz(R: Array) -> list[float]:
    x, y, z, w = quaternion_xyzw_from_matrix(R)
    return [float(w), float(x), float(y), float(z)]


def _placement(body_or_geom: Any, T: Array) -> None:
    body_or_geom.pos = T[:3, 3].tolist()
    body_or_geom.quat = _quat_wxyz(T[:3, :3])


# -- scene objects ------------------------------------------------------------------------------------
def _geom_sphere(mj: Any, spec: Any, geom: Any, prim: Any, name: str) -> None:
    geom.type = mj.mjtGeom.mjGEOM_SPHERE
    geom.size = [prim.radius, 0.0, 0.0]


def _geom_cuboid(mj: Any, spec: Any, geom: Any, prim: Any, name: str) -> None:
    geom.type = mj.mjtGeom.mjGEOM_BOX
    geom.size = (0.5 * np.asarray(prim.size)).tolist()


def _geom_cylinder(mj: Any, spec: Any, geom: Any, prim: Any, name: str) -> None:
    geom.type = mj.mjtGeom.mjGEOM_CYLINDER  # MuJoCo's: axis z, size = [radius, half-height]
    geom.size = [prim.radius, 0.5 * prim.height, 0.0]


def _geom_capsule(mj: Any, spec: Any, geom: Any, prim: Any, name: str) -> None:
    geom.type = mj.mjtGeom.mjGEOM_CAPSULE  # the segment of length `height` swept by the radius
    geom.size = [prim.radius, 0.5 * prim.height, 0.0]


def _geom_cone(mj: Any, spec: Any, geom: Any, prim: Any, name: str) -> None:
    from gelato.geometry.mesh import tessellate

    verts, faces = tessellate(prim.with_pose(Pose()), CONE_SEGMENTS)  # the cone's own frame
    spec.add_mesh(name=f"{name}/mesh", uservert=verts.ravel().tolist(), userface=faces.ravel().tolist())
    geom.type = mj.mjtGeom.mjGEOM_MESH
    geom.meshname = f"{name}/mesh"


def _geom_plane(mj: Any, spec: Any, geom: Any, prim: Any, name: str) -> None:
    if prim.size is None:  # the half-space below z = 0 of its frame: MuJoCo's plane is the same solid
        geom.type = mj.mjtGeom.mjGEOM_PLANE
        geom.size = [0.0, 0.0, 0.05]
    else:
        geom.type = mj.mjtGeom.mjGEOM_BOX
        geom.size = [0.5 * prim.size[0], 0.5 * prim.size[1], 0.5 * THIN_PLANE_M]


#: shape name (``gelato.geometry.SHAPES``) -> the function that makes its MuJoCo geom: the one table.
GEOM_BUILDERS: dict[str, Callable[[Any, Any, Any, Any, str], None]] = {
    "sphere": _geom_sphere,
    "cuboid": _geom_cuboid,
    "cylinder": _geom_cylinder,
    "capsule": _geom_capsule,
    "cone": _geom_cone,
    "plane": _geom_plane,
}


def _object_rgba(obj: Any) -> tuple[float, ...]:
    """The object's ``color`` attribute (or a colour word in its name) as RGBA; table brown, else grey."""
    from matplotlib.colors import is_color_like, to_rgba

    words = [str(obj.attributes.get("color", "")), *obj.name.replace("_", " ").split()]
    for word in words:
        if word and is_color_like(word) and not word.replace(".", "").isdigit():
            return tuple(float(c) for c in to_rgba(word))
    return _TABLE_RGBA if "table" in obj.name.lower() else _OBJECT_RGBA


def _add_objects(mj: Any, spec: Any, scene: Any) -> list[str]:
    names = []
    for i, obj in enumerate(scene.objects):
        shape = obj.primitive.shape
        if shape not in GEOM_BUILDERS:
            raise InputError(
                f"object {obj.name!r} is a {shape!r}, which the simulation cannot build; shapes: "
                f"{', '.join(GEOM_BUILDERS)}"
            )
        body = spec.worldbody.add_body(name=f"object{i}")
        _placement(body, obj.primitive.pose.as_matrix())
        geom = body.add_geom(name=f"object{i}/geom")
        GEOM_BUILDERS[shape](mj, spec, geom, obj.primitive, f"object{i}")
        geom.contype, geom.conaffinity = OBJECT_CONTYPE, OBJECT_CONAFFINITY
        geom.rgba = list(_object_rgba(obj))
        names.append(obj.name)
    return names


# -- the robot's visual meshes ------------------------------------------------------------------------
def _rpy_matrix(rpy: list[float]) -> Array:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    Ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return Rz @ Ry @ Rx


def _urdf_visuals(urdf: Path) -> list[tuple[str, Array, Path]]:
    """``(link, T_link_visual (4, 4), mesh file)`` of every mesh ``<visual>`` in the URDF."""
    share = next(p for p in urdf.parents if p.name == "example-robot-data").parent
    out = []
    for link in ET.parse(urdf).getroot().iter("link"):
        for visual in link.findall("visual"):
            mesh = visual.find("geometry/mesh")
            if mesh is None:
                continue
            origin = visual.find("origin")
            T = np.eye(4)
            if origin is not None:
                T[:3, 3] = [float(v) for v in origin.get("xyz", "0 0 0").split()]
                T[:3, :3] = _rpy_matrix([float(v) for v in origin.get("rpy", "0 0 0").split()])
            filename = mesh.get("filename", "").removeprefix("package://")
            out.append((link.get("name", ""), T, share / filename))
    return out


def _cache_dir() -> Path:
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "gelato" / "mujoco-visual"


def _convert_dae(path: Path) -> list[tuple[Array, NDArray[np.int64], Array]]:
    """The COLLADA file's triangles grouped by colour: ``(vertices (V, 3), faces (F, 3), rgba (4,))``."""
    import trimesh

    scene: Any = trimesh.load(str(path), force="scene")
    groups: dict[tuple[int, ...], list[tuple[Array, NDArray[np.int64]]]] = {}
    for node in scene.graph.nodes_geometry:
        T, name = scene.graph[node]
        mesh = scene.geometry[name]
        visual = mesh.visual
        colour = visual.material.main_color if visual.kind == "texture" else visual.main_color
        verts = np.asarray(mesh.vertices, dtype=np.float64) @ T[:3, :3].T + T[:3, 3]
        groups.setdefault(tuple(int(c) for c in colour), []).append((verts, np.asarray(mesh.faces)))
    out = []
    for colour, parts in groups.items():
        offsets = np.cumsum([0] + [len(v) for v, _ in parts[:-1]])
        verts = np.concatenate([v for v, _ in parts])
        faces = np.concatenate([f + o for (_, f), o in zip(parts, offsets, strict=True)])
        out.append((verts, faces.astype(np.int64), np.asarray(colour, dtype=np.float64) / 255.0))
    return out


def _visual_parts(path: Path) -> list[tuple[Array, NDArray[np.int64], Array]] | None:
    """:func:`_convert_dae`, cached by the file's content hash (converted again where the cache cannot be
    written); None when it is not cached and trimesh or its COLLADA reader (pycollada) is missing."""
    digest = hashlib.sha1(path.read_bytes()).hexdigest()[:16]
    cached = _cache_dir() / f"{path.stem}-{digest}-v{_VISUAL_CACHE_VERSION}.npz"
    if cached.is_file():
        with np.load(cached) as data:
            return [(data[f"v{k}"], data[f"f{k}"], data[f"c{k}"]) for k in range(int(data["n"]))]
    if importlib.util.find_spec("trimesh") is None or importlib.util.find_spec("collada") is None:
        return None
    parts = _convert_dae(path)
    arrays: dict[str, Any] = {"n": np.array(len(parts))}
    for k, (v, f, c) in enumerate(parts):
        arrays |= {f"v{k}": v, f"f{k}": f, f"c{k}": c}
    try:
        cached.parent.mkdir(parents=True, exist_ok=True)
        tmp = cached.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez(tmp, **arrays)
        tmp.replace(cached)
    except OSError as exc:
        logger.info("cannot cache the visual mesh %s in %s: %s", path.name, cached.parent, exc)
    return parts


@functools.cache
def _visual_meshes(name: str) -> tuple[tuple[str, Array, Array, NDArray[np.int64], Array], ...] | None:
    """``(link, T_link_visual, vertices, faces, rgba)`` of the robot's visual meshes, or None when they
    cannot be converted (no trimesh or pycollada, a file it cannot read): the collision solids are drawn."""
    from gelato.robot.model import ROBOTS, urdf_path

    out: list[tuple[str, Array, Array, NDArray[np.int64], Array]] = []
    try:
        for link, T, path in _urdf_visuals(urdf_path(ROBOTS[name])):
            parts = _visual_parts(path)
            if parts is None:
                logger.info("trimesh or pycollada is missing: the simulation draws the collision meshes")
                return None
            out.extend((link, T, verts, faces, rgba) for verts, faces, rgba in parts)
    except Exception as exc:  # a mesh trimesh cannot read: draw the collision solids instead
        logger.warning("the robot's visual meshes could not be converted (%s); drawing collision meshes", exc)
        return None
    return tuple(out)


# -- the robot ----------------------------------------------------------------------------------------
def _add_robot(
    mj: Any, spec: Any, robot: Robot, kp: Array, kv: Array
) -> tuple[list[Any], dict[str, str], Array, str]:
    """The arm's bodies, joints, solids, visuals, TCP site and actuators; returns the joint bodies, the
    geom name -> link table, the torque limits and what is drawn."""
    from gelato.robot.arm_geometry import arm_geometry
    from gelato.robot.model import _pinocchio_model

    pm, tcp_frame = _pinocchio_model(robot.name)
    geometry = arm_geometry(robot.name)
    base = spec.worldbody.add_body(name=pm.frames[pm.getFrameId("panda_link0")].name)
    _placement(base, robot.base.as_matrix())
    bodies = [base]
    for j in range(1, pm.njoints):
        body = bodies[-1].add_body(name=f"{pm.names[j]}_body")
        _placement(body, np.asarray(pm.jointPlacements[j].homogeneous))
        inertia = pm.inertias[j]
        body.mass = float(inertia.mass)
        body.ipos = np.asarray(inertia.lever, dtype=np.float64).tolist()
        I = np.asarray(inertia.inertia, dtype=np.float64)  # about the centre of mass, joint axes
        body.fullinertia = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]
        body.explicitinertial = True
        kind = pm.joints[j].shortname()
        axis = np.eye(3)["XYZ".index(kind[-1])]
        lo, hi = robot.limits.lower_rad[j - 1], robot.limits.upper_rad[j - 1]
        body.add_joint(
            name=pm.names[j],
            type=mj.mjtJoint.mjJNT_HINGE,
            axis=axis.tolist(),
            range=[float(lo), float(hi)],
            limited=mj.mjtLimited.mjLIMITED_TRUE,
            damping=float(pm.damping[j - 1]),
        )
        bodies.append(body)
    visuals = _visual_meshes(robot.name)
    drawn = "collision meshes" if visuals is None else "visual meshes"
    geom_link: dict[str, str] = {}
    for shape in geometry.shapes:
        body = bodies[shape.joint]
        geom = body.add_geom(name=shape.name)
        if type(shape.shape).__name__ == "Box":
            geom.type = mj.mjtGeom.mjGEOM_BOX
            geom.size = np.asarray(shape.shape.halfSide, dtype=np.float64).tolist()
            _placement(geom, shape.T_joint_shape)
        else:  # the hull's vertices in the joint's frame: MuJoCo takes their hull again, the same solid
            spec.add_mesh(name=f"{shape.name}/hull", uservert=shape.vertices_joint.ravel().tolist())
            geom.type = mj.mjtGeom.mjGEOM_MESH
            geom.meshname = f"{shape.name}/hull"
        geom.contype, geom.conaffinity = ROBOT_CONTYPE, ROBOT_CONAFFINITY
        geom.group = HIDDEN_GROUP if visuals is not None else 0
        geom.rgba = list(_ROBOT_RGBA)
        geom_link[shape.name] = shape.link
    for k, (link, T_link_visual, verts, faces, rgba) in enumerate(visuals or ()):
        frame = pm.frames[pm.getFrameId(link)]
        T = np.asarray(frame.placement.homogeneous) @ T_link_visual
        mesh = spec.add_mesh(
            name=f"visual{k}",
            uservert=(verts @ T[:3, :3].T + T[:3, 3]).ravel().tolist(),
            userface=faces.ravel().tolist(),
        )
        mesh.inertia = mj.mjtMeshInertia.mjMESH_INERTIA_SHELL  # open surfaces have no volume
        geom = bodies[frame.parentJoint].add_geom(name=f"visual{k}", type=mj.mjtGeom.mjGEOM_MESH)
        geom.meshname = f"visual{k}"
        geom.contype = geom.conaffinity = 0
        geom.group = VISUAL_GROUP
        geom.rgba = [*rgba[:3].tolist(), 1.0]
    # the SRDF's link pairs that may meet, as explicit pairs (rigidly joined solids never change)
    for a, b in geometry.self_pairs:
        sa, sb = geometry.shapes[a], geometry.shapes[b]
        if sa.joint != sb.joint:
            spec.add_pair(name=f"{sa.name}|{sb.name}", geomname1=sa.name, geomname2=sb.name)
    tcp = pm.frames[tcp_frame]
    site = bodies[tcp.parentJoint].add_site(name="gelato_tcp", size=[0.005, 0.0, 0.0], group=HIDDEN_GROUP)
    _placement(site, np.asarray(tcp.placement.homogeneous))
    torque = np.asarray(pm.effortLimit, dtype=np.float64).copy()
    for j in range(robot.dof):
        act = spec.add_actuator(name=f"{pm.names[j + 1]}_position", target=pm.names[j + 1])
        act.trntype = mj.mjtTrn.mjTRN_JOINT
        act.gaintype, act.biastype = mj.mjtGain.mjGAIN_FIXED, mj.mjtBias.mjBIAS_AFFINE
        act.gainprm = [float(kp[j])] + [0.0] * 9  # force = kp u − kp q − kv q̇
        act.biasprm = [0.0, -float(kp[j]), -float(kv[j])] + [0.0] * 7
        act.ctrllimited = mj.mjtLimited.mjLIMITED_FALSE
        act.forcelimited = mj.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-float(torque[j]), float(torque[j])]
    return bodies, geom_link, torque, drawn


def _add_stage(mj: Any, spec: Any, floor_z: float, centre: Array) -> None:
    """A light and a drawn floor (it collides with nothing) under the lowest object; ``centre`` (3,) is
    the middle of the scene, scene frame."""
    # a spot over the middle of the scene: its shadow map covers only its cone (MuJoCo 3.3 says spot
    # with directional=False, later versions with a light type)
    spot = {"type": mj.mjtLightType.mjLIGHT_SPOT} if hasattr(mj, "mjtLightType") else {"directional": False}
    spec.worldbody.add_light(
        name="key",
        pos=[float(centre[0]) - 0.4, float(centre[1]) - 0.6, float(floor_z) + 2.5],
        dir=[0.4, 0.6, -2.5],
        cutoff=45.0,
        castshadow=True,
        **spot,
    )
    tex = spec.add_texture(
        name="floor",
        type=mj.mjtTexture.mjTEXTURE_2D,
        builtin=mj.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.30, 0.32, 0.36],
        rgb2=[0.24, 0.26, 0.30],
        width=256,
        height=256,
    )
    material = spec.add_material(name="floor", texrepeat=[8.0, 8.0])
    material.textures[mj.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    spec.worldbody.add_geom(
        name="floor",
        type=mj.mjtGeom.mjGEOM_PLANE,
        size=[4.0, 4.0, 0.05],
        pos=[0.0, 0.0, floor_z],
        material="floor",
        contype=0,
        conaffinity=0,
        group=VISUAL_GROUP,
    )


def _floor_z(robot: Robot, scene: Any) -> float:
    lows = [float(robot.base.position[2])]
    for obj in scene.objects:
        prim = obj.primitive
        if not (prim.shape == "plane" and prim.size is None):
            lows.append(float(prim.pose.position[2]) - prim.bounding_radius())
    return min(lows) - 1e-3


def _set_visual(model: Any, frame_size: tuple[int, int]) -> None:
    """The renderer's settings, on the compiled model."""
    vis = model.vis
    vis.global_.offwidth, vis.global_.offheight = int(frame_size[0]), int(frame_size[1])
    vis.headlight.ambient = [0.35, 0.35, 0.35]
    vis.headlight.diffuse = [0.5, 0.5, 0.5]
    vis.quality.shadowsize = 2048  # the default 4096 costs llvmpipe (software EGL) 0.15 s a frame
    vis.scale.contactwidth, vis.scale.contactheight = 0.02, 0.006
    vis.rgba.contactpoint = [0.9, 0.1, 0.1, 1.0]


def build_sim_model(
    robot: Robot,
    scene: Any,
    kp_nm_per_rad: ArrayLike,
    kv_nms_per_rad: ArrayLike,
    timestep_s: float = 0.001,
    frame_size: tuple[int, int] = (640, 480),
) -> SimModel:
    """Compile the MuJoCo model of ``robot`` among the objects of ``scene``.

    Args:
        robot: the arm, its base placed (:func:`gelato.robot.robot_from_entry`).
        scene: a :class:`gelato.scene.Scene` with at least one object.
        kp_nm_per_rad, kv_nms_per_rad: ``(dof,)`` the position actuators' stiffness and damping.
        timestep_s: the physics step.
        frame_size: ``(width, height)`` of the off-screen frame buffer, pixels.

    Raises:
        InputError: a scene without objects, or an object of a shape no geom is built for.
    """
    mj = import_mujoco()
    if scene is None or not len(scene.objects):
        raise InputError("the scene has no objects; the simulation needs the objects the arm moves among")
    spec = mj.MjSpec()
    spec.modelname = f"gelato_{robot.name}"
    spec.option.timestep = float(timestep_s)
    spec.option.integrator = mj.mjtIntegrator.mjINT_IMPLICITFAST
    spec.compiler.degree = False
    kp = np.broadcast_to(np.asarray(kp_nm_per_rad, dtype=np.float64), (robot.dof,)).copy()
    kv = np.broadcast_to(np.asarray(kv_nms_per_rad, dtype=np.float64), (robot.dof,)).copy()
    _, geom_link, torque, drawn = _add_robot(mj, spec, robot, kp, kv)
    object_names = _add_objects(mj, spec, scene)
    centre = np.mean([robot.base.position, *(o.primitive.pose.position for o in scene.objects)], axis=0)
    _add_stage(mj, spec, _floor_z(robot, scene), centre)
    model = spec.compile()
    _set_visual(model, frame_size)
    links: list[str | None] = [None] * model.ngeom
    objects: list[str | None] = [None] * model.ngeom
    for g in range(model.ngeom):
        name = mj.mj_id2name(model, mj.mjtObj.mjOBJ_GEOM, g) or ""
        links[g] = geom_link.get(name)
        if name.startswith("object") and name.endswith("/geom"):
            objects[g] = object_names[int(name[len("object") : -len("/geom")])]
    qpos_adr = np.array(
        [model.jnt_qposadr[mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, n)] for n in robot.joint_names],
        dtype=np.int64,
    )
    tcp_site = int(mj.mj_name2id(model, mj.mjtObj.mjOBJ_SITE, "gelato_tcp"))
    return SimModel(
        model, robot, qpos_adr, kp, kv, torque, tuple(links), tuple(objects), tcp_site, drawn, spec
    )
