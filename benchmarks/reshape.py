"""Benchmark: one optimiser run (Algorithm 1, J = 300) of the compiled engine vs a per-waypoint reference.

Usage::

    python benchmarks/reshape.py            # the table of docs/engine.md
    python benchmarks/reshape.py --quick    # a smaller grid

The timed engine runs all J iterations (``tolerance=0``) like the reference; the last two columns are the
engine with its default configuration, which stops once no waypoint moves more than the tolerance.

The reference (:func:`reference_solve`) is a straightforward transcription of Algorithm 1 in
Python/numpy: for every iteration, for every waypoint, it asks the scene for the closest points of all
objects (one batched numpy/compiled call per waypoint) and adds up the force terms with numpy. It
implements exactly the engine's semantics, so the benchmark first checks that both give the same path,
then times both in the same run and prints the ratio. For the large cases the reference runs fewer
iterations and its time is scaled to J (it has no early stop and the same cost per iteration).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from typing import Any

import numpy as np
from _timing import median_time

from gelato.engine import EngineConfig, FieldSet, build_fields, solve
from gelato.engine import kernels as K
from gelato.geometry import Cuboid, Cylinder, Pose, Sphere
from gelato.scene import Scene, SceneObject
from gelato.trajectory import Trajectory

# -- the reference implementation ---------------------------------------------------------------------


def _falloff(d: float, r: float, b: float) -> float:
    if d <= r:
        return 1.0
    if b <= 0.0 or d >= r + b:
        return 0.0
    x = (d - r) / b
    return 1.0 - x * x * (3.0 - 2.0 * x)


class _Geometry:
    """Normals and signed distances of one point to every object, through the public primitives."""

    def __init__(self, fields: FieldSet) -> None:
        self.scene = fields.scene
        self.point_based = fields.point_based
        self.centres = np.array([o.position for o in self.scene.objects]).reshape(-1, 3)

    def query(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(M, 3)`` normals and ``(M,)`` signed distances of ``p (3,)``."""
        if self.point_based:
            diff = p[None, :] - self.centres
            d = np.linalg.norm(diff, axis=1)
            n = np.where(d[:, None] > 0, diff / np.where(d > 0, d, 1.0)[:, None], [1.0, 0.0, 0.0])
            return n, d
        q = self.scene.query(p[None, :])
        return q.normals[0], q.signed_distances[0]

    def gap(self, m: int, p: np.ndarray, u: np.ndarray, footprint: float) -> tuple[bool, float]:
        """Height of ``p`` along ``u`` over object ``m``'s surface (sphere tracing from above)."""
        t = self.centres[m]
        h0 = float((p - t) @ u)
        lateral = (p - t) - h0 * u
        if self.point_based:
            return bool(np.linalg.norm(lateral) <= footprint), h0
        prim = self.scene.objects[m].primitive
        radius = prim.bounding_radius()
        if not np.isfinite(radius):
            n, sd = self.query(p)
            facing = float(n[m] @ u)
            return (True, float(sd[m]) / facing) if facing >= 1e-6 else (False, 0.0)
        if np.linalg.norm(lateral) > radius:
            return False, 0.0
        top = radius + 1e-3
        s = t + lateral + top * u
        tau = 0.0
        for _ in range(64):
            sd = float(prim.signed_distance((s - tau * u)[None, :])[0])
            if sd < 1e-5:
                return True, h0 - (top - tau)
            tau += sd
            if tau > 2.0 * top:
                return False, 0.0
        return False, 0.0


