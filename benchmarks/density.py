"""Density (issue #20, "Figures"): success, false successes and time of one request at any waypoint count.

For DS.1, DS.2 and the LaTTe regeneration (``n`` fresh samples each, ``--seed``; for LaTTe every
generated sample, whatever its split) each sample is taken at its **own N** (30–60 waypoints) and
resampled evenly along its arc length to ``--sizes`` waypoints (default 500, 1,500, 5,000; ``--upsample
linear`` keeps the polyline exactly, ``smooth`` runs a PCHIP through it as coarse.py does), speeds
interpolated along the arc length. Each is then given ``--jitter`` (default 0 and 1 mm): Gaussian noise
of that standard deviation on every coordinate of every waypoint but the first, seeded per sample, size
and jitter. The resampled, jittered path is the **original** of that request: the system gets it and
the checker judges the result against it.

Each request is reshaped from the sample's **expected** constraints (``sample["expected"]
["constraints"]``) with ``gelato.reshape(..., concurrent=False)`` as tests/agents/test_independent_check.py
does — no parsing. With ``--parse`` it is reshaped from the instruction text instead, as ``gelato eval``
runs its ``gelato`` method (embedded parser, then the observer against the expected constraints).

Per configuration (set × N × jitter), printed: **success** (the system's own verdict, its observer
against the expected constraints), **confirmed** (successes the independent checker
tests/agents/independent.py finds no failed rule in; loaded by file path with ``--checker``), **false**
successes (system success, checker fails), ``t/o`` requests stopped at ``--timeout`` (failures; their
time counts as the timeout, so a row's median and p95 are then lower bounds), the median and
95th-percentile seconds per request (the reshape call, in a worker), and the issue's goals, against the
baseline measured in the same run on the same samples — **own N, no jitter**:

* ``succ``   confirmed success at most 2 points below the baseline's (Δ pts shows the signed change);
* ``false``  no false success;
* ``x6``     at 1,500 waypoints, median ≤ 6× the baseline median;
* ``p95``    at 1,500 waypoints, p95 ≤ 4× the row's own median (``p95/med`` is printed for every row);
* ``1s``     at 5,000 waypoints, median ≤ 1 s.

Then, per set, why requests fail: for the samples that succeed (confirmed) at the baseline but not in a
configuration, the observer's failing checks (``smoothness``, ``distance``, ``local``, ``safety``, ...)
and, for false successes, the checker's failing rules, with a few ids.

Cost: ``n × sets × sizes × jitters`` requests over ``--workers`` processes, the longest first. Measured
before issue #20 (2 cores): own N and 500–1,500 clean ~0.01–0.1 s, 1,500 with 1 mm jitter ~5–10 s,
5,000 clean ~1–25 s, 5,000 with 1 mm jitter 30–80 s each — there the default ``--timeout 30`` bounds
the run; at the issue's goals the default run takes a few minutes.

Run: python benchmarks/density.py [--n 60] [--seed 5151] [--sets ds1,ds2,latte]
         [--sizes own,500,1500,5000] [--jitter 0,0.001] [--workers 2] [--parse]
         [--upsample linear|smooth] [--timeout 30] [--checker tests/agents/independent.py] [--json OUT]
     python benchmarks/density.py --replot OUT.json          (the tables of a saved run again)
     PYTHONPATH=/tmp/before/src python benchmarks/density.py ...   (another tree's code, same checker)
(numba caches its kernels per source tree: the first run on a tree compiles them.)
"""

from __future__ import annotations

import argparse
import json
import logging
import multiprocessing
import os
import signal
import tempfile
import time
import warnings
from collections import Counter, defaultdict
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from _checker import DEFAULT_CHECKER, load_checker, rule_key, write_report

import gelato
from gelato.datasets import generate_dataset
from gelato.errors import GelatoError
from gelato.sample import sample_from_dict

SETS = ("ds1", "ds2", "latte")
OWN = 0  # the size key of "the sample at its own N"


