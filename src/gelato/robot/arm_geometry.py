"""The arm's collision geometry: the URDF's collision shapes as convex solids, their covering spheres,
batched forward kinematics of every link and the bounds on how far a link can move between two
configurations.

What comes from the URDF (``example-robot-data``'s ``panda.urdf``, read by pinocchio):

* one collision mesh per link (``link0`` … ``link7``, ``hand``; 100–150 vertices each) — gelato uses
  the **convex hull** of each (coal's ``Convex``), a superset of the mesh, so a hull that is clear
  means a mesh that is clear, and coal's GJK/EPA gives an exact *signed* distance to a primitive
  (a triangle soup has no inside, so it cannot say how deep a penetration is);
* four boxes per finger (the open fingers: the finger joints are locked at 0.04 m);
* the SRDF's ``disable_collisions`` pairs, which leave the link pairs that can meet each other.

Covering spheres (built here from the hulls, not shipped): each hull is cut into slabs along its
principal axis, and each slab's piece of the hull — a convex polytope whose vertices are the hull's
vertices inside the slab plus the crossings of the hull's edges with the slab's two planes — is
enclosed in one sphere. The union of the spheres contains the whole hull, so the distance from an
object to the spheres is a **lower bound** of the distance to the hull: cheap (one batched
signed-distance call per path) and never optimistic.

Sweep bound: a point of a link carried by joint ``k`` moves, when the joints move from ``q_a`` to
``q_b`` along the straight line in joint space, along a curve no longer than
``L = sum_{j <= k} R_{g,j} |q_b,j − q_a,j|``, where ``R_{g,j}`` bounds the distance of the link's
points from joint ``j``'s axis whatever the configuration (the link offsets along the chain plus the
hull's extent, by the triangle inequality). Every point of that curve is within ``L/2`` of one of its
ends, so the clearance anywhere on the motion is at least the smaller end's clearance minus ``L/2``.
"""

from __future__ import annotations

import functools
import itertools
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.errors import ValidationError
from gelato.robot._deps import require

__all__ = ["ArmGeometry", "LinkShape", "arm_geometry"]

Array = NDArray[np.float64]

#: the fixed base link: it cannot move, so it is checked once against the scene (see ``collision``)
BASE_LINK = "panda_link0"


@dataclass(frozen=True)
class LinkShape:
    """One collision solid of the arm.

    Attributes:
        name: the URDF geometry's name (``panda_hand_0``).
        link: the link it belongs to (``panda_hand``): what reports name.
        joint: the pinocchio joint that carries it (0 = the fixed base).
        T_joint_shape: ``(4, 4)`` its placement in the joint's frame.
        vertices_joint: ``(K, 3)`` the vertices of its convex solid in the joint's frame, metres.
        shape: the coal collision object (``Convex`` of the hull, or ``Box``) in its own frame.
    """

    name: str
    link: str
    joint: int
    T_joint_shape: Array
    vertices_joint: Array
    shape: Any