def reference_solve(trajectory: Trajectory, fields: FieldSet, cfg: EngineConfig) -> np.ndarray:
    """Algorithm 1, one waypoint at a time, with the engine's fields; returns the ``(N, 4)`` waypoints.

    No safety repair, no early stop unless ``cfg.tolerance > 0``: the optimiser loop alone.
    """
    w0 = np.array(trajectory.waypoints, dtype=float)
    p0 = w0[:, :3]
    n = len(w0)
    geo = _Geometry(fields)
    rows = [f.row() for f in fields.fields]
    kinds = [f.kind_code for f in fields.fields]
    targets = [f.target_index for f in fields.fields]
    rest = np.linalg.norm(np.diff(p0, axis=0), axis=1)
    c0 = np.linalg.norm(0.5 * (p0[2:] - 2 * p0[1:-1] + p0[:-2]), axis=1)
    locality = np.zeros((len(rows), n))
    arc = np.concatenate([[0.0], np.cumsum(rest)])
    for f, (kind, m, row) in enumerate(zip(kinds, targets, rows, strict=True)):
        if kind not in (K.KIND_CARTESIAN, K.KIND_CLOSER):
            continue
        ramp = row[K.COL_RAMP] * arc[-1] if kind == K.KIND_CARTESIAN else 0.0
        for i in range(n):
            if m < 0:
                weight = 1.0
            else:
                _, sd = geo.query(p0[i])
                weight = _falloff(sd[m], row[K.COL_RANGE], row[K.COL_BLEND])
            if ramp > 0:  # fade in from the fixed start (and the fixed goal)
                weight *= _falloff(ramp - arc[i], 0.0, ramp)
                if cfg.goal == "fixed":
                    weight *= _falloff(ramp - (arc[-1] - arc[i]), 0.0, ramp)
            locality[f, i] = weight
    w = w0.copy()
    last = n - 1 if cfg.goal == "fixed" else n
    rep = np.array(fields.repulsion_range_m)
    for _ in range(cfg.iterations):
        p = w[:, :3].copy()
        forces = np.zeros((n, 3))
        target_speed = w0[:, 3].copy()
        for i in range(n):
            f_wp = np.zeros(3)
            if i + 1 < n:  # f_i = k (|d_i| - |d_i^0|) d_i / |d_i|, F_i = f_i - f_{i-1}
                d = p[i + 1] - p[i]
                if np.linalg.norm(d) > 0:
                    f_wp += cfg.k * (np.linalg.norm(d) - rest[i]) * d / np.linalg.norm(d)
            if i > 0:
                d = p[i] - p[i - 1]
                if np.linalg.norm(d) > 0:
                    f_wp -= cfg.k * (np.linalg.norm(d) - rest[i - 1]) * d / np.linalg.norm(d)
            f_ang = np.zeros(3)
            if 0 < i < n - 1:  # c_{i-1} acts on waypoint i
                c = 0.5 * (p[i + 1] - p[i]) - 0.5 * (p[i] - p[i - 1])
                if np.linalg.norm(c) > 0:
                    f_ang = cfg.k_ang * (np.linalg.norm(c) - c0[i - 1]) * c / np.linalg.norm(c)
            f_self = cfg.k_self * (p0[i] - p[i])
            f_ext = np.zeros(3)
            logv = 0.0
            normals, sds = geo.query(p[i])
            for m in range(len(rep)):
                if sds[m] < rep[m]:
                    f_ext += cfg.k_obstacle * (rep[m] - sds[m]) * normals[m]
            for f, (kind, m, row) in enumerate(zip(kinds, targets, rows, strict=True)):
                g, u = row[K.COL_GAIN], row[K.COL_UX : K.COL_UX + 3]
                if kind == K.KIND_CARTESIAN:
                    a = row[K.COL_AMOUNT] * locality[f, i]
                    if locality[f, i] != 0.0:
                        f_ext += (cfg.k_self * a + g * (a - (p[i] - p0[i]) @ u)) * u
                    continue
                if m < 0:
                    logv += row[K.COL_EXPONENT] * row[K.COL_LOG_FACTOR]
                    continue
                goal, sd, nrm = row[K.COL_GOAL], sds[m], normals[m]
                if kind in (K.KIND_ABOVE, K.KIND_BELOW):
                    if sd > goal + (row[K.COL_RANGE] if fields.point_based else 0.0):
                        continue
                    hit, gap = geo.gap(m, p[i], u, row[K.COL_RANGE])
                    if hit and gap < goal:
                        f_ext += g * (goal - gap) * u
                elif kind == K.KIND_CLOSER:  # weight from the initial path
                    f_ext += -g * locality[f, i] * (sd - goal) * nrm
                elif kind == K.KIND_FARTHER:
                    if sd < goal:
                        f_ext += g * (goal - sd) * nrm
                else:
                    logv += (
                        row[K.COL_EXPONENT]
                        * _falloff(sd, row[K.COL_RANGE], row[K.COL_BLEND])
                        * row[K.COL_LOG_FACTOR]
                    )
            forces[i] = f_wp + f_ang + f_ext + f_self
            if logv != 0.0:
                target_speed[i] = w0[i, 3] * np.exp(logv)
        steps = cfg.eta * forces
        norms = np.linalg.norm(steps, axis=1)
        too_long = norms > cfg.max_step_m
        steps[too_long] *= (cfg.max_step_m / norms[too_long])[:, None]
        steps[0] = 0.0
        steps[last:] = 0.0
        dv = cfg.eta * cfg.k_speed * (target_speed - w[:, 3])
        w[:, :3] += steps
        w[:, 3] += dv
        if max(np.abs(steps).max(), np.abs(dv).max()) < cfg.tolerance:
            break
    # the speed channel ends at its fixed point on the final path
    for i in range(n):
        logv = 0.0
        normals, sds = geo.query(w[i, :3])
        for row, kind, m in zip(rows, kinds, targets, strict=True):
            if kind == K.KIND_SPEED:
                weight = 1.0 if m < 0 else _falloff(sds[m], row[K.COL_RANGE], row[K.COL_BLEND])
                logv += row[K.COL_EXPONENT] * weight * row[K.COL_LOG_FACTOR]
        w[i, 3] = w0[i, 3] * np.exp(logv) if logv != 0.0 else w0[i, 3]
    return w


