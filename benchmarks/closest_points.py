"""Closest-point queries: gelato vs Open3D on a tessellated mesh vs the memory floor (np.copyto).

For each primitive, 10^6 random points around it. Prints ns per query for
  gelato    Primitive.closest_point (allocates its (N, 3) result; both cores for big batches), and the
            same kernel writing into a preallocated output, as copyto does
  open3d    RaycastingScene.compute_closest_points on a 96-segment tessellation (float32, all cores)
  copyto    np.copyto of an (N, 3) float64 input into an (N, 3) output: the memory floor
and the ratios open3d / gelato (goal >= 10) and gelato / copyto (goal <= 10), plus gelato's maximum
self-consistency error (|sd(q)| on the surface, | |p - q| - |sd(p)| |, |closest(q) - q|; goal <= 1e-9).

Run: python benchmarks/closest_points.py [--n 1000000] [--repeats 7]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from gelato.geometry import Capsule, Cone, Cuboid, Cylinder, Plane, Pose, Primitive, Sphere, kernels
from gelato.geometry.mesh import tessellate


def _best_time(fn: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.min(times))  # best of N: the least disturbed run, for every method alike


def primitives() -> dict[str, Primitive]:
    rng = np.random.default_rng(7)
    q = rng.normal(size=4)
    pose = Pose(position=np.array([0.2, -0.1, 0.7]), quaternion_xyzw=q / np.linalg.norm(q))
    return {
        "sphere": Sphere(radius=0.1, pose=pose),
        "cuboid": Cuboid(size=(0.3, 0.2, 0.1), pose=pose),
        "cylinder": Cylinder(radius=0.08, height=0.2, pose=pose),
        "cone": Cone(radius=0.1, height=0.2, pose=pose),
        "capsule": Capsule(radius=0.05, height=0.2, pose=pose),
        "plane (finite)": Plane(size=(0.6, 0.4), pose=pose),
    }


def max_error(prim: Primitive, points: np.ndarray) -> float:
    q, _, sd = prim.query(points)
    on_surface = np.abs(prim.signed_distance(q)).max()
    length = np.abs(np.linalg.norm(points - q, axis=1) - np.abs(sd)).max()
    fixed = np.abs(prim.closest_point(q) - q).max()
    return float(max(on_surface, length, fixed))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    import open3d as o3d

    rng = np.random.default_rng(0)
    rows = []
    for name, prim in primitives().items():
        r = prim.bounding_radius()
        points = prim.pose.position + rng.uniform(-2 * r, 2 * r, (args.n, 3))
        points = np.ascontiguousarray(points)
        out = np.empty_like(points)
        prim.closest_point(points[:1000])  # compile outside the timing
        t_gelato = _best_time(lambda p=prim, x=points: p.closest_point(x), args.repeats)
        args_k = (prim.code, prim.kernel_params, prim.pose.R_world_local, prim.pose.position, points)
        t_prealloc = _best_time(
            lambda a=args_k, o=out: kernels.query_points(*a, mode=kernels.MODE_CLOSEST, out=(o, None, None)),
            args.repeats,
        )
        t_copy = _best_time(lambda x=points, o=out: np.copyto(o, x), args.repeats)
        verts, tris = tessellate(prim, 96)
        mesh = o3d.t.geometry.TriangleMesh(
            o3d.core.Tensor(verts.astype(np.float32)), o3d.core.Tensor(tris.astype(np.int32))
        )
        scene = o3d.t.geometry.RaycastingScene()
        scene.add_triangles(mesh)
        tensor = o3d.core.Tensor(points.astype(np.float32))
        scene.compute_closest_points(tensor[:1000])
        t_o3d = _best_time(lambda s=scene, t=tensor: s.compute_closest_points(t), max(1, args.repeats // 2))
        err = max_error(prim, points)
        rows.append((name, len(tris), t_gelato, t_prealloc, t_o3d, t_copy, err))

    ns = 1e9 / args.n
    print(f"{args.n:,} points per primitive; best of {args.repeats} runs; ns per query")
    print(
        "| primitive | mesh triangles | gelato | gelato, preallocated out | Open3D | copyto "
        "| Open3D / gelato | gelato / copyto | preallocated / copyto | max error |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, ntri, tg, tp, to, tc, err in rows:
        print(
            f"| {name} | {ntri} | {tg * ns:.1f} | {tp * ns:.1f} | {to * ns:.1f} | {tc * ns:.2f} | "
            f"{to / tg:.1f}x | {tg / tc:.1f}x | {tp / tc:.1f}x | {err:.1e} |"
        )


if __name__ == "__main__":
    main()
