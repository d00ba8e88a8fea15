"""The whole arm against the scene: links, hand and open fingers kept clear of every object, over the
motion and not only at the waypoints.

:class:`ArmCollision` holds an arm (:mod:`gelato.robot.arm_geometry`) placed in a scene and answers
:meth:`~ArmCollision.check` for a joint path ``q (N, dof)`` with an :class:`ArmClearance`: the clearance
of every link to every object (and of the link pairs the SRDF leaves to each other) at every waypoint
and as a lower bound over every motion between two waypoints, the contacts closer than the margin
(link, object, waypoints, clearance), and whether the motion is collision-free.

How it is computed, cheapest first:

1. Batched forward kinematics of every joint frame (numpy), the covering spheres' centres from them,
   and one signed-distance call of gelato's exact primitives for all centres: a lower bound ``d_s`` of
   each solid's distance to each object.
2. Where ``d_s`` minus the sweep bound comes within ``exact_within_m`` of the margin, coal (GJK/EPA on
   the solid's convex hull and the primitive as coal's own shape) gives the exact signed distance, the
   nearest points and the normal.
3. Over a motion from waypoint ``a`` to ``b`` (the straight line in joint space), the clearance is at
   least ``min(d_a, d_b) − L/2`` (see the sweep bound in :mod:`gelato.robot.arm_geometry`). Where that
   does not certify the margin and neither end is itself too close, the motion is bisected in joint
   space and the halves judged the same way (``L`` halves with them) until the margin is certified, a
   sample is found closer than the margin, or ``L/2`` is below ``sweep_tolerance_m``.
4. A planned motion is judged as the controller runs it (:meth:`ArmCollision.check_motion`): the cubic
   Hermite segments through the points at their time stamps, sampled where the spheres cannot certify
   a segment whole, until the straight lines between the samples keep within ``curve_tolerance_m`` of
   the curve; each line is judged as in 3., its bound lowered by that distance.

The fixed base (``panda_link0``) cannot move: it is not judged per waypoint; :meth:`ArmCollision.
validate_base` refuses a base inside an object or an object around the whole base once, as bad input.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError, ValidationError
from gelato.geometry import kernels
from gelato.robot._deps import require
from gelato.robot.arm_geometry import BASE_LINK, ArmGeometry, arm_geometry
from gelato.robot.hermite import DenseMotion, densify
from gelato.robot.model import Robot

__all__ = ["ArmClearance", "ArmCollision", "CollisionConfig", "Contact"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class CollisionConfig:
    """Options of the arm's clearance (units in the names).

    Attributes:
        margin_m: every link keeps at least this from every object (the TCP's margin, 0.01 m).
        self_margin_m: the link pairs the SRDF leaves to each other keep at least this.
        self_exact_within_m: ... and link pairs within ``self_margin + self_exact_within_m`` (their
            spheres are tight enough that a self-collision is rarely near; measuring less there is faster).
        exact_within_m: pairs whose sphere bound is within ``margin + exact_within_m`` are measured
            exactly by coal (the rest are certified by the spheres alone).
        sweep_tolerance_m: a motion is bisected until its sweep bound ``L/2`` is below this.
        report_tolerance_m: the reported smallest distance is within this of the smallest over the
            motion (its pair's motions are bisected until their bounds say so).
        max_samples: at most this many bisection configurations per path (then the bound stays).
        self_collision: judge the link pairs against each other too.
        curve_tolerance_m: :meth:`ArmCollision.check_motion` samples a controller's curve until the
            straight lines between its samples keep within this of it (for the arm's farthest point).
        curve_samples: ... with at most this many straight lines per segment (then the bound is wider).
    """

    margin_m: float = 0.01
    self_margin_m: float = 0.002
    exact_within_m: float = 0.02
    self_exact_within_m: float = 0.005
    sweep_tolerance_m: float = 0.0005
    report_tolerance_m: float = 0.002
    max_samples: int = 20000
    self_collision: bool = True
    curve_tolerance_m: float = 0.0005
    curve_samples: int = 64

    def __post_init__(self) -> None:
        for name in ("margin_m", "self_margin_m", "exact_within_m", "self_exact_within_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValidationError(f"CollisionConfig.{name} must be a number >= 0, got {value!r}")
        for name in ("sweep_tolerance_m", "report_tolerance_m", "curve_tolerance_m"):
            if not (np.isfinite(getattr(self, name)) and getattr(self, name) > 0.0):
                raise ValidationError(f"CollisionConfig.{name} must be positive")
        if self.max_samples < 0:
            raise ValidationError("CollisionConfig.max_samples must be >= 0")
        if self.curve_samples < 1:
            raise ValidationError("CollisionConfig.curve_samples must be >= 1")


@dataclass(frozen=True)
class Contact:
    """A link closer to an object (or to another link) than the margin.

    Attributes:
        link: the arm's link (``panda_hand``).
        object: the scene object's name, or the other link's for a self-collision.
        waypoints: the waypoints where it is too close, and both ends of a motion too close between them.
        clearance_m: the smallest distance measured, metres (negative: inside).
    """

    link: str
    object: str
    waypoints: tuple[int, ...]
    clearance_m: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "link": self.link,
            "object": self.object,
            "waypoints": list(self.waypoints),
            "clearance_m": round(float(self.clearance_m), 6),
        }

    def sentence(self) -> str:
        shown = _ranges(self.waypoints)
        inside = "inside" if self.clearance_m < 0 else "within the margin of"
        return f"{self.link} {inside} {self.object} ({self.clearance_m * 1e3:.1f} mm) at waypoints {shown}"


def _ranges(indices: tuple[int, ...], most: int = 6) -> str:
    if not indices:
        return ""
    runs: list[tuple[int, int]] = []
    for i in indices:
        if runs and i == runs[-1][1] + 1:
            runs[-1] = (runs[-1][0], i)
        else:
            runs.append((i, i))
    text = ", ".join(f"{a}" if a == b else f"{a}-{b}" for a, b in runs[:most])
    return text + (", ..." if len(runs) > most else "")


@dataclass(frozen=True)
class ArmClearance:
    """How close the arm comes to the scene along a joint path.

    Attributes:
        links: the links judged (one column each).
        objects: the scene's objects, then the links met as self-collision partners.
        waypoint_clearance_m: ``(N, len(links), len(objects))`` each link's distance to each object at
            each waypoint: exact (coal) where within ``exact_within_m`` of the margin, else the sphere
            lower bound; +inf where not judged (self pairs the SRDF disables, a link to itself).
        motion_clearance_m: ``(len(links), len(objects))`` a certified lower bound of each pair's
            clearance over the whole motion (waypoints and the motions between them): what decides.
        measured_clearance_m: ``(len(links), len(objects))`` the smallest exact distance measured at a
            waypoint or a configuration sampled between them (+inf where the spheres alone certified
            the pair, farther than ``margin + exact_within_m``): what is reported.
        contacts: every link–object pair closer than its margin somewhere, closest first.
        margin_m: the margin used for objects.
        samples: configurations added between waypoints by the bisection.
        exact_queries: coal distance calls.
        nearest: per ``(waypoint, link, object)`` measured exactly: ``(point on the link (3,), unit
            direction that moves the link away (3,), distance)``, scene frame — for the steering.
        elapsed_s: wall time.
    """

    links: tuple[str, ...]
    objects: tuple[str, ...]
    waypoint_clearance_m: Array
    motion_clearance_m: Array
    measured_clearance_m: Array
    contacts: tuple[Contact, ...]
    margin_m: float
    samples: int = 0
    exact_queries: int = 0
    nearest: dict[tuple[int, int, int], tuple[Array, Array, float]] = field(
        default_factory=dict, repr=False, compare=False
    )
    elapsed_s: float = field(default=0.0, compare=False)
    refine: Callable[[], tuple[Array, Array]] | None = field(default=None, repr=False, compare=False)

    @property
    def collision_free(self) -> bool:
        return not self.contacts

    @functools.cached_property
    def refined(self) -> tuple[Array, Array]:
        """``(motion, measured)`` clearances per link and object after the nearest pair's motions were
        measured (done on the first call that needs a reported number: a verdict needs none)."""
        if self.refine is None:
            return self.motion_clearance_m, self.measured_clearance_m
        return self.refine()

    @property
    def verdict_lower_bound_m(self) -> float:
        """The certified lower bound the verdict rested on, before the reported number was refined."""
        m = self.motion_clearance_m
        return float(m.min()) if m.size else float("inf")

    @property
    def min_link_clearance_m(self) -> float:
        """The smallest distance between any link and any object over the motion, as measured exactly
        (coal) at the waypoints and the configurations sampled between them: for a clear motion within
        ``report_tolerance_m`` of the smallest over it, for a contact the deepest sample (``lower_bound_m``
        bounds the truth from below); where the spheres alone certified every pair, their bound (+inf:
        no object)."""
        m = self.refined[1]
        if m.size and np.isfinite(m).any():
            return float(m[np.isfinite(m)].min())
        return self.lower_bound_m

    @property
    def lower_bound_m(self) -> float:
        """A certified lower bound of the clearance over the whole motion (+inf: no object)."""
        m = self.refined[0]
        return float(m.min()) if m.size else float("inf")

    def measured_contacts(self) -> tuple[Contact, ...]:
        """The contacts with their depths refined (the deepest sample after the branch and bound of
        :attr:`refined`), deepest first."""
        measured = self.refined[1]
        out = []
        for c in self.contacts:
            depth = c.clearance_m
            if c.object in self.objects[: measured.shape[1]]:
                depth = min(depth, float(measured[self.links.index(c.link), self.objects.index(c.object)]))
            out.append(replace(c, clearance_m=depth))
        return tuple(sorted(out, key=lambda c: c.clearance_m))

    def waypoints_in_contact(self) -> list[int]:
        return sorted({i for c in self.contacts for i in c.waypoints})

    def report(self) -> dict[str, Any]:
        """JOINTS.json's collision keys (``shared/contracts.md``, "The arm as geometry")."""
        value = self.min_link_clearance_m
        return {
            "collision_free": self.collision_free,
            "min_link_clearance_m": round(value, 6) if np.isfinite(value) else None,
            "contacts": [c.to_dict() for c in self.measured_contacts()],
            "min_link_clearance_lower_bound_m": round(self.lower_bound_m, 6)
            if np.isfinite(self.lower_bound_m)
            else None,
            "collision_margin_m": self.margin_m,
            "collision_samples": self.samples,
        }

    def sentence(self) -> str:
        if self.collision_free:
            v = self.min_link_clearance_m
            shown = f"{v * 1e3:.1f} mm" if np.isfinite(v) else "no object"
            return f"the arm keeps {self.margin_m * 1e3:g} mm from every object (closest {shown})"
        contacts = self.measured_contacts()
        head = "; ".join(c.sentence() for c in contacts[:3])
        more = f" and {len(contacts) - 3} more" if len(contacts) > 3 else ""
        return f"the arm collides: {head}{more}"


def _coal_primitive(coal: Any, primitive: Any) -> tuple[Any, Any]:
    """The coal shape and transform of one of gelato's primitives (the same solid, see the tests)."""
    shape = primitive.shape
    pose = primitive.pose
    R, t = np.asarray(pose.R_world_local, dtype=np.float64), np.asarray(pose.position, dtype=np.float64)
    if shape == "sphere":
        solid = coal.Sphere(primitive.radius)
    elif shape == "cuboid":
        solid = coal.Box(*primitive.size)
    elif shape == "cylinder":
        solid = coal.Cylinder(primitive.radius, primitive.height)
    elif shape == "cone":
        solid = coal.Cone(primitive.radius, primitive.height)
    elif shape == "capsule":
        solid = coal.Capsule(primitive.radius, primitive.height)
    elif shape == "plane" and primitive.size is None:
        solid = coal.Halfspace(np.array([0.0, 0.0, 1.0]), 0.0)  # the solid half-space below it
    elif shape == "plane":
        solid = coal.Box(primitive.size[0], primitive.size[1], 1e-4)  # a thin rectangle (0.05 mm)
    else:  # pragma: no cover - SHAPES is the table of shapes
        raise ValidationError(f"no collision shape for a {shape!r}")
    return solid, coal.Transform3s(R, t)


class _Refining(NamedTuple):
    """The arrays a check leaves for refining its reported numbers (updated in place): the joint path
    ``(N, dof)``, its frames, per-waypoint-and-pair distances, which of them are exact, the motions'
    half sweeps ``(N - 1, P)`` and the curve's distances from them (zero for straight motions), and
    per pair the motion's lower bound and the smallest measured."""

    qs: Array
    frames: Array
    best: Array
    exact: NDArray[np.bool_]
    chord: Array
    deviation: Array
    motion: Array
    measured: Array


#: robot name, self pairs -> (sphere pairs a, b, their starts per pair, coal functors): built once
_SELF_TABLES: dict[tuple[str, bytes], tuple[Any, Any, Any, tuple[Any, ...]]] = {}


def _self_tables(
    name: str, g: ArmGeometry, self_ab: NDArray[np.int64], coal: Any
) -> tuple[Any, Any, Any, tuple[Any, ...]]:
    """The self pairs' sphere pairs (for their lower bound) and distance functors, cached per robot."""
    key = (name, np.ascontiguousarray(self_ab).tobytes())
    if key not in _SELF_TABLES:
        sa, sb, owner = [], [], []
        for p, (a, b) in enumerate(self_ab):
            ia = np.flatnonzero(g.sphere_shape == a)
            ib = np.flatnonzero(g.sphere_shape == b)
            sa.append(np.repeat(ia, len(ib)))
            sb.append(np.tile(ib, len(ia)))
            owner.append(np.full(len(ia) * len(ib), p))
        empty = np.zeros(0, np.int64)
        owner_a = np.concatenate(owner).astype(np.int64) if owner else empty
        _SELF_TABLES[key] = (
            np.concatenate(sa).astype(np.int64) if sa else empty,
            np.concatenate(sb).astype(np.int64) if sb else empty,
            np.searchsorted(owner_a, np.arange(len(self_ab))).astype(np.int64),
            tuple(coal.ComputeDistance(g.shapes[a].shape, g.shapes[b].shape) for a, b in self_ab),
        )
    return _SELF_TABLES[key]


class ArmCollision:
    """An arm placed in a scene, ready to judge joint paths (build once, :meth:`check` many times).

    Args:
        robot: the arm and its base (:func:`gelato.robot.load_robot`).
        scene: the objects, in the scene frame (the table is an object like any other).
        config: margins and tolerances.
    """

    def __init__(self, robot: Robot, scene: Any, config: CollisionConfig | None = None) -> None:
        self.coal = require("coal", "the arm's collision check")
        self.robot = robot
        self.scene = scene
        self.config = config or CollisionConfig()
        self.geometry: ArmGeometry = arm_geometry(robot.name)
        g = self.geometry
        self.T_scene_base = np.eye(4)
        self.T_scene_base[:3, :3] = robot.base.R_world_local
        self.T_scene_base[:3, 3] = robot.base.position
        self.objects = tuple(scene.names) if len(scene) else ()
        self._coal_objects = [_coal_primitive(self.coal, o.primitive) for o in scene]
        links = tuple(dict.fromkeys(s.link for s in g.shapes if s.link != BASE_LINK))
        self.links = links
        self._shape_link = np.array([links.index(s.link) if s.link in links else -1 for s in g.shapes])
        moving = np.flatnonzero(self._shape_link >= 0)
        m = len(self.objects)
        # pairs: (solid a, object b) for every moving solid, then (solid a, solid b) the SRDF allows
        obj_a = np.repeat(moving, m)
        obj_b = np.tile(np.arange(m), len(moving))
        self_ab = g.self_pairs if self.config.self_collision else np.zeros((0, 2), dtype=np.int64)
        # the moving solid first: a pair with the fixed base is filed under the link that moves
        base_first = self._shape_link[self_ab[:, 0]] < 0
        self_ab = np.where(base_first[:, None], self_ab[:, ::-1], self_ab)
        self.pair_a = np.concatenate([obj_a, self_ab[:, 0]]).astype(np.int64)
        self.pair_b = np.concatenate([obj_b, self_ab[:, 1]]).astype(np.int64)
        self.pair_self = np.concatenate([np.zeros(len(obj_a), bool), np.ones(len(self_ab), bool)])
        self.pair_margin = np.where(self.pair_self, self.config.self_margin_m, self.config.margin_m)
        #: below this sphere bound (less the sweep) a pair is measured exactly
        self._exact_below = self.pair_margin + np.where(
            self.pair_self, self.config.self_exact_within_m, self.config.exact_within_m
        )
        # the partner's column in the report: an object, or the other link (after the objects)
        partners = list(self.objects)
        for b in self_ab[:, 1]:
            name = g.shapes[b].link
            if name not in partners:
                partners.append(name)
        self.partners = tuple(partners)
        col = [int(b) for b in obj_b] + [partners.index(g.shapes[b].link) for b in self_ab[:, 1]]
        self.pair_col = np.array(col, dtype=np.int64)
        self.pair_row = self._shape_link[self.pair_a]
        # sphere pairs for the self pairs' lower bound (built once per robot: _SELF_TABLES)
        self._self_sa, self._self_sb, self._self_starts, self_functors = _self_tables(
            robot.name, g, self_ab, self.coal
        )
        self._request = self.coal.DistanceRequest()
        self._T_joint_shape = np.array([s.T_joint_shape for s in g.shapes])
        self._spheres_of_joint = [
            (int(j), np.flatnonzero(g.sphere_joint == j)) for j in np.unique(g.sphere_joint)
        ]
        self._functors = [
            self.coal.ComputeDistance(g.shapes[a].shape, self._coal_objects[b][0])
            for a, b in zip(obj_a, obj_b, strict=True)
        ] + list(self_functors)
        self._fixed_tf = [self._coal_objects[b][1] for b in obj_b] + [None] * len(self_ab)

    # -- frames -----------------------------------------------------------------------------------
    def frames(self, q: ArrayLike) -> Array:
        """``(N, dof + 1, 4, 4)`` every joint's frame in the scene frame."""
        return self.T_scene_base @ self.geometry.joint_frames(np.asarray(q, dtype=np.float64))

    def sphere_centres(self, frames: Array) -> Array:
        """``(N, S, 3)`` the covering spheres' centres in the scene frame."""
        g = self.geometry
        out = np.empty((len(frames), len(g.sphere_radius), 3))
        for j, idx in self._spheres_of_joint:
            F = frames[:, j]
            out[:, idx] = np.swapaxes(F[:, :3, :3] @ g.sphere_centre_joint[idx].T, 1, 2) + F[:, None, :3, 3]
        return out

    def sphere_bounds(self, frames: Array) -> Array:
        """``(N, P)`` a lower bound of every pair's distance from the covering spheres."""
        g = self.geometry
        centres = self.sphere_centres(frames)
        n, s = centres.shape[:2]
        parts = []
        m = len(self.objects)
        if m:
            points = np.ascontiguousarray(centres.reshape(-1, 3))
            codes, params, Rs, ts = self.scene.kernel_arrays()
            sd = np.empty((m, n * s))
            for k in range(m):  # the distance-only loop of each primitive
                sd[k] = kernels.query_points(
                    int(codes[k]), params[k], Rs[k], ts[k], points, mode=kernels.MODE_DISTANCE
                )[2]
            sd = sd.reshape(m, n, s) - g.sphere_radius
            per_shape = np.minimum.reduceat(sd, g.sphere_starts, axis=2)  # (M, N, G)
            moving = np.flatnonzero(self._shape_link >= 0)
            parts.append(per_shape[:, :, moving].transpose(1, 2, 0).reshape(n, -1))
        if len(self._self_sa):
            # the solids' bounding balls first; their spheres only where two balls come near
            ball = g.ball_joint
            F = frames[:, g.shape_joint]
            centre = (F[..., :3, :3] @ ball[:, :3, None])[..., 0] + F[..., :3, 3]
            a, b = self.pair_a[self.pair_self], self.pair_b[self.pair_self]
            diff = centre[:, a] - centre[:, b]
            coarse = np.sqrt((diff * diff).sum(axis=2)) - ball[a, 3] - ball[b, 3]
            wi, pi = np.nonzero(coarse < self.config.self_margin_m + self.config.self_exact_within_m)
            if len(wi):
                starts = self._self_starts
                ends = np.append(starts[1:], len(self._self_sa))
                counts = ends[pi] - starts[pi]
                flat = np.repeat(starts[pi] - np.cumsum(counts) + counts, counts) + np.arange(counts.sum())
                rows = np.repeat(wi, counts)
                sa, sb = self._self_sa[flat], self._self_sb[flat]
                d = centres[rows, sa] - centres[rows, sb]
                gap = np.sqrt((d * d).sum(axis=1)) - g.sphere_radius[sa] - g.sphere_radius[sb]
                fine = np.minimum.reduceat(gap, np.cumsum(counts) - counts)
                coarse[wi, pi] = np.maximum(coarse[wi, pi], fine)
            parts.append(coarse)
        return np.concatenate(parts, axis=1) if parts else np.zeros((n, 0))

    def pair_sweeps(self, q: Array, frames: Array | None = None, bound: Array | None = None) -> Array:
        """``(N − 1, P)`` the sweep bound ``L`` of every pair between neighbouring configurations:
        the tighter one (with the configurations' ``frames``) for the solids that the sphere ``bound``
        ``(N, P)`` shows near enough to need it (all of them without ``bound``)."""
        g = self.geometry
        L = g.sweep_lengths(q)
        if frames is not None and len(q) > 1:
            if bound is None:
                solids = np.arange(len(g.shapes))
            else:
                loose = np.minimum(bound[:-1], bound[1:]) - 0.5 * (L[:, self.pair_a] + np.where(
                    self.pair_self, L[:, self.pair_b], 0.0))  # fmt: skip
                near = (loose < self._exact_below[None, :]).any(axis=0)
                solids = np.unique(np.concatenate([self.pair_a[near], self.pair_b[near & self.pair_self]]))
            if len(solids):
                L[:, solids] = g.sweep_lengths(q, frames, solids)
        out = L[:, self.pair_a]
        return out + np.where(self.pair_self, L[:, self.pair_b], 0.0)

    def exact(self, frame: Array, pair: int) -> tuple[float, Array, Array]:
        """The exact signed distance of ``pair`` with the joints at ``frame (dof + 1, 4, 4)``, the
        nearest point on the link and the unit direction that moves it away (scene frame)."""
        d, points, away = self.exact_many(frame[None], np.array([pair]), points=True)
        return float(d[0]), points[0], away[0]

    def exact_many(
        self, frames: Array, pairs: NDArray[np.int64], points: bool = False
    ) -> tuple[Array, Array, Array]:
        """Exact signed distances ``(K,)`` of ``pairs (K,)`` with the joints at ``frames (K, dof + 1,
        4, 4)`` (scene frame); with ``points`` also the nearest points on the links ``(K, 3)`` and the
        unit directions that move them away ``(K, 3)`` (zeros otherwise). The placements are computed
        for all K at once; coal is called once per pair through a distance functor built once."""
        g = self.geometry
        k = len(pairs)
        a = self.pair_a[pairs]
        T_a = frames[np.arange(k), g.shape_joint[a]] @ self._T_joint_shape[a]
        self_rows = self.pair_self[pairs]
        T_b = np.zeros((k, 4, 4))
        if self_rows.any():
            b = self.pair_b[pairs[self_rows]]
            T_b[self_rows] = frames[np.flatnonzero(self_rows), g.shape_joint[b]] @ self._T_joint_shape[b]
        d = np.empty(k)
        near = np.zeros((k, 3))
        away = np.zeros((k, 3))
        coal = self.coal  # buffers of this call's own: several threads may measure at once
        res, req, tf_a, tf_b = coal.DistanceResult(), self._request, coal.Transform3s(), coal.Transform3s()
        functors, fixed = self._functors, self._fixed_tf
        for i in range(k):
            p = int(pairs[i])
            tf_a.setRotation(T_a[i, :3, :3])
            tf_a.setTranslation(T_a[i, :3, 3])
            if self_rows[i]:
                tf_b.setRotation(T_b[i, :3, :3])
                tf_b.setTranslation(T_b[i, :3, 3])
                other = tf_b
            else:
                other = fixed[p]
            res.clear()
            d[i] = functors[p](tf_a, other, req, res)
            if points:
                near[i] = res.getNearestPoint1()
                away[i] = res.normal
        if points:  # coal's normal points from the link towards the other solid
            norm = np.linalg.norm(away, axis=1, keepdims=True)
            away = np.where(norm > 1e-12, -away / np.maximum(norm, 1e-12), 0.0)
        return d, near, away

    # -- the check --------------------------------------------------------------------------------
    def check(self, q: ArrayLike) -> ArmClearance:
        """The clearance of the arm along the joint path ``q (N, dof)``, the joints moving in straight
        lines between the waypoints (see the module)."""
        return self._check(self._joint_path(q), None, None)

    def check_motion(self, times_s: ArrayLike, q: ArrayLike, qd: ArrayLike) -> ArmClearance:
        """The clearance of the arm along the motion a trajectory controller runs through the points
        ``q (N, dof)`` with velocities ``qd`` at ``times_s (N,)``: the cubic Hermite segments of
        :mod:`gelato.robot.hermite`, not the straight lines of :meth:`check`.

        The curve is sampled until the straight lines between the samples stay within
        ``curve_tolerance_m`` of it (at most ``curve_samples`` per segment), those lines are judged as
        :meth:`check` judges a path, and every motion's lower bound is lowered by its chord's distance
        from the curve, so the verdict is certified for the curve. The result is in the points'
        indices: a contact between two samples of segment ``i`` is at waypoints ``i`` and ``i + 1``;
        ``samples`` counts the curve's samples with the bisection's."""
        qs = self._joint_path(q)
        qd_ = np.asarray(qd, dtype=np.float64)
        if qd_.shape != qs.shape or not np.all(np.isfinite(qd_)):
            raise InputError(f"joint velocities must be {qs.shape} finite numbers, got {qd_.shape}")
        cfg = self.config
        reach = self.geometry.sweep_radius.max(axis=0)
        # one chord per segment first: where the spheres certify it with the whole segment's deviation,
        # the curve needs no samples; the rest are sampled
        whole = densify(times_s, qs, qd_, reach, cfg.curve_tolerance_m, 1)
        frames = self.frames(qs)
        bound = self.sphere_bounds(frames)
        half = 0.5 * self.pair_sweeps(qs, frames, bound) + self._pair_deviation(whole.deviation_rad)
        fine = ((np.minimum(bound[:-1], bound[1:]) - half) < self._exact_below[None, :]).any(axis=1)
        dense = densify(times_s, qs, qd_, reach, cfg.curve_tolerance_m, cfg.curve_samples, fine)
        return self._check(dense.q_rad, self._pair_deviation(dense.deviation_rad), dense, (frames, bound))

    def _pair_deviation(self, deviation_rad: Array) -> Array:
        """``(K, P)`` how far each pair's solids can be from where a chord puts them, for joint
        deviations ``(K, dof)`` (both solids of a self pair move)."""
        per_solid = deviation_rad @ self.geometry.sweep_radius.T  # (K, G) metres
        return per_solid[:, self.pair_a] + np.where(self.pair_self, per_solid[:, self.pair_b], 0.0)

    def _joint_path(self, q: ArrayLike) -> Array:
        qs = np.asarray(q, dtype=np.float64)
        if qs.ndim != 2 or qs.shape[1] != self.robot.dof or not np.all(np.isfinite(qs)):
            raise InputError(f"a joint path must be (N, {self.robot.dof}) finite numbers, got {qs.shape}")
        return qs

    def _check(
        self,
        qs: Array,
        deviation: Array | None,
        dense: DenseMotion | None,
        at_knots: tuple[Array, Array] | None = None,
    ) -> ArmClearance:
        """:meth:`check` of ``qs``, every motion's bound lowered by ``deviation (N − 1, P)`` (the curve's
        distance from the chord; None: the chords are the motion), reported in the original points of
        ``dense`` (None: ``qs``'s own), whose frames and sphere bounds may come ``at_knots``."""
        t0 = time.perf_counter()
        cfg = self.config
        n, n_pairs = len(qs), len(self.pair_a)
        if dense is not None and at_knots is not None:
            frames = np.empty((n, *at_knots[0].shape[1:]))
            bound = np.empty((n, n_pairs))
            frames[dense.knots], bound[dense.knots] = at_knots
            new = np.setdiff1d(np.arange(n), dense.knots)
            if len(new):
                frames[new] = self.frames(qs[new])
                bound[new] = self.sphere_bounds(frames[new])
        else:
            frames = self.frames(qs)
            bound = self.sphere_bounds(frames)  # (N, P)
        chord = 0.5 * self.pair_sweeps(qs, frames, bound) if n > 1 else np.zeros((0, n_pairs))
        dev = np.zeros_like(chord) if deviation is None else deviation
        half = chord + dev  # what a motion's bound subtracts from its ends' distances
        reach = np.zeros((n, n_pairs))
        if n > 1:
            reach[:-1] = half
            reach[1:] = np.maximum(reach[1:], half)
        best = bound.copy()
        measured = np.full(n_pairs, np.inf)  # the smallest exact distance sampled, per pair
        nearest: dict[tuple[int, int, int], tuple[Array, Array, float]] = {}
        wi, pi = np.nonzero(bound - reach < self._exact_below[None, :])
        queries = len(wi)
        d_w, point_w, away_w = self.exact_many(frames[wi], pi, points=True)
        best[wi, pi] = d_w
        exact = np.zeros_like(best, dtype=bool)
        exact[wi, pi] = True
        np.minimum.at(measured, pi, d_w)
        for k in np.flatnonzero(~self.pair_self[pi]):
            w, p, d = int(wi[k]), int(pi[k]), float(d_w[k])
            key = (w, int(self.pair_row[p]), int(self.pair_col[p]))
            if key not in nearest or d < nearest[key][2]:
                nearest[key] = (point_w[k], away_w[k], d)
        motion = best.min(axis=0) if n else np.full(n_pairs, np.inf)
        margin = self.pair_margin
        between: dict[int, set[int]] = {}  # pair -> segments too close between their waypoints
        samples = 0
        if n > 1:
            ends = np.minimum(best[:-1], best[1:])
            lb = ends - half
            clear_ends = ends >= margin[None, :]
            # segments whose ends are clear: the bound, unless it needs refining (below)
            seg = np.where(clear_ends, lb, np.inf)
            si, sp = np.nonzero((lb < margin[None, :]) & clear_ends)
            refined = {(int(s_), int(p_)): np.inf for s_, p_ in zip(si, sp, strict=True)}
            work = [
                (s_, p_, qs[s_], qs[s_ + 1], best[s_, p_], best[s_ + 1, p_], chord[s_, p_])
                for s_, p_ in refined
            ]
            while work and samples < cfg.max_samples:
                q_mid = np.array([0.5 * (w[2] + w[3]) for w in work])
                f_mid = self.frames(q_mid)
                d_mid = self.exact_many(f_mid, np.array([w[1] for w in work], dtype=np.int64))[0]
                queries += len(work)
                nxt = []
                for i_w, (s_, p_, qa, qb, da, db, h) in enumerate(work):
                    dm = float(d_mid[i_w])
                    samples += 1
                    seg_key = (s_, p_)
                    refined[seg_key] = min(refined[seg_key], dm)
                    measured[p_] = min(measured[p_], dm)
                    if dm < margin[p_]:
                        between.setdefault(p_, set()).add(s_)
                        continue
                    h2 = 0.5 * h
                    for d_lo, d_hi, qa_, qb_ in ((da, dm, qa, q_mid[i_w]), (dm, db, q_mid[i_w], qb)):
                        here = min(d_lo, d_hi) - h2 - dev[s_, p_]
                        if here >= margin[p_] or h2 <= cfg.sweep_tolerance_m:
                            refined[seg_key] = min(refined[seg_key], here)
                            if here < margin[p_]:
                                between.setdefault(p_, set()).add(s_)
                        else:
                            nxt.append((s_, p_, qa_, qb_, d_lo, d_hi, h2))
                work = nxt
            for s_, p_, _qa, _qb, da, db, h in work:  # not resolved within max_samples: the bound stands
                refined[(s_, p_)] = min(refined[(s_, p_)], min(da, db) - h - dev[s_, p_])
                between.setdefault(p_, set()).add(s_)
            for (s_, p_), value in refined.items():
                seg[s_, p_] = value
            # a motion with an end already too close is a contact: a few samples inside say how deep
            ci, cp = np.nonzero(~clear_ends & (lb < margin[None, :]))
            if len(ci):
                # a motion with an end already too close is a contact: 7 inner samples say how deep,
                # and the 8 sub-motions between them (each with an eighth of the sweep) bound it below
                parts = 8
                fractions = np.linspace(0.0, 1.0, parts + 1)[1:-1]
                q_in = qs[ci][:, None] + fractions[None, :, None] * (qs[ci + 1] - qs[ci])[:, None]
                f_flat = self.frames(q_in.reshape(-1, qs.shape[1]))
                d_in = self.exact_many(f_flat, np.repeat(cp, len(fractions)))[0].reshape(len(ci), -1)
                queries += d_in.size
                along = np.column_stack([best[ci, cp], d_in, best[ci + 1, cp]])
                bound_in = (
                    np.minimum(along[:, :-1], along[:, 1:]).min(axis=1) - chord[ci, cp] / parts - dev[ci, cp]
                )
                np.minimum.at(seg, (ci, cp), bound_in)
                np.minimum.at(measured, cp, d_in.min(axis=1))
                for s_, p_ in zip(
                    ci[(d_in < margin[cp, None]).any(axis=1)],
                    cp[(d_in < margin[cp, None]).any(axis=1)],
                    strict=True,
                ):
                    between.setdefault(int(p_), set()).add(int(s_))
            motion = np.minimum(motion, seg.min(axis=0))
        if dense is not None:
            samples += dense.added
        result = self._result_of(best, motion, measured, between, samples, queries, nearest, t0, dense)

        def refine() -> tuple[Array, Array]:  # on demand: only a reported number needs it
            b, e, mo, me = best.copy(), exact.copy(), motion.copy(), measured.copy()
            self._measure_the_nearest(_Refining(qs, self.frames(qs), b, e, chord, dev, mo, me))
            return self._tables(mo)[: len(self.links), : len(self.objects)], self._tables(me)[
                :, : len(self.objects)
            ]

        return replace(result, refine=refine)

    def _tables(self, per_pair: Array) -> Array:
        """``(links, partners)`` the smallest of each link's solids per partner."""
        out = np.full((len(self.links), len(self.partners)), np.inf)
        np.minimum.at(out, (self.pair_row, self.pair_col), per_pair)
        return out

    def _measure_the_nearest(self, r: _Refining) -> int:
        """Make the reported smallest distance a measured one, within ``report_tolerance_m``: while an
        object pair's certified bound over the motion lies below the smallest distance measured so far
        (less the tolerance), measure that pair exactly at its waypoints and branch-and-bound its
        motions (bisect where a motion's bound is below it; the rest is pruned), within a budget of
        ``2N + 60`` coal queries (past it the bounds stand, and the certified lower bound says how
        much nearer the motion could come). Updates ``best``,
        ``exact``, ``motion`` and ``measured`` in place; returns the coal queries made."""
        qs, frames, best, exact, chord, dev, motion, measured = r
        half = chord + dev
        n, tol = len(qs), self.config.report_tolerance_m
        objects = ~self.pair_self
        queries, budget = 0, 4 * n + 100  # at most this much work for a number (the verdict is done)
        # first the waypoints of every object pair whose bound there is below the smallest measured
        for _ in range(8):
            found = measured[objects & np.isfinite(measured)]
            current = float(found.min()) if found.size else np.inf
            wi, pi = np.nonzero(~exact & objects[None, :] & (best < current))
            room = min(budget - queries, max(n // 2, 16))
            if not len(wi) or room <= 0:
                break
            if len(wi) > room:  # the smallest bounds first
                take = np.argpartition(best[wi, pi], room - 1)[:room]
                wi, pi = wi[take], pi[take]
            d = self.exact_many(frames[wi], pi)[0]
            queries += len(wi)
            best[wi, pi], exact[wi, pi] = d, True
            np.minimum.at(measured, pi, d)
            np.minimum.at(motion, pi, d)
        done = np.flatnonzero(objects & exact.any(axis=0))  # the waypoints measured: tighter bounds
        if len(done):
            tight = best[:, done].min(axis=0)
            if n > 1:
                tight = np.minimum(
                    tight, (np.minimum(best[:-1, done], best[1:, done]) - half[:, done]).min(axis=0)
                )
            motion[done] = np.maximum(motion[done], tight)  # two lower bounds: the larger holds too
        # each contact's depth first (its own deepest sample is the target), then the nearest pair
        contacts = np.flatnonzero(objects & (measured < self.pair_margin))
        for p in contacts[np.argsort(motion[contacts])]:
            if queries >= budget:
                break
            queries += self._branch_and_bound(int(p), r, float(measured[p]), budget - queries)
        for _ in range(8):
            found = measured[objects & np.isfinite(measured)]
            current = float(found.min()) if found.size else np.inf
            candidates = np.flatnonzero(objects & (motion < current - tol))
            if not len(candidates) or queries >= budget:
                break
            p = int(candidates[np.argmin(motion[candidates])])
            queries += self._branch_and_bound(p, r, current, budget - queries)
        return queries

    def _branch_and_bound(self, p: int, r: _Refining, current: float, budget: int) -> int:
        """Pair ``p``'s smallest distance over the motion, to ``report_tolerance_m``: its waypoints
        measured where their bound is below ``current`` (the smallest known), then its motions bisected
        where their bound is, the rest pruned. Updates the arrays in place; returns the queries made."""
        qs, frames, best, exact, chord, dev, motion, measured = r
        n, tol = len(qs), self.config.report_tolerance_m
        queries = 0
        at = np.flatnonzero(~exact[:, p] & (best[:, p] < current))
        if len(at):
            d = self.exact_many(frames[at], np.full(len(at), p, dtype=np.int64))[0]
            queries += len(at)
            best[at, p], exact[at, p] = d, True
            measured[p] = min(measured[p], float(d.min()))
            current = min(current, float(d.min()))
        lower = float(best[:, p].min())
        if n > 1:
            lb = np.minimum(best[:-1, p], best[1:, p]) - chord[:, p] - dev[:, p]
            refine = lb < current - tol
            lower = min(lower, float(lb[~refine].min()) if (~refine).any() else np.inf)
            k = np.flatnonzero(refine)
            qa, qb, da, db, h, e = qs[k], qs[k + 1], best[k, p], best[k + 1, p], chord[k, p], dev[k, p]
            while len(qa):
                if queries >= budget:  # out of budget: the bounds left stand
                    lower = min(lower, float((np.minimum(da, db) - h - e).min()))
                    break
                qm = 0.5 * (qa + qb)
                dm = self.exact_many(self.frames(qm), np.full(len(qm), p, dtype=np.int64))[0]
                queries += len(qm)
                current = min(current, float(dm.min()))
                measured[p] = min(measured[p], float(dm.min()))
                lower = min(lower, float(dm.min()))
                # the two halves of every motion, each with half the sweep bound
                qa, qb = np.concatenate([qa, qm]), np.concatenate([qm, qb])
                da, db = np.concatenate([da, dm]), np.concatenate([dm, db])
                h, e = np.concatenate([h, h]) * 0.5, np.concatenate([e, e])
                child = np.minimum(da, db) - h - e
                go = (child < current - tol) & (h > tol)
                if (~go).any():
                    lower = min(lower, float(child[~go].min()))
                qa, qb, da, db, h, e = qa[go], qb[go], da[go], db[go], h[go], e[go]
        motion[p] = max(motion[p], lower) if np.isfinite(motion[p]) else lower
        return queries

    def _result_of(
        self,
        best: Array,
        motion: Array,
        measured: Array,
        between: dict[int, set[int]],
        samples: int,
        queries: int,
        nearest: dict[tuple[int, int, int], tuple[Array, Array, float]],
        t0: float,
        dense: DenseMotion | None = None,
    ) -> ArmClearance:
        rows, cols = len(self.links), len(self.partners)
        # the rows of best are the judged configurations; a dense motion reports at its points: a
        # sample between points i and i + 1 (or a chord of that segment) stands for both
        of_sample: list[tuple[int, ...]]
        if dense is None:
            at_point = np.arange(len(best))
            of_sample = [(int(i),) for i in at_point]
            of_chord = [(int(i), int(i) + 1) for i in at_point[:-1]]
        else:
            at_point = dense.knots
            of_sample = [(int(s), int(s) + 1) for s in np.append(dense.segment, len(dense.knots) - 2)]
            for i, k in enumerate(dense.knots):
                of_sample[int(k)] = (i,)
            of_chord = [(int(s), int(s) + 1) for s in dense.segment]
            # a sample's nearest points are filed under the point nearest to it along its segment
            sample = np.arange(len(best))
            right = np.minimum(np.searchsorted(at_point, sample), len(at_point) - 1)
            left = np.maximum(right - 1, 0)
            closest = np.where(sample - at_point[left] <= at_point[right] - sample, left, right)
            mapped: dict[tuple[int, int, int], tuple[Array, Array, float]] = {}
            for (w, r, c), v in nearest.items():
                key = (int(closest[w]), r, c)
                if key not in mapped or v[2] < mapped[key][2]:
                    mapped[key] = v
            nearest = mapped
        n = len(at_point)
        waypoint = np.full((n, rows, cols), np.inf)
        per_pair = np.full((rows, cols), np.inf)
        np.minimum.at(waypoint, (slice(None), self.pair_row, self.pair_col), best[at_point])  # type: ignore[arg-type]
        np.minimum.at(per_pair, (self.pair_row, self.pair_col), motion)
        sampled = np.full((rows, cols), np.inf)
        np.minimum.at(sampled, (self.pair_row, self.pair_col), measured)
        found: dict[tuple[int, int], set[int]] = {}
        too_close = best < self.pair_margin[None, :]
        for p in sorted(set(np.flatnonzero(too_close.any(axis=0)).tolist()) | set(between)):
            close = {i for k in np.flatnonzero(too_close[:, p]) for i in of_sample[k]}
            for s in between.get(p, ()):
                close.update(of_chord[s])
            if close:
                found.setdefault((int(self.pair_row[p]), int(self.pair_col[p])), set()).update(close)
        # a contact's depth is the deepest measured; only an unresolved motion (out of max_samples)
        # has no measurement inside the margin, and then its bound is what is known
        contacts = [
            Contact(
                self.links[r],
                self.partners[c],
                tuple(sorted(w)),
                float(sampled[r, c] if sampled[r, c] < self.config.margin_m else per_pair[r, c]),
            )
            for (r, c), w in found.items()
        ]
        contacts.sort(key=lambda c: c.clearance_m)
        return ArmClearance(
            links=self.links,
            objects=self.partners,
            waypoint_clearance_m=waypoint,
            motion_clearance_m=per_pair[:, : len(self.objects)] if self.objects else np.zeros((rows, 0)),
            measured_clearance_m=sampled[:, : len(self.objects)] if self.objects else np.zeros((rows, 0)),
            contacts=tuple(contacts),
            margin_m=self.config.margin_m,
            samples=samples,
            exact_queries=queries,
            nearest=nearest,
            elapsed_s=time.perf_counter() - t0,
        )

    # -- bad input --------------------------------------------------------------------------------
    def validate_base(self) -> None:
        """Refuse, in one sentence, a base that lies inside an object or an object around the base.

        Raises:
            InputError: the base's origin more than 1 cm inside an object (a base standing on a table
                touches it: that is its mount), or every vertex of the base link inside one object.
        """
        if not self.objects:
            return
        g = self.geometry
        origin = self.T_scene_base[:3, 3]
        sd = self.scene.signed_distances(origin[None, :])[0]
        base_shapes = [s for s in g.shapes if s.link == BASE_LINK]
        verts = np.concatenate([s.vertices_joint for s in base_shapes]) if base_shapes else origin[None, :]
        verts_scene = verts @ self.T_scene_base[:3, :3].T + origin
        inside_all = (self.scene.signed_distances(verts_scene) < 0.0).all(axis=0)
        solids = [o.primitive.solid for o in self.scene]
        for k, name in enumerate(self.objects):
            if solids[k] and inside_all[k]:
                raise InputError(f"the object {name!r} contains the whole base of the {self.robot.name}")
        for k, name in enumerate(self.objects):
            if solids[k] and sd[k] < -0.01:
                raise InputError(
                    f"the {self.robot.name}'s base at {np.round(origin, 3).tolist()} lies inside the object "
                    f"{name!r} ({-sd[k] * 100:.1f} cm deep)"
                )

    # -- steering ---------------------------------------------------------------------------------
    def distance_gradients(
        self, q: ArrayLike, within_m: float, frame: Array | None = None
    ) -> tuple[Array, Array, list[tuple[int, int]]]:
        """The pairs closer than ``within_m`` at one configuration ``q (dof,)``: their exact distances
        ``(K,)``, the gradients ``(K, dof)`` of those distances in the joints (the link Jacobian of the
        nearest point along the direction that moves it away) and ``(link, partner)`` columns.
        ``frame``: the joints' frames at ``q`` in the scene frame when the caller has them."""
        if frame is None:
            frame = self.frames(np.asarray(q, dtype=np.float64)[None, :])[0]
        dof = self.robot.dof
        bound = self.sphere_bounds(frame[None])[0]
        pairs = np.flatnonzero(bound < within_m)
        if not len(pairs):
            return np.zeros(0), np.zeros((0, dof)), []
        d, point, away = self.exact_many(np.broadcast_to(frame, (len(pairs), *frame.shape)), pairs, True)
        keep = d < within_m
        pairs, d, point, away = pairs[keep], d[keep], point[keep], away[keep]
        g = self.geometry
        origins = frame[1:, :3, 3]
        axes = (frame[1:, :3, :3] @ g.axis_joint[:, :, None])[..., 0]
        # v_j = axis_j x (p - o_j) for the joints that carry the point; the gradient is away . v_j
        arms = np.cross(axes[None], point[:, None, :] - origins[None])  # (K, dof, 3)
        lever = np.einsum("kjc,kc->kj", arms, away)
        carried = np.arange(1, dof + 1)[None, :] <= g.shape_joint[self.pair_a[pairs]][:, None]
        grads = np.where(carried, lever, 0.0)
        if self.pair_self[pairs].any():  # the other link's point moves too: its motion along −away counts
            other = np.where(self.pair_self[pairs], g.shape_joint[self.pair_b[pairs]], 0)
            grads -= np.where(np.arange(1, dof + 1)[None, :] <= other[:, None], lever, 0.0)
        which = [(int(self.pair_row[p]), int(self.pair_col[p])) for p in pairs]
        return d, grads, which

    def repulsion(self, q: ArrayLike, activation_m: float, max_step_rad: float = 0.25) -> Array:
        """``(dof,)`` a joint motion that moves every link closer than ``margin + activation_m`` away
        from what it is near: for each such pair the least-squares step ``g (d* − d) / |g|²`` that
        would bring its distance ``d`` to ``d* = margin + activation_m`` along its gradient ``g``,
        summed and capped at ``max_step_rad`` (the IK projects it onto the task's null space)."""
        target = self.config.margin_m + activation_m
        d, grad, _ = self.distance_gradients(q, target)
        out = np.zeros(self.robot.dof)
        for di, gi in zip(d, grad, strict=True):
            norm2 = float(gi @ gi)
            if norm2 > 1e-12:
                out += gi * (target - di) / norm2
        step = float(np.abs(out).max()) if out.size else 0.0
        return out * (max_step_rad / step) if step > max_step_rad else out