# -- the paths -------------------------------------------------------------------------------------
def resample(w: np.ndarray, n: int, how: str = "linear") -> np.ndarray:
    """``(n, 4)``: ``n`` waypoints evenly along the arc length of ``w`` ``(N, 4)``, speeds interpolated.

    ``linear`` follows the polyline (its corners kept, the path itself unchanged); ``smooth`` a PCHIP
    through the waypoints (a recorded path is smooth). Both ends are kept.
    """
    w = np.asarray(w, dtype=float)
    p = w[:, :3]
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    keep = np.concatenate([[True], seg > 1e-12])  # interpolation needs strictly increasing knots
    if keep.sum() < 2:
        return np.repeat(w[:1], n, axis=0)
    s = np.concatenate([[0.0], np.cumsum(seg)])[keep]
    pk, vk = p[keep], w[keep, 3]
    if how == "linear":
        t = np.linspace(0.0, s[-1], n)
        cols = [np.interp(t, s, pk[:, k]) for k in range(3)] + [np.interp(t, s, vk)]
        return np.column_stack(cols)
    from scipy.interpolate import PchipInterpolator

    u = s / s[-1]
    dense = np.linspace(0.0, 1.0, 20 * n)
    curve = PchipInterpolator(u, pk, axis=0)(dense)
    steps = np.linalg.norm(np.diff(curve, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(steps)]) / steps.sum()
    even = np.linspace(0.0, 1.0, n)
    positions = np.column_stack([np.interp(even, arc, curve[:, k]) for k in range(3)])
    speeds = np.interp(np.interp(even, arc, dense), u, vk)
    return np.column_stack([positions, speeds])


def jittered(w: np.ndarray, sigma: float, seed: list[int]) -> np.ndarray:
    """``w`` with Gaussian noise of ``sigma`` on x, y, z of every waypoint but the first (seeded)."""
    if sigma <= 0.0:
        return w
    out = w.copy()
    noise = np.random.default_rng(seed).normal(0.0, sigma, size=(len(w) - 1, 3))
    out[1:, :3] += noise
    return out


def request_path(raw: dict[str, Any], size: int, sigma: float, how: str, seed: list[int]) -> np.ndarray:
    """The original of one request: the sample's path at ``size`` waypoints (0: its own) with jitter."""
    w = np.asarray(raw["trajectory"], dtype=float)
    if size != OWN:
        w = resample(w, size, how)
    return jittered(w, sigma, seed)


# -- one request -----------------------------------------------------------------------------------
Task = dict[str, Any]  #: raw, kind, index, size, sigma, how, parse, checker, seed, timeout


class RequestTimeout(Exception):
    """A request ran past ``--timeout``."""


def _alarm(signum: int, frame: Any) -> None:
    raise RequestTimeout


def _observer_failures(verdict: Any) -> list[str]:
    """The kinds of the observer's failing checks (``distance``, ``smoothness``, ``safety``, ...)."""
    if verdict is None:
        return ["no verdict"]
    kinds = [str(c.kind) for c in verdict.checks if not c.passed]
    return sorted(set(kinds) | set(verdict.failed_sanity))


def _solve(
    mod: dict[str, Any],
    kind: str,
    original: np.ndarray,
    expected: list[dict[str, Any]],
    parse: bool,
    timeout: float,
) -> tuple[Any, bool, Any, str]:
    """(result, the system's success, its verdict against the expected constraints, parse error)."""
    if timeout > 0:  # a worker runs its tasks in its main thread: SIGALRM reaches the request
        signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, timeout)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if parse:  # as gelato eval's method "gelato": the embedded parser, judged on the expected
                from gelato.evaluation import METHODS, EvalSettings, SampleCase

                settings = EvalSettings(methods=("gelato",), kind=kind)
                case = SampleCase(mod, settings)
                row = METHODS["gelato"](case, settings)[0]
                result = case.cache.get("gelato")
                verdict = None if result is None else case.verdict(result.trajectory, result.verdict,
                                                                   result.constraints)  # fmt: skip
                return result, bool(row.get("success")), verdict, str(row.get("error", ""))
            scene = sample_from_dict(mod, source=str(mod.get("id", "?"))).scene
            result = gelato.reshape(original, scene, expected, concurrent=False)
            return result, bool(result.success), result.verdict, ""
    finally:
        if timeout > 0:
            signal.setitimer(signal.ITIMER_REAL, 0.0)


