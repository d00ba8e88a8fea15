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
  command's targeted speed constraints (``within + 5 cm``, else 15 cm, always the nearest stretch), on the
  whole path when nothing is left; a targeted factor is relative to the original speeds in its zone.
* **Sharp turns** — when a constraint may change positions, no waypoint of the result turns (angle
  between the segments beside it) by more than ``max(120 deg, the original's turn there + 0.2 rad)``.

The edits of issue #21, restated from the "Semantics" of ``docs/edits.md`` (gelato's code for them
unread):

* **extend** — the goal is the original goal plus ``amount`` (0.1 m x the intensity) along the word, or
  along the motion at the goal (read as the last segment or the chord over the last 1-5 cm, the reading
  nearest the result), within ``max(1 cm, 10 %)``; every course point of the original within 1 cm of the
  result; every result waypoint within 1 cm of the original or within that tolerance of the straight
  extension; speeds on the extension the goal's (the mean where the goal is at rest).
* **stop** — the first point of the original's polyline (1 mm samples) within ``within`` (0.1 m; without
  a distance on a path whose waypoints never come that near, their nearest distance + 1 mm) of the
  target is the goal (+-1 cm, the earliest to the latest such point the sampling error allows); every
  result waypoint within 1 cm of the original up to there, and the original's course up to there within
  1 cm of the result. An original that never comes that near fails.
* **extend / stop resample the path**: every other rule (and the sanity rules but the fixed start) then
  compares the result with the original *as the edit leaves it* — each result waypoint's foot on the
  expected path, walked in order, with the original's speed there; when another constraint moves the
  path too (a shift has no foot on the path it left), the expected path at the original waypoints' arc
  fractions, its corners kept.
* **section** — the waypoints after (until) the original's closest approach (each waypoint that may be
  it left out): the speed (+-10 %), the factor or the direction's default (0.5x / 1.5x, +-10 %), and the
  direction's mean ratio; the others' speeds stay (``max(5 mm/s, 5 %)``) unless another speed
  constraint is in the command.
* **not_over** — no waypoint (segment sample, 2.5 mm tolerance) above the target's lowest point within
  the margin of its footprint seen along ``up`` (the projected surface samples bound the distance to the
  footprint within ``R_COV``); the least lateral change: nothing moves when the original is not over it,
  no lateral move wider than the widened footprint + 2 cm, and the waypoints 30 cm from it stay (as
  "local"; with several not_over, "it" is every one of their targets).
* **bound** — every waypoint inside the half-spaces (a direction word's limit is the coordinate of the
  world axis the word points along: ``up`` 0.96 is z <= 0.96); the least change: the original projected
  onto the planes it leaves, within 1 mm, when the command's other position changes are bounds too.
* **turn_speed** — turns on the original's course (the angle between the course segments at each course
  point); the zone the waypoints within 5 cm of arc of a turn over the angle (default 30 deg); the speed
  rules of `speed` there; speeds 10 cm of arc from every turn stay; no turn fails with the sharpest.
  "Per length" leaves the chord open: a turn between the chords of 2 or 3 cm either side of a waypoint
  may be one too (it widens the part whose speeds may change, and a turn there is not "none").
* **smooth_corners** — within 10 cm of arc of the original's corners no course turn of the result over
  the angle; the ends stay and every waypoint within 10 cm of the original path (not judged beside
  another position change).
* **climb** — a waypoint is on a rising (falling) course segment when both course segments beside its
  course point climb (drop) more than 5 deg (possibly: either; the chords of 2 and 3 cm either side read
  it too, surely when all agree); delta (``max(1 cm/s, 10 %)``), factor or direction on them; the rest
  stay (outside every climb of the command); none fails with the steepest.
* **trapezoidal** — by the result's arc length: from a fifth of the cruise speed (the given one, else the
  median of the middle), monotone ramps over the first and last 20 % (ending at a fifth or slower), the
  cruise within 10 % between.
* **constant_acceleration** — time from the speeds (a segment at constant acceleration takes
  ``2 l / (v_i + v_i+1)``), a least-squares line of speed against time with residual RMS within 10 % of
  the mean speed, its slope of the direction's sign and the acceleration within 10 %; without an
  acceleration the fitted change over the path at least 15 % of the mean speed (never a constant speed).
* **pattern** — the offset across the original's horizontal direction of motion changes sides
  ``floor(2 periods h) - 1`` times (between every two whole half waves, over the fraction ``h`` of the
  length that is horizontal: a steep climb has no horizontal across; offsets under 2 % of the
  amplitude have no side); every window of half a period (plus two waypoint spacings) between 10 % and
  90 % of the length reaches 75 % of the amplitude; no offset over 125 %; no offset at the ends.
  Periods by default the path's length over 20 cm, at least 2. With another position change in the
  command, the offset's mean over a period is removed and the ends are not judged.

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
NEAREST_LENGTH = 0.2  # issue #20: the nearest waypoints stand for 20 cm of the original path ...
NEAREST_MIN = 3  # ... and are at least 3
SPACING_WINDOW = 0.02  # m: a waypoint's spacing is the chord across about 2 cm of waypoints over their count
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
KINK_TOL = 0.002  # issue #20: on a dense path no waypoint's change 2 mm off its neighbours' midpoint ...
KINK_SLOPE = 2.0  # ... plus 2 x half the spacing there (a corner of slope change 2 passes at any spacing)
SHORT_SEGMENT = 1e-6  # m: a turn beside a shorter segment has no direction and is not judged
SPEED_CHANGE = 0.15
FACTOR_FRACTION = 0.1
FACTOR_TRANSITION = 0.02  # issue #20: the factor is not judged within 2 cm of path of its zone's edges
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
# issue #21 (docs/edits.md): the edits that move the path, and those that change speeds only
POSITION_TYPES |= {"extend", "stop", "not_over", "bound", "smooth_corners", "pattern"}
SPEED_TYPES |= {"section", "turn_speed", "climb"}
SPEED_CHANGING = set(SPEED_TYPES)
ENDPOINT_CHANGE = 0.02  # a moved end, along its direction word, at intensity 1
ENDPOINT_AT, ENDPOINT_NEXT_TO = 0.04, 0.1  # an end at / next to an object: at most this far from it
PROFILE_FRACTION = 1.0 / 3.0  # a speed profile is judged on the last (first) third by arc length
KNOWN_TYPES = POSITION_TYPES | SPEED_TYPES

# -- the edits of issue #21 (docs/edits.md, "Records" and "Semantics"), restated ------------------------
EXTEND_DEFAULT = 0.1  # m, extend without an amount
FOLLOW_TOL = 0.01  # extend: every point of the original's course within 1 cm of the result
STOP_WITHIN, STOP_TOL = 0.1, 0.01  # stop: default `within`; the goal at the cut within 1 cm
SECTION_SLOWER, SECTION_FASTER = 0.5, 1.5  # section: the direction's default factors (+-10 %)
NOT_OVER_REACH = 0.30  # not_over: waypoints this far from the footprint stay (as "local")
NOT_OVER_SLACK = 0.02  # not_over: no lateral move wider than the widened footprint + 2 cm
BOUND_TOL, BOUND_INSIDE_TOL = 0.001, 1e-6  # bound: least change within 1 mm; inside up to rounding
TURN_ANGLE, TURN_REACH = 30.0, 0.05  # turns: default angle (deg); the zone, metres of arc
TURN_SLACK_DEG = 1.0  # a turn within 1 deg of the angle may be read either way
SMOOTH_REACH = 0.10  # smooth_corners: within 10 cm of the original; "where the original had one"
CLIMB_ANGLE, CLIMB_SLACK_DEG = 5.0, 0.5  # climb: a course segment steeper than 5 deg (+-0.5 either way)
CLIMB_DELTA_TOL = 0.01  # climb delta: +-max(0.01 m/s, 10 %)
TRAPEZOID_RAMP, TRAPEZOID_START = 0.2, 0.2  # ramps over 20 % of the length, from a fifth of the cruise
RAMP_TOL = SPEED_FLOOR  # a monotone ramp: no step back by more than 1 mm/s
ACCEL_RMS, ACCEL_TOL = 0.1, 0.1  # constant acceleration: residual RMS within 10 % of the mean speed
STOP_APPROACH_SLACK = 0.001  # a stop without a distance on a path never 0.1 m near: its closest approach
PATTERN_AMPLITUDE, PATTERN_LENGTH, PATTERN_MIN_PERIODS = 0.02, 0.2, 2  # defaults: 2 cm, one per 20 cm
PATTERN_AMPLITUDE_TOL, PATTERN_BLEND = 0.25, 0.1  # amplitude +-25 %; ends blended over 10 % of the length
PATTERN_SIGN_FLOOR = 0.02  # offsets under 2 % of the amplitude have no side (a blended lobe still has)
CHORD_WINDOWS = (0.02, 0.03)  # "per length": slopes and turns may also be read on chords this long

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


