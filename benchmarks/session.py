"""Time of one session turn, from Enter to the updated path (goal <= 300 ms after warm-up).

Two cases: the built-in dinner table (N = 40 waypoints, M = 8 objects) and a 1,000-waypoint path over a
table carrying 19 objects of mixed primitives (spheres, cuboids, cylinders, cones, capsules, a finite
plane; M = 20). On each, a conversation of typical turns — closer, higher, more, too much, slow down near
the vase, farther, a bit more, stay above the table — is played ``--repeats`` times, each time in a fresh
session, after one warm-up conversation (numba kernels, caches). Every ``Session.apply`` is timed: the
words, the holds carried from earlier turns, the solve, the observer, the ``kept`` re-judging.

The baseline is one plain ``gelato.reshape`` of the turn's own constraints (as dicts: no parsing, no
holds) on the same path — the path the turn started from — timed right after the turn in the same run.

Run: python benchmarks/session.py [--repeats 5] [--n 1000] [--objects 20] [--skip-large]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from rich.console import Console
from rich.table import Table

import gelato
from gelato.demo import demo_sample, demo_trajectory
from gelato.scene import Scene, scene_from_dict
from gelato.session import Session

GOAL_S = 0.300
#: the conversation: one line per turn, as typed
CONVERSATION = (
    "move closer to the red bowl",
    "go higher",
    "more",
    "too much",
    "slow down near the vase",
    "move farther from the blue bowl",
    "a bit more",
    "stay above the table",
)


@dataclass
class Timings:
    """Seconds per turn of the conversation: the session's turn and the plain reshape beside it."""

    turn: dict[str, list[float]] = field(default_factory=dict)
    baseline: dict[str, list[float]] = field(default_factory=dict)
    failed: list[str] = field(default_factory=list)
    undid: list[str] = field(default_factory=list)

    def add(self, words: str, turn_s: float, baseline_s: float) -> None:
        self.turn.setdefault(words, []).append(turn_s)
        self.baseline.setdefault(words, []).append(baseline_s)

    def all(self, which: dict[str, list[float]]) -> np.ndarray:
        return np.array([t for times in which.values() for t in times])


def large_case(n_waypoints: int, n_objects: int, seed: int = 12) -> tuple[np.ndarray, Scene]:
    """A table and ``n_objects - 1`` objects of mixed primitives on it; the demo's curve, resampled."""
    rng = np.random.default_rng(seed)
    top = 0.75
    objects: list[dict[str, object]] = [
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.3, top - 0.02], "size": [1.5, 1.0, 0.04]},
        {
            "name": "red bowl",
            "shape": "cylinder",
            "position": [0.12, 0.22, top + 0.03],
            "radius": 0.08,
            "height": 0.06,
        },
        {
            "name": "blue bowl",
            "shape": "cylinder",
            "position": [-0.28, 0.45, top + 0.03],
            "radius": 0.08,
            "height": 0.06,
        },
        {
            "name": "vase",
            "shape": "cylinder",
            "position": [0.0, 0.58, top + 0.125],
            "radius": 0.05,
            "height": 0.25,
        },
    ]
    kinds = [
        ("ball", "sphere"),
        ("box", "cuboid"),
        ("cup", "cylinder"),
        ("cone", "cone"),
        ("bottle", "capsule"),
        ("mat", "plane"),
    ]
    colours = ("green", "yellow", "white", "black", "orange", "purple", "grey", "pink", "brown")
    taken = [np.array([0.12, 0.22]), np.array([-0.28, 0.45]), np.array([0.0, 0.58])]  # the bowls, the vase
    i = 0
    while len(objects) < n_objects:
        xy = np.array([rng.uniform(-0.65, 0.65), rng.uniform(-0.15, 0.75)])
        if any(np.linalg.norm(xy - t) < 0.14 for t in taken):
            continue
        taken.append(xy)
        category, shape = kinds[i % len(kinds)]
        name = f"{colours[(i // len(kinds)) % len(colours)]} {category}"
        i += 1
        size = float(rng.uniform(0.03, 0.05))
        o: dict[str, object] = {"name": name, "shape": shape}
        if shape == "sphere":
            o.update(position=[*xy, top + size], radius=size)
        elif shape == "cuboid":
            o.update(position=[*xy, top + size], size=[2 * size, 1.5 * size, 2 * size])
        elif shape == "plane":
            o.update(position=[*xy, top + 0.002], size=[0.12, 0.09])
        elif shape == "capsule":  # lying on its side
            o.update(
                position=[*xy, top + size],
                radius=size,
                height=0.12,
                quaternion_xyzw=[0.0, 0.70710678, 0.0, 0.70710678],
            )
        else:
            o.update(position=[*xy, top + 1.5 * size], radius=size, height=3 * size)
        objects.append(o)
    return demo_trajectory(n_waypoints).waypoints.copy(), scene_from_dict({"objects": objects})