def run_request(task: Task) -> dict[str, Any]:
    """One sample at one size and jitter: reshape, the checker on a success, the numbers."""
    raw, kind, index, size, sigma = task["raw"], task["kind"], task["index"], task["size"], task["sigma"]
    how, parse, seed, timeout = task["how"], task["parse"], task["seed"], float(task["timeout"])
    checker_path = task["checker"]
    ind = load_checker(checker_path)
    sid = str(raw.get("id", index))
    original = request_path(raw, size, sigma, how, [seed, index, size, round(sigma * 1e6)])
    expected = [dict(c) for c in (raw.get("expected") or {}).get("constraints", [])]
    feasible = (raw.get("expected") or {}).get("feasible", True) is not False
    rec: dict[str, Any] = {
        "id": sid, "set": kind, "size": size, "jitter": sigma, "n_waypoints": len(original),
        "feasible": feasible,
    }  # fmt: skip
    mod = dict(raw, trajectory=original.tolist())
    mod["expected"] = {k: v for k, v in (raw.get("expected") or {}).items() if k != "trajectory"}
    t0 = time.perf_counter()
    try:
        result, success, verdict, parse_error = _solve(mod, kind, original, expected, parse, timeout)
    except Exception as exc:  # a bad sample (GelatoError), a timeout or a crash: a failed request
        why = "crash"
        if isinstance(exc, (RequestTimeout, GelatoError)):
            why = "timeout" if isinstance(exc, RequestTimeout) else "error"
        rec.update(error=f"{why}: {type(exc).__name__}: {exc}", success=False, confirmed=False, false=[],
                   seconds=time.perf_counter() - t0, observer_failures=[why], observer_detail=[])  # fmt: skip
        return rec
    rec["seconds"] = time.perf_counter() - t0
    if parse:
        rec["parse_error"] = parse_error
    rec["error"] = ""
    rec["success"] = success
    rec["agent"] = "" if result is None else str(result.agent or "")
    rec["observer_failures"] = [] if success else _observer_failures(verdict)
    rec["observer_detail"] = [] if success or verdict is None else verdict.failures()[:3]
    rec["false"] = []
    t1 = time.perf_counter()
    if success and result is not None:
        checker = ind.Checker(ind.IndependentScene(mod), original, np.asarray(result.trajectory), expected)
        found = ind.failures(checker.run())
        rec["false"] = [{"rule": rule_key(f.rule), "constraint": f.constraint, "text": str(f)} for f in found]
        rec["unchecked"] = sorted(set(checker.unchecked))
    rec["confirmed"] = bool(success and not rec["false"])
    rec["check_seconds"] = time.perf_counter() - t1
    return rec


def _init_worker(checker_path: str, level: int, warm: Task | None) -> None:
    logging.getLogger("gelato.engine").setLevel(level)
    load_checker(checker_path)
    if warm is not None:  # load the numba caches and warm imports before any timed request
        run_request(warm)


def run_all(tasks: list[Task], checker: str, workers: int) -> list[dict[str, Any]]:
    # the longest requests first: the pool's last minutes are not one 5,000-waypoint solve alone
    order = sorted(range(len(tasks)), key=lambda i: -(tasks[i]["size"] or 1))
    warm = next((t for t in tasks if t["size"] == OWN), tasks[0])
    run_request(warm)  # compiles (or loads) the numba caches the workers then load
    if workers <= 1 or len(tasks) < 2:
        done = [run_request(tasks[i]) for i in order]
    else:
        # fresh interpreters (spawn), never a fork of a process that may run numba's threads
        ctx = multiprocessing.get_context("spawn")
        level = logging.getLogger("gelato.engine").level
        with ProcessPoolExecutor(
            workers, mp_context=ctx, initializer=_init_worker, initargs=(checker, level, warm)
        ) as ex:
            done = list(ex.map(run_request, [tasks[i] for i in order], chunksize=1))
    out: list[dict[str, Any]] = [{}] * len(tasks)
    for i, rec in zip(order, done, strict=True):
        out[i] = rec
    return out


# -- the figures -----------------------------------------------------------------------------------
def _pct(a: int, b: int) -> float:
    return 100.0 * a / b if b else float("nan")