def _moved_too(i: int, rule: str, limit: float) -> Finding:
    """A rule not judged because another constraint of the command changes positions too."""
    why = "not judged: another constraint of the command changes positions"
    return Finding(i, rule, True, 0.0, limit, 0.0, why)


def _largest(
    i: int | None, rule: str, values: np.ndarray, limit: float, tol: float = 0.0, where: str = "waypoint"
) -> Finding:
    """The rule "no value over ``limit`` (within ``tol``)" judged at the largest of ``values``, named
    ``f"{where} {j}"`` by its index ``j``."""
    j = int(np.argmax(values))
    return Finding(i, rule, values[j] <= limit + tol + EPS, float(values[j]), limit, tol, f"{where} {j}")


def spacing(p: np.ndarray) -> np.ndarray:
    """``(N,)`` how much path each waypoint of ``p`` stands for (docs/observer.md, "per length"): the
    chord from waypoint ``i - K`` to ``i + K`` (clipped to the path) over the index span, with ``K`` the
    nearest whole number to 1 cm over the mean spacing (at least 1), the mean spacing the length through
    every ``max(1, N // 200)``-th waypoint over ``N - 1``; never under a quarter of that mean."""
    n = len(p)
    if n < 2:
        return np.zeros(n)
    step = max(1, n // 200)
    idx = list(range(0, n, step))
    if idx[-1] != n - 1:
        idx.append(n - 1)
    mean = float(sum(np.linalg.norm(p[b] - p[a]) for a, b in itertools.pairwise(idx))) / (n - 1)
    if mean <= 0.0:
        return np.zeros(n)
    half = max(1, math.floor(0.5 * SPACING_WINDOW / mean + 0.5))
    out = np.empty(n)
    for i in range(n):
        a, b = max(i - half, 0), min(i + half, n - 1)
        out[i] = max(float(np.linalg.norm(p[b] - p[a])) / (b - a), 0.25 * mean)
    return out


def _nearest(d: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The nearest waypoints by ``d``, until their ``w`` (spacing) reaches NEAREST_LENGTH, at least
    NEAREST_MIN (all when the path is shorter)."""
    order = np.argsort(d, kind="stable")
    total, k = 0.0, 0
    for j in order:
        k += 1
        total += float(w[j])
        if total >= NEAREST_LENGTH - 1e-12:
            break
    return order[: min(max(k, NEAREST_MIN), len(d))]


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


# -- issue #21: helpers of the edits (docs/edits.md, "Semantics"), restated without gelato -------------
def arc_lengths(p: np.ndarray) -> np.ndarray:
    """``(N,)`` arc length from the first point of ``p`` to each point."""
    p = np.asarray(p, dtype=float)
    if len(p) == 0:
        return np.zeros(0)
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])


def course_runs(n: int, size: int) -> list[tuple[int, int]]:
    """The waypoint index range ``[a, b)`` each course point of ``course(p, size)`` averages."""
    if size >= n:
        return [(i, i + 1) for i in range(n)]
    runs, extra = divmod(n - 2, size - 2)
    out, start = [(0, 1)], 1
    for r in range(size - 2):
        length = runs + (1 if r < extra else 0)
        out.append((start, start + length))
        start += length
    out.append((n - 1, n))
    return out


def course_arcs(p: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The course points of ``p`` and where they stand on its arc length (the mean over each run), with
    the course point of every waypoint: ``(points (M, 3), arcs (M,), owner (N,))``."""
    arc = arc_lengths(p)
    runs = course_runs(len(p), size)
    owner = np.empty(len(p), dtype=int)
    for r, (a, b) in enumerate(runs):
        owner[a:b] = r
    return course(p, size), np.array([arc[a:b].mean() for a, b in runs]), owner


def dense_polyline(p: np.ndarray, step: float = SEGMENT_STEP) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The waypoints of ``p`` and points at most ``step`` apart between them, in order: ``(points, arc,
    is_waypoint)``."""
    pts, flags = [], []
    for k in range(len(p) - 1):
        a, b = p[k], p[k + 1]
        m = max(math.ceil(np.linalg.norm(b - a) / step), 1)
        f = np.arange(m)[:, None] / m
        pts.append(a + f * (b - a))
        flags.append(np.arange(m) == 0)
    pts.append(p[-1:])
    flags.append(np.ones(1, dtype=bool))
    q = np.vstack(pts)
    return q, arc_lengths(q), np.concatenate(flags)


def resampled_like_original(
    original: np.ndarray, verts: np.ndarray, upto: int, forced: tuple[float, ...] = ()
) -> tuple[np.ndarray, np.ndarray]:
    """``(N, 3)`` points and their arc lengths: the polyline ``verts`` sampled at the arc fractions of
    ``original``'s waypoints (docs/edits.md: N kept, "resampled along its arc length"), with the
    polyline's corners kept: first the arcs ``forced`` (an extension's old goal), then each vertex
    ``1 .. upto - 1`` that the even sampling could cut by more than 1 mm (half the shorter segment beside it
    times the sine of half its turn), the sharpest first, put on the nearest sample that is not yet a
    corner, where that keeps the samples in order."""
    arc_o = arc_lengths(original)
    arc_v = arc_lengths(verts)
    n = len(original)
    frac = arc_o / arc_o[-1] if arc_o[-1] > 0 else np.linspace(0.0, 1.0, n)
    t = frac * arc_v[-1]
    seg = np.linalg.norm(np.diff(verts, axis=0), axis=1)
    cuts = []
    for j in range(1, min(upto, len(verts) - 1)):
        a, b = verts[j] - verts[j - 1], verts[j + 1] - verts[j]
        la, lb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
        if la < 1e-12 or lb < 1e-12:
            continue
        turn = float(np.arccos(np.clip(a @ b / (la * lb), -1.0, 1.0)))
        cut = 0.5 * min(seg[j - 1], seg[j]) * np.sin(0.5 * turn)
        if cut > 1e-3:
            cuts.append((cut, float(arc_v[j])))
    taken = np.zeros(n, dtype=bool)
    taken[[0, -1]] = True
    for at in [*forced, *(a for _, a in sorted(cuts, reverse=True))]:
        i = int(np.clip(np.searchsorted(t, at), 1, n - 1))
        for j in sorted({i - 1, i}, key=lambda j: abs(t[j] - at)):
            if 0 < j < n - 1 and not taken[j] and t[j - 1] < at < t[j + 1]:
                t[j], taken[j] = at, True
                break
    pts = np.column_stack([np.interp(t, arc_v, verts[:, k]) for k in range(3)])
    return pts, t


def project_in_order(
    points: np.ndarray, verts: np.ndarray, slack: float = 0.005
) -> tuple[np.ndarray, np.ndarray]:
    """Each point's foot on the polyline ``verts`` and the foot's arc length, walking forwards: among the
    feet no more than ``slack`` behind the previous one the nearest (of equally near ones the first not
    behind it), unless the nearest of all is 2 cm nearer (a path that retraces itself — "go left" after
    moving right — is read in order)."""
    a, b = verts[:-1], verts[1:]
    ab = b - a
    seg = np.linalg.norm(ab, axis=1)
    start = arc_lengths(verts)[:-1]
    l2 = np.maximum(seg**2, 1e-300)
    feet, arcs, prev = np.empty((len(points), 3)), np.empty(len(points)), 0.0
    for i, q in enumerate(points):
        t = np.clip(((q - a) * ab).sum(axis=1) / l2, 0.0, 1.0)
        foot = a + t[:, None] * ab
        d = np.linalg.norm(q - foot, axis=1)
        s = start + t * seg
        best = int(np.argmin(d))
        ahead = np.flatnonzero(s >= prev - slack)
        if len(ahead):
            j = int(ahead[np.argmin(d[ahead])])
            ties = ahead[(d[ahead] <= d[j] + 1e-4) & (s[ahead] >= prev)]
            if len(ties):  # equally near: the foot that does not go back
                j = int(ties[np.argmin(s[ties])])
            if d[j] <= d[best] + 0.02:
                best = j
        feet[i], arcs[i], prev = foot[best], s[best], s[best]
    return feet, arcs


def chords(p: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """``(back, forward)``: for each waypoint the chord from the point ``w`` of arc before it to it, and
    from it to the point ``w`` after it (clipped to the path: zero at the ends)."""
    arc = arc_lengths(p)

    def point(s: np.ndarray) -> np.ndarray:
        return np.column_stack([np.interp(s, arc, p[:, k]) for k in range(3)])

    return p - point(np.maximum(arc - w, 0.0)), point(np.minimum(arc + w, arc[-1])) - p


def slope_deg(v: np.ndarray, up: np.ndarray) -> np.ndarray:
    """``(M,)`` how steeply each vector climbs, degrees (NaN for a vector shorter than SHORT_SEGMENT)."""
    rise = v @ up
    flat = np.linalg.norm(v - np.outer(rise, up), axis=1)
    out = np.degrees(np.arctan2(rise, flat))
    return np.where(np.linalg.norm(v, axis=1) > SHORT_SEGMENT, out, np.nan)


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(M,)`` the angle between the rows of ``a`` and ``b``, degrees (NaN beside a short one)."""
    na, nb = np.linalg.norm(a, axis=1), np.linalg.norm(b, axis=1)
    ok = (na > SHORT_SEGMENT) & (nb > SHORT_SEGMENT)
    cos = np.einsum("ij,ij->i", a, b) / np.where(ok, na * nb, 1.0)
    return np.where(ok, np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))), np.nan)


