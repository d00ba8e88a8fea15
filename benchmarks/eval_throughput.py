"""``gelato eval`` throughput on DS.1 (goal: 10,000 samples in <= 2 minutes on 2 cores, all agents).

Generates (or reuses, with ``--data``) a DS.1 folder and evaluates it with the method ``gelato`` — the
embedded parser, the four agents, the observer and up to three refinement rounds — on ``--workers``
processes. In the same run, on the same samples, two baselines set the scale:

* ``copy``: the runner alone (reading samples, the judge, the metrics, the pool), no reshaping;
* ``once``: one optimiser pass per sample (parser + one solve), no agents and no refinement.

Prints samples/s, the projected time for 10,000 samples and the ratios; ``--full N`` also times every
default method on the first N samples. Numbers measured while other jobs share the cores are slower:
the load average is printed before and after. "work" is this process's CPU time plus, with workers,
the sum of the samples' in-worker wall time (the fork-server workers are not this process's children,
so their CPU time cannot be read from here).

Run: python benchmarks/eval_throughput.py [--n 10000] [--workers 2] [--data DIR] [--full 500]
"""

from __future__ import annotations

import argparse
import logging
import os
import tempfile
import time
from pathlib import Path

from gelato.datasets import generate_dataset, load_dataset
from gelato.evaluation import EvalSettings, default_methods, evaluate_samples
from gelato.evaluation.aggregate import method_rows, rate


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def _cpu_s() -> float:
    """CPU seconds of this process (the pool's workers are fork-server children, not counted here)."""
    t = os.times()
    return t.user + t.system


def _work_s(rows: list[dict[str, object]], method: str) -> float:
    """Seconds the workers spent on ``method``: the sum of its rows' ``elapsed_s`` (one thread each)."""
    return sum(float(r.get("elapsed_s") or 0.0) for r in rows if r.get("method") == method)  # type: ignore[arg-type]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10_000, help="DS.1 samples to evaluate")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--data", type=Path, default=None, help="an existing DS.1 folder (else generated)")
    parser.add_argument("--full", type=int, default=0, help="also time every default method on N samples")
    args = parser.parse_args()
    logging.getLogger("gelato.engine").setLevel(logging.ERROR)

    with tempfile.TemporaryDirectory() as tmp:
        folder = args.data
        if folder is None:
            folder = Path(tmp) / "ds1"
            t0 = time.perf_counter()
            generate_dataset("ds1", n=args.n, seed=1, out_dir=folder, workers=args.workers)
            print(f"generated {args.n} DS.1 samples in {time.perf_counter() - t0:.1f} s")
        manifest, samples = load_dataset(folder)
        items = list(samples)[: args.n]
        print(f"{len(items)} samples, {args.workers} workers, {os.cpu_count()} cores; load average {_load()}")
        timings: dict[str, float] = {}
        cpu: dict[str, float] = {}
        for method in ("copy", "once", "gelato"):
            settings = EvalSettings(methods=(method,), kind=str(manifest["kind"]))
            c0 = _cpu_s()
            run = evaluate_samples(items, settings, workers=args.workers, chunk_size=16)
            cpu[method] = _cpu_s() - c0 + (_work_s(run.rows, method) if args.workers > 1 else 0.0)
            timings[method] = run.wall_s
            success = rate(method_rows(run.rows, method))
            print(
                f"  {method:7s} {run.wall_s:7.1f} s wall  {run.samples_per_s:7.1f} samples/s  "
                f"{1e4 / run.samples_per_s:6.1f} s per 10,000  "
                f"work {1e3 * cpu[method] / len(items):5.1f} ms/sample  success {100 * (success or 0):.1f} %"
            )
        base = timings["gelato"]
        per_10k = base * 1e4 / len(items)
        idle = cpu["gelato"] * 1e4 / len(items) / args.workers
        print(
            f"gelato vs copy (runner only): x{base / timings['copy']:.1f}; vs one optimiser pass: "
            f"x{base / timings['once']:.2f}; goal <= 120 s per 10,000: "
            f"{'met' if per_10k <= 120 else 'NOT met'} ({per_10k:.0f} s wall; {idle:.0f} s if the "
            f"{args.workers} workers had their cores to themselves: work time / workers)"
        )
        if args.full:
            methods = default_methods("ds1")
            settings = EvalSettings(methods=methods, kind="ds1")
            run = evaluate_samples(items[: args.full], settings, workers=args.workers)
            print(f"  all default methods {methods}: {run.samples_per_s:.1f} samples/s on {run.n_samples}")
        print(f"load average after: {_load()}")


if __name__ == "__main__":
    main()
