"""Tabletop scenes for the whole-arm benchmark: a Panda at a table's edge, tall objects, TCP paths among them.

:func:`tabletop_scenes` draws ``n`` full gelato samples (``shared/contracts.md``: ``objects``,
``trajectory`` rows ``[x, y, z, v]``, ``instruction``, ``robot``, ``axes``) from a seeded numpy
``default_rng``; every other one is ``"low"`` (index 0, 2, ...), the rest ``"high"`` (the sample's
``kind``).

The frame: the table top is ``z = 0``; the Panda's base is the origin, unrotated, facing +x, on a stand
flush with the table top just behind its near edge (``TABLE_GAP_M`` from the base's link0 mesh, whose
front reaches x = 0.072 m). The robot does not stand *on* the table, so that ``panda_link0`` is not in
contact with the table at every configuration (a checker without a "supporting surface" exemption would
flag every motion); everything else is as if it did. The direction words are the robot's: front +x,
right -y, up +z.

Objects (3 to 6, at least two of them bottles) stand on the table 0.35-0.7 m from the base within ±55°
of +x, at least ``MIN_GAP_M`` apart (footprint to footprint), mostly less than the 0.2 m of the Franka
hand: bottles (cylinders 0.2-0.3 m tall, radius 0.03-0.045), cups (short cylinders), boxes (cuboids,
turned about z), a cone (upright, apex up) and a capsule lying on the table.

Paths: 30-60 waypoints, the TCP 0.3-0.75 m from the base horizontally (in the Panda's reach, gripper
pointing down), at a constant speed.

* ``high``: the TCP 0.25-0.40 m above the table and at least 6 cm above the tallest object, a curve
  across the workspace passing over an object.
* ``low``: the TCP 0.04-0.12 m above the table, either through the gap between two neighbouring
  objects (radially, from near the base outwards, or back) or sweeping sideways through the group;
  pushed away from every object's footprint to a drawn clearance of 3-6 cm and smoothed, so the TCP
  keeps at least ``TCP_CLEARANCE_M`` (2 cm) from every object (checked with the scene's exact signed
  distances) while the hand (0.2 m across) or the wrist may well meet a neighbouring bottle.

Every path starts where a robot could be: its first waypoint ``START_ROOM_M`` (0.1 m, half the hand's
width) horizontally from every object's footprint (a start inside a bottle is no request anyone can
make; the fixed start could not be repaired).

Instructions: one of :data:`INSTRUCTIONS`, its ``<object>`` the object nearest the path.

API::

    scenes = tabletop_scenes(n=40, seed=0)      # list of sample dicts
    low_only(scenes), high_only(scenes)         # the "low" / "high" ones
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

__all__ = [
    "INSTRUCTIONS",
    "START_ROOM_M",
    "TCP_CLEARANCE_M",
    "high_only",
    "low_only",
    "tabletop_scenes",
]

#: the smallest distance of the TCP to any object (the table included) on every path
TCP_CLEARANCE_M = 0.02
#: the robot is where a path starts: the first waypoint leaves room for the Franka hand (half of its
#: 0.2 m across, horizontally from every object's footprint), as a real start would
START_ROOM_M = 0.10
#: the table: its top at z = 0, its near edge this far in front of the base's link0 (front at x = 0.072)
LINK0_FRONT_M = 0.072
TABLE_GAP_M = 0.03
TABLE_SIZE_M = (1.0, 1.4, 0.04)
#: objects' footprints at least this far apart
MIN_GAP_M = 0.08
#: the reach band of the TCP (horizontal distance from the base)
REACH_M = (0.30, 0.75)
OBJECT_RADIUS_M = (0.35, 0.70)
OBJECT_ANGLE_RAD = math.radians(55.0)
HIGH_Z_M = (0.25, 0.40)
LOW_Z_M = (0.04, 0.12)
ROBOT = {"model": "panda", "base_position": [0.0, 0.0, 0.0], "base_quaternion_xyzw": [0.0, 0.0, 0.0, 1.0]}
AXES = {"right": [0.0, -1.0, 0.0], "front": [1.0, 0.0, 0.0], "up": [0.0, 0.0, 1.0]}

INSTRUCTIONS = (
    "move closer to the {object}",
    "stay farther from the {object}",
    "go higher",
    "slow down near the {object}",
    "move a bit to the left",
)

_COLOURS = ("red", "green", "blue", "white", "yellow", "black", "orange", "brown")


def _yaw_quaternion(yaw: float) -> list[float]:
    return [0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)]


def _lying_quaternion(yaw: float) -> list[float]:
    """A turn of 90 deg about x (local z lies along -y), then ``yaw`` about the world z."""
    c, s = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    h = math.sqrt(0.5)
    # q_yaw * q_x(90): (0, 0, s, c) * (h, 0, 0, h)
    return [c * h, s * h, s * h, c * h]


class _Footprint:
    """An object's outline on the table (its shadow from above): the TCP keeps away from it horizontally,
    which keeps it at least as far away in 3-D."""

    def __init__(self, kind: str, centre: np.ndarray, a: float, b: float = 0.0, yaw: float = 0.0) -> None:
        self.kind, self.centre, self.a, self.b, self.yaw = kind, centre, a, b, yaw

    def radius(self) -> float:
        """The circle about the centre that holds the footprint."""
        return self.a if self.kind == "disc" else float(math.hypot(self.a, self.b))

    def distance(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(M,)`` signed 2-D distance of the points ``(M, 2)`` to the outline and ``(M, 2)`` unit directions
        away from it."""
        d = xy - self.centre
        if self.kind == "disc":
            r = np.linalg.norm(d, axis=1)
            u = d / np.maximum(r, 1e-12)[:, None]
            return r - self.a, u
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        local = d @ np.array([[c, -s], [s, c]])  # world -> local (rotate by -yaw)
        if self.kind == "stadium":  # a segment of half length a along local x, radius b
            nearest = np.column_stack([np.clip(local[:, 0], -self.a, self.a), np.zeros(len(local))])
            v = local - nearest
            r = np.linalg.norm(v, axis=1)
            u = v / np.maximum(r, 1e-12)[:, None]
            dist = r - self.b
        else:  # a rectangle of half sizes a, b
            q = np.abs(local) - np.array([self.a, self.b])
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
            inside = np.minimum(q.max(axis=1), 0.0)
            dist = outside + inside
            grad = np.where(q > 0, q, 0.0) * np.sign(local)
            on_inside = outside == 0
            if on_inside.any():
                axis = np.argmax(q[on_inside], axis=1)
                g = np.zeros((int(on_inside.sum()), 2))
                g[np.arange(len(g)), axis] = np.sign(local[on_inside][np.arange(len(g)), axis])
                grad[on_inside] = g
            u = grad / np.maximum(np.linalg.norm(grad, axis=1), 1e-12)[:, None]
        return dist, u @ np.array([[c, s], [-s, c]])  # local -> world


