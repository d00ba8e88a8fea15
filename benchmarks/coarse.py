"""The coarse stage on long paths: success and time with and without it, over DS.1 / DS.2 samples.

The datasets' paths have 30–60 waypoints, where the stage never runs. Here each sample drawn in the run
(seed 0) is resampled to ``--n`` waypoints evenly in arc length — by default through a monotone cubic
(PCHIP) of its waypoints, as a long path from a planner or a demonstration is smooth; ``--upsample
linear`` keeps the polyline and its corners — with its speeds interpolated, the scene and the expected
constraints as they are — and reshaped by the agents with the stage off
(``RefinementConfig(coarse_waypoints=0)``, the baseline, measured in the same run) and on (the
default). Printed: the share of samples reshaped successfully, median and 95th percentile wall time,
how many successes are lifted coarse attempts, and — as a reference — the same samples at their own
resolution. Every success is the observer's verdict at the full resolution.

Run: python benchmarks/coarse.py [--dataset ds2] [--samples 60] [--n 1000] [--upsample smooth|linear]
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from gelato.agents import AgentContext, RefinementConfig, orchestrate
from gelato.agents.coarse import arc_parameter, resample
from gelato.constraints import parse_constraints
from gelato.datasets.generate import make_generator
from gelato.engine import EngineConfig
from gelato.sample import sample_from_dict
from gelato.trajectory import Trajectory


def upsample(trajectory: Trajectory, n: int, how: str) -> Trajectory:
    """``n`` waypoints evenly in arc length: along the polyline (linear) or a PCHIP through it (smooth)."""
    if how == "linear":
        return resample(trajectory, n)[0]
    from scipy.interpolate import PchipInterpolator

    w = trajectory.waypoints
    u = arc_parameter(w)
    keep = np.concatenate([[True], np.diff(u) > 0])  # PCHIP needs strictly increasing knots
    dense = np.linspace(0.0, 1.0, 20 * n)
    curve = PchipInterpolator(u[keep], w[keep, :3], axis=0)(dense)
    steps = np.linalg.norm(np.diff(curve, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(steps)]) / steps.sum()
    even = np.linspace(0.0, 1.0, n)
    positions = np.column_stack([np.interp(even, s, curve[:, k]) for k in range(3)])
    speeds = np.interp(np.interp(even, s, dense), u[keep], w[keep, 3])
    return Trajectory(np.column_stack([positions, speeds]))


def run(ctx: AgentContext, refinement: RefinementConfig) -> tuple[bool, float, str]:
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out = orchestrate(ctx, refinement=refinement)
    return out.success, time.perf_counter() - t0, out.chosen.agent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="ds2", choices=["ds1", "ds2", "ds3"])
    parser.add_argument("--samples", type=int, default=60)
    parser.add_argument("--n", type=int, default=1000, help="waypoints of the long paths")
    parser.add_argument("--upsample", choices=["smooth", "linear"], default="smooth")
    args = parser.parse_args()
    generator = make_generator(args.dataset)
    rows: dict[str, list[tuple[bool, float, str]]] = {"native": [], "off": [], "on": []}
    index = 0
    while len(rows["on"]) < args.samples:
        raw = generator.draw(0, index)
        index += 1
        if raw is None:
            continue
        sample = sample_from_dict(raw)
        records = tuple(parse_constraints(raw["expected"]["constraints"], sample.scene.names))
        native = AgentContext(sample.trajectory, sample.scene, records, EngineConfig())
        long_path = upsample(sample.trajectory, args.n, args.upsample)
        long_ctx = AgentContext(long_path, sample.scene, records, EngineConfig())
        rows["native"].append(run(native, RefinementConfig()))
        rows["off"].append(run(long_ctx, RefinementConfig(coarse_waypoints=0)))
        rows["on"].append(run(long_ctx, RefinementConfig()))
    print(f"{args.dataset}, {args.samples} samples (seed 0), resampled ({args.upsample}) to N = {args.n}:")
    print("| run | success | median s | p95 s | successes by a lifted coarse attempt |")
    print("|---|---:|---:|---:|---:|")
    names = {
        "native": "the samples at their own N (30–60 waypoints)",
        "off": f"N = {args.n}, coarse stage off (baseline)",
        "on": f"N = {args.n}, coarse stage on (default)",
    }
    for key, label in names.items():
        ok = np.array([r[0] for r in rows[key]])
        t = np.array([r[1] for r in rows[key]])
        lifted = sum(r[0] and r[2].startswith("coarse-") for r in rows[key])
        print(
            f"| {label} | {ok.mean() * 100:.0f} % | {np.median(t):.3f} | {np.percentile(t, 95):.3f} | "
            f"{lifted} |"
        )
    on, off = rows["on"], rows["off"]
    gained = sum(a[0] and not b[0] for a, b in zip(on, off, strict=True))
    lost = sum(b[0] and not a[0] for a, b in zip(on, off, strict=True))
    print(f"the stage turned {gained} failures into successes and {lost} successes into failures")


if __name__ == "__main__":
    main()