@dataclass(frozen=True)
class ArmGeometry:
    """Every collision solid of an arm, its covering spheres and its kinematic chain.

    Attributes:
        shapes: the solids, in URDF order.
        sphere_shape: ``(S,)`` index of the solid each covering sphere belongs to (sorted).
        sphere_joint: ``(S,)`` the joint that carries each sphere.
        sphere_centre_joint: ``(S, 3)`` sphere centres in their joint's frame, metres.
        sphere_radius: ``(S,)`` metres.
        sweep_radius: ``(G, dof)`` ``R_{g,j}``: a bound on the distance of solid g's points from joint
            j's axis, whatever the configuration (0 for joints after the one that carries it).
        T_parent_joint: ``(dof, 4, 4)`` each joint's frame in its parent joint's frame at q = 0.
        axis_joint: ``(dof, 3)`` each joint's rotation axis in its own frame.
        self_pairs: ``(P, 2)`` pairs of solids that may touch (different links, not disabled by the SRDF).
        ball_joint: ``(G, 4)`` each solid's bounding ball ``[cx, cy, cz, r]`` in its joint's frame.
    """

    shapes: tuple[LinkShape, ...]
    sphere_shape: NDArray[np.int64]
    sphere_joint: NDArray[np.int64]
    sphere_centre_joint: Array
    sphere_radius: Array
    sweep_radius: Array
    T_parent_joint: Array
    axis_joint: Array
    self_pairs: NDArray[np.int64]
    ball_joint: Array

    @property
    def links(self) -> tuple[str, ...]:
        return tuple(s.link for s in self.shapes)

    @property
    def shape_joint(self) -> NDArray[np.int64]:
        return np.array([s.joint for s in self.shapes], dtype=np.int64)

    @property
    def sphere_starts(self) -> NDArray[np.int64]:
        """``(G,)`` index of each solid's first sphere (for ``np.minimum.reduceat``)."""
        return np.searchsorted(self.sphere_shape, np.arange(len(self.shapes))).astype(np.int64)

    # -- kinematics -------------------------------------------------------------------------------
    def joint_frames(self, q: Array) -> Array:
        """``(N, dof + 1, 4, 4)`` every joint's frame in the base frame (index 0: the base itself).

        Batched over configurations ``q (N, dof)`` radians; revolute joints about ``axis_joint``.
        """
        q = np.asarray(q, dtype=np.float64).reshape(-1, self.T_parent_joint.shape[0])
        n, dof = q.shape
        K, K2 = self._axis_matrices
        s, c = np.sin(q)[..., None, None], np.cos(q)[..., None, None]
        local = np.broadcast_to(self.T_parent_joint, (n, dof, 4, 4)).copy()
        local[..., :3, :3] = self.T_parent_joint[None, :, :3, :3] @ (np.eye(3) + s * K + (1.0 - c) * K2)
        out = np.empty((n, dof + 1, 4, 4))
        out[:, 0] = np.eye(4)
        for j in range(dof):
            out[:, j + 1] = out[:, j] @ local[:, j]
        return out

    @functools.cached_property
    def _axis_matrices(self) -> tuple[Array, Array]:
        """``(dof, 3, 3)`` each joint axis's cross-product matrix ``K`` and ``K²`` (Rodrigues)."""
        k = self.axis_joint
        zero = np.zeros(len(k))
        K = np.stack(
            [
                np.stack([zero, -k[:, 2], k[:, 1]], axis=-1),
                np.stack([k[:, 2], zero, -k[:, 0]], axis=-1),
                np.stack([-k[:, 1], k[:, 0], zero], axis=-1),
            ],
            axis=1,
        )
        return K, K @ K

    def sweep_lengths(
        self, q: Array, frames: Array | None = None, solids: NDArray[np.int64] | None = None
    ) -> Array:
        """``(N − 1, G)`` ``L``: the longest path any point of each solid travels between neighbouring
        configurations of ``q (N, dof)``, metres.

        Without ``frames``: ``sum_j R_{g,j} |Δq_j|`` (configuration-free). With ``frames``
        (``joint_frames(q)``, any one base pose) also the smaller of two tighter bounds, each taken from
        the better end of the motion (``solids``: only these columns):

        * first order: a point's velocity along the motion is ``J_p(q(t)) Δq``; at an end it is at most
          ``|v_c| + |ω| r`` over the solid's bounding ball (centre velocity ``v_c``, angular velocity
          ``ω`` of the solid, ball radius ``r``), and it changes by at most ``2 |Δq|₁ Σ_j R_{g,j}|Δq_j|``
          per unit of t (taking ``|∂²p/∂q_i∂q_j| <= 2 R_{g,max(i,j)}`` on a revolute chain, ``R`` falling
          along it), so ``L <= |v_c| + |ω| r + |Δq|₁ Σ_j R_{g,j} |Δq_j|`` — joints that cancel count once;
          (The second derivative is in fact at most ``R_{g,max(i,j)}`` — by the Jacobi identity the two
          terms of ``∂/∂q_i (z_j × (p − o_j))`` fold into ``z_i × (z_j × (p − o_j))`` — and that slack is
          what lets a bisection halve this bound: the later half of a motion is at most
          ``|v_0|/2 + 3A/8 <= L/2`` with ``A = |Δq|₁ Σ R|Δq|``. Keep the 2 if this is ever tightened, or
          recompute the bound for each half.)
        * axis distances: ``L <= sum_j (r_j + D_j) |Δq_j|``, ``r_j`` the ball's distance from joint j's
          axis and ``D_j = sum_{i>j} R_{g,i} |Δq_i|`` what the later joints can carry it meanwhile.
        """
        qs = np.asarray(q, dtype=np.float64)
        delta = np.diff(qs, axis=0)
        steps = np.abs(delta)
        if frames is None:
            return steps @ self.sweep_radius.T
        chosen = np.arange(len(self.shapes)) if solids is None else np.asarray(solids, dtype=np.int64)
        R = self.sweep_radius[chosen]  # (G, dof), zero after each solid's joint
        loose = steps @ R.T  # (N-1, G)
        carries = R > 0.0  # (G, dof)
        # axis distances
        carried = steps[:, None, :] * R[None]  # (N-1, G, dof)
        later = np.cumsum(carried[..., ::-1], axis=-1)[..., ::-1] - carried  # D_j
        r, rel, axes = self._ball_geometry(frames, chosen)  # (N, G, dof), (N, G, dof, 3), (N, dof, 3)
        by_axes = (np.where(carries[None], np.minimum(r[:-1], r[1:]) + later, 0.0) * steps[:, None, :]).sum(
            -1
        )
        # first order plus the second-order remainder
        arms = np.cross(axes[:, None, :, :], rel)  # z_j x (c - o_j): (N, G, dof, 3)
        radius = self.ball_joint[chosen, 3]
        first = []
        for end in (slice(None, -1), slice(1, None)):
            w = np.where(carries[None], delta[:, None, :], 0.0)  # (N-1, G, dof)
            v_c = np.einsum("ngjc,ngj->ngc", arms[end], w)
            omega = np.einsum("njc,ngj->ngc", axes[end], w)
            first.append(np.linalg.norm(v_c, axis=-1) + np.linalg.norm(omega, axis=-1) * radius)
        reach = np.where(carries[None], steps[:, None, :], 0.0).sum(-1)  # |Δq|₁ over the carrying joints
        by_order = np.minimum(first[0], first[1]) + reach * loose
        return np.minimum(np.minimum(loose, by_axes), by_order)

    def _ball_geometry(self, frames: Array, chosen: NDArray[np.int64]) -> tuple[Array, Array, Array]:
        """For the solids ``chosen``: the largest distance of their points from each joint's axis
        ``(N, G, dof)`` (by the bounding ball), the ball centres relative to the joints' origins
        ``(N, G, dof, 3)`` and the joints' axes ``(N, dof, 3)``."""
        ball = self.ball_joint[chosen]
        F = frames[:, self.shape_joint[chosen]]  # (N, G, 4, 4)
        centre = (F[..., :3, :3] @ ball[:, :3, None])[..., 0] + F[..., :3, 3]
        origins = frames[:, 1:, :3, 3]  # (N, dof, 3)
        axes = (frames[:, 1:, :3, :3] @ self.axis_joint[:, :, None])[..., 0]
        rel = centre[:, :, None, :] - origins[:, None, :, :]  # (N, G, dof, 3)
        along = (rel * axes[:, None]).sum(axis=-1)
        off = np.sqrt(np.maximum((rel * rel).sum(axis=-1) - along * along, 0.0))
        return off + ball[None, :, None, 3], rel, axes