def _draw_object(rng: np.random.Generator, kind: str, xy: np.ndarray, name: str) -> dict:
    x, y = float(xy[0]), float(xy[1])
    colour = name.split()[0]
    if kind in ("bottle", "cup"):
        r = rng.uniform(0.03, 0.045) if kind == "bottle" else rng.uniform(0.035, 0.045)
        h = rng.uniform(0.2, 0.3) if kind == "bottle" else rng.uniform(0.08, 0.12)
        obj = {"shape": "cylinder", "position": [x, y, h / 2], "radius": r, "height": h}
    elif kind == "box":
        size = [rng.uniform(0.06, 0.12), rng.uniform(0.06, 0.12), rng.uniform(0.1, 0.25)]
        yaw = rng.uniform(-math.pi / 2, math.pi / 2)
        obj = {"shape": "cuboid", "position": [x, y, size[2] / 2], "size": size}
        obj["quaternion_xyzw"] = _yaw_quaternion(yaw)
    elif kind == "cone":
        r, h = rng.uniform(0.04, 0.06), rng.uniform(0.12, 0.2)
        obj = {"shape": "cone", "position": [x, y, h / 2], "radius": r, "height": h}
    elif kind == "capsule":
        r, h = rng.uniform(0.025, 0.035), rng.uniform(0.12, 0.2)
        yaw = rng.uniform(-math.pi / 2, math.pi / 2)
        obj = {"shape": "capsule", "position": [x, y, r], "radius": r, "height": h}
        obj["quaternion_xyzw"] = _lying_quaternion(yaw)
    else:
        raise ValueError(kind)
    category = {"bottle": "bottle", "cup": "cup", "box": "box", "cone": "cone", "capsule": "toy"}[kind]
    obj = {"name": name, **obj, "attributes": {"color": colour, "category": category}}
    return _rounded(obj)


