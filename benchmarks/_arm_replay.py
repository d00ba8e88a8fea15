"""An independent replay of the Franka Panda's motion through a scene: the oracle for the whole-arm check.

It shares no code with ``gelato.robot`` or ``gelato.geometry``: the arm is pybullet's (DIRECT mode, no
window), its kinematics and collision meshes from ``pybullet_data/franka_panda/panda.urdf``; the scene's
objects are built from their JSON dicts (``shared/contracts.md``: every primitive centred at its
``position``, its own axis local +z; a cone's base at z = -h/2 and apex at +h/2; a capsule's ``height`` is
its segment's length; a ``plane`` with ``size`` a thin rectangle, without it the solid half-space below
it) as pybullet collision shapes: box, sphere, cylinder and capsule are pybullet's own, a cone is a convex
hull tessellated here, an infinite plane pybullet's ``GEOM_PLANE``.

The joints move linearly from one waypoint to the next, in steps of at most ``max_step_rad`` on every
joint (or ``substeps`` steps per segment) — or, given the waypoints' time stamps and joint velocities,
along the cubic Hermite curve a trajectory controller runs through them (scipy's
``CubicHermiteSpline``, sampled as finely) — the fingers open at 0.04 m each; at every replayed
configuration ``getClosestPoints`` gives the distance of every link of the arm, the hand and both fingers
(``panda_link0``, the fixed base, included) to every object, negative inside.

What the oracle resolves (measured against exact distances to the convex hulls of example-robot-data's
link meshes, a QP per pair, 300 random configurations each; ``python benchmarks/_arm_replay.py`` prints
the model-against-model table):

* pybullet pads every convex-hull shape by its collision margin (1 mm; for a multibody's links it cannot
  be changed): a link's distance reads 1 mm short. The oracle adds the margin back to the mesh links
  (a box's margin lies inside the box, so box links get nothing) and sets the objects' margins to 0
  (sharp box corners and cylinder rims; a sphere's or capsule's margin is its radius, exact anyway).
  Then ``model="example-robot-data"`` is exact to 0.03 mm (outside and inside); the default model, whose
  meshes are not those hulls, within ±0.9 mm (link6's mesh differs most).
* The fingers are the one real difference: pybullet_data's finger is one convex hull of its mesh,
  example-robot-data's four boxes (screw mount, sledge, diagonal, rubber tip); pybullet_data's reads
  closer by 0.4 mm median, up to ~14 mm where the hull fills the boxes' notch.
* So an arm is ``clear`` when its smallest distance is at least ``margin_m - tolerance_m``
  (``tolerance_m`` 2 mm by default); pairs within the tolerance of the margin are not a disagreement.
  To judge the fingers to the millimetre, replay with ``model="example-robot-data"``.

Two models: ``model="pybullet_data"`` (the default, pybullet's meshes: independent of the project's
files) and ``model="example-robot-data"`` (the very URDF gelato reads, loaded by pybullet: same geometry,
independent code) — the pair measures the mesh disagreement.

Link naming: pybullet's link index is its joint index; ``panda_link0`` is the base (index -1). In
pybullet_data's file ``panda_link8`` (7) and ``panda_grasptarget`` (11, 0.105 m from the hand: not the
TCP) have no collision shape; example-robot-data's file has ``panda_hand_tcp`` at index 9, so the
fingers are 10 and 11 there (9 and 10 in pybullet_data's). Links are looked up by name.

API::

    r = replay(objects, base_position, base_quaternion_xyzw, q_rad)      # (N, 7) waypoints
    r.clear, r.min_distance_m, r.min_pair, r.pairs[("panda_hand", "bottle")].waypoints
    r.contacts()                  # contract records {"link", "object", "waypoints", "clearance_m"}
    r.compare(report, ignore_links=['panda_link0'])   # against a JOINTS.json report
    replay_sample(sample_dict, q_rad)                  # a sample's objects and robot entry
    with PandaReplayer(objects, base_position, base_quaternion_xyzw) as arm:   # reuse one world
        arm.replay(q1); arm.replay(q2); arm.tcp_pose(q); arm.link_frames(q)
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "ARM_JOINTS",
    "FINGER_OPENING_M",
    "T_FLANGE_TCP",
    "PairReplay",
    "PandaReplayer",
    "Replay",
    "mesh_disagreement",
    "replay",
    "replay_sample",
]

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
FINGER_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
#: each finger's opening (the contract's open gripper)
FINGER_OPENING_M = 0.04
#: the TCP in the flange (``panda_link8``) frame: 0.1034 m along z, turned -45 deg about z
T_FLANGE_TCP = np.array(
    [
        [math.cos(-math.pi / 4), -math.sin(-math.pi / 4), 0.0, 0.0],
        [math.sin(-math.pi / 4), math.cos(-math.pi / 4), 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.1034],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
#: pairs farther apart than this are not queried further (their distance reads +inf)
QUERY_DISTANCE_M = 5.0
#: a cone's base polygon: vertices on the circumscribed circle, so the hull holds the cone
CONE_SEGMENTS = 64
#: half the thickness of the box that stands for a finite plane (a rectangle; added back to its distances)
PLANE_HALF_THICKNESS_M = 0.0005
OVITA_POINT_SIZE_M = 0.05


def _pybullet() -> Any:
    import pybullet  # the dev extra

    return pybullet


def _urdf(model: str) -> tuple[str, str | None]:
    """The URDF's path and the search path its ``package://`` meshes resolve against."""
    if model == "pybullet_data":
        import pybullet_data

        return os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf"), None
    if model == "example-robot-data":
        import importlib.metadata

        for f in importlib.metadata.files("example-robot-data") or []:
            if str(f).endswith("panda_description/urdf/panda.urdf"):
                path = str(f.locate())
                # .../share/example-robot-data/robots/panda_description/urdf/panda.urdf; its meshes are
                # package://example-robot-data/robots/..., so the search path is .../share
                share = os.path.dirname(path)
                for _ in range(4):
                    share = os.path.dirname(share)
                return path, share
        raise FileNotFoundError("example-robot-data holds no panda_description/urdf/panda.urdf")
    raise ValueError(f"unknown model {model!r}: 'pybullet_data' or 'example-robot-data'")


