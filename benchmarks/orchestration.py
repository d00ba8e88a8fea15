"""The whole pipeline without an LLM: embedded parser, 4 agents, up to 3 rounds (goal <= 60 ms).

Scene: a table and 9 objects on it (M = 10); a path of N = 100 waypoints above it; one instruction of
three clauses. Prints the median wall time of ``gelato.reshape`` (parse + agents + observer +
refinement) as called (the default: the agents one after another on CPython) and with the agents in a
thread pool (``concurrent=True``), against the baseline of a single
optimiser pass of the same three constraints (``gelato.engine.reshape_once``) measured in the same run.

Then the certified final stage (goal: it adds <= 40 ms median when it runs): on DS.2 samples drawn in
the run (seed 5, feasible ones) whose agents all fail after 3 rounds, the median and 95th percentile of
the stage's wall time, against the agents' own time on the same samples (the baseline).

Run: python benchmarks/orchestration.py [--repeats 30] [--certified 60]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _timing import median_time

import gelato
from gelato.engine import reshape_once
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

INSTRUCTION = "move closer to the red bowl, stay away from the vase and slow down near the mug"


def build_case(n_waypoints: int = 100) -> tuple[Trajectory, object]:
    rng = np.random.default_rng(3)
    objects: list[dict[str, object]] = [
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.3, 0.73], "size": [1.2, 0.8, 0.04]},
        {
            "name": "red bowl",
            "shape": "cylinder",
            "position": [0.1, 0.2, 0.78],
            "radius": 0.08,
            "height": 0.06,
        },
        {
            "name": "vase",
            "shape": "cylinder",
            "position": [-0.25, 0.45, 0.87],
            "radius": 0.05,
            "height": 0.24,
        },
        {"name": "mug", "shape": "cylinder", "position": [0.35, 0.45, 0.8], "radius": 0.04, "height": 0.1},
    ]
    shapes = ["sphere", "cuboid", "cone", "capsule", "cylinder", "sphere"]
    for i, shape in enumerate(shapes):
        pos = [float(rng.uniform(-0.55, 0.55)), float(rng.uniform(-0.05, 0.65)), 0.8]
        extra: dict[str, object] = (
            {"radius": 0.03, "height": 0.08} if shape != "cuboid" else {"size": [0.08] * 3}
        )
        if shape == "sphere":
            extra = {"radius": 0.04}
        objects.append({"name": f"item {i}", "shape": shape, "position": pos, **extra})
    scene = scene_from_dict({"objects": objects})
    s = np.linspace(0, 1, n_waypoints)
    positions = np.column_stack([-0.6 + 1.2 * s, 0.05 + 0.5 * s, 0.98 + 0.03 * np.sin(np.pi * s)])
    return Trajectory(np.column_stack([positions, np.full(n_waypoints, 0.2)])), scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument(
        "--certified", type=int, default=60, help="DS.2 failures to time the stage on (0: skip)"
    )
    args = parser.parse_args()
    traj, scene = build_case()
    parsed = gelato.parse_instruction(INSTRUCTION, scene)
    constraints = parsed["constraints"]
    result = gelato.reshape(traj, scene, INSTRUCTION)
    t_parse = median_time(lambda: gelato.parse_instruction(INSTRUCTION, scene), args.repeats)
    t_single = median_time(lambda: reshape_once(traj, scene, constraints), args.repeats)
    t_default = median_time(lambda: gelato.reshape(traj, scene, INSTRUCTION), args.repeats)
    t_conc = median_time(lambda: gelato.reshape(traj, scene, INSTRUCTION, concurrent=True), args.repeats)
    print(
        f"N = {len(traj)}, M = {len(scene)}, {len(constraints)} constraints; "
        f"result: success={result.success}, agent={result.agent}, rounds={result.rounds}"
    )
    print("| step | median ms | ratio to one optimiser pass |")
    print("|---|---:|---:|")
    for name, t in (
        ("one optimiser pass (baseline)", t_single),
        ("parse (embedded)", t_parse),
        ("whole pipeline (default)", t_default),
        ("whole pipeline, agents in threads (concurrent=True)", t_conc),
    ):
        print(f"| {name} | {t * 1e3:.1f} | {t / t_single:.1f}x |")
    print(f"goal: whole pipeline <= 60 ms -> {'met' if t_default <= 0.06 else 'MISSED'}")
    if args.certified:
        certified_stage(args.certified)


def certified_stage(n_cases: int) -> None:
    """Time the certified stage where it runs: DS.2 samples whose agents fail after 3 rounds."""
    from gelato.agents import (
        AgentContext,
        CertifyConfig,
        ObserverConfig,
        RefinementConfig,
        certify,
        orchestrate,
    )
    from gelato.constraints import parse_constraints
    from gelato.datasets.generate import make_generator
    from gelato.engine import EngineConfig
    from gelato.sample import sample_from_dict

    generator = make_generator("ds2")
    cases = []
    for index in range(40 * n_cases):
        if len(cases) >= n_cases:
            break
        raw = generator.draw(5, index)
        if raw is None or raw["expected"].get("feasible") is False:
            continue
        sample = sample_from_dict(raw)
        records = tuple(parse_constraints(raw["expected"]["constraints"], sample.scene.names))
        ctx = AgentContext(sample.trajectory, sample.scene, records, EngineConfig(), ObserverConfig())
        t0 = time.perf_counter()
        out = orchestrate(
            ctx, refinement=RefinementConfig(), concurrent=False, certified=CertifyConfig(enabled=False)
        )
        agents_s = time.perf_counter() - t0
        if not out.success:
            cases.append((ctx, out.chosen, agents_s))
    stage, passed, steps = [], 0, []
    for ctx, chosen, _ in cases:
        t0 = time.perf_counter()
        done = certify(ctx, chosen)
        stage.append(time.perf_counter() - t0)
        passed += done.success
        steps.append(done.steps)
    agents = np.array([c[2] for c in cases])
    t = np.array(stage)
    print(f"\ncertified stage on {len(cases)} DS.2 samples the agents fail (seed 5): {passed} pass after it")
    print("| | median ms | 95th percentile ms |")
    print("|---|---:|---:|")
    a50, a95 = 1e3 * np.median(agents), 1e3 * np.percentile(agents, 95)
    print(f"| agents, 3 rounds, in turn (baseline) | {a50:.1f} | {a95:.1f} |")
    print(f"| certified stage | {1e3 * np.median(t):.1f} | {1e3 * np.percentile(t, 95):.1f} |")
    print(
        f"stage / agents (median): {np.median(t) / np.median(agents):.2f}x; steps median {np.median(steps):g}"
    )
    print(f"goal: the stage adds <= 40 ms median -> {'met' if np.median(t) <= 0.04 else 'MISSED'}")


if __name__ == "__main__":
    main()