def _rounded(obj: dict) -> dict:
    out = {}
    for k, v in obj.items():
        if isinstance(v, float):
            out[k] = round(v, 4)
        elif isinstance(v, list):
            out[k] = [round(float(x), 8 if k == "quaternion_xyzw" else 4) for x in v]
        else:
            out[k] = v
    return out


def _footprint_of(obj: dict) -> _Footprint:
    """The footprint of a rounded object dict (so the path keeps away from what is written)."""
    xy = np.array(obj["position"][:2], dtype=float)
    q = obj.get("quaternion_xyzw", [0.0, 0.0, 0.0, 1.0])
    if obj["shape"] in ("cylinder", "cone"):
        return _Footprint("disc", xy, obj["radius"])
    if obj["shape"] == "cuboid":
        yaw = 2.0 * math.atan2(q[2], q[3])
        return _Footprint("rect", xy, obj["size"][0] / 2, obj["size"][1] / 2, yaw)
    # a lying capsule: its world axis is R e_z; its horizontal direction gives the stadium's yaw
    x, y, z, w = q
    axis = np.array([2 * (x * z + w * y), 2 * (y * z - w * x)])
    return _Footprint("stadium", xy, obj["height"] / 2, obj["radius"], math.atan2(axis[1], axis[0]))


def _table() -> dict:
    lx, ly, lz = TABLE_SIZE_M
    near = LINK0_FRONT_M + TABLE_GAP_M
    return {
        "name": "table",
        "shape": "cuboid",
        "position": [round(near + lx / 2, 4), 0.0, -lz / 2],
        "size": [lx, ly, lz],
        "attributes": {"color": "brown", "category": "table"},
    }


def _draw_objects(rng: np.random.Generator) -> tuple[list[dict], list[_Footprint]]:
    n = int(rng.integers(3, 7))
    kinds = [
        "bottle",
        "bottle",
        *rng.choice(["bottle", "cup", "box", "cone", "capsule"], size=n - 2).tolist(),
    ]
    rng.shuffle(kinds)
    colours = list(rng.permutation(_COLOURS))
    objects: list[dict] = []
    feet: list[_Footprint] = []
    used: set[str] = set()
    for kind in kinds:
        for _ in range(200):
            r = rng.uniform(*OBJECT_RADIUS_M)
            a = rng.uniform(-OBJECT_ANGLE_RAD, OBJECT_ANGLE_RAD)
            xy = np.array([r * math.cos(a), r * math.sin(a)])
            colour = colours[len(objects) % len(colours)]
            name = f"{colour} {kind if kind != 'capsule' else 'toy rocket'}"
            if name in used:
                continue
            obj = _draw_object(rng, kind, xy, name)
            foot = _footprint_of(obj)
            if all(
                np.linalg.norm(foot.centre - f.centre) - foot.radius() - f.radius() >= MIN_GAP_M for f in feet
            ):
                objects.append(obj)
                feet.append(foot)
                used.add(name)
                break
    return objects, feet


