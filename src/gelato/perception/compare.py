"""Registration accuracy: match a registered scene to the true one and measure the errors.

Objects are matched one-to-one by centre distance (Hungarian assignment), a pair farther apart than
``max_center_distance_m`` counting as a miss. Support objects (tables) are left out. Per match:

- centre error: ``|c_est - c_true|`` (m);
- size error: mean absolute difference of the full extents, metres: the diameter (and height) of a
  sphere, cylinder, cone or capsule, the three edges of a cuboid (after the symmetry below); when the
  shapes differ, of the sorted extents of their local bounding boxes;
- orientation error, symmetry-aware (degrees): none for a sphere; the angle between the axes of
  cylinders and capsules, up to sign; between the apex directions of cones; for cuboids the smallest
  rotation angle of ``R_true^T R_est G`` over the 24 rotations ``G`` mapping a box onto itself
  (edge lengths compared in the matching order);
- shape correct: same primitive type.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from gelato.geometry import Cuboid, Primitive
from gelato.perception.naming import parse_label
from gelato.perception.obb import box_symmetries
from gelato.scene import Scene, SceneObject

__all__ = ["ObjectMatch", "SceneComparison", "compare_scenes", "extents"]

_AXIAL = ("cylinder", "cone", "capsule")


@dataclass(frozen=True)
class ObjectMatch:
    """One true object and the registered object matched to it."""

    true_name: str
    estimated_name: str
    true_shape: str
    estimated_shape: str
    center_error_m: float
    size_error_m: float
    orientation_error_deg: float  #: NaN when undefined (spheres, or shapes without a common axis)

    @property
    def shape_correct(self) -> bool:
        return self.true_shape == self.estimated_shape

    def to_dict(self) -> dict[str, object]:
        return {**asdict(self), "shape_correct": self.shape_correct}


@dataclass(frozen=True)
class SceneComparison:
    """All matches of one scene, and the true / registered objects left unmatched."""

    matches: tuple[ObjectMatch, ...]
    missed: tuple[str, ...]
    spurious: tuple[str, ...]

    @property
    def recall(self) -> float:
        total = len(self.matches) + len(self.missed)
        return len(self.matches) / total if total else 1.0

    @property
    def precision(self) -> float:
        total = len(self.matches) + len(self.spurious)
        return len(self.matches) / total if total else 1.0


def extents(prim: Primitive) -> NDArray[np.float64]:
    """Full extents ``(3,)`` along the primitive's local axes, metres."""
    p = prim.parameters()
    if prim.shape == "cuboid":
        return np.asarray(p["size"], dtype=np.float64)
    r = float(p.get("radius", 0.0))  # type: ignore[arg-type]
    if prim.shape == "sphere":
        return np.full(3, 2 * r)
    height = float(p.get("height", 0.0))  # type: ignore[arg-type]
    if prim.shape == "capsule":
        height += 2 * r
    return np.array([2 * r, 2 * r, height])


def _angle_deg(R: NDArray[np.float64]) -> float:
    return float(np.degrees(np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))))


def _axis_angle_deg(a: NDArray[np.float64], b: NDArray[np.float64], signed: bool) -> float:
    c = float(np.clip(a @ b, -1.0, 1.0))
    return float(np.degrees(np.arccos(c if signed else abs(c))))


def _errors(true: Primitive, est: Primitive) -> tuple[float, float]:
    """``(size error m, orientation error deg)`` of one pair."""
    Rt, Re = true.pose.R_world_local, est.pose.R_world_local
    if true.shape == est.shape == "cuboid":
        assert isinstance(true, Cuboid) and isinstance(est, Cuboid)
        G, perm = min(box_symmetries(), key=lambda gp: _angle_deg(Rt.T @ Re @ gp[0]))
        size = float(np.mean(np.abs(extents(true) - extents(est)[perm])))
        return size, _angle_deg(Rt.T @ Re @ G)
    if true.shape == est.shape:
        size = float(np.mean(np.abs(extents(true)[1:] - extents(est)[1:])))
        if true.shape == "sphere":
            return float(abs(extents(true)[0] - extents(est)[0])), float("nan")
        return size, _axis_angle_deg(Rt[:, 2], Re[:, 2], signed=true.shape == "cone")
    size = float(np.mean(np.abs(np.sort(extents(true)) - np.sort(extents(est)))))
    if true.shape in _AXIAL and est.shape in _AXIAL:
        return size, _axis_angle_deg(Rt[:, 2], Re[:, 2], signed=False)
    return size, float("nan")


def _items(scene: Scene) -> list[SceneObject]:
    return [
        o
        for o in scene.objects
        if not parse_label(o.name).support and o.attributes.get("category") not in ("table", "support")
    ]


def compare_scenes(truth: Scene, estimate: Scene, *, max_center_distance_m: float = 0.05) -> SceneComparison:
    """Match ``estimate`` to ``truth`` and measure every match (see the module docstring)."""
    from scipy.optimize import linear_sum_assignment

    true_objs, est_objs = _items(truth), _items(estimate)
    if not true_objs or not est_objs:
        return SceneComparison((), tuple(o.name for o in true_objs), tuple(o.name for o in est_objs))
    cost = np.linalg.norm(
        np.array([o.position for o in true_objs])[:, None, :]
        - np.array([o.position for o in est_objs])[None],
        axis=-1,
    )
    rows, cols = linear_sum_assignment(cost)
    matches = []
    matched_true, matched_est = set(), set()
    for i, j in zip(rows, cols, strict=True):
        if cost[i, j] > max_center_distance_m:
            continue
        t, e = true_objs[i], est_objs[j]
        size, angle = _errors(t.primitive, e.primitive)
        matches.append(ObjectMatch(t.name, e.name, t.shape, e.shape, float(cost[i, j]), size, angle))
        matched_true.add(i)
        matched_est.add(j)
    missed = tuple(o.name for i, o in enumerate(true_objs) if i not in matched_true)
    spurious = tuple(o.name for j, o in enumerate(est_objs) if j not in matched_est)
    return SceneComparison(tuple(matches), missed, spurious)