def _covering_spheres(vertices: Array, edges: NDArray[np.int64], max_slabs: int = 10) -> list[Array]:
    """Spheres ``[cx, cy, cz, r]`` whose union contains the convex hull of ``vertices (K, 3)``
    (``edges (E, 2)`` its edges): one per slab along the principal axis (see the module)."""
    centre = vertices.mean(axis=0)
    _, _, vt = np.linalg.svd(vertices - centre, full_matrices=False)
    axis = vt[0]
    t = (vertices - centre) @ axis
    across = vertices - centre - np.outer(t, axis)
    width = 2.0 * float(np.linalg.norm(across, axis=1).max())
    length = float(t.max() - t.min())
    slabs = int(np.clip(np.ceil(length / max(0.5 * width, 1e-6)), 1, max_slabs))
    bounds = np.linspace(t.min(), t.max(), slabs + 1)
    ta, tb = t[edges[:, 0]], t[edges[:, 1]]
    out = []
    for lo, hi in itertools.pairwise(bounds):
        pts = [vertices[(t >= lo - 1e-12) & (t <= hi + 1e-12)]]
        for plane in (lo, hi):
            cross = (np.minimum(ta, tb) < plane) & (np.maximum(ta, tb) > plane)
            if cross.any():
                a, b = edges[cross, 0], edges[cross, 1]
                f = ((plane - t[a]) / (t[b] - t[a]))[:, None]
                pts.append(vertices[a] + f * (vertices[b] - vertices[a]))
        piece = np.concatenate(pts)
        c = 0.5 * (piece.min(axis=0) + piece.max(axis=0))
        r = float(np.linalg.norm(piece - c, axis=1).max()) * (1.0 + 1e-9) + 1e-9
        out.append(np.array([*c, r]))
    return out


def _hull(vertices: Array) -> tuple[Array, NDArray[np.int64]]:
    from scipy.spatial import ConvexHull

    hull = ConvexHull(vertices)
    pts = vertices[hull.vertices]
    remap = np.full(len(vertices), -1, dtype=np.int64)
    remap[hull.vertices] = np.arange(len(hull.vertices))
    tri = remap[hull.simplices]
    edges = np.unique(
        np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [0, 2]]]), axis=1), axis=0
    )
    return pts, edges


def _box_vertices(half: Array) -> tuple[Array, NDArray[np.int64]]:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=np.float64)
    pts = signs * half
    edges = np.array([(a, b) for a in range(8) for b in range(a + 1, 8) if (signs[a] != signs[b]).sum() == 1])
    return pts, edges


def _disabled_pairs(srdf: Path) -> set[frozenset[str]]:
    if not srdf.is_file():
        raise ValidationError(f"the robot's SRDF {srdf} is missing; reinstall gelato[robot]")
    root = ET.parse(srdf).getroot()
    return {frozenset((e.get("link1", ""), e.get("link2", ""))) for e in root.iter("disable_collisions")}