def _bezier(s: np.ndarray, a: np.ndarray, c: np.ndarray, b: np.ndarray) -> np.ndarray:
    s = s[:, None]
    return (1 - s) ** 2 * a + 2 * (1 - s) * s * c + s**2 * b


def _polar(r: float, angle: float) -> np.ndarray:
    return np.array([r * math.cos(angle), r * math.sin(angle)])


def _resample(xy: np.ndarray, n: int) -> np.ndarray:
    seg = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    u = np.linspace(0.0, arc[-1], n)
    return np.column_stack([np.interp(u, arc, xy[:, 0]), np.interp(u, arc, xy[:, 1])])


def _clamp_reach(xy: np.ndarray) -> np.ndarray:
    r = np.linalg.norm(xy, axis=1)
    return xy * (np.clip(r, *REACH_M) / np.maximum(r, 1e-12))[:, None]


def _push(xy: np.ndarray, feet: list[_Footprint], clearance: float, iterations: int = 80) -> np.ndarray:
    """Move the points away from every footprint to ``clearance``, smoothing in between; ends fixed."""
    xy = xy.copy()
    for it in range(iterations):
        for f in feet:
            d, u = f.distance(xy)
            short = d < clearance
            xy[short] += (clearance - d[short])[:, None] * u[short]
        xy = _clamp_reach(xy)
        if it < iterations - 10:  # smooth, then let the last passes only push
            xy[1:-1] += 0.25 * (xy[:-2] + xy[2:] - 2 * xy[1:-1])
    return xy


def _low_path(rng: np.random.Generator, feet: list[_Footprint], n: int) -> np.ndarray | None:
    if rng.random() < 0.5 and len(feet) >= 2:  # through the gap between two neighbours, radially
        angles = np.array([math.atan2(f.centre[1], f.centre[0]) for f in feet])
        order = np.argsort(angles)
        k = int(rng.integers(len(order) - 1))
        fa, fb = feet[order[k]], feet[order[k + 1]]
        gap = 0.5 * (fa.centre + fb.centre)
        angle = math.atan2(gap[1], gap[0])
        start = _polar(rng.uniform(0.30, 0.34), angle + rng.uniform(-0.25, 0.25))
        end = _polar(rng.uniform(0.70, 0.75), angle + rng.uniform(-0.25, 0.25))
        if rng.random() < 0.5:
            start, end = end, start
        via = gap
    else:  # sideways through the group
        f = feet[int(rng.integers(len(feet)))]
        r = float(np.linalg.norm(f.centre)) + rng.choice([-1.0, 1.0]) * (f.radius() + rng.uniform(0.03, 0.07))
        r = float(np.clip(r, 0.33, 0.72))
        a0 = rng.uniform(-1.0, -0.5)
        a1 = rng.uniform(0.5, 1.0)
        if rng.random() < 0.5:
            a0, a1 = a1, a0
        start, end = _polar(r + rng.uniform(-0.03, 0.03), a0), _polar(r + rng.uniform(-0.03, 0.03), a1)
        via = _polar(r, 0.5 * (a0 + a1))
    control = 2 * via - 0.5 * (start + end)
    xy = _bezier(np.linspace(0.0, 1.0, 4 * n), start, control, end)
    clearance = rng.uniform(0.03, 0.06)
    for f in feet:  # ends pushed out first, then everything
        for i in (0, len(xy) - 1):
            d, u = f.distance(xy[i : i + 1])
            if d[0] < clearance:
                xy[i] += (clearance - d[0]) * u[0]
    xy = _push(xy, feet, clearance)
    xy = _resample(xy, n)
    xy = _push(xy, feet, clearance, iterations=12)
    z0, z1 = rng.uniform(*LOW_Z_M, size=2)
    s = np.linspace(0.0, 1.0, n)
    z = z0 + (z1 - z0) * s + rng.uniform(-0.02, 0.02) * np.sin(np.pi * s)
    return np.column_stack([xy, np.clip(z, *LOW_Z_M)])