# -- the benchmark scenes ---------------------------------------------------------------------------


def bench_scene(n_objects: int, seed: int = 0) -> Scene:
    """A 1.2 x 0.8 m table and ``n_objects - 1`` small objects on and around it."""
    rng = np.random.default_rng(seed)
    objects = [SceneObject("table", Cuboid.from_center_size([0.0, 0.2, 0.72], [1.2, 0.8, 0.04]))]
    for k in range(n_objects - 1):
        centre = rng.uniform([-0.8, -0.3, 0.78], [0.8, 0.7, 1.1])
        kind = k % 3
        if kind == 0:
            prim: Any = Cylinder(radius=0.04, height=0.1, pose=Pose(position=centre))
        elif kind == 1:
            prim = Sphere(radius=0.04, pose=Pose(position=centre))
        else:
            prim = Cuboid.from_center_size(centre, [0.08, 0.06, 0.1], [0.0, 0.0, 0.3826834, 0.9238795])
        objects.append(SceneObject(f"object {k}", prim))
    return Scene(tuple(objects))


def bench_path(n_waypoints: int) -> Trajectory:
    """A wavy 2 m pass over the table, 0.2 m above it, at 0.2 m/s."""
    s = np.linspace(0.0, 1.0, n_waypoints)
    x = -1.0 + 2.0 * s
    y = 0.2 + 0.15 * np.sin(2 * np.pi * s)
    z = 0.95 + 0.05 * np.sin(3 * np.pi * s)
    return Trajectory.from_positions(np.column_stack([x, y, z]), 0.2)


def bench_constraints(scene: Scene) -> list[dict[str, Any]]:
    target = scene.names[1] if len(scene) > 1 else "table"
    return [
        {"type": "distance", "direction": "closer", "target": target, "intensity": 1.0},
        {"type": "speed", "direction": "slower", "target": "table", "intensity": 1.0},
    ]


def check_agreement(cfg: EngineConfig) -> float:
    """Largest difference between the engine's optimiser loop and the reference on a small case."""
    scene = bench_scene(10)
    traj = bench_path(40)
    fields = build_fields(scene, bench_constraints(scene), cfg)
    engine = solve(traj, fields, replace(cfg, repair=False))
    reference = reference_solve(traj, fields, cfg)
    return float(np.abs(engine.trajectory.waypoints - reference).max())


def _curvature(p: np.ndarray) -> float:
    """Largest second difference of a path, metres (the quantity F_ang regulates)."""
    return float(np.linalg.norm(p[2:] - 2 * p[1:-1] + p[:-2], axis=1).max())