def summarise(recs: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(recs)
    secs = np.array([r["seconds"] for r in recs] or [0.0])
    succ = sum(r["success"] for r in recs)
    conf = sum(r["confirmed"] for r in recs)
    false = [r for r in recs if r["success"] and r["false"]]
    return {
        "n": n,
        "waypoints": sorted({r["n_waypoints"] for r in recs}),
        "success": succ,
        "confirmed": conf,
        "false": len(false),
        "success_pct": _pct(succ, n),
        "confirmed_pct": _pct(conf, n),
        "errors": sum(bool(r.get("error")) for r in recs),
        "timeouts": sum(str(r.get("error", "")).startswith("timeout") for r in recs),
        "median_s": float(np.median(secs)),
        "p95_s": float(np.percentile(secs, 95)),
        "check_median_s": float(np.median([r.get("check_seconds", 0.0) for r in recs] or [0.0])),
        "false_ids": [r["id"] for r in false],
    }


def goals(row: dict[str, Any], base: dict[str, Any], size: int, is_base: bool) -> dict[str, str]:
    """PASS / MISS of each goal of the issue for one configuration ("-" where it does not apply)."""

    def mark(ok: bool) -> str:
        return "PASS" if ok else "MISS"

    return {
        "succ": "base" if is_base else mark(base["confirmed_pct"] - row["confirmed_pct"] <= 2.0 + 1e-9),
        "false": mark(row["false"] == 0),
        "x6": mark(row["median_s"] <= 6.0 * base["median_s"]) if size == 1500 else "-",
        "p95": mark(row["p95_s"] <= 4.0 * row["median_s"]) if size == 1500 else "-",
        "1s": mark(row["median_s"] <= 1.0) if size == 5000 else "-",
    }


def _size_name(size: int) -> str:
    return "own" if size == OWN else f"{size:,}"


HEADER = (
    f"| {'set':5s} | {'N':>5s} | {'jitter':>6s} | {'n':>3s} | {'success':>7s} | {'confirmed':>9s} | "
    f"{'Δ pts':>6s} | {'false':>5s} | {'t/o':>3s} | {'med s':>6s} | {'p95 s':>6s} | {'p95/med':>7s} | "
    f"{'med/own':>7s} | "
    f"{'succ':4s} | {'false':5s} | {'x6':4s} | {'p95':4s} | {'1s':4s} |"
)


def print_row(kind: str, size: int, sigma: float, s: dict[str, Any], base: dict[str, Any]) -> None:
    g = s["goals"]
    delta = s["confirmed_pct"] - base["confirmed_pct"]
    ratio = s["median_s"] / base["median_s"] if base["median_s"] > 0 else float("nan")
    print(
        f"| {kind:5s} | {_size_name(size):>5s} | {sigma * 1000:4.1f}mm | {s['n']:3d} | "
        f"{s['success_pct']:6.1f}% | {s['confirmed_pct']:8.1f}% | {delta:+6.1f} | {s['false']:5d} | "
        f"{s['timeouts']:3d} | "
        f"{s['median_s']:6.2f} | {s['p95_s']:6.2f} | {s['p95_s'] / max(s['median_s'], 1e-9):7.1f} | "
        f"{ratio:7.1f} | {g['succ']:4s} | {g['false']:5s} | {g['x6']:4s} | {g['p95']:4s} | {g['1s']:4s} |"
    )


def reasons(
    recs: dict[tuple[int, float], list[dict[str, Any]]], base_key: tuple[int, float], examples: int
) -> dict[str, Any]:
    """Per configuration: the observer's failing checks on the samples lost against the baseline, and
    the checker's failing rules on the false successes (with ids)."""
    base_ok = {r["id"] for r in recs[base_key] if r["confirmed"]}
    out: dict[str, Any] = {}
    for (size, sigma), rs in recs.items():
        lost = [r for r in rs if r["id"] in base_ok and not r["confirmed"]]
        gained = [r for r in rs if r["id"] not in base_ok and r["confirmed"]]
        obs: Counter[str] = Counter()
        for r in lost:
            if not r["success"]:
                obs.update(r["observer_failures"])
        chk: Counter[str] = Counter()
        chk_ex: dict[str, list[str]] = defaultdict(list)
        for r in rs:
            if r["success"] and r["false"]:
                for key in sorted({f["rule"] for f in r["false"]}):
                    chk[key] += 1
                    if len(chk_ex[key]) < examples:
                        text = next(f["text"] for f in r["false"] if f["rule"] == key)
                        chk_ex[key].append(f"{r['id']}: {text}")
        all_obs: Counter[str] = Counter(k for r in rs if not r["success"] for k in r["observer_failures"])
        out[f"{size}/{sigma:g}"] = {
            "size": size,
            "jitter": sigma,
            "lost": len(lost),
            "lost_ids": [r["id"] for r in lost][:examples],
            "gained": len(gained),
            "lost_by_observer_check": dict(obs.most_common()),
            "failures_by_observer_check": dict(all_obs.most_common()),
            "false_by_checker_rule": dict(chk.most_common()),
            "false_examples": dict(chk_ex),
            "errors": sum(bool(r.get("error")) for r in rs),
            "error_examples": [f"{r['id']}: {r['error'][:200]}" for r in rs if r.get("error")][:examples],
        }
    return out


def print_reasons(kind: str, why: dict[str, Any]) -> None:
    print(f"\n{kind}: why requests fail (observer's failing checks; checker's rules on false successes)")
    for v in why.values():
        lost = (
            f"lost vs own-N {v['lost']} {v['lost_ids']}, gained {v['gained']}; "
            f"lost by check {v['lost_by_observer_check'] or '{}'}"
        )
        print(
            f"  N {_size_name(v['size']):>5s}, jitter {v['jitter'] * 1000:.1f} mm: {lost}; "
            f"all failures by check {v['failures_by_observer_check'] or '{}'}"
        )
        if v["errors"]:
            print(f"    errors {v['errors']}: {v['error_examples']}")
        if v["false_by_checker_rule"]:
            print(f"    false successes by checker rule {v['false_by_checker_rule']}")
            for rule, ex in v["false_examples"].items():
                for e in ex:
                    print(f"      [{rule}] {e}")


Printed = list[tuple[str, int, float, dict[str, Any], dict[str, Any]]]


def report_set(
    kind: str,
    n_samples: int,
    flat: list[dict[str, Any]],
    sizes: list[int],
    jitters: list[float],
    examples: int,
    note: str,
    printed: Printed,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Print one set's table and failure reasons from its request records; return (rows, reasons)."""
    recs: dict[tuple[int, float], list[dict[str, Any]]] = defaultdict(list)
    for r in flat:
        recs[(r["size"], r["jitter"])].append(r)
    base_key = (OWN, 0.0)
    base = summarise(recs[base_key])
    rows = {}
    print(f"\n== {kind}: {n_samples} samples, own N {base['waypoints']}, {note}")
    print(HEADER)
    print("|" + "|".join("---" for _ in range(18)) + "|")
    for size in sizes:
        for sigma in jitters:
            if not recs.get((size, sigma)):
                continue
            s = summarise(recs[(size, sigma)])
            s["goals"] = goals(s, base, size, (size, sigma) == base_key)
            rows[f"{size}/{sigma:g}"] = {"size": size, "jitter": sigma, **s}
            print_row(kind, size, sigma, s, base)
            printed.append((kind, size, sigma, s, base))
    why = reasons(recs, base_key, examples)
    print_reasons(kind, why)
    return rows, why


def print_goals(printed: Printed) -> dict[str, int]:
    """The count of PASS per goal over every printed row; returns the misses per goal."""
    misses = Counter(g for *_, s, _b in printed for g, v in s["goals"].items() if v == "MISS")
    total = Counter(g for *_, s, _b in printed for g, v in s["goals"].items() if v in ("PASS", "MISS"))
    print("\ngoals: " + ", ".join(f"{g} {total[g] - misses[g]}/{total[g]} PASS" for g in total))
    return dict(misses)


def replot(path: Path, examples: int) -> None:
    """The tables of a saved ``--json`` again, from its records (nothing is solved)."""
    data = json.loads(path.read_text(encoding="utf-8"))
    print(
        f"from {path}: gelato {data['gelato']}; checker {data['checker']}; seed {data['seed']}, "
        f"n {data['n']}, "
        f"upsample {data['upsample']}, {'parsed instructions' if data['parse'] else 'expected constraints'}"
    )
    printed: Printed = []
    for kind, v in data["sets"].items():
        note = f"wall {v['wall_s']:.0f} s (generation {v['generate_s']:.0f} s)"
        report_set(kind, v["samples"], v["records"], data["sizes"], data["jitter"], examples, note, printed)
    print_goals(printed)


def load_samples(kind: str, n: int, seed: int, root: Path, workers: int) -> list[dict[str, Any]]:
    folder = root / kind
    generate_dataset(kind, n, seed, folder, workers=workers)
    lines = (folder / "samples.jsonl").read_text(encoding="utf-8").splitlines()
    return [json.loads(line) for line in lines if line.strip()]


def _ints(text: str) -> list[int]:
    return [OWN if t.strip() == "own" else int(t.strip().replace(",", "").replace("_", "")) for t in
            text.split(",") if t.strip()]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=60, help="samples per set")
    parser.add_argument("--seed", type=int, default=5151, help="generation seed (fresh: not a tuned one)")
    parser.add_argument("--sets", default=",".join(SETS), help="datasets, comma-separated")
    parser.add_argument("--sizes", default="own,500,1500,5000", help="waypoint counts; 'own' = as generated")
    parser.add_argument("--jitter", default="0,0.001", help="jitter standard deviations, metres")
    parser.add_argument("--upsample", choices=["linear", "smooth"], default="linear")
    parser.add_argument("--parse", action="store_true", help="reshape from the instruction text")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--timeout", type=float, default=30.0,
        help="seconds a request may run before it is stopped and counted a failure (0: no limit)",
    )  # fmt: skip
    parser.add_argument("--checker", type=Path, default=DEFAULT_CHECKER, help="the independent checker file")
    parser.add_argument("--json", type=Path, default=None, help="write the numbers (and per-request records)")
    parser.add_argument("--examples", type=int, default=3, help="ids listed per failing rule")
    parser.add_argument("--replot", type=Path, default=None, help="print the tables of a saved --json again")
    args = parser.parse_args()
    if args.replot:
        replot(args.replot, args.examples)
        return
    logging.getLogger("gelato.engine").setLevel(logging.ERROR)
    checker = str(args.checker.resolve())
    load_checker(checker)
    sizes = _ints(args.sizes)
    if OWN not in sizes:
        sizes = [OWN, *sizes]  # the baseline is always measured
    jitters = [float(j) for j in args.jitter.split(",") if j.strip()]
    if 0.0 not in jitters:
        jitters = [0.0, *jitters]
    source = str(Path(gelato.__file__).resolve().parent)
    print(
        f"gelato from {source}; checker {checker}; seed {args.seed}, n {args.n}, sizes {args.sizes}, "
        f"jitter {jitters} m, upsample {args.upsample}, "
        f"{'parsed instructions' if args.parse else 'expected constraints'}; {args.workers} workers, "
        f"{os.cpu_count()} cores; load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    )
    out: dict[str, Any] = {
        "seed": args.seed, "n": args.n, "sizes": sizes, "jitter": jitters, "upsample": args.upsample,
        "parse": args.parse, "gelato": source, "checker": checker, "sets": {},
    }  # fmt: skip
    printed: Printed = []
    t_all = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for kind in [k.strip() for k in args.sets.split(",") if k.strip()]:
            t0 = time.perf_counter()
            samples = load_samples(kind, args.n, args.seed, Path(tmp), args.workers)
            t1 = time.perf_counter()
            tasks: list[Task] = [
                {
                    "raw": raw,
                    "kind": kind,
                    "index": i,
                    "size": size,
                    "sigma": sigma,
                    "how": args.upsample,
                    "parse": args.parse,
                    "checker": checker,
                    "seed": args.seed,
                    "timeout": args.timeout,
                }
                for i, raw in enumerate(samples)
                for size in sizes
                for sigma in jitters
            ]
            flat = run_all(tasks, checker, args.workers)
            wall = time.perf_counter() - t1
            note = f"wall {wall:.0f} s (generation {t1 - t0:.0f} s)"
            rows, why = report_set(kind, len(samples), flat, sizes, jitters, args.examples, note, printed)
            out["sets"][kind] = {
                "samples": len(samples), "wall_s": wall, "generate_s": t1 - t0, "rows": rows,
                "reasons": why, "records": flat,
            }  # fmt: skip
    out["goals_missed"] = print_goals(printed)
    print(f"total wall {time.perf_counter() - t_all:.0f} s")
    write_report(args.json, out)


if __name__ == "__main__":
    main()