def _shape_of(p: Any, cid: int, obj: Mapping[str, Any]) -> tuple[int, list[float], list[float]]:
    """A pybullet collision shape for one contract object dict, with its position and quaternion."""
    name = obj.get("name", "?")
    shape = obj.get("shape")
    if shape is None and all(k in obj for k in ("x", "y", "z")):  # an OVITA point object
        dims = obj.get("dimensions", OVITA_POINT_SIZE_M)
        if isinstance(dims, Mapping):
            dims = [dims["x"], dims["y"], dims["z"]]
        size = [float(dims)] * 3 if isinstance(dims, int | float) else [float(v) for v in dims]
        position = [float(obj["x"]), float(obj["y"]), float(obj["z"])]
        s = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.5 * v for v in size], physicsClientId=cid)
        return s, position, [0.0, 0.0, 0.0, 1.0]
    if not isinstance(shape, str):
        raise ValueError(f"object {name!r} has no shape")
    shape = shape.lower()
    position = [float(v) for v in obj["position"]]
    quat = [float(v) for v in obj.get("quaternion_xyzw", [0.0, 0.0, 0.0, 1.0])]
    norm = math.sqrt(sum(v * v for v in quat))
    quat = [v / norm for v in quat]
    if shape == "sphere":
        s = p.createCollisionShape(p.GEOM_SPHERE, radius=float(obj["radius"]), physicsClientId=cid)
    elif shape == "cuboid":
        half = [0.5 * float(v) for v in obj["size"]]
        s = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
    elif shape == "cylinder":
        s = p.createCollisionShape(
            p.GEOM_CYLINDER, radius=float(obj["radius"]), height=float(obj["height"]), physicsClientId=cid
        )
    elif shape == "capsule":  # pybullet's capsule height is its segment's length, as the contract's
        s = p.createCollisionShape(
            p.GEOM_CAPSULE, radius=float(obj["radius"]), height=float(obj["height"]), physicsClientId=cid
        )
    elif shape == "cone":
        r, h = float(obj["radius"]), float(obj["height"])
        rc = r / math.cos(math.pi / CONE_SEGMENTS)
        angles = np.arange(CONE_SEGMENTS) * (2 * math.pi / CONE_SEGMENTS)
        vertices = [[rc * math.cos(a), rc * math.sin(a), -0.5 * h] for a in angles] + [[0.0, 0.0, 0.5 * h]]
        s = p.createCollisionShape(p.GEOM_MESH, vertices=vertices, physicsClientId=cid)
    elif shape == "plane":
        size = obj.get("size")
        if size is None:  # the solid half-space below the plane
            s = p.createCollisionShape(p.GEOM_PLANE, planeNormal=[0, 0, 1], physicsClientId=cid)
        else:
            half = [0.5 * float(size[0]), 0.5 * float(size[1]), PLANE_HALF_THICKNESS_M]
            s = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
    else:
        raise ValueError(f"object {name!r}: unknown shape {shape!r}")
    return s, position, quat