def measure_defaults() -> None:
    """The sweeps behind the defaults of ``EngineConfig`` (``docs/engine.md``)."""
    table = SceneObject("table", Cuboid.from_center_size([0.0, 0.2, 0.72], [1.2, 0.8, 0.04]))
    bowl = SceneObject("bowl", Cylinder(radius=0.08, height=0.06, pose=Pose(position=[0.1, 0.25, 0.77])))
    scene = Scene((table, bowl))
    s = np.linspace(0.0, 1.0, 100)
    path = Trajectory.from_positions(
        np.column_stack([-1 + 2 * s, 0 * s, 0.95 + 0.05 * np.sin(6 * s - 3)]), 0.2
    )
    base = EngineConfig()

    def run(cfg: EngineConfig, c: dict[str, Any]) -> list[str]:
        r = solve(path, build_fields(scene, [c], cfg), cfg)
        k = scene.index(c["target"])
        near = [
            np.sort(scene.signed_distances(p)[:, k])[:5].mean()
            for p in (path.positions, r.trajectory.positions)
        ]
        dev = np.linalg.norm(r.trajectory.positions - path.positions, axis=1).max()
        curv = _curvature(r.trajectory.positions) / _curvature(path.positions)
        frac = (near[0] - near[1]) / (near[0] - cfg.closer_standoff_m)
        return [f"{r.iterations}", "yes" if r.converged else "no", f"{frac:.2f}", f"{dev:.3f}", f"{curv:.1f}"]

    head = (
        "| {} | iterations | converged | fraction of the way (5 nearest) | max deviation (m) | curvature x |"
    )
    closer = {"type": "distance", "direction": "closer", "target": "bowl", "intensity": 1.0}
    strong = {**closer, "intensity": 1.5, "importance": 10.0}  # weight capped at max_gain
    print("\n" + head.format("eta (strongest weight)") + "\n|---:|---:|---:|---:|---:|---:|")
    for eta in (0.05, 0.1, 0.2, 0.4):
        print("| " + " | ".join([f"{eta}", *run(replace(base, eta=eta), strong)]) + " |")
    print("\n" + head.format("k_self") + "\n|---:|---:|---:|---:|---:|---:|")
    for k_self in (0.05, 0.1, 0.2, 0.4):
        print("| " + " | ".join([f"{k_self}", *run(replace(base, k_self=k_self), closer)]) + " |")
    print("\n" + head.format("k_ang") + "\n|---:|---:|---:|---:|---:|---:|")
    for k_ang in (1.0, 2.0, 4.0, 8.0):
        print("| " + " | ".join([f"{k_ang}", *run(replace(base, k_ang=k_ang), closer)]) + " |")
    print("\n" + head.format("intensity (distance_gain 0.4)") + "\n|---:|---:|---:|---:|---:|---:|")
    for intensity in (0.7, 1.0, 1.5):
        print("| " + " | ".join([f"{intensity}", *run(base, {**closer, "intensity": intensity})]) + " |")
    # ranges: how far from the surface the nearest waypoint of random passes by random objects lies
    rng = np.random.default_rng(0)
    gaps = []
    for _ in range(400):
        m = bench_scene(6, seed=int(rng.integers(1 << 30)))
        t = bench_path(100).positions + rng.normal(0.0, 0.05, 3)
        gaps.extend(m.signed_distances(t).min(axis=0)[1:])
    q = np.percentile(gaps, [25, 50, 75, 90])
    print(
        "\nnearest approach of a bench path to an object (m): "
        f"quartiles {q[0]:.3f} {q[1]:.3f} {q[2]:.3f}, p90 {q[3]:.3f}"
    )
    # obstacle repulsion: how often the final projection has to act, and how far untargeted objects bend
    for r_rep in (0.0, 0.01, 0.03, 0.06):
        cfg, repaired, bend = replace(base, repulsion_range_m=max(r_rep, 1e-9)), 0, []
        for seed in range(40):
            m = bench_scene(10, seed=seed)
            c = [
                {"type": "distance", "direction": "closer", "target": m.names[1 + seed % 9], "intensity": 1.5}
            ]
            res = solve(bench_path(100), build_fields(m, c, cfg), cfg)
            repaired += res.repair_passes > 1
            bend.append(np.abs(res.trajectory.positions - bench_path(100).positions).max())
        print(
            f"repulsion range {r_rep:.2f} m: projection needed in {repaired}/40 runs, "
            f"median max deviation {np.median(bend):.3f} m"
        )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N in {40, 100}, M in {1, 10}")
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--defaults", action="store_true", help="print the sweeps behind the defaults")
    args = parser.parse_args(argv)
    if args.defaults:
        measure_defaults()
        return 0
    cfg = EngineConfig(tolerance=0.0)  # always the full J iterations
    sizes_n = (40, 100) if args.quick else (40, 100, 400, 1600)
    sizes_m = (1, 10) if args.quick else (1, 10, 50)
    diff = check_agreement(cfg)
    print(f"engine vs reference, N=40, M=10, J={cfg.iterations}: max |difference| = {diff:.2e}")
    print(
        "| N | M | engine (ms) | reference (ms) | ratio | engine ns per N*M*J "
        "| engine, default early stop (ms) | its iterations |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    early = EngineConfig()  # what a user gets: stops once no waypoint moves more than the tolerance
    for m in sizes_m:
        scene = bench_scene(m)
        for n in sizes_n:
            traj = bench_path(n)
            fields = build_fields(scene, bench_constraints(scene), cfg)
            solve(traj, fields, cfg)  # compile / warm up
            t_engine = median_time(lambda: solve(traj, fields, cfg), args.repeats, warm=False)  # noqa: B023
            j_ref = max(2, min(cfg.iterations, int(6000 / n)))
            ref_cfg = replace(cfg, iterations=j_ref)
            once = median_time(lambda: reference_solve(traj, fields, ref_cfg), 1, warm=False)  # noqa: B023
            t_ref = once * cfg.iterations / j_ref
            per = t_engine / (n * m * cfg.iterations) * 1e9
            early_fields = build_fields(scene, bench_constraints(scene), early)
            t_early = median_time(lambda: solve(traj, early_fields, early), args.repeats, warm=False)  # noqa: B023
            early_iterations = solve(traj, early_fields, early).iterations
            cells = [
                n,
                m,
                f"{t_engine * 1e3:.2f}",
                f"{t_ref * 1e3:.0f}",
                f"{t_ref / t_engine:.0f}x",
                f"{per:.1f}",
                f"{t_early * 1e3:.2f}",
                early_iterations,
            ]
            print("| " + " | ".join(str(c) for c in cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