@functools.cache
def arm_geometry(name: str) -> ArmGeometry:
    """The collision geometry of the robot ``name`` (see :data:`gelato.robot.ROBOTS`), built once."""
    from gelato.robot.model import ROBOTS, _locked, _pinocchio_model, urdf_path

    pin = require("pinocchio", "the arm's collision geometry")
    coal = require("coal", "the arm's collision geometry")
    spec = ROBOTS[name]
    urdf = urdf_path(spec)
    model, _ = _pinocchio_model(name)
    full = pin.buildModelFromUrdf(str(urdf))
    # the URDF's mesh paths are package://example-robot-data/...: the share folder holds that package
    share = next(p for p in urdf.parents if p.name == "example-robot-data").parent
    geom_full = pin.buildGeomFromUrdf(full, str(urdf), pin.COLLISION, package_dirs=[str(share)])
    q_ref, lock = _locked(pin, full, spec)
    reduced, geom = pin.buildReducedModel(full, geom_full, lock, q_ref)
    dof = reduced.nq
    if dof != model.nq:
        raise ValidationError("the collision model's joints are not those of the kinematic model")
    T_parent_joint = np.array([reduced.jointPlacements[j].homogeneous for j in range(1, dof + 1)])
    axes = []
    for j in range(1, dof + 1):
        kind = reduced.joints[j].shortname()
        if kind not in ("JointModelRX", "JointModelRY", "JointModelRZ"):
            raise ValidationError(f"joint {reduced.names[j]} is a {kind}; only revolute joints are supported")
        axes.append(np.eye(3)["XYZ".index(kind[-1])])
    shapes: list[LinkShape] = []
    spheres: list[tuple[int, Array]] = []
    for obj in geom.geometryObjects:
        g = obj.geometry
        T = np.asarray(obj.placement.homogeneous)
        if isinstance(g, coal.Box):
            local, edges = _box_vertices(np.asarray(g.halfSide, dtype=np.float64))
            solid = g
        else:
            g.buildConvexHull(True, "Qt")
            mesh_pts = np.asarray(g.vertices(), dtype=np.float64).reshape(-1, 3)
            local, edges = _hull(mesh_pts)
            solid = g.convex
        link = reduced.frames[obj.parentFrame].name
        vertices_joint = local @ T[:3, :3].T + T[:3, 3]
        index = len(shapes)
        shapes.append(LinkShape(obj.name, link, int(obj.parentJoint), T, vertices_joint, solid))
        for sphere in _covering_spheres(local, edges):
            spheres.append((index, np.array([*(T[:3, :3] @ sphere[:3] + T[:3, 3]), sphere[3]])))
    sphere_shape = np.array([i for i, _ in spheres], dtype=np.int64)
    order = np.argsort(sphere_shape, kind="stable")
    sphere_shape = sphere_shape[order]
    sph = np.array([s for _, s in spheres])[order]
    # R_{g,j}: chain offsets from joint j to the solid's joint, plus the solid's reach from that joint
    offsets = np.linalg.norm(T_parent_joint[:, :3, 3], axis=1)  # |o_j − o_{j−1}|, fixed by the links
    sweep = np.zeros((len(shapes), dof))
    for gi, s in enumerate(shapes):
        reach = float(np.linalg.norm(s.vertices_joint, axis=1).max())
        for j in range(1, s.joint + 1):  # joint j (1-based) carries the solid when j <= its joint
            sweep[gi, j - 1] = offsets[j : s.joint].sum() + reach
    disabled = _disabled_pairs(urdf.parent.parent / "srdf" / (urdf.stem + ".srdf"))
    pairs = [
        (a, b)
        for a in range(len(shapes))
        for b in range(a + 1, len(shapes))
        if shapes[a].link != shapes[b].link and frozenset((shapes[a].link, shapes[b].link)) not in disabled
    ]
    return ArmGeometry(
        shapes=tuple(shapes),
        sphere_shape=sphere_shape,
        sphere_joint=np.array([shapes[i].joint for i in sphere_shape], dtype=np.int64),
        sphere_centre_joint=sph[:, :3].copy(),
        sphere_radius=sph[:, 3].copy(),
        sweep_radius=sweep,
        T_parent_joint=T_parent_joint,
        axis_joint=np.array(axes),
        self_pairs=np.array(pairs, dtype=np.int64).reshape(-1, 2),
        ball_joint=np.array([_ball(s.vertices_joint) for s in shapes]),
    )


def _ball(points: Array) -> Array:
    """``[cx, cy, cz, r]`` a ball around ``points (K, 3)`` (its box's centre, the farthest point)."""
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    return np.array([*centre, float(np.linalg.norm(points - centre, axis=1).max()) + 1e-9])