def play(session: Session, timings: Timings | None) -> None:
    """The conversation on ``session``; each turn timed beside a plain reshape when ``timings``."""
    for words in CONVERSATION:
        start = session.trajectory
        t0 = time.perf_counter()
        turn = session.apply(words)
        turn_s = time.perf_counter() - t0
        if timings is None:
            continue
        if not turn.success:
            timings.failed.append(words)
        if turn.undoes:
            timings.undid.append(f"{words!r} undoes {list(turn.undoes)}")
        own = [dict(c) for c in turn.own_constraints]
        t0 = time.perf_counter()
        gelato.reshape(start, session.scene, own)
        timings.add(words, turn_s, time.perf_counter() - t0)


def run(make: Callable[[], Session], repeats: int) -> Timings:
    play(make(), None)  # warm-up: kernels, caches
    timings = Timings()
    for _ in range(repeats):
        play(make(), timings)
    return timings


def report(console: Console, title: str, timings: Timings) -> tuple[float, float]:
    table = Table(title=title, caption="apply: Session.apply; reshape: one gelato.reshape (baseline)")
    for name in ("turn", "apply median ms", "apply p95 ms", "reshape median ms", "reshape p95 ms", "ratio"):
        table.add_column(name, justify="left" if name == "turn" else "right")
    for words in CONVERSATION:
        t, b = np.array(timings.turn[words]), np.array(timings.baseline[words])
        table.add_row(
            words,
            f"{1e3 * np.median(t):.1f}",
            f"{1e3 * np.percentile(t, 95):.1f}",
            f"{1e3 * np.median(b):.1f}",
            f"{1e3 * np.percentile(b, 95):.1f}",
            f"{np.median(t) / np.median(b):.2f}x",
        )
    t, b = timings.all(timings.turn), timings.all(timings.baseline)
    median, p95 = float(np.median(t)), float(np.percentile(t, 95))
    table.add_section()
    table.add_row(
        f"all {len(t)} turns",
        f"{1e3 * median:.1f}",
        f"{1e3 * p95:.1f}",
        f"{1e3 * np.median(b):.1f}",
        f"{1e3 * np.percentile(b, 95):.1f}",
        f"{median / np.median(b):.2f}x",
    )
    console.print(table)
    verdict = "met" if p95 <= GOAL_S else ("met at the median only" if median <= GOAL_S else "MISSED")
    console.print(
        f"goal: a turn <= {1e3 * GOAL_S:.0f} ms -> {verdict} (median {1e3 * median:.0f} ms, "
        f"p95 {1e3 * p95:.0f} ms, slowest {1e3 * t.max():.0f} ms); p95 / baseline p95 "
        f"{p95 / np.percentile(b, 95):.2f}x"
    )
    if timings.failed:
        console.print(f"turns not done: {sorted(set(timings.failed))}")
    if timings.undid:
        console.print(f"turns that undid an earlier one: {sorted(set(timings.undid))}")
    return median, p95


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="conversations timed per case")
    parser.add_argument("--n", type=int, default=1000, help="waypoints of the large case")
    parser.add_argument("--objects", type=int, default=20, help="objects of the large case, table included")
    parser.add_argument("--skip-large", action="store_true")
    args = parser.parse_args()
    console = Console()
    if not console.is_terminal:  # a pipe or a file: wide enough for one line per row
        console = Console(width=120)
    demo = demo_sample()
    timings = run(lambda: Session.from_sample(demo), args.repeats)
    report(console, f"dinner table: N = {len(demo.trajectory)}, M = {len(demo.scene)}", timings)
    if not args.skip_large:
        path, scene = large_case(args.n, args.objects)
        timings = run(lambda: Session(path, scene), args.repeats)
        report(console, f"large: N = {len(path)}, M = {len(scene)}", timings)


if __name__ == "__main__":
    main()
