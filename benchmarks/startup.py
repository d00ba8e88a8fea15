"""Start-up of ``gelato reshape`` as a process: warm caches (goal <= 2.5x the baseline) and a first run.

Baseline, measured in the same run: a process that imports numpy, scipy and matplotlib
(``python -c "import numpy, scipy, matplotlib"``). Each timed process is ``gelato reshape`` of the
built-in dinner-table sample (N = 40 waypoints, M = 8 objects, one sentence of three clauses, four
agents), its table printed to a pipe.

* warm: the on-disk caches hold everything (the ahead-of-time module of
  :mod:`gelato.geometry.kernel_cache`, and numba's JIT cache); median of ``--repeats`` processes,
  interleaved with the baseline's. Also with ``GELATO_AOT=0``: numba's JIT cache alone, which is how
  every run started before the module existed.
* first run (goal <= 20 s): ``NUMBA_CACHE_DIR`` set to a new empty folder, so that nothing is
  compiled (the Python bytecode is, as after ``pip install``). The default — the run compiles the
  reshape's kernels together with the background builder it starts — and ``GELATO_AOT=0`` (the run
  compiles alone, as before). For the default the table also gives when the builder's module existed
  and the second run in that folder. ``--cold`` runs of each, median.

Wall times are of the whole process; the machine's load average is printed, since other jobs share its
two cores. Run: python benchmarks/startup.py [--repeats 15] [--cold 1]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gelato.demo import demo_sample
from gelato.geometry import kernel_cache

WARM_GOAL = 2.5
COLD_GOAL_S = 20.0
BASELINE = [sys.executable, "-c", "import numpy, scipy, matplotlib"]


def run(cmd: list[str], env: dict[str, str] | None = None) -> float:
    """Wall seconds of one process (its output to a pipe); a failure stops the benchmark."""
    t0 = time.perf_counter()
    done = subprocess.run(cmd, env={**os.environ, **(env or {})}, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if done.returncode not in (0, 3):
        raise SystemExit(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()}")
    return elapsed


def wait_for(path: Path, since: float, timeout_s: float = 900.0) -> float:
    """Seconds from ``since`` until ``path`` exists (the builder's module); then waits for the builder."""
    import fcntl

    while not path.exists():
        if time.perf_counter() - since > timeout_s:
            raise SystemExit(f"{path} did not appear within {timeout_s:.0f} s")
        time.sleep(0.1)
    ready = time.perf_counter() - since
    with open(path.with_name(path.name.split(".")[0] + ".build.lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # the builder holds it until it is done
    time.sleep(1.0)  # and exits
    return ready


def module_in(cache: Path) -> Path:
    code = "from gelato.geometry import kernel_cache as k; print(k.module_path())"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return Path(out.stdout.strip())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="warm processes of each kind")
    parser.add_argument("--cold", type=int, default=1, help="first runs of each kind (each in a new folder)")
    args = parser.parse_args()
    load0 = os.getloadavg()

    folder = Path(tempfile.mkdtemp(prefix="gelato-startup-"))
    sample = folder / "sample.json"
    sample.write_text(json.dumps(demo_sample().raw))
    reshape = [sys.executable, "-m", "gelato", "reshape", str(sample), "--out", str(folder / "out.json")]

    # warm: make sure both caches hold everything, then interleave
    kernel_cache.build()
    warm_note = kernel_cache.status()
    for env in ({}, {"GELATO_AOT": "0"}):
        run(reshape, env)
    base, warm, jit = [], [], []
    for _ in range(args.repeats):
        base.append(run(BASELINE))
        warm.append(run(reshape))
        jit.append(run(reshape, {"GELATO_AOT": "0"}))
    t_base, t_warm = float(np.median(base)), float(np.median(warm))

    # first runs, each in a new cache folder
    cold, cold_jit, ready, second = [], [], [], []
    for i in range(args.cold):
        cache = folder / f"cache-{i}"
        module = module_in(cache)
        env = {"NUMBA_CACHE_DIR": str(cache)}
        t0 = time.perf_counter()
        cold.append(run(reshape, env))
        ready.append(wait_for(module, t0))
        second.append(run(reshape, env))
        cold_jit.append(run(reshape, {"NUMBA_CACHE_DIR": str(folder / f"cache-jit-{i}"), "GELATO_AOT": "0"}))
    t_cold = float(np.median(cold)) if cold else float("nan")

    print(f"gelato reshape of the demo sample; {warm_note}")
    print(f"load average {load0[0]:.1f} at the start, {os.getloadavg()[0]:.1f} at the end (2 cores)\n")
    rows = [
        ("import numpy, scipy, matplotlib (baseline)", base, True),
        ("gelato reshape, warm", warm, True),
        ("gelato reshape, warm, JIT cache only (GELATO_AOT=0)", jit, True),
        ("first run, empty caches", cold, True),
        ("first run, empty caches, JIT only (GELATO_AOT=0)", cold_jit, True),
        ("ahead-of-time module ready (from the first run's start)", ready, False),
        ("second run (the module in place, the builder gone)", second, True),
    ]
    print("| process | median s | min s | ratio to the baseline |")
    print("|---|---:|---:|---:|")
    for name, times, ratio in rows:
        if not times:  # --cold 0
            continue
        median = float(np.median(times))
        print(f"| {name} | {median:.2f} | {min(times):.2f} | {f'{median / t_base:.2f}x' if ratio else ''} |")
    warm_ok = t_warm / t_base <= WARM_GOAL
    cold_ok = t_cold <= COLD_GOAL_S
    print(f"\ngoal: warm <= {WARM_GOAL}x the baseline -> {'met' if warm_ok else 'MISSED'}")
    if cold:
        print(f"goal: first run <= {COLD_GOAL_S:.0f} s -> {'met' if cold_ok else 'MISSED'}")


if __name__ == "__main__":
    main()
