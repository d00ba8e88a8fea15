"""Loopholes (issue #19): successes of the whole system that an independent check does not confirm.

For DS.1, DS.2 and DS.3 (fresh samples, ``--seed``) each sample is reshaped **from its instruction text**
as ``gelato eval`` does it — the method ``gelato`` of :data:`gelato.evaluation.METHODS` on a
:class:`~gelato.evaluation.SampleCase`: the embedded parser, the four agents, the observer, up to three
refinement rounds and the certified stage — and the row's ``success`` is taken as gelato reports it
(its observer against the sample's **expected** constraints). Every success is then re-judged against
the same expected constraints by the independent checker ``tests/agents/independent.py`` (its own
sampled geometry, its own statement of the rules; loaded by file path with ``--checker``, so the code
measured can be another tree's: ``PYTHONPATH=OTHER/src``). A **false success** is a success the checker
finds a failed rule in.

Printed per dataset: samples, feasible ones (``expected.feasible`` not false), success over all and over
the feasible, per category (each of ``meta.categories`` a sample holds; success of its feasible
samples), the infeasible samples diagnosed (success false with a non-empty ``conflicts``, and by the
conflict's ``rule``), successes on infeasible samples, the false successes by rule with a few ids, and
the median / p95 seconds per sample (parse + reshape, in a worker).

Baseline, measured in the same run on the same samples: **doing nothing** (the input path returned
unchanged, ``gelato eval``'s ``copy``), judged by gelato's observer and by the checker. A rule that
passes the unchanged path is a loophole by itself ("doing nothing never passes"); the system's success
is printed as a ratio to it where it is not zero.

Run: python benchmarks/loopholes.py [--n 300] [--seed 4051] [--workers 2] [--kinds ds1,ds2,ds3]
         [--checker tests/agents/independent.py] [--json OUT.json] [--examples 5]
     PYTHONPATH=/tmp/before/src python benchmarks/loopholes.py \
         --checker /work/main/tests/agents/independent.py
(numba caches its kernels per source tree: the first run on a tree compiles them.)
"""

from __future__ import annotations

import argparse
import json
import logging
import multiprocessing
import os
import tempfile
import time
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from _checker import DEFAULT_CHECKER, load_checker, rule_key, write_report

import gelato
from gelato.datasets import generate_dataset
from gelato.errors import GelatoError
from gelato.evaluation import METHODS, EvalSettings, SampleCase

KINDS = ("ds1", "ds2", "ds3")


