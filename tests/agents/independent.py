"""A second, independent implementation of what ``success: true`` promises (issue #10, "No false success").

Nothing here imports ``gelato``: the scene is read from the sample's JSON (``objects``, ``axes``), the
geometry is measured from **dense samples of each primitive's surface** (``surface_samples``) and from
point-membership inequalities written from the shape table of ``shared/contracts.md``, and the rules are
re-implemented from ``docs/observer.md`` with its documented thresholds. It shares no code with
``gelato.agents`` (observer, checks, footprint) nor with gelato's analytic closest-point kernels.

The semantics of issue #19 ("no loophole between the words and the checks"), restated from its
specification (``/tmp/s19/spec.md`` of the session) as ``docs/observer.md`` settled them (a share of
0.6, "local" measured from the original path and not judged beside another position change):

* **Cartesian** — the named part P (without a target every waypoint but the start, leaving out those
  of the original within ``max(15 cm, nearest approach + 15 cm)`` of another position change's target,
  unless nothing would be left; with one, the original's waypoints within 15 cm of it plus the 5
  nearest) must move: the mean displacement ``s``
  along the direction reaches the threshold *and* a share of at least 0.6 of P (by the original's arc
  length, ``w_i = (l_{i-1} + l_i) / 2``) moves that far. An ``amount`` holds on a share of at least 0.6
  of P (``|s - amount| <= max(1 cm, 10 %)``) and no waypoint of the path overshoots it. With a target,
  **local**: the waypoints farther than ``max(30 cm, nearest + 15 cm)`` from it stay within
  ``max(1 cm, 20 % of the amount)`` (of the largest move over P without an amount) of the original
  path, the polyline (a waypoint sliding along its own course has not moved the path); not judged when
  another constraint of the command changes positions.
* **Speed with `within`** — the zone is the modified path's waypoints within ``within + 5 mm``; an
  empty zone fails (speed and factor), with the nearest approach in the detail.
* **Specific beats general** — a global speed constraint is judged outside the zones of the
  command's targeted speed constraints (``within + 5 cm``, else 15 cm, always the 5 nearest), on the
  whole path when nothing is left; a targeted factor is relative to the original speeds in its zone.
* **Sharp turns** — when a constraint may change positions, no waypoint of the result turns (angle
  between the segments beside it) by more than ``max(120 deg, the original's turn there + 0.2 rad)``.

Where the sampling error leaves a waypoint's membership of a set open, every rule takes the reading
most favourable to the result (a rule fails only when it fails for every reading).

Discretisation error, and how the tolerances cover it
-----------------------------------------------------
* **Surface distance.** Every surface is sampled on a grid whose steps are at most ``SPACING`` (2 mm) of
  arc length along both surface directions, so every surface point has a sample within the covering
  radius ``R_COV`` (1.5 mm; ``SPACING / sqrt(2)`` plus a little for curved rings). The nearest-sample
  distance ``d_s`` then over-estimates the true unsigned distance ``d`` by at most
  ``sqrt(d^2 + (1 + d / rho) R_COV^2) - d <= min(R_COV, R_COV^2 / (2 d) + R_COV^2 / (2 rho))`` (``rho``
  the smallest radius of curvature, at least ``R_MIN``): up to 1.5 mm on the surface, a few hundredths of
  a millimetre at centimetres. ``distance_error`` returns that bound per point; every rule that compares
  distances widens its threshold by the bounds of the distances involved (see each rule).
* **Sign.** Whether a point is inside is decided exactly by the shape's inequalities (``contains``).
* **Vertical lines** (above / below): the line through a waypoint is marched through the solid in
  ``LINE_STEP`` (0.5 mm) steps with the membership test, and both ends of the inside run are refined by
  bisection to ~1e-6 m. A line whose chord through the object is shorter than the step may be missed
  (it grazes the footprint's rim); no tolerance is needed otherwise.
* **Segments** (safety): points every ``SEGMENT_STEP`` (1 mm) between waypoints. The observer samples
  every 5 mm, and a signed distance is 1-Lipschitz, so between two of its samples the true clearance may
  dip up to 2.5 mm below what it saw: that is the tolerance on segment points (none on waypoints).

A rule "disagrees" only when it fails by more than those tolerances: a real false success, not sampling
noise.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

SPACING = 0.002  # m, largest step between surface samples along either surface direction
R_COV = 0.0015  # m, covering radius of those samples (SPACING / sqrt(2) = 1.41 mm, rounded up)
R_MIN = 0.005  # m, radius of curvature below which the error bound falls back to R_COV
LINE_STEP = 0.0005  # m, step of the vertical line march (above / below)
SEGMENT_STEP = 0.001  # m, spacing of the safety samples between waypoints
SEGMENT_TOL = 0.0025  # m, half the observer's 5 mm segment spacing (1-Lipschitz dip between samples)
COARSE = 0.008  # m, spacing of the coarse face grid that bounds distances from above
EPS = 1e-9

# -- the observer's documented defaults (docs/observer.md, "Defaults"), restated, not imported -------
NEAREST = 5
DISTANCE_CHANGE = 0.02
HEADROOM_FRACTION = 0.25
CARTESIAN_CHANGE = 0.02
CARTESIAN_INFLUENCE = 0.15
AMOUNT_TOL, AMOUNT_FRACTION = 0.01, 0.1
SHARE = 0.6  # issue #19: the share (by original arc length) of the named part that must move
LOCAL_REACH = 0.30  # "local": far means beyond max(30 cm, nearest + 15 cm) of the target
LOCAL_TRANSITION = 0.15  # ... the 15 cm; also how far past another target's nearest approach a global
# shift leaves the path to that target
LOCAL_TOL, LOCAL_FRACTION = 0.01, 0.2  # "local": a far waypoint stays within max(1 cm, 20 % of the amount)
SHARP_TURN, SHARP_TURN_SLACK = 2.0 * math.pi / 3.0, 0.2  # rad: no new turn over max(120 deg, original + 0.2)
COURSE_STEP = 0.02  # issue #20: turns are judged on the course, about one averaged point per 2 cm
KINK_TOL = 0.002  # issue #20: on a dense path no waypoint's change 2 mm off its neighbours' midpoint
SHORT_SEGMENT = 1e-6  # m: a turn beside a shorter segment has no direction and is not judged
SPEED_CHANGE = 0.15
FACTOR_FRACTION = 0.1
SPEED_FLOOR = 0.001
SPEED_INFLUENCE = 0.15
WITHIN_TRANSITION = 0.05
WITHIN_SLACK = 0.005  # issue #19: the zone of `within` is d1 <= within + 5 mm
METRIC_TOL = 0.005
ABOVE_CLEARANCE = 0.02
MARGIN = 0.01
POSITION_TOL = 0.005
SPEED_TOL, SPEED_TOL_FRACTION = 0.005, 0.05

POSITION_TYPES = {"distance", "cartesian", "above", "below", "endpoint"}
SPEED_TYPES = {"speed", "profile"}
ENDPOINT_CHANGE = 0.02  # a moved end, along its direction word, at intensity 1
ENDPOINT_AT, ENDPOINT_NEXT_TO = 0.04, 0.1  # an end at / next to an object: at most this far from it
PROFILE_FRACTION = 1.0 / 3.0  # a speed profile is judged on the last (first) third by arc length
KNOWN_TYPES = POSITION_TYPES | SPEED_TYPES

# the schema's direction spellings, written out again on purpose: this module imports nothing of gelato
_ALIASES = {
    "further": "farther",
    "away": "farther",
    "near": "closer",
    "nearer": "closer",
    "top": "up",
    "bottom": "down",
    "upper": "up",
    "lower": "down",
    "above": "up",
    "below": "down",
    "forward": "front",
    "forwards": "front",
    "backward": "back",
    "backwards": "back",
    "behind": "back",
    "quicker": "faster",
    "slow": "slower",
    "fast": "faster",
}
_OPPOSITE = {"right": "left", "left": "right", "front": "back", "back": "front", "up": "down", "down": "up"}
_DEFAULT_AXES = {"right": (1.0, 0.0, 0.0), "front": (0.0, 1.0, 0.0), "up": (0.0, 0.0, 1.0)}


def distance_error(d: np.ndarray) -> np.ndarray:
    """Bound on ``|d_sampled - d_true|`` (m) for sampled signed distances ``d`` (see the module doc)."""
    a = np.maximum(np.abs(np.asarray(d, dtype=float)) - R_COV, 0.0)  # the true distance is at least this
    with np.errstate(divide="ignore"):
        far = R_COV**2 / (2.0 * a) + R_COV**2 / (2.0 * R_MIN)
    return np.minimum(R_COV, far)


# -- surface samples, local frame ---------------------------------------------------------------------
def _steps(length: float, h: float = SPACING) -> np.ndarray:
    return np.linspace(-0.5 * length, 0.5 * length, max(math.ceil(length / h), 1) + 1)


def _ring(radius: float, z: float, h: float = SPACING) -> np.ndarray:
    if radius <= 1e-12:
        return np.array([[0.0, 0.0, z]])
    n = max(math.ceil(2.0 * math.pi * radius / h), 3)
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.full(n, z)])


def _disk(radius: float, z: float) -> list[np.ndarray]:
    return [_ring(r, z) for r in np.linspace(0.0, radius, max(math.ceil(radius / SPACING), 1) + 1)]


def _grid(lx: float, ly: float) -> np.ndarray:
    x, y = np.meshgrid(_steps(lx), _steps(ly), indexing="ij")
    return np.column_stack([x.ravel(), y.ravel()])


def _box_surface(size: np.ndarray) -> np.ndarray:
    faces = []
    for k in range(3):
        i, j = [a for a in range(3) if a != k]
        uv = _grid(size[i], size[j])
        for sign in (-1.0, 1.0):
            p = np.zeros((len(uv), 3))
            p[:, i], p[:, j], p[:, k] = uv[:, 0], uv[:, 1], sign * 0.5 * size[k]
            faces.append(p)
    return np.vstack(faces)


def _sphere_surface(radius: float, z0: float = 0.0, polar: tuple[float, float] = (0.0, math.pi)) -> list:
    lo, hi = polar
    n = max(math.ceil(radius * (hi - lo) / SPACING), 1) + 1
    return [_ring(radius * math.sin(t), z0 + radius * math.cos(t)) for t in np.linspace(lo, hi, n)]


def _wall(radius: float, height: float) -> list:
    return [_ring(radius, z) for z in _steps(height)]


def _cone_surface(radius: float, height: float) -> list:
    slant = math.hypot(radius, height)
    s = np.linspace(0.0, slant, max(math.ceil(slant / SPACING), 1) + 1)
    rings = [_ring(radius * (1 - t / slant), -0.5 * height + height * t / slant) for t in s]
    return rings + _disk(radius, -0.5 * height)


# -- one object ---------------------------------------------------------------------------------------
@dataclass
class Solid:
    """One scene object: its pose, parameters, membership test and surface samples (world frame)."""

    name: str
    shape: str
    position: np.ndarray
    rotation: np.ndarray  # world_from_local, 3x3
    params: dict[str, Any]
    _samples: np.ndarray | None = field(default=None, repr=False)
    _tree: Any = field(default=None, repr=False)

    @classmethod
    def from_json(cls, obj: dict[str, Any]) -> Solid:
        shape = obj.get("shape")
        params = dict(obj)
        if shape is None:  # OVITA / LaTTe point object: a 5 cm cuboid (or its "dimensions")
            shape = "cuboid"
            position = [obj["x"], obj["y"], obj["z"]]
            params["size"] = obj.get("dimensions", [0.05, 0.05, 0.05])
        else:
            position = obj["position"]
        quat = obj.get("quaternion_xyzw", [0.0, 0.0, 0.0, 1.0])
        rot = Rotation.from_quat(np.asarray(quat, dtype=float)).as_matrix()  # scipy: [x, y, z, w]
        return cls(str(obj["name"]), str(shape), np.asarray(position, dtype=float), rot, params)

    @property
    def infinite_plane(self) -> bool:
        return self.shape == "plane" and self.params.get("size") is None

    @property
    def solid(self) -> bool:
        return self.shape != "plane" or self.infinite_plane

    def local(self, points: np.ndarray) -> np.ndarray:
        return (np.asarray(points, dtype=float) - self.position) @ self.rotation

    def world(self, local: np.ndarray) -> np.ndarray:
        return local @ self.rotation.T + self.position

    def contains(self, points: np.ndarray) -> np.ndarray:
        """``(N,)`` whether each point (world) lies in the closed solid (a thin plane: never)."""
        q = self.local(points)
        x, y, z = q[:, 0], q[:, 1], q[:, 2]
        p = self.params
        if self.shape == "sphere":
            return np.sum(q * q, axis=1) <= p["radius"] ** 2
        if self.shape == "cuboid":
            return np.all(np.abs(q) <= 0.5 * np.asarray(p["size"], dtype=float), axis=1)
        if self.shape == "cylinder":
            return (x * x + y * y <= p["radius"] ** 2) & (np.abs(z) <= 0.5 * p["height"])
        if self.shape == "cone":  # base disk at z = -h/2, apex at +h/2
            h = p["height"]
            allowed = p["radius"] * (0.5 * h - z) / h
            return (np.abs(z) <= 0.5 * h) & (np.hypot(x, y) <= allowed)
        if self.shape == "capsule":
            zc = np.clip(z, -0.5 * p["height"], 0.5 * p["height"])
            return x * x + y * y + (z - zc) ** 2 <= p["radius"] ** 2
        if self.shape == "plane":
            return z <= 0.0 if self.infinite_plane else np.zeros(len(q), dtype=bool)
        raise ValueError(f"unknown shape {self.shape!r}")

    def bounding_radius(self) -> float:
        p = self.params
        if self.shape == "sphere":
            return float(p["radius"])
        if self.shape == "cuboid":
            return 0.5 * float(np.linalg.norm(p["size"]))
        if self.shape in ("cylinder", "cone"):
            return math.hypot(p["radius"], 0.5 * p["height"])
        if self.shape == "capsule":
            return 0.5 * p["height"] + p["radius"]
        if self.shape == "plane" and not self.infinite_plane:
            return 0.5 * math.hypot(*p["size"][:2])
        return math.inf

    def surface_samples(self) -> np.ndarray:
        """``(S, 3)`` world points on the surface, at most ``SPACING`` apart along both directions."""
        if self._samples is None:
            p, s = self.params, self.shape
            if s == "sphere":
                parts = _sphere_surface(p["radius"])
            elif s == "cuboid":
                parts = [_box_surface(np.asarray(p["size"], dtype=float))]
            elif s == "cylinder":
                h = p["height"]
                parts = _wall(p["radius"], h) + _disk(p["radius"], -0.5 * h) + _disk(p["radius"], 0.5 * h)
            elif s == "cone":
                parts = _cone_surface(p["radius"], p["height"])
            elif s == "capsule":
                r, h = p["radius"], p["height"]
                parts = (
                    _wall(r, h)
                    + _sphere_surface(r, 0.5 * h, (0.0, 0.5 * math.pi))
                    + _sphere_surface(r, -0.5 * h, (0.5 * math.pi, math.pi))
                )
            elif s == "plane" and not self.infinite_plane:
                uv = _grid(float(p["size"][0]), float(p["size"][1]))
                parts = [np.column_stack([uv, np.zeros(len(uv))])]
            else:
                raise ValueError(f"no surface samples for {s!r}")
            self._samples = self.world(np.vstack(parts))
        return self._samples

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """``(N,)`` distance (m) to the nearest surface sample, negative inside (see ``distance_error``)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if self.infinite_plane:  # the half-space below local z = 0: its height is exact, nothing to sample
            return self.local(pts)[:, 2]
        if len(pts) == 0:
            return np.zeros(0)
        if self.shape == "cuboid" or self.shape == "plane":
            d = self._flat_distance(self.local(pts))
        else:
            if self._tree is None:
                self._tree = cKDTree(self.surface_samples())
            d, _ = self._tree.query(pts)
        return np.where(self.contains(pts), -d, d) if self.solid else d

    # Flat faces (cuboids, finite planes) can be a table's metre of surface: 400 000 samples at 2 mm.
    # Only the fine samples that can be the nearest to some query are generated, which gives exactly
    # the nearest-sample distance of the full fine grid: a coarse grid's nearest sample bounds the true
    # distance from above (U >= d), the full grid's nearest sample lies within d + R_COV <= U + R_COV,
    # so every fine sample within U + R_COV of a query is kept (a square around that disk on each face).
    def _faces(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, float]]:
        """``(centre, axis_a, axis_b, normal, length_a, length_b)`` of each flat face, local frame."""
        eye = np.eye(3)
        if self.shape == "plane":
            lx, ly = (float(v) for v in self.params["size"][:2])
            return [(np.zeros(3), eye[0], eye[1], eye[2], lx, ly)]
        size = np.asarray(self.params["size"], dtype=float)
        faces = []
        for k in range(3):
            i, j = [a for a in range(3) if a != k]
            for sign in (-1.0, 1.0):
                faces.append((sign * 0.5 * size[k] * eye[k], eye[i], eye[j], sign * eye[k], size[i], size[j]))
        return faces

    def _flat_distance(self, q: np.ndarray) -> np.ndarray:
        faces = self._faces()
        if self._tree is None:  # the coarse grid (COARSE apart): an upper bound of every distance
            coarse = []
            for c, ea, eb, _, la, lb in faces:
                a, b = np.meshgrid(_steps(la, COARSE), _steps(lb, COARSE), indexing="ij")
                coarse.append(c + a.reshape(-1, 1) * ea + b.reshape(-1, 1) * eb)
            self._tree = cKDTree(np.vstack(coarse))
        upper, _ = self._tree.query(q)
        reach = upper + R_COV + 1e-9
        fine = []
        for c, ea, eb, n, la, lb in faces:
            ga, gb = _steps(la), _steps(lb)
            ha, hb = (ga[1] - ga[0]) if len(ga) > 1 else 1.0, (gb[1] - gb[0]) if len(gb) > 1 else 1.0
            rel = q - c
            z2 = (rel @ n) ** 2
            keep = reach**2 > z2
            if not keep.any():
                continue
            rho = np.sqrt(reach[keep] ** 2 - z2[keep])
            a, b = rel[keep] @ ea, rel[keep] @ eb
            i0 = np.floor((a - rho - ga[0]) / ha).astype(int)
            i1 = np.ceil((a + rho - ga[0]) / ha).astype(int)
            j0 = np.floor((b - rho - gb[0]) / hb).astype(int)
            j1 = np.ceil((b + rho - gb[0]) / hb).astype(int)
            ok = (i1 >= 0) & (i0 < len(ga)) & (j1 >= 0) & (j0 < len(gb))
            if not ok.any():
                continue
            i0, i1 = np.clip(i0[ok], 0, len(ga) - 1), np.clip(i1[ok], 0, len(ga) - 1)
            j0, j1 = np.clip(j0[ok], 0, len(gb) - 1), np.clip(j1[ok], 0, len(gb) - 1)
            marks = np.zeros((len(ga) + 1, len(gb) + 1))  # 2-D difference array of the squares
            np.add.at(marks, (i0, j0), 1.0)
            np.add.at(marks, (i1 + 1, j0), -1.0)
            np.add.at(marks, (i0, j1 + 1), -1.0)
            np.add.at(marks, (i1 + 1, j1 + 1), 1.0)
            ia, ib = np.nonzero(np.cumsum(np.cumsum(marks, axis=0), axis=1)[:-1, :-1] > 0.5)
            fine.append(c + ga[ia].reshape(-1, 1) * ea + gb[ib].reshape(-1, 1) * eb)
        d, _ = cKDTree(np.vstack(fine)).query(q)
        return np.asarray(d, dtype=float)

    def vertical_interval(
        self, points: np.ndarray, up: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For the lines ``p + t * up``: ``hit (N,)``, ``t_enter (N,)``, ``t_exit (N,)`` (NaN without a hit).

        Solids are marched in ``LINE_STEP`` steps with ``contains`` and both ends refined by bisection
        (every primitive is convex: one inside run). A thin plane is hit where the line pierces it.
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        n = len(pts)
        hit, t_in, t_out = np.zeros(n, dtype=bool), np.full(n, np.nan), np.full(n, np.nan)
        if self.shape == "plane":
            q, d = self.local(pts), self.rotation.T @ up
            if abs(d[2]) < 1e-12:
                return hit, t_in, t_out
            t = -q[:, 2] / d[2]
            if self.infinite_plane:
                far = 1e3  # the half-space's unbounded side
                lo, hi = (t, np.full(n, far)) if d[2] < 0 else (np.full(n, -far), t)
                return np.ones(n, dtype=bool), lo, hi
            xy = q[:, :2] + t[:, None] * d[:2]
            hit = np.all(np.abs(xy) <= 0.5 * np.asarray(self.params["size"][:2], dtype=float), axis=1)
            return hit, np.where(hit, t, np.nan), np.where(hit, t, np.nan)
        radius = self.bounding_radius()
        t_c = (self.position - pts) @ up  # parameter of the point of the line nearest the centre
        lateral = np.linalg.norm((pts + t_c[:, None] * up) - self.position, axis=1)
        steps = np.arange(-radius, radius + LINE_STEP, LINE_STEP)
        for i in np.flatnonzero(lateral <= radius):
            ts = t_c[i] + steps
            inside = self.contains(pts[i] + ts[:, None] * up)
            if not inside.any():
                continue
            k = np.flatnonzero(inside)
            t_in[i] = self._bisect(pts[i], up, ts[k[0]], ts[k[0] - 1] if k[0] > 0 else ts[k[0]])
            t_out[i] = self._bisect(
                pts[i], up, ts[k[-1]], ts[k[-1] + 1] if k[-1] + 1 < len(ts) else ts[k[-1]]
            )
            hit[i] = True
        return hit, t_in, t_out

    def grazing_lines(
        self, points: np.ndarray, up: np.ndarray, candidates: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Lines ``p + t * up`` the march may have missed: a chord through the solid shorter than
        ``LINE_STEP`` (a line through a cone's base just inside its rim). ``possible (N,)`` marks the
        ``candidates`` whose line comes within ``LINE_STEP / 2`` (plus the sampling error) of the solid,
        with the first and last ``t`` where it does (NaN elsewhere)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        n = len(pts)
        possible, t_lo, t_hi = np.zeros(n, dtype=bool), np.full(n, np.nan), np.full(n, np.nan)
        if self.shape == "plane":
            return possible, t_lo, t_hi
        radius = self.bounding_radius()
        t_c = (self.position - pts) @ up
        lateral = np.linalg.norm((pts + t_c[:, None] * up) - self.position, axis=1)
        steps = np.arange(-radius, radius + LINE_STEP, LINE_STEP)
        for i in np.flatnonzero(np.asarray(candidates, dtype=bool) & (lateral <= radius + LINE_STEP)):
            ts = t_c[i] + steps
            d = self.signed_distance(pts[i] + ts[:, None] * up)
            near = d <= 0.5 * LINE_STEP + distance_error(d)
            if near.any():
                possible[i], t_lo[i], t_hi[i] = True, ts[near].min(), ts[near].max()
        return possible, t_lo, t_hi

    def _bisect(self, p: np.ndarray, up: np.ndarray, t_inside: float, t_outside: float) -> float:
        a, b = t_inside, t_outside
        for _ in range(30):
            m = 0.5 * (a + b)
            if self.contains((p + m * up)[None, :])[0]:
                a = m
            else:
                b = m
        return 0.5 * (a + b)


# -- the scene ------------------------------------------------------------------------------------------
class IndependentScene:
    """The objects and direction words of a scene/sample dict, measured without gelato."""

    def __init__(self, data: dict[str, Any]):
        self.objects = [Solid.from_json(o) for o in data.get("objects", [])]
        self.by_name = {o.name: o for o in self.objects}
        words = {k: np.asarray(v, dtype=float) for k, v in _DEFAULT_AXES.items()}
        for word, vec in (data.get("axes") or {}).items():
            v = np.asarray(vec, dtype=float)
            v = v / np.linalg.norm(v)
            if word in _DEFAULT_AXES:
                words[word] = v
            elif word in _OPPOSITE:
                words[_OPPOSITE[word]] = -v
        for word in list(words):
            words[_OPPOSITE[word]] = -words[word]
        self.axes = words

    def direction(self, word: str) -> np.ndarray:
        return self.axes[_ALIASES.get(word, word)]

    @property
    def up(self) -> np.ndarray:
        return self.axes["up"]


# -- findings -------------------------------------------------------------------------------------------
@dataclass
class Finding:
    """One rule as measured independently: ``passed`` already includes the tolerance."""

    constraint: int | None  # index into the constraints; None for safety / sanity
    rule: str
    passed: bool
    measured: float
    threshold: float
    tolerance: float
    detail: str = ""

    def __str__(self) -> str:
        which = "safety" if self.constraint is None else f"constraint {self.constraint}"
        verdict = "ok" if self.passed else "FAILS"
        return (
            f"{which} {self.rule}: {verdict}, measured {self.measured:.5g} vs threshold {self.threshold:.5g} "
            f"(tolerance {self.tolerance:.3g}){'; ' + self.detail if self.detail else ''}"
        )


def _nearest(d: np.ndarray) -> np.ndarray:
    return np.argsort(d, kind="stable")[: min(NEAREST, len(d))]


def polyline_distance(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    """``(M,)`` Euclidean distance of each point to the polyline through ``path`` ``(N, 3)`` (exact)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    a, b = path[:-1], path[1:]
    if len(a) == 0:
        return np.linalg.norm(pts - path[0], axis=1)
    ab = b - a
    length2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    best = np.full(len(pts), np.inf)
    for k0 in range(0, len(pts), 256):  # blocks of points: (256, N - 1, 3) at most
        q = pts[k0 : k0 + 256, None, :]
        t = np.clip(np.einsum("mij,ij->mi", q - a, ab) / length2, 0.0, 1.0)
        d = np.linalg.norm(q - (a + t[..., None] * ab), axis=2)
        best[k0 : k0 + 256] = d.min(axis=1)
    return best


def turning_angles(p: np.ndarray) -> np.ndarray:
    """``(N,)`` angle (rad) between the segments beside each interior waypoint; NaN at the ends and beside
    a segment shorter than ``SHORT_SEGMENT``."""
    out = np.full(len(p), np.nan)
    if len(p) < 3:
        return out
    d1, d2 = p[1:-1] - p[:-2], p[2:] - p[1:-1]
    n1, n2 = np.linalg.norm(d1, axis=1), np.linalg.norm(d2, axis=1)
    ok = (n1 > SHORT_SEGMENT) & (n2 > SHORT_SEGMENT)
    cos = np.einsum("ij,ij->i", d1, d2) / np.where(ok, n1 * n2, 1.0)
    out[1:-1] = np.where(ok, np.arccos(np.clip(cos, -1.0, 1.0)), np.nan)
    return out


def course_size(p: np.ndarray) -> int:
    """How many points the course of ``p`` has (docs/observer.md, "measured on the course"): the length
    taken from every ``max(1, N // 200)``-th waypoint (and the last), one point per 2 cm plus one, at least
    3; a path of no more than 1.5 times that many waypoints is its own course."""
    n = len(p)
    if n <= 3:
        return n
    k = max(1, n // 200)
    idx = list(range(0, n, k))
    if idx[-1] != n - 1:
        idx.append(n - 1)
    length = float(sum(np.linalg.norm(p[b] - p[a]) for a, b in itertools.pairwise(idx)))
    size = max(3, math.ceil(length / COURSE_STEP) + 1)
    return n if n <= 1.5 * size else size


def course(p: np.ndarray, size: int) -> np.ndarray:
    """The first and last waypoints, and between them the means of ``size - 2`` consecutive runs of the
    interior waypoints as equal in count as possible (the longer runs first)."""
    n = len(p)
    if size >= n:
        return p
    inner = n - 2
    runs, extra = divmod(inner, size - 2)
    points, start = [p[0]], 1
    for r in range(size - 2):
        length = runs + (1 if r < extra else 0)
        points.append(p[start : start + length].mean(axis=0))
        start += length
    points.append(p[-1])
    return np.array(points)


def _segment_points(p: np.ndarray, step: float = SEGMENT_STEP) -> tuple[np.ndarray, np.ndarray]:
    """Points strictly between consecutive waypoints at most ``step`` apart, and their segment index."""
    out, seg = [np.zeros((0, 3))], [np.zeros(0, dtype=int)]
    for k, (a, b) in enumerate(itertools.pairwise(p)):
        m = math.ceil(np.linalg.norm(b - a) / step) - 1
        if m > 0:
            f = np.arange(1, m + 1)[:, None] / (m + 1)
            out.append(a + f * (b - a))
            seg.append(np.full(m, k))
    return np.vstack(out), np.concatenate(seg)


class Checker:
    """Every rule of ``success`` for one original, one result and their constraints."""

    def __init__(
        self, scene: IndependentScene, original: np.ndarray, modified: np.ndarray, constraints: list
    ):
        self.scene = scene
        self.o = np.asarray(original, dtype=float)
        self.m = np.asarray(modified, dtype=float)
        self.constraints = [dict(c) for c in constraints]
        for c in self.constraints:
            if isinstance(c.get("direction"), str):
                c["direction"] = _ALIASES.get(c["direction"].strip().lower(), c["direction"].strip().lower())
        self.seg0, self.seg1 = _segment_points(self.o[:, :3]), _segment_points(self.m[:, :3])
        self._d: dict[str, dict[str, np.ndarray]] = {}
        self.unchecked: list[str] = []

    def distances(self, name: str) -> dict[str, np.ndarray]:
        """Sampled signed distances to ``name`` of the waypoints of both paths ("original", "modified")
        and of the segment samples that could come near the margin ("seg0", "seg1").

        A signed distance is 1-Lipschitz, so on a segment of length L between waypoints at (true)
        distances a and b no point is nearer than (a + b - L) / 2; segments whose bound (less the
        sampling error) stays 1 cm beyond the margin cannot matter to the safety rules and are not queried.
        """
        if name not in self._d:
            obj = self.scene.by_name[name]
            w = obj.signed_distance(np.vstack([self.o[:, :3], self.m[:, :3]]))
            out = {"original": w[: len(self.o)], "modified": w[len(self.o) :]}
            for key, traj, (pts, seg) in (("seg0", self.o, self.seg0), ("seg1", self.m, self.seg1)):
                dw = out["original" if key == "seg0" else "modified"]
                length = np.linalg.norm(np.diff(traj[:, :3], axis=0), axis=1)
                low = 0.5 * (dw[:-1] + dw[1:] - length) - R_COV
                near = low < MARGIN + 0.01
                keep = near[seg] if len(seg) else np.zeros(0, dtype=bool)
                out[key] = obj.signed_distance(pts[keep])
                out[key + "_segment"] = seg[keep]
            self._d[name] = out
        return self._d[name]

    def dist(self, name: str, which: str) -> np.ndarray:
        return self.distances(name)[which]

    # -- distance -------------------------------------------------------------------------------------
    def distance(self, i: int, c: dict) -> list[Finding]:
        intensity = float(c.get("intensity", 1.0))
        d0, d1 = self.dist(c["target"], "original"), self.dist(c["target"], "modified")
        n0, n1 = _nearest(d0), _nearest(d1)
        before, after = float(d0[n0].mean()), float(d1[n1].mean())
        # k-smallest means move by at most the largest error of the values near the front
        e_b = float(distance_error(d0[n0]).max())
        e_a = float(distance_error(d1[n1]).max())
        md, xd = c.get("min_distance"), c.get("max_distance")
        out = []
        if c["direction"] == "closer":
            floor = max(MARGIN, md or 0.0)
            thr = intensity * min(DISTANCE_CHANGE, HEADROOM_FRACTION * max(before - floor, 0.0))
            if xd is not None:
                thr = min(thr, max(before - xd, 0.0))
            # the change carries both errors; the threshold moves with `before` by at most e_b
            tol = e_b + e_a + e_b
            out.append(
                Finding(
                    i,
                    "distance closer: before - after",
                    before - after >= thr - tol,
                    before - after,
                    thr,
                    tol,
                    f"before {before:.4f}, after {after:.4f}",
                )
            )
        else:
            thr = intensity * DISTANCE_CHANGE
            e_min = 0.0
            if md is not None:
                thr = min(thr, max(md - float(d0.min()), 0.0))
                e_min = float(distance_error(d0.min()))
            tol = e_b + e_a + e_min
            out.append(
                Finding(
                    i,
                    "distance farther: after - before",
                    after - before >= thr - tol,
                    after - before,
                    thr,
                    tol,
                    f"before {before:.4f}, after {after:.4f}",
                )
            )
        if md is not None:
            j = int(np.argmin(d1))
            tol = METRIC_TOL + float(distance_error(d1[j]))
            out.append(
                Finding(
                    i,
                    "min_distance: smallest distance of any waypoint",
                    d1[j] >= md - tol,
                    float(d1[j]),
                    md,
                    tol,
                    f"waypoint {j}",
                )
            )
        if xd is not None:
            j = int(n1[np.argmax(d1[n1])])
            tol = METRIC_TOL + float(distance_error(d1[j]))
            out.append(
                Finding(
                    i,
                    "max_distance: farthest of the nearest waypoints",
                    d1[j] <= xd + tol,
                    float(d1[j]),
                    xd,
                    tol,
                    f"waypoint {j}",
                )
            )
        return out

    # -- zones under sampling error ---------------------------------------------------------------------
    def _zones(self, name: str, which: str, radius: float) -> list[np.ndarray]:
        """Index sets "surely within radius" and "possibly within radius" (both with the nearest)."""
        d = self.dist(name, which)
        e = distance_error(d)
        zones = []
        for mask in (d + e <= radius, d - e <= radius):
            mask = mask.copy()
            mask[_nearest(d)] = True
            zones.append(np.flatnonzero(mask))
        return zones

    # -- cartesian ------------------------------------------------------------------------------------
    def _global_part(self, i: int) -> list[np.ndarray]:
        """The part a shift without a target is judged on: every waypoint after the start, except those
        near another position change's target (the original within ``max(15 cm, nearest + 15 cm)`` of
        it; the more specific words win there), or all of them when nothing would be left. Two readings
        when sampling leaves membership open: near surely / near possibly."""
        n = len(self.o)
        start = 1 if n > 1 else 0
        readings = []
        for sign in (-1.0, 1.0):  # d - e: "possibly near" leaves the most out; d + e the least
            keep = np.zeros(n, dtype=bool)
            keep[start:] = True
            for j, other in enumerate(self.constraints):
                target = other.get("target")
                if j == i or not target or other.get("type") not in POSITION_TYPES:
                    continue
                d = self.dist(target, "original")
                d = d + sign * distance_error(d)
                keep &= d > max(CARTESIAN_INFLUENCE, float(d.min()) + LOCAL_TRANSITION)
            if not keep.any():
                keep[start:] = True
            readings.append(np.flatnonzero(keep))
        return readings

    def weights(self) -> np.ndarray:
        """Arc-length weights of the ORIGINAL path, ``w_i = (l_{i-1} + l_i) / 2`` (none beyond the ends)."""
        steps = np.linalg.norm(np.diff(self.o[:, :3], axis=0), axis=1)
        w = np.zeros(len(self.o))
        w[:-1] += 0.5 * steps
        w[1:] += 0.5 * steps
        return w

    def share(self, idx: np.ndarray, holds: np.ndarray) -> float:
        """Arc-length share of the waypoints ``idx`` for which ``holds`` (a count share if they weigh 0)."""
        if len(idx) == 0:
            return 0.0
        w, ok = self.weights()[idx], np.asarray(holds, dtype=bool)
        total = float(w.sum())
        if total <= 0.0:
            return float(ok.mean())
        return float(w[ok].sum() / total)

    def _other_position_change(self, i: int) -> bool:
        """Whether another constraint of the command may change positions (then "local" is not judged)."""
        return any(k != i and o.get("type") in POSITION_TYPES for k, o in enumerate(self.constraints))

    def cartesian(self, i: int, c: dict) -> list[Finding]:
        """Direction (mean and share), amount (share and no overshoot), and with a target "local"."""
        intensity = float(c.get("intensity", 1.0))
        u = self.scene.direction(c["direction"])
        amount = c.get("amount")
        if c.get("target"):
            zones = self._zones(c["target"], "original", CARTESIAN_INFLUENCE)
        else:
            zones = self._global_part(i)
        thr = intensity * CARTESIAN_CHANGE
        if amount is not None:
            thr = min(thr, 0.5 * amount)
        s = (self.m[:, :3] - self.o[:, :3]) @ u  # displacement of every waypoint along the direction
        # a rule holds if it holds for one of the zones the sampling cannot tell apart
        rises = [float(s[idx].mean()) for idx in zones]
        moved = [self.share(idx, s[idx] >= thr - EPS) for idx in zones]
        k, m = int(np.argmax(rises)), int(np.argmax(moved))
        word = c["direction"]
        out = [
            Finding(
                i,
                f"cartesian {word}: mean rise along the direction",
                rises[k] >= thr - EPS,
                rises[k],
                thr,
                0.0,
                f"{len(zones[k])} waypoints",
            ),
            Finding(
                i,
                f"cartesian {word}: share of the part moved by the threshold",
                moved[m] >= SHARE - EPS,
                moved[m],
                SHARE,
                0.0,
                f"share (by original arc length) of {len(zones[m])} waypoints with s >= {thr:.4g} m",
            ),
        ]
        if amount is not None:
            tol = max(AMOUNT_TOL, AMOUNT_FRACTION * amount)
            hits = [self.share(idx, np.abs(s[idx] - amount) <= tol + EPS) for idx in zones]
            k = int(np.argmax(hits))
            out.append(
                Finding(
                    i,
                    "amount: share of the part moved by the amount",
                    hits[k] >= SHARE - EPS,
                    hits[k],
                    SHARE,
                    0.0,
                    f"share of {len(zones[k])} waypoints with |s - {amount:.4g}| <= {tol:.3g} m",
                )
            )
            j = int(np.argmax(s))
            out.append(
                Finding(
                    i,
                    "amount: no waypoint beyond the amount",
                    s[j] <= amount + tol + EPS,
                    float(s[j]),
                    amount,
                    tol,
                    f"waypoint {j}",
                )
            )
        if c.get("target"):
            out.append(self._local(i, c, s, zones))
        return out

    def _local(self, i: int, c: dict, s: np.ndarray, zones: list[np.ndarray]) -> Finding:
        """The rule "local": waypoints surely far from the target stay near the original path (polyline)."""
        amount = c.get("amount")
        size = float(amount) if amount is not None else float(max(s[idx].max() for idx in zones))
        bound = max(LOCAL_TOL, LOCAL_FRACTION * size)
        name = "local: farthest waypoint from the original path, far from the target"
        if self._other_position_change(i):
            why = "not judged: another constraint of the command changes positions"
            return Finding(i, name, True, 0.0, bound, 0.0, why)
        d0 = self.dist(c["target"], "original")
        e0 = distance_error(d0)
        j0 = int(np.argmin(d0))
        reach = max(LOCAL_REACH, float(d0[j0] + e0[j0]) + CARTESIAN_INFLUENCE)
        far = np.flatnonzero(d0 - e0 > reach)  # surely far, whatever the sampling error
        if not len(far):
            return Finding(i, name, True, 0.0, bound, 0.0, "no waypoint is surely far from the target")
        off = polyline_distance(self.m[far, :3], self.o[:, :3])
        j = int(np.argmax(off))
        return Finding(
            i,
            name,
            off[j] <= bound + EPS,
            float(off[j]),
            bound,
            0.0,
            f"waypoint {int(far[j])} of {len(far)} farther than {reach:.3f} m from {c['target']!r}",
        )

    # -- speed ----------------------------------------------------------------------------------------
    def _targeted_zone(self, c: dict, surely: bool) -> np.ndarray:
        """The zone of a targeted speed constraint (modified path): ``d1 <= within + 5 cm`` with `within`,
        else ``d1 <= 15 cm``, always the 5 nearest; ``surely`` / possibly under the sampling error."""
        d = self.dist(c["target"], "modified")
        e = distance_error(d)
        reach = c["within"] + WITHIN_TRANSITION if c.get("within") is not None else SPEED_INFLUENCE
        zone = (d + e <= reach) if surely else (d - e <= reach)
        zone[_nearest(d)] = True
        return zone

    def _speed_sets(self, c: dict) -> list[np.ndarray | None]:
        """Candidate judged sets (None: an empty zone), one per reading the sampling cannot tell apart.

        * global (no target): the waypoints outside the zones of the command's targeted speed
          constraints ("specific beats general"; surely outside, possibly outside), the whole path when
          nothing is left or there is no targeted one;
        * target without `within`: the 5 nearest waypoints of the modified path;
        * `within`: the zone ``d1 <= within + 5 mm`` (surely, possibly), None where it is empty.
        """
        n = len(self.m)
        if not c.get("target"):
            targeted = [k for k in self.constraints if k.get("type") == "speed" and k.get("target")]
            if not targeted:
                return [np.arange(n)]
            sets: list[np.ndarray | None] = []
            for surely_in in (False, True):  # outside the possible zones (surely outside), then the sure ones
                inside = np.zeros(n, dtype=bool)
                for k in targeted:
                    inside |= self._targeted_zone(k, surely_in)
                idx = np.flatnonzero(~inside)
                sets.append(idx if len(idx) else np.arange(n))
            return sets
        d = self.dist(c["target"], "modified")
        within = c.get("within")
        if within is None:
            return [_nearest(d)]
        e = distance_error(d)
        reach = within + WITHIN_SLACK
        return [np.flatnonzero(mask) if mask.any() else None for mask in (d + e <= reach, d - e <= reach)]

    def _speed_zone_possible(self, c: dict) -> np.ndarray:
        """Every waypoint that speed constraint ``c`` may possibly change (for the other `within` rules)."""
        if not c.get("target"):
            return np.ones(len(self.m), dtype=bool)
        return self._targeted_zone(c, surely=False)

    def speed(self, i: int, c: dict) -> list[Finding]:
        intensity = float(c.get("intensity", 1.0))
        v0, v1 = self.o[:, 3], self.m[:, 3]
        factor = c.get("factor")
        thr = intensity * SPEED_CHANGE
        if factor is not None:
            thr = min(thr, 0.5 * abs(1.0 - factor))
        slower = c["direction"] == "slower"
        bound = 1 - thr if slower else 1 + thr
        sets = self._speed_sets(c)
        found = [idx for idx in sets if idx is not None]
        if not found:  # an empty zone: doing nothing (or anything) there never passes
            d = self.dist(c["target"], "modified")
            j = int(np.argmin(d))
            why = f"empty zone: the path comes no nearer than {d[j]:.4f} m to {c['target']!r} (waypoint {j})"
            out = [Finding(i, f"speed {c['direction']}: mean speed ratio", False, float(d[j]),
                           c["within"] + WITHIN_SLACK, float(distance_error(d[j])), why)]  # fmt: skip
            if factor is not None:
                out.append(Finding(i, "factor: speed ratio farthest from the factor", False, float(d[j]),
                                   c["within"] + WITHIN_SLACK, float(distance_error(d[j])), why))  # fmt: skip
            return out
        ratios = [float(v1[idx].mean() / max(v0[idx].mean(), SPEED_FLOOR)) for idx in found]
        k = int(np.argmin(ratios) if slower else np.argmax(ratios))
        ok = ratios[k] <= 1 - thr + EPS if slower else ratios[k] >= 1 + thr - EPS
        out = [
            Finding(
                i,
                f"speed {c['direction']}: mean speed ratio",
                bool(ok),
                ratios[k],
                bound,
                0.0,
                f"{len(found[k])} waypoints",
            )
        ]
        if factor is not None:
            # "every waypoint of the zone": with `within`, judged on the waypoints surely in it (none
            # surely in, some possibly: not judged); a global one passes if it holds on one reading
            if c.get("target") and c.get("within") is not None:
                candidates = [sets[0]] if sets[0] is not None else []
            else:
                candidates = found
            tol = FACTOR_FRACTION * factor
            best: Finding | None = None
            for idx in candidates:
                moving = idx[v0[idx] >= SPEED_FLOOR]
                if not len(moving):
                    continue
                r = v1[moving] / v0[moving]
                j = int(np.argmax(np.abs(r - factor)))
                f = Finding(
                    i,
                    "factor: speed ratio farthest from the factor",
                    abs(r[j] - factor) <= tol + EPS,
                    float(r[j]),
                    factor,
                    tol,
                    f"waypoint {int(moving[j])} of {len(moving)}",
                )
                if best is None or (f.passed and not best.passed):
                    best = f
            if best is not None:
                out.append(best)
        if c.get("target") and c.get("within") is not None:
            d = self.dist(c["target"], "modified")
            outside = d - distance_error(d) > c["within"] + WITHIN_TRANSITION  # surely outside
            for idx in found:
                outside[idx] = False
            for other in self.constraints:
                if other is not c and other.get("type") == "speed":
                    outside &= ~self._speed_zone_possible(other)
            allowed = np.maximum(SPEED_TOL, SPEED_TOL_FRACTION * v0)
            excess = np.where(outside, np.abs(v1 - v0) - allowed, -np.inf)
            if outside.any():
                j = int(np.argmax(excess))
                out.append(
                    Finding(
                        i,
                        "within: speed change beyond within + 5 cm",
                        excess[j] <= EPS,
                        float(abs(v1[j] - v0[j])),
                        float(allowed[j]),
                        0.0,
                        f"waypoint {j}",
                    )
                )
        return out

    # -- above / below --------------------------------------------------------------------------------
    def above_below(self, i: int, c: dict) -> list[Finding]:
        intensity = float(c.get("intensity", 1.0))
        up = self.scene.up
        solid = self.scene.by_name[c["target"]]
        hit, t_in, t_out = solid.vertical_interval(self.m[:, :3], up)
        above = c["type"] == "above"
        gap = -t_out if above else t_in
        clearance = c.get("clearance")
        required = clearance if clearance is not None else intensity * ABOVE_CLEARANCE
        tol = (METRIC_TOL if clearance is not None else 0.0) + 1e-5  # bisection ends ~1e-6 m
        idx = np.flatnonzero(hit)
        if not len(idx):
            # no line surely meets the solid; one may still graze it (a chord shorter than the march's
            # step): judged on those, with the step and the sampling error as tolerance
            graze, t_lo, t_hi = solid.grazing_lines(self.m[:, :3], up, ~hit)
            gidx = np.flatnonzero(graze)
            if not len(gidx):
                return [
                    Finding(
                        i,
                        f"{c['type']}: a waypoint over the footprint",
                        False,
                        0.0,
                        1.0,
                        0.0,
                        f"no waypoint passes {'over' if above else 'under'} {c['target']!r}",
                    )
                ]
            g_gap = -t_hi if above else t_lo
            tol += LINE_STEP + 2 * R_COV
            j = int(gidx[np.argmax(g_gap[gidx])])  # the most favourable reading: any grazing line
            return [
                Finding(
                    i,
                    f"{c['type']}: height over the footprint (grazing lines only)",
                    g_gap[j] >= required - tol,
                    float(g_gap[j]),
                    required,
                    tol,
                    f"{len(gidx)} waypoints whose line may graze {c['target']!r}; best at waypoint {j}",
                )
            ]
        j = int(idx[np.argmin(gap[idx])])
        return [
            Finding(
                i,
                f"{c['type']}: smallest height over the footprint",
                gap[j] >= required - tol,
                float(gap[j]),
                required,
                tol,
                f"{len(idx)} waypoints over the footprint; lowest at waypoint {j}",
            )
        ]

    # -- safety and the untouched parts ---------------------------------------------------------------
    # -- edits of the path as a whole ---------------------------------------------------------------
    def endpoint(self, i: int, c: dict) -> list[Finding]:
        n = len(self.o)
        e, other = (0, n - 1) if c["end"] == "start" else (n - 1, 0)
        out = []
        if c.get("target"):
            d = float(self.dist(c["target"], "modified")[e])
            bound = ENDPOINT_NEXT_TO if c.get("relation") == "next_to" else ENDPOINT_AT
            err = float(distance_error(d))
            out.append(
                Finding(i, f"endpoint: the {c['end']} by {c['target']!r}", d <= bound + err, d, bound, err)
            )
        else:
            u = self.scene.direction(c["direction"])
            shift = float((self.m[e, :3] - self.o[e, :3]) @ u)
            amount = c.get("amount")
            thr = float(c.get("intensity", 1.0)) * ENDPOINT_CHANGE
            if amount is not None:
                thr = min(thr, 0.5 * amount)
            out.append(
                Finding(
                    i, f"endpoint: the {c['end']} moved {c['direction']}", shift >= thr - EPS, shift, thr, 0.0
                )
            )
            if amount is not None:
                tol = max(AMOUNT_TOL, AMOUNT_FRACTION * amount)
                out.append(
                    Finding(i, "endpoint amount", abs(shift - amount) <= tol + EPS, shift, amount, tol)
                )
        other_end = "goal" if other else "start"
        if any(k.get("type") == "endpoint" and k.get("end") == other_end for k in self.constraints):
            return out  # another edit moves the other end
        kept = float(np.linalg.norm(self.m[other, :3] - self.o[other, :3]))
        out.append(
            Finding(i, "endpoint: the other end stays", kept <= POSITION_TOL + EPS, kept, POSITION_TOL, 0.0)
        )
        return out

    def profile(self, i: int, c: dict) -> list[Finding]:
        v0, v1 = self.o[:, 3], self.m[:, 3]
        steps = np.linalg.norm(np.diff(self.m[:, :3], axis=0), axis=1)
        arc = np.concatenate([[0.0], np.cumsum(steps)])
        s = arc / arc[-1] if arc[-1] > 0 else np.zeros(len(arc))
        kind = c["kind"]
        if kind == "constant":
            target = c.get("speed") or float(v0.mean())
            tol = max(SPEED_TOL, FACTOR_FRACTION * target)
            worst = float(np.abs(v1 - target).max())
            return [Finding(i, "profile: constant speed", worst <= tol + EPS, worst, 0.0, tol)]
        idx = (
            np.flatnonzero(s <= PROFILE_FRACTION)
            if kind == "start_slow"
            else np.flatnonzero(s >= 1 - PROFILE_FRACTION)
        )
        ratio = float(v1[idx].mean() / max(v0[idx].mean(), SPEED_FLOOR))
        thr = float(c.get("intensity", 1.0)) * SPEED_CHANGE
        ok = ratio >= 1 + thr - EPS if kind == "accelerate" else ratio <= 1 - thr + EPS
        out = [Finding(i, f"profile {kind}: mean speed ratio over the stretch", ok, ratio, thr, 0.0)]
        if kind == "decelerate" and c.get("stop"):
            rise = float(np.diff(v1[idx]).max()) if len(idx) > 1 else 0.0
            out.append(
                Finding(
                    i,
                    "profile: stop at the goal",
                    v1[-1] <= SPEED_TOL + EPS and rise <= SPEED_TOL + EPS,
                    float(v1[-1]),
                    SPEED_TOL,
                    0.0,
                    f"largest rise {rise:.3g}",
                )
            )
        return out

    def safety(self) -> list[Finding]:
        out = []
        p0, p1 = self.o[:, :3], self.m[:, :3]
        s1 = self.seg1[0]
        for obj in self.scene.objects:
            sd = self.distances(obj.name)
            w0, g0, w1, g1 = sd["original"], sd["seg0"], sd["modified"], sd["seg1"]
            c0 = min(float(w0.min()), float(g0.min()) if len(g0) else math.inf)
            # the result's worst point, waypoint or segment sample, with its own tolerance
            cand = [(float(w1.min()), float(distance_error(w1.min())), int(np.argmin(w1)), "waypoint")]
            if len(g1):
                j = int(np.argmin(g1))
                j_seg = int(sd["seg1_segment"][j])
                cand.append(
                    (
                        float(g1[j]),
                        float(distance_error(g1[j])) + SEGMENT_TOL,
                        j_seg,
                        "segment after waypoint",
                    )
                )
            required = MARGIN
            inherited = c0 < MARGIN
            if inherited:  # the original already came closer: no closer than it did
                required = c0
            e0 = float(distance_error(c0)) if inherited else 0.0
            worst = min(cand, key=lambda t: t[0] - required + t[1] + e0)
            value, tol, j, kind = worst
            tol += e0
            out.append(
                Finding(
                    None,
                    f"clearance to {obj.name!r}",
                    value >= required - tol,
                    value,
                    required,
                    tol,
                    f"{kind} {j}" + (f"; original's own clearance {c0:.4f}" if inherited else ""),
                )
            )
            if obj.solid and c0 >= 0.0:  # zero penetration (unless the original already went in)
                inside = int(obj.contains(p1).sum() + (obj.contains(s1).sum() if len(s1) else 0))
                out.append(
                    Finding(
                        None,
                        f"no penetration of {obj.name!r}",
                        inside == 0,
                        float(inside),
                        0.0,
                        0.0,
                        "points inside (waypoints and segment samples)",
                    )
                )
        moved = float(np.linalg.norm(p1[0] - p0[0]))
        if not any(c.get("type") == "endpoint" and c.get("end") == "start" for c in self.constraints):
            out.append(
                Finding(
                    None, "first waypoint unchanged", moved <= POSITION_TOL + EPS, moved, POSITION_TOL, 0.0
                )
            )
        types = {c.get("type") for c in self.constraints}
        if types & POSITION_TYPES:  # sharp_turns: no new turn over max(120 deg, the original's + 0.2 rad)
            size = course_size(p0)  # the original's count splits both paths alike
            a0, a1 = turning_angles(course(p0, size)), turning_angles(course(p1, size))
            allowed = np.maximum(SHARP_TURN, np.nan_to_num(a0, nan=0.0) + SHARP_TURN_SLACK)
            excess = np.where(np.isnan(a1), -np.inf, a1 - allowed)
            j = int(np.argmax(excess))
            if np.isfinite(excess[j]):
                out.append(
                    Finding(
                        None,
                        "sharp turns: largest turn over its allowance",
                        excess[j] <= EPS,
                        float(a1[j]),
                        float(allowed[j]),
                        0.0,
                        f"waypoint {j} turns {math.degrees(a1[j]):.1f} deg",
                    )
                )
        if types & POSITION_TYPES and len(p0) > 3 and course_size(p0) < len(p0):  # kinks, dense paths only
            change = p1 - p0
            off = 0.5 * np.linalg.norm(change[:-2] - 2.0 * change[1:-1] + change[2:], axis=1)
            j = int(np.argmax(off))
            out.append(
                Finding(
                    None, "kinks: a waypoint's change off its neighbours'", off[j] <= KINK_TOL + EPS,
                    float(off[j]), KINK_TOL, 0.0, f"waypoint {j + 1}",
                )
            )  # fmt: skip
        if types and types <= SPEED_TYPES:
            shift = np.linalg.norm(p1 - p0, axis=1)
            j = int(np.argmax(shift))
            out.append(
                Finding(
                    None,
                    "speed-only command: positions unchanged",
                    shift[j] <= POSITION_TOL + EPS,
                    float(shift[j]),
                    POSITION_TOL,
                    0.0,
                    f"waypoint {j}",
                )
            )
        if types and types <= POSITION_TYPES:
            v0, v1 = self.o[:, 3], self.m[:, 3]
            allowed = np.maximum(SPEED_TOL, SPEED_TOL_FRACTION * v0)
            j = int(np.argmax(np.abs(v1 - v0) - allowed))
            out.append(
                Finding(
                    None,
                    "geometric-only command: speeds unchanged",
                    abs(v1[j] - v0[j]) <= allowed[j] + EPS,
                    float(abs(v1[j] - v0[j])),
                    float(allowed[j]),
                    0.0,
                    f"waypoint {j}",
                )
            )
        return out

    def run(self) -> list[Finding]:
        findings: list[Finding] = []
        if len(self.m) != len(self.o):
            return [Finding(None, "same number of waypoints", False, len(self.m), len(self.o), 0.0)]
        for i, c in enumerate(self.constraints):
            kind = c.get("type")
            if kind == "distance":
                findings += self.distance(i, c)
            elif kind == "cartesian":
                findings += self.cartesian(i, c)
            elif kind == "speed":
                findings += self.speed(i, c)
            elif kind in ("above", "below"):
                findings += self.above_below(i, c)
            elif kind == "endpoint":
                findings += self.endpoint(i, c)
            elif kind == "profile":
                findings += self.profile(i, c)
            else:  # a type added after this checker: not judged here (listed by the caller)
                self.unchecked.append(str(kind))
        return findings + self.safety()


def check(sample: dict[str, Any], original: Any, modified: Any, constraints: list) -> list[Finding]:
    """All findings for ``modified`` (``(N, 4)``) against ``original`` in the sample's scene."""
    return Checker(IndependentScene(sample), original, modified, constraints).run()


def failures(findings: list[Finding]) -> list[Finding]:
    return [f for f in findings if not f.passed]