def _high_path(rng: np.random.Generator, objects: list[dict], feet: list[_Footprint], n: int) -> np.ndarray:
    tallest = max(o["position"][2] + _half_height(o) for o in objects)
    lo = max(HIGH_Z_M[0], tallest + 0.06)
    z0, z1 = rng.uniform(lo, HIGH_Z_M[1], size=2)
    a0, a1 = rng.uniform(-1.0, -0.3), rng.uniform(0.3, 1.0)
    if rng.random() < 0.5:
        a0, a1 = a1, a0
    start, end = _polar(rng.uniform(0.35, 0.7), a0), _polar(rng.uniform(0.35, 0.7), a1)
    over = feet[int(rng.integers(len(feet)))].centre
    control = 2 * over - 0.5 * (start + end)
    xy = _clamp_reach(_bezier(np.linspace(0.0, 1.0, 4 * n), start, control, end))
    xy = _resample(xy, n)
    s = np.linspace(0.0, 1.0, n)
    z = z0 + (z1 - z0) * s
    return np.column_stack([xy, z])


def _half_height(obj: dict) -> float:
    if obj["shape"] == "cuboid":
        return obj["size"][2] / 2
    if obj["shape"] == "capsule":
        return obj["radius"]
    return obj["height"] / 2


def _signed_distances(objects: list[dict], points: np.ndarray) -> np.ndarray:
    from gelato.scene import scene_from_dict

    return scene_from_dict({"objects": objects}).signed_distances(points)


def _instruction(rng: np.random.Generator, objects: list[dict], sd: np.ndarray) -> tuple[str, str | None]:
    template = INSTRUCTIONS[int(rng.integers(len(INSTRUCTIONS)))]
    if "{object}" not in template:
        return template, None
    names = [o["name"] for o in objects]
    nearest = names[int(np.argmin(sd[:, 1:].min(axis=0))) + 1]  # column 0 is the table
    return template.format(object=nearest), nearest


def _scene(rng: np.random.Generator, index: int, kind: str) -> dict[str, Any]:
    for _ in range(100):
        objects, feet = _draw_objects(rng)
        if len(objects) < 3:
            continue
        n = int(rng.integers(30, 61))
        for _ in range(20):
            path = _low_path(rng, feet, n) if kind == "low" else _high_path(rng, objects, feet, n)
            if path is None:
                continue
            path = np.round(path, 4)
            everything = [_table(), *objects]
            sd = _signed_distances(everything, path)
            reach = np.linalg.norm(path[:, :2], axis=1)
            room = min(float(f.distance(path[:1, :2])[0][0]) for f in feet)
            if (
                sd.min() < TCP_CLEARANCE_M
                or room < START_ROOM_M
                or reach.min() < REACH_M[0] - 1e-3
                or reach.max() > REACH_M[1] + 1e-3
            ):
                continue
            speed = round(float(rng.uniform(0.08, 0.2)), 3)
            instruction, target = _instruction(rng, everything, sd)
            return {
                "id": f"tabletop-{index:03d}-{kind}",
                "kind": kind,
                "objects": everything,
                "trajectory": [[*map(float, p), speed] for p in path],
                "instruction": instruction,
                "target": target,
                "robot": dict(ROBOT),
                "axes": dict(AXES),
            }
    raise RuntimeError(f"no {kind} scene found for index {index}")


def tabletop_scenes(n: int = 40, seed: int = 0) -> list[dict[str, Any]]:
    """``n`` tabletop samples (index 0, 2, ... ``"low"``, the others ``"high"``), drawn from ``seed``."""
    rng = np.random.default_rng(seed)
    return [_scene(rng, i, "low" if i % 2 == 0 else "high") for i in range(n)]


def low_only(scenes: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The scenes whose path weaves low among the objects."""
    return [s for s in scenes if s.get("kind") == "low"]


def high_only(scenes: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The scenes whose path passes high above the objects."""
    return [s for s in scenes if s.get("kind") == "high"]