def _findings_text(findings: Iterable[Any], constraints: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for f in findings:
        c = constraints[f.constraint] if f.constraint is not None else None
        out.append(
            {
                "rule": rule_key(f.rule),
                "constraint": f.constraint,
                "type": None if c is None else c.get("type"),
                "text": str(f),
            }
        )
    return out


def run_sample(args: tuple[dict[str, Any], str, str]) -> dict[str, Any]:
    """One sample: gelato as ``gelato eval`` runs it, then the checker on its success and on the input."""
    raw, kind, checker_path = args
    ind = load_checker(checker_path)
    settings = EvalSettings(methods=("gelato",), kind=kind)
    sid = str(raw.get("id", "?"))
    expected = [dict(c) for c in (raw.get("expected") or {}).get("constraints", [])]
    feasible = (raw.get("expected") or {}).get("feasible", True) is not False
    meta = raw.get("meta") or {}
    categories = sorted({str(c) for c in meta.get("categories") or [c.get("type") for c in expected]})
    rec: dict[str, Any] = {"id": sid, "categories": categories, "feasible": feasible}
    t0 = time.perf_counter()
    try:
        case = SampleCase(raw, settings)
        row = METHODS["gelato"](case, settings)[0]
    except GelatoError as exc:  # a bad sample (as gelato eval's error row)
        rec.update(error=f"bad sample: {exc}", success=False, self_success=False, seconds=0.0,
                   conflicts=[], false=[], copy_success=False, copy_checker=False)  # fmt: skip
        return rec
    rec["seconds"] = time.perf_counter() - t0
    result = case.cache.get("gelato")
    rec["error"] = row.get("error", "")
    rec["success"] = bool(row.get("success"))
    rec["self_success"] = bool(row.get("self_success"))
    rec["diagnosed"] = row.get("diagnosed", "")
    rec["conflicts"] = [
        {"rule": str(c.get("rule", "")), "constraints": list(c.get("constraints", []))}
        for c in (getattr(result, "conflicts", ()) or ())
    ]
    scene = ind.IndependentScene(raw)
    original = case.original
    t1 = time.perf_counter()
    rec["false"] = []
    if rec["success"] and result is not None:
        checker = ind.Checker(scene, original, np.asarray(result.trajectory, dtype=float), expected)
        rec["false"] = _findings_text(ind.failures(checker.run()), expected)
        rec["unchecked"] = sorted(set(checker.unchecked))
    # the baseline: the input path unchanged, judged by gelato's observer and by the checker
    verdict = case.verdict(original)
    rec["copy_success"] = bool(verdict is not None and verdict.success)
    copy_failed = ind.failures(ind.Checker(scene, original, original, expected).run()) if expected else [1]
    rec["copy_checker"] = not copy_failed
    rec["copy_checker_rules"] = [] if not expected else sorted({rule_key(f.rule) for f in copy_failed})
    rec["check_seconds"] = time.perf_counter() - t1
    return rec


def _init_worker(checker_path: str, level: int) -> None:
    logging.getLogger("gelato.engine").setLevel(level)
    load_checker(checker_path)


def run_all(samples: list[dict[str, Any]], kind: str, checker: str, workers: int) -> list[dict[str, Any]]:
    tasks = [(raw, kind, checker) for raw in samples]
    if workers <= 1 or len(tasks) < 2:
        return [run_sample(t) for t in tasks]
    first = run_sample(tasks[0])  # compiles (or loads) the numba caches the workers then load
    # fresh interpreters (spawn), never a fork of a process that may run numba's threads
    ctx = multiprocessing.get_context("spawn")
    level = logging.getLogger("gelato.engine").level
    with ProcessPoolExecutor(
        workers, mp_context=ctx, initializer=_init_worker, initargs=(checker, level)
    ) as ex:
        rest = list(ex.map(run_sample, tasks[1:], chunksize=4))
    return [first, *rest]


def _pct(a: int, b: int) -> str:
    return f"{100.0 * a / b:5.1f} %" if b else "   n/a "


def summarise(kind: str, recs: list[dict[str, Any]], examples: int) -> dict[str, Any]:
    n = len(recs)
    feas = [r for r in recs if r["feasible"]]
    infeas = [r for r in recs if not r["feasible"]]
    succ = [r for r in recs if r["success"]]
    false = [r for r in succ if r["false"]]
    by_rule: Counter[str] = Counter()
    by_rule_examples: dict[str, list[str]] = defaultdict(list)
    for r in false:
        for key in sorted({f["rule"] for f in r["false"]}):
            by_rule[key] += 1
            if len(by_rule_examples[key]) < examples:
                text = next(f["text"] for f in r["false"] if f["rule"] == key)
                by_rule_examples[key].append(f"{r['id']}: {text}")
    cats: dict[str, dict[str, int]] = defaultdict(lambda: {"n": 0, "feasible": 0, "success": 0, "false": 0})
    for r in recs:
        for c in r["categories"]:
            cats[c]["n"] += 1
            if r["feasible"]:
                cats[c]["feasible"] += 1
                cats[c]["success"] += int(r["success"])
                cats[c]["false"] += int(bool(r["success"] and r["false"]))
    diag = [r for r in infeas if not r["success"] and r["conflicts"]]
    diag_rules: Counter[str] = Counter(c["rule"] or "?" for r in diag for c in r["conflicts"])
    secs = np.array([r["seconds"] for r in recs if not r.get("error", "").startswith("bad sample")] or [0.0])
    copy_obs = sum(r["copy_success"] for r in recs)
    copy_ind = sum(r["copy_checker"] for r in recs)
    copy_obs_feas = sum(r["copy_success"] for r in feas)
    return {
        "kind": kind,
        "n": n,
        "feasible": len(feas),
        "success": len(succ),
        "success_feasible": sum(r["success"] for r in feas),
        "self_success": sum(r["self_success"] for r in recs),
        "parse_errors": sum(bool(r.get("error")) for r in recs),
        "infeasible": len(infeas),
        "infeasible_diagnosed": len(diag),
        "infeasible_diagnosed_expected_group": sum(r.get("diagnosed") is True for r in infeas),
        "diagnosed_by_rule": dict(diag_rules),
        "success_on_infeasible": [r["id"] for r in infeas if r["success"]],
        "false_successes": len(false),
        "false_by_rule": dict(by_rule),
        "false_examples": dict(by_rule_examples),
        "false_ids": [r["id"] for r in false],
        "categories": {k: dict(v) for k, v in sorted(cats.items())},
        "median_s": float(np.median(secs)),
        "p95_s": float(np.percentile(secs, 95)),
        "check_median_s": float(np.median([r.get("check_seconds", 0.0) for r in recs])),
        "copy_success": copy_obs,
        "copy_success_feasible": copy_obs_feas,
        "copy_checker_pass": copy_ind,
        "copy_success_ids": [r["id"] for r in recs if r["copy_success"]][:20],
        "unchecked_types": sorted({t for r in recs for t in r.get("unchecked", [])}),
    }


def print_summary(s: dict[str, Any]) -> None:
    n, nf = s["n"], s["feasible"]
    print(
        f"\n== {s['kind']}: n {n}, feasible {nf}, infeasible {s['infeasible']}, "
        f"parse errors {s['parse_errors']}"
    )
    print(f"  success               {s['success']:4d} / {n:4d}  {_pct(s['success'], n)}")
    print(f"  success of feasible   {s['success_feasible']:4d} / {nf:4d}  {_pct(s['success_feasible'], nf)}")
    base = s["copy_success_feasible"]
    ratio = f"x{s['success_feasible'] / base:.1f}" if base else "(baseline 0)"
    print(
        f"  baseline: unchanged path, success by gelato's observer {s['copy_success']} "
        f"({base} of feasible), by the checker {s['copy_checker_pass']}; system / baseline {ratio}"
    )
    print(f"  {'category':14s} {'n':>5s} {'feas':>5s} {'success':>8s} {'of feas':>8s} {'false':>6s}")
    for cat, v in s["categories"].items():
        print(
            f"  {cat:14s} {v['n']:5d} {v['feasible']:5d} {v['success']:8d} "
            f"{_pct(v['success'], v['feasible']):>8s} {v['false']:6d}"
        )
    ni = s["infeasible"]
    print(
        f"  infeasible diagnosed (success false, conflicts named) {s['infeasible_diagnosed']} / {ni} "
        f"{_pct(s['infeasible_diagnosed'], ni)}; "
        f"the expected group {s['infeasible_diagnosed_expected_group']}; "
        f"by rule {s['diagnosed_by_rule'] or '{}'}"
    )
    if s["success_on_infeasible"]:
        print(
            f"  success on an infeasible sample: {len(s['success_on_infeasible'])} "
            f"{s['success_on_infeasible'][:5]}"
        )
    print(
        f"  FALSE SUCCESSES {s['false_successes']} of {s['success']} successes "
        f"{_pct(s['false_successes'], s['success'])}; by rule {s['false_by_rule'] or '{}'}"
    )
    for rule, ex in s["false_examples"].items():
        for e in ex:
            print(f"    [{rule}] {e}")
    if s["unchecked_types"]:
        print(f"  constraint types the checker does not judge: {s['unchecked_types']}")
    print(
        f"  seconds per sample (parse + reshape): median {s['median_s']:.2f}, p95 {s['p95_s']:.2f}; "
        f"checker median {s['check_median_s']:.2f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=300, help="samples per dataset")
    parser.add_argument("--seed", type=int, default=4051, help="generation seed (fresh: not a tuned one)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--kinds", default=",".join(KINDS), help="datasets, comma-separated")
    parser.add_argument("--checker", type=Path, default=DEFAULT_CHECKER, help="the independent checker file")
    parser.add_argument("--json", type=Path, default=None, help="write the numbers (and per-sample records)")
    parser.add_argument("--examples", type=int, default=5, help="ids listed per failing rule")
    args = parser.parse_args()
    logging.getLogger("gelato.engine").setLevel(logging.ERROR)
    checker = str(args.checker.resolve())
    load_checker(checker)
    print(
        f"gelato from {Path(gelato.__file__).resolve().parent}; checker {checker}; seed {args.seed}, "
        f"n {args.n}, {args.workers} workers, {os.cpu_count()} cores; load average "
        f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    )
    source = str(Path(gelato.__file__).resolve().parent)
    out: dict[str, Any] = {
        "seed": args.seed,
        "n": args.n,
        "gelato": source,
        "checker": checker,
        "datasets": {},
    }
    with tempfile.TemporaryDirectory() as tmp:
        for kind in [k.strip() for k in args.kinds.split(",") if k.strip()]:
            t0 = time.perf_counter()
            folder = Path(tmp) / kind
            generate_dataset(kind, args.n, args.seed, folder, workers=args.workers)
            lines = (folder / "samples.jsonl").read_text(encoding="utf-8").splitlines()
            samples = [json.loads(line) for line in lines if line.strip()]
            t1 = time.perf_counter()
            recs = run_all(samples, kind, checker, args.workers)
            wall = time.perf_counter() - t1
            s = summarise(kind, recs, args.examples)
            s.update(generate_s=t1 - t0, wall_s=wall)
            print_summary(s)
            print(f"  wall {wall:.0f} s for {len(recs)} samples (generation {t1 - t0:.0f} s)")
            out["datasets"][kind] = {**s, "samples": recs}
    print()
    write_report(args.json, out)


if __name__ == "__main__":
    main()