def halfspaces(c: dict, scene: IndependentScene) -> list[tuple[np.ndarray, float]]:
    """A bound record as half-spaces ``n . p <= c`` (``n`` unit). A direction word's limit is a scene
    coordinate: along the world axis the word points along (``up`` 1.25: z <= 1.25; ``down`` 0.8: z >= 0.8),
    else along the word's own vector."""
    if c.get("axis"):
        e = np.eye(3)["xyz".index(c["axis"])]
        out = []
        if c.get("min") is not None:
            out.append((-e, -float(c["min"])))
        if c.get("max") is not None:
            out.append((e, float(c["max"])))
        return out
    u = scene.direction(c["direction"])
    k = int(np.argmax(np.abs(u)))
    if abs(abs(u[k]) - 1.0) < 1e-9:  # along a world axis: the limit is that coordinate
        return [(np.sign(u[k]) * np.eye(3)[k], float(np.sign(u[k]) * c["limit"]))]
    positive = _ALIASES.get(c["direction"], c["direction"]) in _DEFAULT_AXES
    return [(u, float(c["limit"]) if positive else -float(c["limit"]))]


def clip_to(points: np.ndarray, spaces: list[tuple[np.ndarray, float]]) -> np.ndarray:
    """``points`` projected onto each half-space they leave, one after the other (the least change for
    half-spaces along orthogonal or parallel axes)."""
    q = np.array(points, dtype=float, copy=True)
    for n, c in spaces:
        over = q @ n - c
        q = q - np.maximum(over, 0.0)[..., None] * n
    return q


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
        self._fp: dict[str, dict[str, Any]] = {}
        self._build_reference()  # issue #21: an extend or a stop resamples the path (self.o_true kept)
        self.seg0, self.seg1 = _segment_points(self.o[:, :3]), _segment_points(self.m[:, :3])
        self.w0 = spacing(self.o[:, :3])  # the length each waypoint stands for (the nearest stretch)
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

    def _off_the_edges(self, idx: np.ndarray) -> np.ndarray:
        """``idx`` without its waypoints closer than FACTOR_TRANSITION of path to an edge of the set (an
        edge half way, by the original's spacing, between a member and a neighbour that is not); all of
        ``idx`` when that leaves nothing (docs/observer.md: the ramp at a zone's edge is not judged)."""
        n = len(self.o)
        member = np.zeros(n, dtype=bool)
        member[idx] = True
        arc = np.cumsum(self.w0) - self.w0[0]
        edges = [0.5 * (arc[k] + arc[k + 1]) for k in range(n - 1) if member[k] != member[k + 1]]
        if not edges or not len(idx):
            return idx
        keep = [j for j in idx if min(abs(arc[j] - e) for e in edges) >= FACTOR_TRANSITION]
        return np.asarray(keep, dtype=int) if keep else idx

    # -- distance -------------------------------------------------------------------------------------
    def distance(self, i: int, c: dict) -> list[Finding]:
        intensity = float(c.get("intensity", 1.0))
        d0, d1 = self.dist(c["target"], "original"), self.dist(c["target"], "modified")
        n0, n1 = _nearest(d0, self.w0), _nearest(d1, self.w0)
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
            mask[_nearest(d, self.w0)] = True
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
            out.append(_largest(i, "amount: no waypoint beyond the amount", s, amount, tol))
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
            return _moved_too(i, name, bound)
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
        else ``d1 <= 15 cm``, always the nearest stretch; ``surely`` / possibly under the sampling error."""
        d = self.dist(c["target"], "modified")
        e = distance_error(d)
        reach = c["within"] + WITHIN_TRANSITION if c.get("within") is not None else SPEED_INFLUENCE
        zone = (d + e <= reach) if surely else (d - e <= reach)
        zone[_nearest(d, self.w0)] = True
        return zone

    def _speed_sets(self, c: dict) -> list[np.ndarray | None]:
        """Candidate judged sets (None: an empty zone), one per reading the sampling cannot tell apart.

        * global (no target): the waypoints outside the zones of the command's targeted speed
          constraints ("specific beats general"; surely outside, possibly outside), the whole path when
          nothing is left or there is no targeted one;
        * target without `within`: the nearest stretch (20 cm) of waypoints of the modified path;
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
            return [_nearest(d, self.w0)]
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
                moving = self._off_the_edges(idx[v0[idx] >= SPEED_FLOOR])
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
        if kind == "trapezoidal":
            return self.trapezoidal(i, c)
        if kind == "constant_acceleration":
            return self.constant_acceleration(i, c)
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

    # -- issue #21: the edits (docs/edits.md, "Semantics") -----------------------------------------------
    def _other(self, i: int, kinds: set[str]) -> bool:
        """Whether a constraint of the command other than ``i`` is of one of ``kinds``."""
        return any(k != i and o.get("type") in kinds for k, o in enumerate(self.constraints))

    def _bounds(self, skip: int | None = None) -> list[tuple[np.ndarray, float]]:
        spaces: list[tuple[np.ndarray, float]] = []
        for k, c in enumerate(self.constraints):
            if k != skip and c.get("type") == "bound":
                spaces += halfspaces(c, self.scene)
        return spaces

    def _motion_directions(self, p: np.ndarray) -> list[np.ndarray]:
        """Readings of "the direction of motion at the goal": the last segment, and the chords over the
        last 1, 2, 3 and 5 cm of the path (the record does not say over how much path)."""
        arc = arc_lengths(p)
        out = []
        for back in (0.0, 0.01, 0.02, 0.03, 0.05):
            if back == 0.0:
                steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
                moving = np.flatnonzero(steps > SHORT_SEGMENT)
                if not len(moving):
                    continue
                j = int(moving[-1])
                d = p[j + 1] - p[j]
            else:
                s = max(arc[-1] - back, 0.0)
                q = np.array([np.interp(s, arc, p[:, k]) for k in range(3)])
                d = p[-1] - q
            norm = float(np.linalg.norm(d))
            if norm > SHORT_SEGMENT:
                out.append(d / norm)
        return out

    def _extend_plan(self, c: dict) -> dict[str, Any]:
        """The extension the record asks for: its direction ``u`` (the reading nearest the result's goal
        when the record names none), ``amount``, the expected goal and the expected path."""
        o = self.o_true[:, :3]
        # docs/edits.md: "defaults scale with intensity": 0.1 m x I without an amount
        amount = float(c.get("amount") or EXTEND_DEFAULT * float(c.get("intensity", 1.0)))
        if c.get("direction"):
            us = [self.scene.direction(c["direction"])]
        else:
            us = self._motion_directions(o) or [np.zeros(3)]
        spaces = self._bounds()
        goals = [clip_to(o[-1] + amount * u, spaces) for u in us]
        k = int(np.argmin([np.linalg.norm(self.m[-1, :3] - g) for g in goals]))
        v0 = self.o_true[:, 3]
        v_goal = float(v0[-1]) if v0[-1] >= SPEED_FLOOR else float(v0.mean())
        verts = np.vstack([o, goals[k][None, :]])
        return {
            "u": us[k],
            "amount": amount,
            "goal": goals[k],
            "verts": verts,
            "v_goal": v_goal,
            "readings": len(us),
        }

    def _stop_plan(self, c: dict) -> dict[str, Any]:
        """Where the original first comes within ``within`` of the target, on its polyline (1 mm samples):
        the earliest and the latest arc length the sampling error leaves possible."""
        o = self.o_true[:, :3]
        within = float(c.get("within") or STOP_WITHIN)
        if c.get("within") is None:  # never that near: its closest approach (its nearest waypoint + 1 mm)
            nearest = float(self.scene.by_name[c["target"]].signed_distance(o).min())
            if nearest > within:
                within = nearest + STOP_APPROACH_SLACK
        pts, arc, _ = dense_polyline(o)
        d = self.scene.by_name[c["target"]].signed_distance(pts)
        e = distance_error(d)
        possible, surely = d - e <= within, d + e <= within
        plan: dict[str, Any] = {"within": within, "nearest": float(d.min()), "at": float(arc[np.argmin(d)])}
        if not possible.any():
            plan["verts"] = None
            return plan
        k0 = int(np.argmax(possible))
        if surely.any():
            k1 = int(np.argmax(surely))
        else:  # no sample surely within: the first run of possible ones
            run = np.flatnonzero(~possible[k0:])
            k1 = k0 + (int(run[0]) - 1 if len(run) else len(pts) - 1 - k0)
        arc0 = arc_lengths(o)
        keep = np.flatnonzero(arc0 < arc[k1] - 1e-12)
        plan.update(early=float(arc[k0]), late=float(arc[k1]), cut=pts[k0 : k1 + 1])
        plan["verts"] = np.vstack([o[keep], pts[k1][None, :]])
        return plan

    def _build_reference(self) -> None:
        """With an extend or a stop the result is resampled along its arc length: every rule of the other
        constraints (and the sanity rules) compares the result with the original *as that edit leaves it*
        — each result waypoint's foot on the expected path (walked in order), the original's speed there
        (linear in arc length; on an extension the goal's speed)."""
        self.o_true = self.o
        self.plans: dict[int, dict[str, Any]] = {}
        self.v_alt = np.full(len(self.m), np.nan)
        self.on_extension = np.zeros(len(self.m), dtype=bool)
        n0 = len(self.o)
        if n0 < 2 or len(self.m) != n0:
            return
        which = [k for k, c in enumerate(self.constraints) if c.get("type") in ("extend", "stop")]
        for k in which:
            c = self.constraints[k]
            self.plans[k] = self._extend_plan(c) if c["type"] == "extend" else self._stop_plan(c)
        if not which:
            return
        plan = self.plans[which[0]]  # one resampling edit shapes the reference (the first)
        verts = plan.get("verts")
        if verts is None:
            return
        arc0 = arc_lengths(self.o_true[:, :3])
        length0 = float(arc0[-1])
        if self._other(which[0], POSITION_TYPES - {"extend", "stop"}):
            # the result is moved off the expected path too (a shift along it has no foot): waypoint i of
            # the reference is the expected path at the original's arc fraction of waypoint i
            extend = self.constraints[which[0]]["type"] == "extend"
            forced = (length0,) if extend else ()  # the old goal is a corner of the extended path
            feet, s = resampled_like_original(self.o_true[:, :3], verts, len(verts) - 1, forced)
        else:
            feet, s = project_in_order(self.m[:, :3], verts)
        v0 = self.o_true[:, 3]
        speeds = np.interp(np.minimum(s, length0), arc0, v0)
        if self.constraints[which[0]]["type"] == "extend":
            ext = s > length0 + 1e-6
            speeds[ext] = plan["v_goal"]
            self.on_extension = ext
            if abs(plan["v_goal"] - v0[-1]) > SPEED_TOL:  # the goal at rest: the junction reads both ways
                gap = float(np.linalg.norm(np.diff(self.m[:, :3], axis=0), axis=1).max())
                near = np.abs(s - length0) <= gap
                self.v_alt[near] = np.where(ext[near], v0[-1], plan["v_goal"])
        self.o = np.column_stack([feet, speeds])

    def extend(self, i: int, c: dict) -> list[Finding]:
        plan = self.plans[i]
        o, m = self.o_true[:, :3], self.m[:, :3]
        amount = plan["amount"]
        tol = max(AMOUNT_TOL, AMOUNT_FRACTION * amount)
        off = float(np.linalg.norm(m[-1] - plan["goal"]))
        how = (
            f"along {c['direction']!r}"
            if c.get("direction")
            else f"along the motion at the goal ({plan['readings']} readings)"
        )
        out = [
            Finding(
                i,
                "extend: the goal is the original goal plus the amount",
                off <= tol + EPS,
                off,
                0.0,
                tol,
                f"{amount:.3g} m {how}",
            )
        ]
        if self._other(i, POSITION_TYPES - {"extend"}):
            out.append(_moved_too(i, "extend: the path followed", FOLLOW_TOL))
            return out
        size = course_size(o)
        pts, _, _ = course_arcs(o, size)
        gap = polyline_distance(pts, m)
        rule = "extend: the original followed to its goal (its course within 1 cm of the result)"
        out.append(_largest(i, rule, gap, FOLLOW_TOL, where="course point"))
        d_orig = polyline_distance(m, o)
        d_ext = polyline_distance(m, np.vstack([o[-1], plan["goal"]]))
        excess = np.minimum(d_orig - FOLLOW_TOL, d_ext - tol)
        j = int(np.argmax(excess))
        out.append(
            Finding(
                i,
                "extend: nothing but the original and the straight extension",
                excess[j] <= EPS,
                float(min(d_orig[j], d_ext[j])),
                FOLLOW_TOL,
                tol,
                f"waypoint {j}: {d_orig[j]:.4f} m from the original, {d_ext[j]:.4f} m from the extension",
            )
        )
        if not self._other(i, SPEED_CHANGING) and self.on_extension.any():
            idx = np.flatnonzero(self.on_extension)
            v_goal = plan["v_goal"]
            allowed = max(SPEED_TOL, SPEED_TOL_FRACTION * v_goal)
            err = np.abs(self.m[idx, 3] - v_goal)
            alt = self.v_alt[idx]
            err = np.where(np.isnan(alt), err, np.minimum(err, np.abs(self.m[idx, 3] - np.nan_to_num(alt))))
            k = int(np.argmax(err))
            out.append(
                Finding(
                    i,
                    "extend: speeds on the extension are the goal's",
                    err[k] <= allowed + EPS,
                    float(self.m[idx[k], 3]),
                    v_goal,
                    allowed,
                    f"waypoint {int(idx[k])}",
                )
            )
        return out

    def stop(self, i: int, c: dict) -> list[Finding]:
        plan = self.plans[i]
        o, m = self.o_true[:, :3], self.m[:, :3]
        if plan.get("verts") is None:
            why = (
                f"the original never comes within {plan['within']:.3g} m of {c['target']!r}: "
                f"its nearest approach is {plan['nearest']:.4f} m (at {plan['at']:.3f} m of its length)"
            )
            return [
                Finding(
                    i,
                    "stop: the original comes near the target",
                    False,
                    plan["nearest"],
                    plan["within"],
                    0.0,
                    why,
                )
            ]
        cut = clip_to(plan["cut"], self._bounds())
        off = float(np.linalg.norm(cut - m[-1], axis=1).min())
        tol = SEGMENT_STEP  # the cut is found on 1 mm samples
        out = [
            Finding(
                i,
                "stop: the goal where the original first comes within `within`",
                off <= STOP_TOL + tol + EPS,
                off,
                STOP_TOL,
                tol,
                f"cut between {plan['early']:.4f} and {plan['late']:.4f} m of the original's length",
            )
        ]
        if self._other(i, POSITION_TYPES - {"stop"}):
            out.append(_moved_too(i, "stop: the original up to the cut", STOP_TOL))
            return out
        beyond = polyline_distance(m, plan["verts"])
        out.append(_largest(i, "stop: nothing but the original up to the cut", beyond, STOP_TOL, tol))
        size = course_size(o)
        pts, arcs, _ = course_arcs(o, size)
        before = pts[arcs <= plan["early"]]
        if len(before):
            gap = polyline_distance(before, m)
            rule = "stop: the original followed up to the cut (its course within 1 cm)"
            out.append(_largest(i, rule, gap, STOP_TOL, where="course point"))
        return out

    def _closest_candidates(self, name: str) -> np.ndarray:
        """The waypoints of the (reference) original that may be its closest approach to ``name``."""
        d = self.dist(name, "original")
        e = distance_error(d)
        return np.flatnonzero(d - e <= float((d + e).min()))

    def section(self, i: int, c: dict) -> list[Finding]:
        v0, v1 = self.o[:, 3], self.m[:, 3]
        n = len(v0)
        cand = self._closest_candidates(c["target"])
        lo, hi = int(cand.min()), int(cand.max())
        after = c["event"] == "after"
        inside = np.arange(hi + 1, n) if after else np.arange(0, lo)  # surely in the section
        outside = np.arange(0, lo) if after else np.arange(hi + 1, n)  # surely out of it
        where = (
            f"{'after' if after else 'until'} waypoint {lo if lo == hi else f'{lo}-{hi}'} (closest approach)"
        )
        out = []
        if not len(inside):
            out.append(
                Finding(
                    i,
                    "section: a waypoint in the section",
                    False,
                    0.0,
                    1.0,
                    0.0,
                    f"nothing {where} of {n} waypoints",
                )
            )
            return out
        speed, factor = c.get("speed"), c.get("factor")
        intensity = float(c.get("intensity", 1.0))
        if speed is not None:
            tol = FACTOR_FRACTION * speed
            err = np.abs(v1[inside] - speed)
            k = int(np.argmax(err))
            out.append(
                Finding(
                    i,
                    "section: the speed on the section",
                    err[k] <= tol + EPS,
                    float(v1[inside[k]]),
                    float(speed),
                    tol,
                    f"waypoint {int(inside[k])}; {where}",
                )
            )
        else:
            if factor is None and intensity == 1.0:
                factor = SECTION_SLOWER if c.get("direction") == "slower" else SECTION_FASTER
            moving = inside[v0[inside] >= SPEED_FLOOR]
            if factor is not None and len(moving):
                r = v1[moving] / v0[moving]
                tol = FACTOR_FRACTION * factor
                k = int(np.argmax(np.abs(r - factor)))
                out.append(
                    Finding(
                        i,
                        "section: speed ratio on the section farthest from the factor",
                        abs(r[k] - factor) <= tol + EPS,
                        float(r[k]),
                        float(factor),
                        tol,
                        f"waypoint {int(moving[k])}; {where}",
                    )
                )
            if c.get("direction"):
                ratio = float(v1[inside].mean() / max(v0[inside].mean(), SPEED_FLOOR))
                thr = intensity * SPEED_CHANGE
                slower = c["direction"] == "slower"
                ok = ratio <= 1 - thr + EPS if slower else ratio >= 1 + thr - EPS
                out.append(
                    Finding(
                        i,
                        f"section {c['direction']}: mean speed ratio on the section",
                        ok,
                        ratio,
                        1 - thr if slower else 1 + thr,
                        0.0,
                        where,
                    )
                )
        keep = np.zeros(n, dtype=bool)
        keep[outside] = True
        return out + self._unchanged(i, "section", keep, SPEED_CHANGING)

    def _footprint(self, name: str) -> dict[str, Any]:
        """The target's footprint seen from above: its surface samples projected along ``up`` (every
        footprint point has one within ``R_COV``, and each lies in the footprint, so the nearest one's
        distance ``d2`` bounds the distance ``f`` to the footprint: ``d2 - R_COV <= f <= d2``)."""
        if name not in self._fp:
            obj, up = self.scene.by_name[name], self.scene.up
            e1 = np.cross(up, [1.0, 0.0, 0.0])
            if np.linalg.norm(e1) < 1e-6:
                e1 = np.cross(up, [0.0, 1.0, 0.0])
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(up, e1)
            basis = np.column_stack([e1, e2])
            if obj.infinite_plane:
                self._fp[name] = {"basis": basis, "tree": None, "bottom": -math.inf, "width": math.inf}
            else:
                s = obj.surface_samples()
                q = s @ basis
                self._fp[name] = {
                    "basis": basis,
                    "tree": cKDTree(q),
                    "bottom": float((s @ up).min()),
                    "width": float(np.linalg.norm(q.max(axis=0) - q.min(axis=0))),
                }
        return self._fp[name]

    def footprint_distance(self, name: str, points: np.ndarray) -> np.ndarray:
        """``(M,)`` ``d2`` of ``points`` (see ``_footprint``); points below the object's lowest point are
        not over it (``inf``)."""
        fp = self._footprint(name)
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if fp["tree"] is None:
            d = np.zeros(len(pts))
        else:
            d, _ = fp["tree"].query(pts @ fp["basis"])
        return np.where(pts @ self.scene.up >= fp["bottom"], d, np.inf)

    def not_over(self, i: int, c: dict) -> list[Finding]:
        name = c["target"]
        d_w = self.footprint_distance(name, self.m[:, :3])
        pts, seg = self.seg1
        d_s = self.footprint_distance(name, pts) if len(pts) else np.zeros(0)
        # over the widened footprint surely: d2 <= margin (waypoints); on segments, where the observer's
        # 5 mm samples may straddle it, d2 <= margin - 2.5 mm
        ex_w = MARGIN - d_w
        ex_s = MARGIN - SEGMENT_TOL - d_s
        j = int(np.argmax(ex_w))
        worst = (float(ex_w[j]), float(d_w[j]), f"waypoint {j}", 0.0)
        if len(d_s):
            k = int(np.argmax(ex_s))
            if ex_s[k] > worst[0]:
                worst = (float(ex_s[k]), float(d_s[k]), f"segment after waypoint {int(seg[k])}", SEGMENT_TOL)
        out = [
            Finding(
                i,
                "not_over: nothing over the footprint widened by the margin",
                worst[0] < -EPS or not np.isfinite(worst[1]),
                worst[1],
                MARGIN,
                worst[3],
                worst[2],
            )
        ]
        if self._other(i, POSITION_TYPES - {"not_over"}):
            out.append(_moved_too(i, "not_over: the least lateral change", 0.0))
            return out
        o = self.o[:, :3]
        # with several not_over of one command, each judges the least change over all their targets
        names = list(dict.fromkeys(k["target"] for k in self.constraints if k.get("type") == "not_over"))
        d0 = np.min([self.footprint_distance(t, o) for t in names], axis=0)
        d0_seg = (
            np.min([self.footprint_distance(t, self.seg0[0]) for t in names], axis=0)
            if len(self.seg0[0])
            else np.zeros(0)
        )
        up = self.scene.up
        change = self.m[:, :3] - o
        lateral = np.linalg.norm(change - np.outer(change @ up, up), axis=1)
        if float(min(d0.min(), d0_seg.min() if len(d0_seg) else math.inf)) - R_COV > MARGIN:
            j = int(np.argmax(np.linalg.norm(change, axis=1)))
            moved = float(np.linalg.norm(change[j]))
            out.append(
                Finding(
                    i,
                    "not_over: the original is not over it, nothing changes",  # (nor over the others)
                    moved <= POSITION_TOL + EPS,
                    moved,
                    POSITION_TOL,
                    0.0,
                    f"waypoint {j}",
                )
            )
            return out
        width = max(self._footprint(t)["width"] for t in names)
        bound = width + 2.0 * MARGIN + NOT_OVER_SLACK
        out.append(_largest(i, "not_over: no lateral move wider than the widened footprint", lateral, bound))
        far = np.flatnonzero(d0 - R_COV > NOT_OVER_REACH)
        if len(far):
            size = float(lateral.max())
            tol = max(LOCAL_TOL, LOCAL_FRACTION * size)
            gap = polyline_distance(self.m[far, :3], o)
            k = int(np.argmax(gap))
            out.append(
                Finding(
                    i,
                    "not_over: waypoints far from the footprint stay",
                    gap[k] <= tol + EPS,
                    float(gap[k]),
                    tol,
                    0.0,
                    f"waypoint {int(far[k])}, {d0[far[k]]:.3f} m from the footprint"
                    + ("s" if len(names) > 1 else ""),
                )
            )
        return out

    def bound(self, i: int, c: dict) -> list[Finding]:
        spaces = halfspaces(c, self.scene)
        p = self.m[:, :3]
        over = np.max(np.column_stack([p @ n - lim for n, lim in spaces]), axis=1)
        j = int(np.argmax(over))
        # a half-space is convex: with every waypoint inside, every segment is
        out = [
            Finding(
                i,
                "bound: every waypoint inside",
                over[j] <= BOUND_INSIDE_TOL,
                float(over[j]),
                0.0,
                BOUND_INSIDE_TOL,
                f"waypoint {j} (m beyond the plane)",
            )
        ]
        if self._other(i, POSITION_TYPES - {"bound"}):
            out.append(_moved_too(i, "bound: the least change", BOUND_TOL))
            return out
        expected = clip_to(self.o[:, :3], self._bounds())
        gap = np.linalg.norm(p - expected, axis=1)
        rule = "bound: the least change (outside projected onto the plane, the rest stay)"
        out.append(_largest(i, rule, gap, BOUND_TOL))
        return out

    def _turns(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The (reference) original's course: turning angles (degrees, NaN at the ends), the arc length of
        each course point and of each waypoint."""
        o = self.o[:, :3]
        size = course_size(o)
        pts, arcs, _ = course_arcs(o, size)
        return np.degrees(turning_angles(pts)), arcs, arc_lengths(o)

    def _speed_rules(self, i: int, c: dict, zone: np.ndarray, label: str) -> list[Finding]:
        """Direction (mean ratio) and factor (each waypoint) on ``zone``, as for `speed`."""
        v0, v1 = self.o[:, 3], self.m[:, 3]
        intensity = float(c.get("intensity", 1.0))
        factor = c.get("factor")
        thr = intensity * SPEED_CHANGE
        if factor is not None:
            thr = min(thr, 0.5 * abs(1.0 - factor))
        slower = c["direction"] == "slower"
        ratio = float(v1[zone].mean() / max(v0[zone].mean(), SPEED_FLOOR))
        ok = ratio <= 1 - thr + EPS if slower else ratio >= 1 + thr - EPS
        out = [
            Finding(
                i,
                f"{label} {c['direction']}: mean speed ratio",
                ok,
                ratio,
                1 - thr if slower else 1 + thr,
                0.0,
                f"{len(zone)} waypoints",
            )
        ]
        moving = zone[v0[zone] >= SPEED_FLOOR]
        if factor is not None and len(moving):
            r = v1[moving] / v0[moving]
            tol = FACTOR_FRACTION * factor
            k = int(np.argmax(np.abs(r - factor)))
            out.append(
                Finding(
                    i,
                    f"{label}: speed ratio farthest from the factor",
                    abs(r[k] - factor) <= tol + EPS,
                    float(r[k]),
                    float(factor),
                    tol,
                    f"waypoint {int(moving[k])}",
                )
            )
        return out

    def _unchanged(self, i: int, label: str, keep: np.ndarray, kinds: set[str]) -> list[Finding]:
        """The speeds of the waypoints ``keep`` stay (max(5 mm/s, 5 %)), unless another constraint of
        ``kinds`` may change them."""
        name = f"{label}: the other speeds stay"
        if self._other(i, kinds):
            return [
                Finding(
                    i,
                    name,
                    True,
                    0.0,
                    0.0,
                    0.0,
                    "not judged: another constraint of the command changes speeds",
                )
            ]
        idx = np.flatnonzero(keep)
        if not len(idx):
            return []
        v0, v1 = self.o[idx, 3], self.m[idx, 3]
        allowed = np.maximum(SPEED_TOL, SPEED_TOL_FRACTION * v0)
        excess = np.abs(v1 - v0) - allowed
        k = int(np.argmax(excess))
        return [
            Finding(
                i,
                name,
                excess[k] <= EPS,
                float(abs(v1[k] - v0[k])),
                float(allowed[k]),
                0.0,
                f"waypoint {int(idx[k])}",
            )
        ]

    def turn_speed(self, i: int, c: dict) -> list[Finding]:
        angle = float(c.get("angle_deg") or TURN_ANGLE)
        turns, arcs, arc = self._turns()
        a = np.nan_to_num(turns, nan=-1.0)
        sure, possible = a > angle + TURN_SLACK_DEG, a > angle - TURN_SLACK_DEG
        # "per length": the turn between the chords of 2 and 3 cm either side of a waypoint reads it too
        by_chord = np.max(
            [np.nan_to_num(angle_deg(*chords(self.o[:, :3], w)), nan=-1.0) for w in CHORD_WINDOWS], axis=0
        )
        chord_turns = by_chord > angle - TURN_SLACK_DEG
        if not possible.any() and not chord_turns.any():
            j = int(np.argmax(a))
            return [
                Finding(
                    i,
                    f"turn_speed: a turn over {angle:g} deg",
                    False,
                    float(max(a[j], 0.0)),
                    angle,
                    0.0,
                    f"no turn of the course over {angle:g} deg; the sharpest is {max(a[j], 0.0):.1f} deg "
                    f"(course point {j}; {by_chord.max():.1f} deg on 2-3 cm chords)",
                )
            ]

        def near(mask: np.ndarray, reach: float, where: np.ndarray = arcs) -> np.ndarray:
            if not mask.any():
                return np.zeros(len(arc), dtype=bool)
            return np.min(np.abs(arc[:, None] - where[mask][None, :]), axis=1) <= reach + 1e-12

        zone = np.flatnonzero(near(sure, TURN_REACH))
        if not len(zone):
            out = [
                Finding(
                    i,
                    f"turn_speed {c['direction']}: mean speed ratio",
                    True,
                    0.0,
                    0.0,
                    0.0,
                    f"not judged: no turn surely over {angle:g} deg (within {TURN_SLACK_DEG:g} deg)",
                )
            ]
        else:
            out = self._speed_rules(i, c, zone, "turn_speed")
        keep = ~near(possible, TURN_REACH + WITHIN_TRANSITION) & ~near(
            chord_turns, TURN_REACH + WITHIN_TRANSITION, arc
        )
        return out + self._unchanged(i, "turn_speed", keep, SPEED_CHANGING)

    def smooth_corners(self, i: int, c: dict) -> list[Finding]:
        angle = float(c.get("angle_deg") or TURN_ANGLE)
        o, m = self.o[:, :3], self.m[:, :3]
        size = course_size(o)  # the original's runs split both paths alike
        pts0, arcs, _ = course_arcs(o, size)
        a0 = np.nan_to_num(np.degrees(turning_angles(pts0)), nan=0.0)
        a1 = np.degrees(turning_angles(course(m, size)))
        corners = a0 > angle
        out = []
        if corners.any():
            near = np.min(np.abs(arcs[:, None] - arcs[corners][None, :]), axis=1) <= SMOOTH_REACH
        else:
            near = np.zeros(len(arcs), dtype=bool)
        # judged where the original had a corner: its course points within 10 cm of arc of one
        allowed = np.full(len(arcs), angle)
        excess = np.where(np.isnan(a1) | ~near, -np.inf, a1 - allowed)
        j = int(np.argmax(excess))
        detail = (
            f"course point {j}; {int(corners.sum())} course points of the original turn over {angle:g} deg"
        )
        out.append(
            Finding(
                i,
                f"smooth_corners: no turn over {angle:g} deg where the original had a corner",
                bool(excess[j] <= EPS) or not np.isfinite(excess[j]),
                float(np.nan_to_num(a1[j])),
                float(allowed[j]),
                0.0,
                detail,
            )
        )
        if self._other(i, POSITION_TYPES - {"smooth_corners"}):  # the other change may move ends and path
            out.append(_moved_too(i, "smooth_corners: ends kept, near the path", POSITION_TOL))
            return out
        ends = float(max(np.linalg.norm(m[0] - o[0]), np.linalg.norm(m[-1] - o[-1])))
        out.append(
            Finding(i, "smooth_corners: ends kept", ends <= POSITION_TOL + EPS, ends, POSITION_TOL, 0.0)
        )
        gap = polyline_distance(m, o)
        out.append(
            _largest(i, "smooth_corners: every waypoint within 10 cm of the original path", gap, SMOOTH_REACH)
        )
        return out

    def _slopes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(M - 1,)`` the slope (degrees, + rising) of each course segment of the (reference) original,
        and the course point of each waypoint."""
        o = self.o[:, :3]
        pts, _, owner = course_arcs(o, course_size(o))
        d = np.diff(pts, axis=0)
        rise = d @ self.scene.up
        flat = np.linalg.norm(d - np.outer(rise, self.scene.up), axis=1)
        return np.degrees(np.arctan2(rise, flat)), owner

    def _climb_sets(self, c: dict) -> tuple[np.ndarray, np.ndarray, float]:
        """Waypoints surely / possibly on a rising (falling) course segment (a waypoint touches the
        segments before and after its course point: surely when both climb more than 5 deg, possibly when
        one may; read per length on the chords of 2 and 3 cm either side of it as well: surely when every
        reading climbs, possibly when one does), and the steepest slope that way."""
        slope, owner = self._slopes()
        if c["slope"] == "falling":
            slope = -slope
        m = len(slope) + 1
        before = np.full(m, np.nan)
        after = np.full(m, np.nan)
        before[1:], after[:-1] = slope, slope
        both = np.where(np.isnan(before), after, np.where(np.isnan(after), before, np.minimum(before, after)))
        either = np.where(
            np.isnan(before), after, np.where(np.isnan(after), before, np.maximum(before, after))
        )
        sure = (np.nan_to_num(both, nan=-90.0) > CLIMB_ANGLE + CLIMB_SLACK_DEG)[owner]
        possible = (np.nan_to_num(either, nan=-90.0) > CLIMB_ANGLE - CLIMB_SLACK_DEG)[owner]
        steep = float(slope.max()) if len(slope) else 0.0
        sign = -1.0 if c["slope"] == "falling" else 1.0
        for w in CHORD_WINDOWS:  # "per length": the chords either side of each waypoint read it too
            back, fwd = (sign * slope_deg(v, self.scene.up) for v in chords(self.o[:, :3], w))
            low = np.nan_to_num(np.fmin(back, fwd), nan=-90.0)
            high = np.nan_to_num(np.fmax(back, fwd), nan=-90.0)
            sure &= low > CLIMB_ANGLE + CLIMB_SLACK_DEG
            possible |= high > CLIMB_ANGLE - CLIMB_SLACK_DEG
            steep = max(steep, float(high.max()))
        return sure, possible, steep

    def climb(self, i: int, c: dict) -> list[Finding]:
        sure, possible, steep = self._climb_sets(c)
        word = "rises" if c["slope"] == "rising" else "drops"
        if not possible.any():
            return [
                Finding(
                    i,
                    f"climb: a waypoint whose course {word} more than {CLIMB_ANGLE:g} deg",
                    False,
                    steep,
                    CLIMB_ANGLE,
                    0.0,
                    f"the steepest course segment {word} {steep:.1f} deg",
                )
            ]
        idx = np.flatnonzero(sure)
        v0, v1 = self.o[:, 3], self.m[:, 3]
        out = []
        if not len(idx):
            out.append(
                Finding(
                    i,
                    f"climb {c['direction']}",
                    True,
                    0.0,
                    0.0,
                    0.0,
                    f"not judged: no waypoint surely {c['slope']} (within {CLIMB_SLACK_DEG:g} deg)",
                )
            )
        elif c.get("delta") is not None:
            delta = float(c["delta"]) * (1.0 if c["direction"] == "faster" else -1.0)
            tol = max(CLIMB_DELTA_TOL, FACTOR_FRACTION * abs(delta))
            err = np.abs((v1[idx] - v0[idx]) - delta)
            k = int(np.argmax(err))
            out.append(
                Finding(
                    i,
                    f"climb: speed change by the delta on {c['slope']} waypoints",
                    err[k] <= tol + EPS,
                    float(v1[idx[k]] - v0[idx[k]]),
                    delta,
                    tol,
                    f"waypoint {int(idx[k])} of {len(idx)}",
                )
            )
        else:
            out += self._speed_rules(i, c, idx, "climb")
        keep = ~possible
        for k, other in enumerate(self.constraints):
            if k != i and other.get("type") == "climb":
                keep &= ~self._climb_sets(other)[1]
        return out + self._unchanged(i, "climb", keep, SPEED_CHANGING - {"climb"})

    def trapezoidal(self, i: int, c: dict) -> list[Finding]:
        v1 = self.m[:, 3]
        arc = arc_lengths(self.m[:, :3])
        s = arc / arc[-1] if arc[-1] > 0 else np.linspace(0.0, 1.0, len(arc))
        up, mid, down = (
            s <= TRAPEZOID_RAMP,
            (s > TRAPEZOID_RAMP) & (s < 1 - TRAPEZOID_RAMP),
            s >= 1 - TRAPEZOID_RAMP,
        )
        cruise = (
            float(c["speed"])
            if c.get("speed") is not None
            else float(np.median(v1[mid] if mid.any() else v1))
        )
        out = []
        if mid.any():
            err = np.abs(v1[mid] - cruise)
            k = int(np.argmax(err))
            tol = FACTOR_FRACTION * cruise
            out.append(
                Finding(
                    i,
                    "trapezoidal: cruise over the middle",
                    err[k] <= tol + EPS,
                    float(v1[mid][k]),
                    cruise,
                    tol,
                    f"waypoint {int(np.flatnonzero(mid)[k])}",
                )
            )
        start = TRAPEZOID_START * cruise
        tol = max(SPEED_TOL, FACTOR_FRACTION * start)
        out.append(
            Finding(
                i,
                "trapezoidal: the ramp starts at a fifth of the cruise speed",
                abs(v1[0] - start) <= tol + EPS,
                float(v1[0]),
                start,
                tol,
            )
        )
        out.append(
            Finding(
                i,
                "trapezoidal: the ramp down ends at a fifth of the cruise speed or slower",
                v1[-1] <= start + tol + EPS,
                float(v1[-1]),
                start,
                tol,
            )
        )
        for name, mask, sign in (("up", up, 1.0), ("down", down, -1.0)):
            dv = sign * np.diff(v1[mask])
            worst = float(-dv.min()) if len(dv) else 0.0
            out.append(
                Finding(
                    i,
                    f"trapezoidal: the ramp {name} monotone",
                    worst <= RAMP_TOL + EPS,
                    worst,
                    0.0,
                    RAMP_TOL,
                    f"largest step against the ramp over {int(mask.sum())} waypoints",
                )
            )
        return out

    def constant_acceleration(self, i: int, c: dict) -> list[Finding]:
        v = self.m[:, 3]
        steps = np.linalg.norm(np.diff(self.m[:, :3], axis=0), axis=1)
        # a segment run at constant acceleration from v_i to v_{i+1} takes 2 l / (v_i + v_{i+1})
        dt = 2.0 * steps / np.maximum(v[:-1] + v[1:], 2.0 * SPEED_FLOOR)
        t = np.concatenate([[0.0], np.cumsum(dt)])
        total = float(t[-1])
        out = []
        if total <= 0.0 or len(v) < 3:
            return [Finding(i, "constant_acceleration: a path to time", False, total, 0.0, 0.0, "no motion")]
        slope, intercept = np.polyfit(t, v, 1)
        rms = float(np.sqrt(np.mean((v - (slope * t + intercept)) ** 2)))
        mean = max(float(v.mean()), float(steps.sum() / total))
        tol = ACCEL_RMS * mean
        out.append(
            Finding(
                i,
                "constant_acceleration: speed against time a straight line (residual RMS)",
                rms <= tol + EPS,
                rms,
                0.0,
                tol,
                f"slope {slope:.4g} m/s^2 over {total:.3g} s",
            )
        )
        direction = c.get("direction")
        if direction is not None:
            ok = slope > 0.0 if direction == "faster" else slope < 0.0
            out.append(
                Finding(
                    i, f"constant_acceleration: the slope is {direction}", bool(ok), float(slope), 0.0, 0.0
                )
            )
        acc = c.get("acceleration")
        if acc is not None:
            tol_a = ACCEL_TOL * acc
            got = abs(slope) if direction is None else float(slope) * (1.0 if direction == "faster" else -1.0)
            out.append(
                Finding(
                    i,
                    "constant_acceleration: the acceleration",
                    abs(got - acc) <= tol_a + EPS,
                    got,
                    float(acc),
                    tol_a,
                )
            )
        else:  # an acceleration, never a constant speed
            change = abs(float(slope)) * total
            thr = float(c.get("intensity", 1.0)) * SPEED_CHANGE * mean
            out.append(
                Finding(
                    i,
                    "constant_acceleration: the speed changes (not a constant speed)",
                    change >= thr - EPS,
                    change,
                    thr,
                    0.0,
                    "fitted change over the path, m/s",
                )
            )
        return out

    def pattern(self, i: int, c: dict) -> list[Finding]:
        o, m = self.o[:, :3], self.m[:, :3]
        n = len(o)
        up = self.scene.up
        arc = arc_lengths(o)
        length = float(arc[-1])
        # docs/edits.md: "defaults scale with intensity": 0.02 m x I without an amplitude
        amplitude = float(c.get("amplitude") or PATTERN_AMPLITUDE * float(c.get("intensity", 1.0)))
        # the default (docs/edits.md): the path's length / 20 cm, at least 2 (not a whole number: the
        # mean over a period removes a pattern's own offset only over its own period)
        per = length / PATTERN_LENGTH
        periods = float(c["periods"]) if c.get("periods") else float(max(PATTERN_MIN_PERIODS, per))
        # across the direction of motion: the chord over about 2 cm of the original, its horizontal normal
        mean_step = length / max(n - 1, 1)
        half = max(1, math.floor(0.5 * SPACING_WINDOW / max(mean_step, 1e-12) + 0.5))
        tangent = o[np.minimum(np.arange(n) + half, n - 1)] - o[np.maximum(np.arange(n) - half, 0)]
        flat = tangent - np.outer(tangent @ up, up)
        normal = np.cross(up, flat)
        size = np.linalg.norm(normal, axis=1)
        ok = size > 1e-9
        normal[ok] /= size[ok][:, None]
        e = np.where(ok, ((m - o) * normal).sum(axis=1), 0.0)
        if self._other(i, POSITION_TYPES - {"pattern"}):
            # another change moves the path too: the offset's slow part (a mean over a period) is its
            window = length / periods
            e = e - np.array([e[np.abs(arc - s) <= 0.5 * window].mean() for s in arc])
        out = []
        big = np.flatnonzero(np.abs(e) >= PATTERN_SIGN_FLOOR * amplitude)
        changes = int(np.sum(np.diff(np.sign(e[big])) != 0)) if len(big) else 0
        # a sign change between every two whole half waves (a fraction of one at the end is in the blend)
        # of the path's horizontal part: where the path climbs steeply there is no horizontal across
        flat_length = float(np.linalg.norm(np.diff(o - np.outer(o @ up, up), axis=0), axis=1).sum())
        flat = min(1.0, flat_length / length) if length > 0.0 else 1.0
        need = math.floor(2.0 * periods * flat + 1e-9) - 1
        out.append(
            Finding(
                i,
                "pattern: the offset changes sides",
                changes >= need,
                float(changes),
                float(need),
                0.0,
                f"{periods:g} periods over {length:.3f} m",
            )
        )
        h = length / (2.0 * periods) + 2.0 * mean_step
        lo_s, hi_s = PATTERN_BLEND * length, (1.0 - PATTERN_BLEND) * length
        starts = np.flatnonzero((arc >= lo_s) & (arc + h <= hi_s))
        low = 1.0 - PATTERN_AMPLITUDE_TOL
        if len(starts):
            peaks = np.array([np.abs(e[(arc >= arc[j]) & (arc <= arc[j] + h)]).max() for j in starts])
            k = int(np.argmin(peaks))
            out.append(
                Finding(
                    i,
                    "pattern: the amplitude reached every half period",
                    peaks[k] >= low * amplitude - EPS,
                    float(peaks[k]),
                    amplitude,
                    PATTERN_AMPLITUDE_TOL * amplitude,
                    f"weakest window from {arc[starts[k]]:.3f} m, {h:.3f} m long",
                )
            )
        j = int(np.argmax(np.abs(e)))
        high = (1.0 + PATTERN_AMPLITUDE_TOL) * amplitude
        out.append(
            Finding(
                i,
                "pattern: no offset beyond the amplitude",
                abs(e[j]) <= high + EPS,
                float(abs(e[j])),
                amplitude,
                PATTERN_AMPLITUDE_TOL * amplitude,
                f"waypoint {j}",
            )
        )
        if self._other(i, POSITION_TYPES - {"pattern"}):  # the other change may move the ends
            out.append(_moved_too(i, "pattern: the ends blended in", POSITION_TOL))
            return out
        ends = float(max(abs(e[0]), abs(e[-1]), np.linalg.norm(m[-1] - o[-1])))
        out.append(
            Finding(
                i,
                "pattern: the ends blended in (no offset at the ends)",
                ends <= POSITION_TOL + EPS,
                ends,
                POSITION_TOL,
                0.0,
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
        moved = float(np.linalg.norm(p1[0] - self.o_true[0, :3]))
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
            allowed = KINK_TOL + 0.5 * KINK_SLOPE * self.w0[1:-1]  # per length: a corner passes, a spike not
            j = int(np.argmax(off - allowed))
            out.append(
                Finding(
                    None, "kinks: a waypoint's change off its neighbours'", off[j] <= allowed[j] + EPS,
                    float(off[j]), float(allowed[j]), 0.0, f"waypoint {j + 1}",
                )
            )  # fmt: skip
        if types and types <= SPEED_TYPES:
            shift = np.linalg.norm(p1 - p0, axis=1)
            out.append(_largest(None, "speed-only command: positions unchanged", shift, POSITION_TOL))
        if types and types <= POSITION_TYPES:
            v0, v1 = self.o[:, 3], self.m[:, 3]
            allowed = np.maximum(SPEED_TOL, SPEED_TOL_FRACTION * v0)
            err = np.abs(v1 - v0)
            alt = ~np.isnan(self.v_alt)  # an extension's junction when the goal is at rest: either reading
            err[alt] = np.minimum(err[alt], np.abs(v1[alt] - self.v_alt[alt]))
            j = int(np.argmax(err - allowed))
            out.append(
                Finding(
                    None,
                    "geometric-only command: speeds unchanged",
                    err[j] <= allowed[j] + EPS,
                    float(err[j]),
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
            elif kind in EDIT_RULES:  # issue #21
                findings += getattr(self, kind)(i, c)
            else:  # a type added after this checker: not judged here (listed by the caller)
                self.unchecked.append(str(kind))
        return findings + self.safety()


EDIT_RULES = (
    "extend",
    "stop",
    "section",
    "not_over",
    "bound",
    "turn_speed",
    "smooth_corners",
    "climb",
    "pattern",
)


def check(sample: dict[str, Any], original: Any, modified: Any, constraints: list) -> list[Finding]:
    """All findings for ``modified`` (``(N, 4)``) against ``original`` in the sample's scene."""
    return Checker(IndependentScene(sample), original, modified, constraints).run()


def failures(findings: list[Finding]) -> list[Finding]:
    return [f for f in findings if not f.passed]