@dataclass(frozen=True)
class PairReplay:
    """One link against one object over the whole motion.

    Attributes:
        min_distance_m: the smallest distance over every replayed configuration (negative = inside).
        at_t: where it happens, as a waypoint parameter (``i + s``: the fraction ``s`` of segment i -> i+1).
        waypoints: the nearest waypoint of every configuration closer than the margin (sorted, unique).
        segments: ``i`` of every segment i -> i+1 with a configuration closer than the margin, its ends
            included.
    """

    link: str
    object: str
    min_distance_m: float
    at_t: float
    waypoints: tuple[int, ...]
    segments: tuple[int, ...]


@dataclass(frozen=True)
class Replay:
    """The replayed motion against the scene.

    Attributes:
        pairs: ``(link, object) -> PairReplay`` for every link with a collision shape and every object.
        min_distance_m: the smallest distance of any link to any object over the motion.
        min_pair: its ``(link, object)``.
        clear: ``min_distance_m >= margin_m - tolerance_m``.
        t: ``(C,)`` the waypoint parameter of each replayed configuration.
        distances: ``(C, L, O)`` every distance at every configuration (links and objects in the order of
            ``links`` and ``objects``).
    """

    pairs: dict[tuple[str, str], PairReplay]
    min_distance_m: float
    min_pair: tuple[str, str]
    margin_m: float
    tolerance_m: float
    clear: bool
    links: tuple[str, ...]
    objects: tuple[str, ...]
    t: np.ndarray = field(repr=False)
    distances: np.ndarray = field(repr=False)
    model: str = "pybullet_data"

    @property
    def n_configs(self) -> int:
        return len(self.t)

    @property
    def min_per_config(self) -> np.ndarray:
        """``(C,)`` the smallest link-object distance at each replayed configuration."""
        if self.distances.size == 0:
            return np.full(len(self.t), np.inf)
        return self.distances.reshape(len(self.t), -1).min(axis=1)

    def below(self, threshold_m: float | None = None) -> list[PairReplay]:
        """The pairs closer than ``threshold_m`` (default: the margin) somewhere, closest first."""
        limit = self.margin_m if threshold_m is None else threshold_m
        return sorted(
            (pr for pr in self.pairs.values() if pr.min_distance_m < limit), key=lambda pr: pr.min_distance_m
        )

    def contacts(self) -> list[dict[str, Any]]:
        """The contract's ``contacts`` records of the pairs closer than the margin, closest first."""
        return [
            {
                "link": pr.link,
                "object": pr.object,
                "waypoints": list(pr.waypoints),
                "clearance_m": pr.min_distance_m,
            }
            for pr in self.below()
        ]

    def compare(self, report: Mapping[str, Any], ignore_links: Iterable[str] = ()) -> dict[str, Any]:
        """Where a JOINTS.json ``report`` (``collision_free``, ``min_link_clearance_m``, ``contacts``) and
        this replay disagree, beyond the tolerance.

        Args:
            report: the other checker's report.
            ignore_links: links left out of our side (e.g. ``"panda_link0"``, the fixed base, for a
                checker that judges the base once and not per waypoint).

        Returns:
            ``{"agree", "collision_free": (theirs, ours), "min_clearance_m": (theirs, ours),
            "overclaim_m", "missed", "spurious"}``. ``missed``: our pairs below ``margin - tolerance``
            the report does not list; ``spurious``: the report's pairs we see at or above
            ``margin + tolerance`` everywhere (both as ``(link, object, our min distance)``);
            ``overclaim_m``: how much the report's smallest clearance exceeds ours beyond the tolerance
            while ours is above ``-tolerance`` (0 if not) — a report may be conservative (a lower bound
            over a motion; a depth taken where it first found a contact), never more optimistic than
            the replay. ``agree``: the verdicts match (or ours lies within the tolerance of the margin),
            nothing missed, nothing spurious, no overclaim.
        """
        ignored = set(ignore_links)
        ours_pairs = [pr for pr in self.pairs.values() if pr.link not in ignored]
        ours_min = min((pr.min_distance_m for pr in ours_pairs), default=float("inf"))
        ours_clear = ours_min >= self.margin_m - self.tolerance_m
        theirs_free = report.get("collision_free")
        theirs_min = report.get("min_link_clearance_m")
        listed = {(c["link"], c["object"]) for c in report.get("contacts", [])}
        missed = sorted(
            (
                (pr.link, pr.object, pr.min_distance_m)
                for pr in ours_pairs
                if pr.min_distance_m < self.margin_m - self.tolerance_m and (pr.link, pr.object) not in listed
            ),
            key=lambda m: m[2],
        )
        spurious = []
        for link, obj in sorted(listed):
            ours = self.pairs.get((link, obj))
            d = float("nan") if ours is None else ours.min_distance_m
            if ours is None or d >= self.margin_m + self.tolerance_m:
                spurious.append((link, obj, d))
        overclaim = 0.0
        if theirs_min is not None and np.isfinite(ours_min) and ours_min > -self.tolerance_m:
            overclaim = max(0.0, float(theirs_min) - ours_min - self.tolerance_m)
        borderline = abs(ours_min - self.margin_m) <= self.tolerance_m
        free_ok = theirs_free is None or bool(theirs_free) == ours_clear or borderline
        return {
            "agree": bool(free_ok and not missed and not spurious and overclaim == 0.0),
            "collision_free": (theirs_free, bool(ours_clear)),
            "min_clearance_m": (theirs_min, ours_min),
            "overclaim_m": overclaim,
            "missed": missed,
            "spurious": spurious,
        }


