"""Scenes, paths and independent measures for the session tests (numpy and the primitives only).

The measures here restate what the observer measures (the mean distance of the nearest 20 cm, the
clearance along waypoints and between them) from the primitives' signed distances, so that a test can
check a session's verdicts against numbers it computed itself.
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

from gelato.demo import demo_sample
from gelato.scene import Scene, scene_from_dict
from gelato.session import Session

Array = NDArray[np.float64]

#: the observer's default safety margin (``ObserverConfig.margin_m``)
MARGIN_M = 0.01
#: the observer's nearest stretch (issue #20): the waypoints nearest a target that stand for this much of
#: the path it started from (``ObserverConfig.nearest_length_m``), m ...
NEAREST_LENGTH_M = 0.2
#: ... and at least this many (``ObserverConfig.nearest_waypoints``)
NEAREST_MIN = 3


def demo_session() -> Session:
    """A session on the built-in dinner table (40 waypoints, 8 objects)."""
    return Session.from_sample(demo_sample())


def copy_session(session: Session) -> Session:
    """An independent session with the same turns, current and redo stack (no solve)."""
    return Session.from_dict(session.to_dict())


def spacing(path: Array) -> Array:
    """``(N,)`` the length of path each waypoint stands for: half the chord between its two neighbours
    (the segment beside it at the ends). The observer takes the chord over about 2 cm of waypoints; on
    the paths here, whose waypoints lie 3-4 cm apart, that window holds one neighbour on each side."""
    p = path[:, :3]
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    assert seg.mean() > 0.0067, "restated for waypoints at least ~7 mm apart (a 2 cm window of ±1)"
    out = np.empty(len(p))
    out[1:-1] = 0.5 * np.linalg.norm(p[2:] - p[:-2], axis=1)
    out[0], out[-1] = seg[0], seg[-1]
    return out


def nearest_count(d: Array, along: Array) -> int:
    """How many of the waypoints nearest by ``d`` the observer averages over: the fewest whose spacing
    along the path ``along`` (the path a turn started from) adds up to ``NEAREST_LENGTH_M``, at least
    ``NEAREST_MIN`` (every one when the path is shorter)."""
    covered = np.cumsum(spacing(along)[np.argsort(d, kind="stable")])
    reached = np.flatnonzero(covered >= NEAREST_LENGTH_M - 1e-12)
    k = int(reached[0]) + 1 if len(reached) else len(d)
    return min(max(k, NEAREST_MIN), len(d))


def near(scene: Scene, target: str, path: Array, along: Array | None = None) -> float:
    """Mean signed distance (m) of the waypoints of ``path`` nearest the surface of ``target``, as many as
    stand for 20 cm of ``along`` (the path the turn started from; ``path`` itself when not given)."""
    d = scene.object(target).primitive.signed_distance(np.ascontiguousarray(path[:, :3]))
    k = nearest_count(d, path if along is None else along)
    return float(np.sort(d)[:k].mean())


def displacement(a: Array, b: Array) -> float:
    """Mean distance (m) between the waypoints of two paths of the same length."""
    return float(np.linalg.norm(a[:, :3] - b[:, :3], axis=1).mean())


def dense_points(path: Array, spacing_m: float = 0.002) -> Array:
    """The waypoints and points every ``spacing_m`` along each segment between them, ``(K, 3)``."""
    p = path[:, :3]
    out = [p]
    for a, b in itertools.pairwise(p):
        n = int(np.ceil(np.linalg.norm(b - a) / spacing_m))
        if n > 1:
            s = np.linspace(0.0, 1.0, n + 1)[1:-1, None]
            out.append(a + s * (b - a))
    return np.ascontiguousarray(np.vstack(out))


def clearance(scene: Scene, path: Array) -> float:
    """Smallest signed distance (m) of the path, between waypoints included, to any object."""
    return float(scene.signed_distances(dense_points(path)).min())


def snapshot(session: Session) -> tuple[object, ...]:
    """Everything a failed request must leave as it was."""
    return (
        len(session.turns),
        session.current,
        session.can_redo,
        session.to_dict()["redo"],
        session.trajectory.tobytes(),
        tuple(t.index for t in session.turns),
    )


def ball_scene() -> Scene:
    """A ball of 5 cm radius 15 cm beside a straight path, and a table far below it."""
    return scene_from_dict(
        {
            "objects": [
                {"name": "ball", "shape": "sphere", "position": [0.0, 0.15, 1.0], "radius": 0.05},
                {"name": "table", "shape": "cuboid", "position": [0.0, 0.0, 0.7], "size": [1.4, 0.8, 0.04]},
            ]
        }
    )


def straight_path(n: int = 30, speed_mps: float = 0.2) -> Array:
    """x from -0.5 to 0.5 at y = 0, z = 1.0, constant speed."""
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack([-0.5 + s, np.zeros(n), np.full(n, 1.0), np.full(n, speed_mps)])
