"""``gelato eval`` and ``gelato dataset generate`` on the process pool and on Ray: samples/s, same results.

Generates a LaTTe folder of ``--n`` samples twice — with the process pool and with a local Ray, both of
``--workers`` CPUs — and checks that both files have the same bytes; then evaluates every sample of the
``--split`` (default: all of them) with ``--methods`` on each executor, on the same samples in the same
chunks, and checks that the rows are the same (``elapsed_s`` aside). Prints for each executor the time to
start (Ray's start-up; the pool's workers start behind the warm-up sample), the evaluation's wall time
(warm-up excluded, as ``gelato eval`` reports it), samples/s and the ratio against the process pool
measured in the same run; then the numbers of the report (success and LaTTe's MSE per method) from both.
The machine may be shared: the load average is printed before and after.

Run: python benchmarks/executors.py [--n 100000] [--workers 2] [--methods latte,extract,copy]
     [--split all] [--data DIR] [--skip-generate]
"""

from __future__ import annotations

import argparse
import hashlib
import logging
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from gelato.datasets import generate_dataset, load_dataset
from gelato.evaluation import EvalSettings, evaluate_samples
from gelato.evaluation.aggregate import mean_of, method_rows, rate

EXECUTORS = ("process", "ray")
TIME_COLUMNS = ("elapsed_s",)


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def _digest(folder: Path) -> str:
    h = hashlib.sha256()
    for name in ("manifest.json", "samples.jsonl"):
        h.update((folder / name).read_bytes())
    return h.hexdigest()[:16]


def _generate(args: argparse.Namespace, root: Path) -> Path:
    """Both executors' datasets; returns the process pool's folder."""
    folders = {}
    seconds = {}
    for executor in EXECUTORS:
        folders[executor] = root / f"latte-{executor}"
        t0 = time.perf_counter()
        generate_dataset(
            "latte", args.n, args.seed, folders[executor], workers=args.workers, executor=executor
        )
        seconds[executor] = time.perf_counter() - t0
        print(
            f"  generate {executor:7s} {seconds[executor]:7.1f} s  {args.n / seconds[executor]:7.1f} "
            f"samples/s (start-up included)  x{seconds['process'] / seconds[executor]:.2f} the pool's rate  "
            f"sha256 {_digest(folders[executor])}"
        )
    same = all(
        (folders["ray"] / name).read_bytes() == (folders["process"] / name).read_bytes()
        for name in ("manifest.json", "samples.jsonl")
    )
    print(f"  datasets byte-identical: {'yes' if same else 'NO'}")
    return folders["process"]


def _strip(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k not in TIME_COLUMNS} for r in rows]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000, help="LaTTe samples to generate")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--methods", default="latte,extract,copy", help="comma-separated methods")
    parser.add_argument("--split", default="all", choices=("all", "train", "val", "test"))
    parser.add_argument("--data", type=Path, default=None, help="an existing LaTTe folder (no generation)")
    parser.add_argument("--limit", type=int, default=None, help="evaluate only the first N samples")
    args = parser.parse_args()
    logging.getLogger("gelato.engine").setLevel(logging.ERROR)
    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    print(f"{os.cpu_count()} cores, {args.workers} workers; load average {_load()}")

    with tempfile.TemporaryDirectory() as tmp:
        folder = args.data if args.data is not None else _generate(args, Path(tmp))
        manifest, samples = load_dataset(folder)
        items = list(samples if args.split == "all" else samples.split(args.split))[: args.limit]
        settings = EvalSettings(
            methods=methods, kind=str(manifest["kind"]), speed_shift=float(manifest.get("speed_shift") or 0.0)
        )
        print(f"evaluating {len(items)} samples ({args.split}) x {len(methods)} methods {methods}")
        runs = {}
        for executor in EXECUTORS:
            t0 = time.perf_counter()
            run = evaluate_samples(items, settings, workers=args.workers, executor=executor)
            whole = time.perf_counter() - t0
            runs[executor] = run
            ratio = runs["process"].wall_s / run.wall_s
            print(
                f"  eval {executor:7s} start + warm-up {whole - run.wall_s:5.1f} s  evaluation "
                f"{run.wall_s:7.1f} s  {run.samples_per_s:7.1f} samples/s  x{ratio:.3f} the pool's rate  "
                f"(whole call {whole:.1f} s, {len(items) / whole:.1f} samples/s)"
            )
        same = _strip(runs["ray"].rows) == _strip(runs["process"].rows)
        print(f"  results.csv rows identical (elapsed_s aside): {'yes' if same else 'NO'}")
        for method in methods:
            numbers = []
            for executor in EXECUTORS:
                rows = method_rows(runs[executor].rows, method)
                success, mse = rate(rows), mean_of(rows, "mse")
                numbers.append(
                    f"{executor}: success {100 * (success or 0):.2f} %"
                    + (f", MSE {mse:.6f}" if mse is not None else "")
                )
            print(f"  {method:10s} " + " | ".join(numbers))
    print(f"load average after: {_load()}")


if __name__ == "__main__":
    main()