def _segment_configs(
    q: np.ndarray, max_step_rad: float, substeps: int | None
) -> tuple[np.ndarray, np.ndarray]:
    """Linear joint interpolation: the configurations and their waypoint parameters ``t``."""
    if len(q) == 1:
        return q.copy(), np.zeros(1)
    configs, ts = [], []
    for i in range(len(q) - 1):
        dq = q[i + 1] - q[i]
        k = substeps if substeps is not None else max(1, math.ceil(float(np.abs(dq).max()) / max_step_rad))
        s = np.arange(k) / k
        configs.append(q[i] + s[:, None] * dq)
        ts.append(i + s)
    configs.append(q[-1:])
    ts.append(np.array([len(q) - 1.0]))
    return np.concatenate(configs), np.concatenate(ts)


def _curve_configs(
    q: np.ndarray, times_s: Any, qd: Any, max_step_rad: float, substeps: int | None
) -> tuple[np.ndarray, np.ndarray]:
    """The cubic Hermite curve through ``q`` with velocities ``qd`` at ``times_s``, sampled so that no
    joint moves more than ``max_step_rad`` between samples: the configurations and their waypoint
    parameters ``t`` (segment index plus the fraction of its duration)."""
    from scipy.interpolate import CubicHermiteSpline

    t = np.asarray(times_s, dtype=np.float64).reshape(-1)
    v = np.asarray(qd, dtype=np.float64)
    if t.shape != (len(q),) or v.shape != q.shape:
        raise ValueError("times_s (N,) and velocities (N, 7) must match the waypoints")
    configs, ts = [], []
    for i in range(len(q) - 1):
        h = t[i + 1] - t[i]
        if h <= 0.0:  # a repeated stamp: the controller jumps; judge the straight line
            s = np.arange(substeps or max(1, math.ceil(float(np.abs(q[i + 1] - q[i]).max()) / max_step_rad)))
            s = s / len(s)
            configs.append(q[i] + s[:, None] * (q[i + 1] - q[i]))
        else:
            curve = CubicHermiteSpline([0.0, h], q[i : i + 2], v[i : i + 2] * 1.0, axis=0)
            if substeps is None:
                probe = curve(np.linspace(0.0, h, 65))
                travel = float(np.abs(np.diff(probe, axis=0)).sum(axis=0).max())
                k = max(1, math.ceil(travel / max_step_rad))
            else:
                k = substeps
            s = np.arange(k) / k
            configs.append(curve(s * h))
        ts.append(i + s)
    configs.append(q[-1:])
    ts.append(np.array([len(q) - 1.0]))
    return np.concatenate(configs), np.concatenate(ts)


class PandaReplayer:
    """One pybullet world (DIRECT) holding the Panda at its base pose and the scene's objects."""

    def __init__(
        self,
        objects: Sequence[Mapping[str, Any]],
        base_position: Sequence[float] = (0.0, 0.0, 0.0),
        base_quaternion_xyzw: Sequence[float] = (0.0, 0.0, 0.0, 1.0),
        *,
        model: str = "pybullet_data",
        finger_opening_m: float = FINGER_OPENING_M,
        collision_margin_m: float = 0.0,
    ) -> None:
        p = _pybullet()
        self._p = p
        self.model = model
        self.cid = p.connect(p.DIRECT)
        try:
            path, search = _urdf(model)
            if search is not None:
                p.setAdditionalSearchPath(search, physicsClientId=self.cid)
            self.robot = p.loadURDF(
                path,
                basePosition=[float(v) for v in base_position],
                baseOrientation=[float(v) for v in base_quaternion_xyzw],
                useFixedBase=True,
                physicsClientId=self.cid,
            )
            index: dict[str, int] = {}
            joints: dict[str, int] = {}
            for j in range(p.getNumJoints(self.robot, physicsClientId=self.cid)):
                info = p.getJointInfo(self.robot, j, physicsClientId=self.cid)
                joints[info[1].decode()] = j
                index[info[12].decode()] = j
            index["panda_link0"] = -1
            self.link_index = index
            self.arm_joints = [joints[n] for n in ARM_JOINTS]
            for n in FINGER_JOINTS:
                p.resetJointState(self.robot, joints[n], finger_opening_m, physicsClientId=self.cid)
            #: the links with collision geometry, base first, in index order
            self.links = tuple(
                sorted(
                    (
                        n
                        for n, j in index.items()
                        if p.getCollisionShapeData(self.robot, j, physicsClientId=self.cid)
                    ),
                    key=lambda n: index[n],
                )
            )
            self._column = {index[n]: c for c, n in enumerate(self.links)}
            # pybullet pads a link's mesh hull by its collision margin (1 mm, not changeable for links); a
            # box's margin lies inside it. The padding is added back to the hull links' distances.
            self.padding_m = np.zeros(len(self.links))
            for c, n in enumerate(self.links):
                kinds = {
                    s[2] for s in p.getCollisionShapeData(self.robot, index[n], physicsClientId=self.cid)
                }
                if kinds == {p.GEOM_MESH}:
                    self.padding_m[c] = p.getDynamicsInfo(self.robot, index[n], physicsClientId=self.cid)[-1]
            self.objects = tuple(str(o.get("name", f"object {i}")) for i, o in enumerate(objects))
            if len(set(self.objects)) != len(self.objects):
                raise ValueError(f"object names must be unique: {self.objects}")
            self.bodies = []
            #: finite planes (rectangles, a thin box here): their half thickness is added back, floored at 0
            self.rectangle = np.array(
                [str(o.get("shape", "")).lower() == "plane" and o.get("size") is not None for o in objects],
                bool,
            )
            for obj in objects:
                shape, position, quat = _shape_of(p, self.cid, obj)
                body = p.createMultiBody(
                    baseMass=0.0,
                    baseCollisionShapeIndex=shape,
                    basePosition=position,
                    baseOrientation=quat,
                    physicsClientId=self.cid,
                )
                # boxes, cylinders and hulls: sharp corners (a sphere's or capsule's margin is its radius)
                if p.getCollisionShapeData(body, -1, physicsClientId=self.cid)[0][2] not in (
                    p.GEOM_SPHERE,
                    p.GEOM_CAPSULE,
                ):
                    p.changeDynamics(body, -1, collisionMargin=collision_margin_m, physicsClientId=self.cid)
                self.bodies.append(body)
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        if self.cid is not None and self._p.isConnected(self.cid):
            self._p.disconnect(self.cid)
        self.cid = None  # type: ignore[assignment]

    def __enter__(self) -> PandaReplayer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def set_q(self, q: Iterable[float]) -> None:
        for j, v in zip(self.arm_joints, q, strict=True):
            self._p.resetJointState(self.robot, j, float(v), physicsClientId=self.cid)

    def distances(self) -> np.ndarray:
        """``(L, O)`` the distance of every link to every object at the current configuration."""
        p = self._p
        out = np.full((len(self.links), len(self.bodies)), np.inf)
        p.performCollisionDetection(physicsClientId=self.cid)
        for o, body in enumerate(self.bodies):
            for pt in p.getClosestPoints(self.robot, body, QUERY_DISTANCE_M, physicsClientId=self.cid):
                c = self._column.get(pt[3])
                if c is not None and pt[8] < out[c, o]:
                    out[c, o] = pt[8]
        out += self.padding_m[:, None]
        out[:, self.rectangle] = np.maximum(out[:, self.rectangle] + PLANE_HALF_THICKNESS_M, 0.0)
        return out

    def link_frames(self, q: Iterable[float]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Every link's URDF frame in the scene: ``name -> (position (3,), rotation (3, 3))``."""
        p = self._p
        self.set_q(q)
        frames = {}
        for name, j in self.link_index.items():
            if j < 0:
                pos, orn = p.getBasePositionAndOrientation(self.robot, physicsClientId=self.cid)
                # the base's reported pose is its inertial frame's; take the link frame from link1's parent
                info = p.getDynamicsInfo(self.robot, -1, physicsClientId=self.cid)
                inv_pos, inv_orn = p.invertTransform(info[3], info[4])
                pos, orn = p.multiplyTransforms(pos, orn, inv_pos, inv_orn)
            else:
                state = p.getLinkState(self.robot, j, computeForwardKinematics=True, physicsClientId=self.cid)
                pos, orn = state[4], state[5]
            R = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
            frames[name] = (np.array(pos), R)
        return frames

    def tcp_pose(self, q: Iterable[float]) -> tuple[np.ndarray, np.ndarray]:
        """The TCP (panda_link8, then T_FLANGE_TCP) in the scene: position (3,) and rotation (3, 3)."""
        p = self._p
        self.set_q(q)
        state = p.getLinkState(
            self.robot,
            self.link_index["panda_link8"],
            computeForwardKinematics=True,
            physicsClientId=self.cid,
        )
        R = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        return np.array(state[4]) + R @ T_FLANGE_TCP[:3, 3], R @ T_FLANGE_TCP[:3, :3]

    def replay(
        self,
        q_rad: Any,
        *,
        substeps: int | None = None,
        max_step_rad: float = 0.005,
        margin_m: float = 0.01,
        tolerance_m: float = 0.002,
        times_s: Any = None,
        velocities_radps: Any = None,
    ) -> Replay:
        """Replay ``q_rad`` ``(N, 7)`` against every object: joints linear between waypoints, or with
        ``times_s (N,)`` and ``velocities_radps (N, 7)`` the cubic Hermite curve through them."""
        q = np.atleast_2d(np.asarray(q_rad, dtype=np.float64))
        if q.ndim != 2 or q.shape[1] != 7 or len(q) == 0:
            raise ValueError(f"q_rad must be (N, 7) radians, got shape {q.shape}")
        if substeps is not None and substeps < 1:
            raise ValueError("substeps must be at least 1")
        if times_s is not None and velocities_radps is not None and len(q) > 1:
            configs, t = _curve_configs(q, times_s, velocities_radps, max_step_rad, substeps)
        else:
            configs, t = _segment_configs(q, max_step_rad, substeps)
        d = np.empty((len(configs), len(self.links), len(self.bodies)))
        for c, qc in enumerate(configs):
            self.set_q(qc)
            d[c] = self.distances()
        nearest = np.rint(t).astype(int)
        n_seg = max(len(q) - 1, 1)
        # a configuration inside segment i -> i+1 belongs to it; a waypoint's to the segments on both sides
        seg_after = np.minimum(np.floor(t).astype(int), n_seg - 1)
        seg_before = np.where(t == np.floor(t), np.floor(t).astype(int) - 1, seg_after)
        pairs: dict[tuple[str, str], PairReplay] = {}
        for li, link in enumerate(self.links):
            for oi, obj in enumerate(self.objects):
                col = d[:, li, oi]
                k = int(np.argmin(col))
                below = col < margin_m
                segs = {
                    int(s)
                    for s in np.concatenate([seg_after[below], seg_before[below]])
                    if 0 <= s < len(q) - 1
                }
                pairs[(link, obj)] = PairReplay(
                    link=link,
                    object=obj,
                    min_distance_m=float(col[k]),
                    at_t=float(t[k]),
                    waypoints=tuple(sorted(set(nearest[below].tolist()))),
                    segments=tuple(sorted(segs)),
                )
        if pairs:
            best = min(pairs.values(), key=lambda pr: pr.min_distance_m)
            min_d, min_pair = best.min_distance_m, (best.link, best.object)
        else:
            min_d, min_pair = float("inf"), ("", "")
        return Replay(
            pairs=pairs,
            min_distance_m=min_d,
            min_pair=min_pair,
            margin_m=margin_m,
            tolerance_m=tolerance_m,
            clear=bool(min_d >= margin_m - tolerance_m),
            links=self.links,
            objects=self.objects,
            t=t,
            distances=d,
            model=self.model,
        )


def replay(
    objects: Sequence[Mapping[str, Any]],
    base_position: Sequence[float],
    base_quaternion_xyzw: Sequence[float],
    q_rad: Any,
    *,
    substeps: int | None = None,
    max_step_rad: float = 0.005,
    margin_m: float = 0.01,
    tolerance_m: float = 0.002,
    model: str = "pybullet_data",
    times_s: Any = None,
    velocities_radps: Any = None,
) -> Replay:
    """Replay the joint path ``q_rad`` ``(N, 7)`` of a Panda based at the given pose among ``objects``.

    Args:
        objects: the scene's object dicts (a sample's ``objects``).
        base_position, base_quaternion_xyzw: the robot entry's base pose in the scene frame.
        q_rad: ``(N, 7)`` joint positions, radians, one row per waypoint.
        substeps: configurations per segment (default: as many as ``max_step_rad`` needs).
        max_step_rad: the largest step of any joint between two replayed configurations.
        margin_m: the clearance asked of every link (the contract's 0.01 m).
        tolerance_m: how far below the margin the oracle still calls the arm clear (its own meshes).
        model: ``"pybullet_data"`` (pybullet's meshes) or ``"example-robot-data"`` (gelato's URDF).
        times_s, velocities_radps: the waypoints' time stamps and joint velocities (JOINTS.json's): the
            joints then follow the cubic Hermite curve through them, as a trajectory controller does.
    """
    with PandaReplayer(objects, base_position, base_quaternion_xyzw, model=model) as arm:
        return arm.replay(
            q_rad,
            substeps=substeps,
            max_step_rad=max_step_rad,
            margin_m=margin_m,
            tolerance_m=tolerance_m,
            times_s=times_s,
            velocities_radps=velocities_radps,
        )


def replay_sample(sample: Mapping[str, Any], q_rad: Any, **kwargs: Any) -> Replay:
    """:func:`replay` with a sample dict's ``objects`` and ``robot`` entry (base default: the origin)."""
    robot = sample.get("robot") or {}
    return replay(
        sample["objects"],
        robot.get("base_position", [0.0, 0.0, 0.0]),
        robot.get("base_quaternion_xyzw", [0.0, 0.0, 0.0, 1.0]),
        q_rad,
        **kwargs,
    )


#: the Panda's joint limits (datasheet), for random configurations
Q_LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
Q_UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])


def mesh_disagreement(n: int = 200, seed: int = 0, near_m: float = 0.1) -> dict[str, Any]:
    """pybullet_data's Panda against example-robot-data's, link by link, at random configurations.

    A 0.1 m cube is put at a random point near a random link (within ``near_m`` of its origin) at each of
    ``n`` random configurations; both models read the distance of every link to it.

    Returns:
        ``{"per_link": {link: {"n", "median_abs_m", "p95_abs_m", "max_abs_m", "mean_m"}}, "all": {...}}``
        of ``pybullet_data - example-robot-data`` over pairs within 0.15 m in either model.
    """
    rng = np.random.default_rng(seed)
    box = [{"name": "box", "shape": "cuboid", "position": [0.0, 0.0, 0.0], "size": [0.1, 0.1, 0.1]}]
    base = ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
    diffs: dict[str, list[float]] = {}
    with (
        PandaReplayer(box, *base, model="pybullet_data") as a,
        PandaReplayer(box, *base, model="example-robot-data") as b,
    ):
        p = a._p
        for _ in range(n):
            q = rng.uniform(Q_LOWER, Q_UPPER)
            frames = a.link_frames(q)
            link = a.links[int(rng.integers(len(a.links)))]
            centre = frames[link][0] + rng.uniform(-near_m, near_m, 3)
            for arm in (a, b):
                arm.set_q(q)
                p.resetBasePositionAndOrientation(
                    arm.bodies[0], centre.tolist(), [0, 0, 0, 1], physicsClientId=arm.cid
                )
            da, db = a.distances()[:, 0], b.distances()[:, 0]
            for i, name in enumerate(a.links):
                j = b.links.index(name)
                if min(da[i], db[j]) < 0.15:
                    diffs.setdefault(name, []).append(float(da[i] - db[j]))

    def stats(v: list[float]) -> dict[str, float]:
        x = np.asarray(v)
        return {
            "n": len(x),
            "median_abs_m": float(np.median(np.abs(x))),
            "p95_abs_m": float(np.quantile(np.abs(x), 0.95)),
            "max_abs_m": float(np.abs(x).max()),
            "mean_m": float(x.mean()),
            "min_m": float(x.min()),
            "max_m": float(x.max()),
        }

    return {
        "per_link": {k: stats(v) for k, v in diffs.items()},
        "all": stats([x for v in diffs.values() for x in v]),
    }


if __name__ == "__main__":
    import json

    print(json.dumps(mesh_disagreement(), indent=1))
