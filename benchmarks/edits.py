"""Edits beyond one constraint per object (issue #21): parses, end-to-end results and costs.

For the development and held-out sets (``tests/language/data/edits_dev.json``, ``edits_heldout.json``, and the
second round's ``edits_dev2.json`` / ``edits_heldout2.json``;
scenes in ``tests/language/data/edits_scenes/``), per set and per kind (an item counts in each of its
tags):

- **exact parses**, scored with ``benchmarks/open_ended.py``'s matching (imported, not copied);
- **end to end**: every item whose parse succeeded and asks for something is run through
  ``gelato.reshape`` on a path across its scene (:func:`path_across`: over the small objects, with two
  sharp corners, a climb and a descent). **Done** = gelato says success *and* the independent checker
  (``tests/agents/independent.py``, loaded from its file) finds no failed rule; **proved** = no success,
  with a proved conflict; **not done** = neither; **false success** = gelato's success that the checker
  rejects; a **crash** (an exception in parsing, reshaping or checking) is counted, never a stop;
- **silent wrong answers** (goal 0): a false success, or a result called complete (success, nothing
  unsupported) on a parse that was wrong, or a parse that reported nothing unsupported but was wrong
  (``open_ended``'s "silent" and "wrong, reported complete");
- with ``--expected`` (default on), the same end to end from the set's *expected* records (the first
  alternative; parse-independent: what the engine and the observer do when the words are understood);
- **cost** (N = 100, the kitchen path, one constraint per new type, median of repeats): the observer's
  check (``gelato.agents.observe`` of the engine's result with the constraint minus the same call on the
  same result with none, the two called alternately: a moved path costs the safety and sanity checks
  more, which is not the type's check) — per observation of a judge built once per request (as the
  agents and the refinement use it: ``Observer(original, scene, [record]).observe``), with the judge's
  one-time set-up (the reference after the shape edits) and the one-shot ``observe()`` beside it; and
  the engine's edit (``gelato.engine.solve`` under the constraint's fields minus under no fields,
  alike); goal <= 1 ms each. The solve includes the iterations the fields drive, not only the
  edit itself.

Run: ``python benchmarks/edits.py [--sets dev heldout] [--no-expected] [--no-cost] [--repeats R]
[--path across|terrain] [--failures N] [--json OUT.json]`` (a few minutes; ``--path terrain`` runs
every item on a harder path that follows the objects' heights). ``PYTHONPATH=OTHER/src`` measures
another checkout's code with this tree's sets and checker.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import traceback
from collections import Counter, defaultdict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import open_ended
from _checker import DEFAULT_CHECKER, load_checker, rule_key, write_report
from _timing import median_time

import gelato

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "language" / "data"
SCENES = DATA / "edits_scenes"
SETS = {
    "dev": DATA / "edits_dev.json",
    "heldout": DATA / "edits_heldout.json",
    "dev2": DATA / "edits_dev2.json",  # the second round's development set (written before its code)
    "heldout2": DATA / "edits_heldout2.json",  # never tuned on: scored once, at the end of the work
}
#: the constraint types (and profile kinds) of issue #21, the kinds the tables lead with
NEW_KINDS = (
    "extend", "stop", "section", "not_over", "bound", "turn_speed", "smooth_corners", "climb", "profile",
    "pattern",
)  # fmt: skip
OUTCOMES = ("done", "proved", "not_done", "false_success", "crash")


# -- the path -------------------------------------------------------------------------------------
def _extent(obj: Mapping[str, Any]) -> tuple[float, float, float]:
    """``(bounding radius, bottom, top)`` of a primitive along z (rotated ones by their bounding sphere)."""
    z = float(obj["position"][2])
    shape = obj.get("shape")
    if shape == "sphere":
        r = float(obj["radius"])
        return r, z - r, z + r
    if shape == "cuboid":
        size = np.asarray(obj["size"], dtype=float)
        radius, half = 0.5 * float(np.linalg.norm(size)), 0.5 * float(size[2])
    elif shape == "capsule":
        radius = half = 0.5 * float(obj["height"]) + float(obj["radius"])
    elif shape in ("cylinder", "cone"):
        half = 0.5 * float(obj["height"])
        radius = float(np.hypot(obj["radius"], half))
    else:  # a plane
        return 0.0, z, z
    if obj.get("quaternion_xyzw") not in (None, [0, 0, 0, 1], [0.0, 0.0, 0.0, 1.0]):
        return radius, z - radius, z + radius
    return radius, z - half, z + half


def _near_footprint(obj: Mapping[str, Any], xy: np.ndarray, reach: float) -> np.ndarray:
    """``(M,)`` whether each point ``xy`` lies within ``reach`` of the object's footprint seen from above
    (a rotated one: of its bounding circle)."""
    d = xy - np.asarray(obj["position"][:2], dtype=float)
    rotated = obj.get("quaternion_xyzw") not in (None, [0, 0, 0, 1], [0.0, 0.0, 0.0, 1.0])
    if obj.get("shape") == "cuboid" and not rotated:
        half = 0.5 * np.asarray(obj["size"][:2], dtype=float) + reach
        return np.all(np.abs(d) <= half, axis=1)
    radius = _extent(obj)[0] if rotated or "radius" not in obj else float(obj["radius"])
    return np.linalg.norm(d, axis=1) <= radius + reach


def path_across(scene_data: Mapping[str, Any], n: int = 60) -> np.ndarray:
    """A path across the scene's small objects (``(n, 4)``): from 15 cm before them to 15 cm past them
    along x, out to the side of them and back across (two corners of at most about 90 deg, at
    waypoints), 8 cm over the highest of them, climbing 6 cm on the first leg and coming down on the
    last, slow at both ends. Small: less than 50 cm across (cylinders, spheres, capsules and cones count
    as small)."""
    objects = list(scene_data["objects"])
    small = [o for o in objects if max(o.get("size", [0.2, 0.2, 0.2])[:2]) < 0.5] or objects
    p = _route(small, n)
    p[:, 2] += max(_extent(o)[2] for o in small) + 0.08
    return _with_speeds(p)


def _route(small: Sequence[Mapping[str, Any]], n: int) -> np.ndarray:
    """``(n, 3)``: the route over the small objects, z the 6 cm climbed on the first leg (0 at the ends)."""
    pos = np.array([o["position"] for o in small], dtype=float)
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    x0, x1 = lo[0] - 0.15, hi[0] + 0.15
    width = x1 - x0
    ymid, half = 0.5 * (lo[1] + hi[1]), min(max(0.5 * (hi[1] - lo[1]), 0.1), 0.25 * width)
    corners = np.array(
        [
            [x0, ymid, 0.0],
            [x0 + 0.3 * width, ymid + half, 0.06],
            [x0 + 0.7 * width, ymid - half, 0.06],
            [x1, ymid, 0.0],
        ]
    )
    legs = np.linalg.norm(np.diff(corners[:, :2], axis=0), axis=1)
    counts = np.maximum(np.round((n - 1) * legs / legs.sum()).astype(int), 1)
    counts[int(np.argmax(counts))] += (n - 1) - int(counts.sum())
    points = [corners[:1]]
    for k, m in enumerate(counts):
        t = np.arange(1, m + 1)[:, None] / m
        points.append(corners[k] + t * (corners[k + 1] - corners[k]))
    return np.vstack(points)


def _with_speeds(p: np.ndarray) -> np.ndarray:
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(steps)]) / steps.sum()
    return np.column_stack([p, 0.05 + 0.2 * np.sin(np.pi * s)])


def path_terrain(scene_data: Mapping[str, Any], n: int = 60) -> np.ndarray:
    """A harder path across the scene's small objects (``--path terrain``; ``(n, 4)``): the route of
    :func:`path_across`, following the objects it passes over 7 cm above them (the tops of what stands
    within 6 cm of its footprint, a moving maximum over 10 cm of path then a mean over 10 cm, so it climbs
    and drops smoothly; a hanging object is passed under), with 6 cm more climbed on the first leg and
    come down on the last, slow at both ends; hanging: its bottom 5 cm above the top of everything
    large."""
    objects = list(scene_data["objects"])
    small = [o for o in objects if max(o.get("size", [0.2, 0.2, 0.2])[:2]) < 0.5] or objects
    large = [o for o in objects if o not in small]
    floor = max((_extent(o)[2] for o in large), default=min(_extent(o)[1] for o in objects))
    standing = [o for o in objects if o in large or _extent(o)[1] <= floor + 0.05]
    p = _route(small, n)
    xy = p[:, :2]
    ground = np.full(len(p), max(min(_extent(o)[1] for o in objects), 0.0))  # the floor elsewhere
    for o in standing:
        ground = np.where(_near_footprint(o, xy, 0.06), np.maximum(ground, _extent(o)[2]), ground)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    near = np.abs(arc[:, None] - arc[None, :]) <= 0.05
    lifted = np.array([ground[row].max() for row in near]) + 0.07
    p[:, 2] += np.array([lifted[row].mean() for row in near])
    return _with_speeds(p)


# -- one item end to end ----------------------------------------------------------------------------
@dataclass
class Run:
    """One reshape and its independent judgement."""

    outcome: str  # one of OUTCOMES
    constraints: list[dict[str, Any]] = field(default_factory=list)
    success: bool = False
    complete: bool = False
    conflicts: list[str] = field(default_factory=list)
    failed_rules: list[str] = field(default_factory=list)  # the checker's, on a success
    failed_keys: list[str] = field(default_factory=list)  # the same, as rule names without numbers
    gelato_failures: list[str] = field(default_factory=list)  # gelato's, without a success
    unchecked: list[str] = field(default_factory=list)
    seconds: float = 0.0
    error: str = ""


PATHS: dict[str, Callable[[Mapping[str, Any]], np.ndarray]] = {"across": path_across, "terrain": path_terrain}


def run_item(
    checker: Any,
    scene_data: Mapping[str, Any],
    scene: Any,
    constraints: Sequence[Mapping[str, Any]],
    unsupported: Sequence[Any] = (),
    path: str = "across",
) -> Run:
    """Reshape the path across the scene under ``constraints`` and judge it independently."""
    original = PATHS[path](scene_data)
    records = [dict(c) for c in constraints]
    run = _run(checker, scene_data, scene, original, records, unsupported)
    run.constraints = records
    return run


def _run(
    checker: Any,
    scene_data: Mapping[str, Any],
    scene: Any,
    original: np.ndarray,
    constraints: list[dict[str, Any]],
    unsupported: Sequence[Any],
) -> Run:
    t0 = time.perf_counter()
    try:
        result = gelato.reshape(original, scene, constraints, concurrent=False)
        seconds = time.perf_counter() - t0
        if result.success:
            judge = checker.Checker(
                checker.IndependentScene(dict(scene_data)),
                original,
                np.asarray(result.trajectory),
                constraints,
            )
            bad = checker.failures(judge.run())
            run = Run(
                "false_success" if bad else "done",
                success=True,
                complete=not unsupported,
                failed_rules=[str(f) for f in bad],
                failed_keys=[rule_key(f.rule) for f in bad],
                unchecked=sorted(set(judge.unchecked)),
            )
        else:
            conflicts = [f"{c.get('rule')}: {c.get('reason', '')}" for c in result.conflicts]
            run = Run("proved" if conflicts else "not_done", conflicts=conflicts)
            run.gelato_failures = [str(f) for f in result.failures()[:3]]
        run.seconds = seconds
        return run
    except Exception as exc:  # a crash is counted, never a stop
        return Run("crash", seconds=time.perf_counter() - t0, error=_error(exc))


def _error(exc: BaseException) -> str:
    tail = traceback.extract_tb(exc.__traceback__)[-1:]
    where = f" at {Path(tail[0].filename).name}:{tail[0].lineno}" if tail else ""
    return f"{type(exc).__name__}: {exc}{where}"


def _expected_records(item: Mapping[str, Any]) -> list[dict[str, Any]]:
    expect = item["expect"]
    option = (expect.get("alternatives") or [expect.get("constraints") or []])[0]
    return [dict(c) for c in option]


# -- a whole set ------------------------------------------------------------------------------------
@dataclass
class ItemResult:
    item: dict[str, Any]
    exact: bool
    parse_crash: bool
    parse_silent: (
        bool  # open_ended: unsupported/error expected, nothing reported; or wrong, reported complete
    )
    parsed: Any
    run: Run | None = None  # from the parse
    expected_run: Run | None = None  # from the expected records
    reason: str = ""

    @property
    def silent_wrong(self) -> bool:
        """Claimed complete while wrong: a false success, a complete result on a wrong parse, or a wrong
        parse that reported nothing unsupported."""
        if self.run is not None and self.run.outcome == "false_success":
            return True
        if self.run is not None and self.run.complete and not self.exact:
            return True
        return self.parse_silent


def score_set(
    path: Path, checker: Any, expected: bool, log: Any = None, route: str = "across"
) -> tuple[list[ItemResult], dict[str, Any]]:
    items = open_ended.load_set(path)
    scene_files = {
        name: json.loads((SCENES / name).read_text(encoding="utf-8")) for name in {i["scene"] for i in items}
    }
    scenes = {name: gelato.scene.scene_from_dict(data) for name, data in scene_files.items()}
    results = []
    for item in items:
        data, scene = scene_files[item["scene"]], scenes[item["scene"]]
        try:
            outcome = open_ended.score_item(item, scene)
        except Exception as exc:  # the matching itself: counted as a parse crash
            results.append(ItemResult(dict(item), False, True, False, _error(exc), reason="crash"))
            continue
        parsed = outcome.parsed
        res = ItemResult(
            dict(item), bool(outcome.exact), bool(outcome.crash),
            bool(outcome.silent or outcome.wrong_complete),
            parsed, reason=outcome.reason,
        )  # fmt: skip
        if isinstance(parsed, dict) and parsed.get("constraints"):
            uns = parsed.get("unsupported") or ()
            res.run = run_item(checker, data, scene, parsed["constraints"], uns, path=route)
        if expected and not item["expect"].get("error"):
            records = _expected_records(item)
            if records:
                res.expected_run = run_item(checker, data, scene, records, path=route)
        if log is not None:
            log(res)
        results.append(res)
    return results, scene_files


def summarise(name: str, results: Sequence[ItemResult]) -> dict[str, Any]:
    """The set's numbers: overall, per kind (tag), the outcome counts and the silent wrong answers."""

    def block(rs: Sequence[ItemResult]) -> dict[str, Any]:
        parse_ran = [r for r in rs if r.run is not None]
        exact_ran = [r for r in parse_ran if r.exact]
        expected_ran = [r for r in rs if r.expected_run is not None]
        out: dict[str, Any] = {
            "items": len(rs),
            "exact": sum(r.exact for r in rs),
            "parse_crashes": sum(r.parse_crash for r in rs),
            "ran": len(parse_ran),
            "ran_exact": len(exact_ran),
            "e2e_exact": dict(Counter(r.run.outcome for r in exact_ran if r.run)),
            "e2e_all": dict(Counter(r.run.outcome for r in parse_ran if r.run)),
            "done_exact": sum(1 for r in exact_ran if r.run and r.run.outcome == "done"),
            "silent_wrong": sum(r.silent_wrong for r in rs),
            "false_success": sum(1 for r in parse_ran if r.run and r.run.outcome == "false_success"),
            "proved": sum(1 for r in parse_ran if r.run and r.run.outcome == "proved"),
        }
        if expected_ran:
            out["expected_ran"] = len(expected_ran)
            out["e2e_expected"] = dict(
                Counter(r.expected_run.outcome for r in expected_ran if r.expected_run)
            )
        return out

    per_tag: dict[str, list[ItemResult]] = defaultdict(list)
    for r in results:
        for tag in r.item.get("tags", ()):
            per_tag[tag].append(r)
    order = [k for k in NEW_KINDS if k in per_tag] + sorted(k for k in per_tag if k not in NEW_KINDS)
    failing_rules = Counter(
        key for r in results for run in (r.run, r.expected_run) if run is not None for key in run.failed_keys
    )
    return {
        "set": name,
        "overall": block(results),
        "per_kind": {k: block(per_tag[k]) for k in order},
        "checker_rules_failed_on_successes": dict(failing_rules.most_common()),
        "unchecked_types": sorted(
            {t for r in results for run in (r.run, r.expected_run) if run for t in run.unchecked}
        ),
        "items": [
            {
                "id": r.item.get("id"),
                "tags": r.item.get("tags"),
                "scene": r.item["scene"],
                "instruction": r.item["instruction"],
                "exact": r.exact,
                "reason": r.reason,
                "parsed": open_ended.describe_parsed(r.parsed) if isinstance(r.parsed, dict) else r.parsed,
                "silent_wrong": r.silent_wrong,
                "run": asdict(r.run) if r.run else None,
                "expected_run": asdict(r.expected_run) if r.expected_run else None,
            }
            for r in results
        ],
    }


# -- cost -------------------------------------------------------------------------------------------
COST_SCENE = "kitchen.json"


def cost_constraints(original: np.ndarray) -> dict[str, dict[str, Any]]:
    """One record per new type (and profile kind) for the kitchen path of :func:`path_across`."""
    top = float(original[:, 2].max())
    return {
        "extend": {"type": "extend", "direction": "left", "amount": 0.15},
        "stop": {"type": "stop", "target": "vase", "within": 0.15},
        "section": {"type": "section", "event": "after", "target": "red bowl", "speed": 0.1},
        "not_over": {"type": "not_over", "target": "white mug"},
        "bound": {"type": "bound", "direction": "up", "limit": round(top - 0.03, 3)},
        "turn_speed": {"type": "turn_speed", "direction": "slower"},
        "smooth_corners": {"type": "smooth_corners"},
        "climb": {"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.1},
        "profile trapezoidal": {"type": "profile", "kind": "trapezoidal"},
        "profile constant_acceleration": {"type": "profile", "kind": "constant_acceleration"},
        "pattern": {"type": "pattern", "kind": "zigzag", "amplitude": 0.02},
    }


def paired(fn: Callable[[], object], base: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median wall seconds of ``fn`` and of ``base``, called alternately (one untimed call of each first),
    so that both see the same machine."""
    fn(), base()
    a, b = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t1 = time.perf_counter()
        base()
        a.append(t1 - t0)
        b.append(time.perf_counter() - t1)
    return float(np.median(a)), float(np.median(b))


def measure_costs(repeats: int, n: int = 100) -> dict[str, Any]:
    """Per type: the observer's check and the engine's edit at ``n`` waypoints, median microseconds,
    each against its baseline measured alongside it (observe with no constraint; solve under no fields)."""
    from gelato.agents import Observer, observe
    from gelato.engine import build_fields, solve

    data = json.loads((SCENES / COST_SCENE).read_text(encoding="utf-8"))
    scene = gelato.scene.scene_from_dict(data)
    original = path_across(data, n)
    out: dict[str, Any] = {"n": n, "scene": COST_SCENE, "repeats": repeats, "types": {}}
    try:
        empty = build_fields(scene, [])
        base_solve = partial(solve, original, empty)
        base_observe = partial(observe, original, original, scene, [])
        out["baseline_us"] = {
            "observe": 1e6 * median_time(base_observe, repeats),
            "solve": 1e6 * median_time(base_solve, repeats),
        }
    except Exception as exc:
        out["error"] = _error(exc)
        return out
    for name, record in cost_constraints(original).items():
        row: dict[str, Any] = {"record": record}
        modified = original
        try:
            fields = build_fields(scene, [record])
            t, t0 = paired(partial(solve, original, fields), base_solve, repeats)
            row["solve_us"], row["engine_us"] = 1e6 * t, 1e6 * (t - t0)
            row["engine_ratio"] = t / t0 if t0 > 0 else None
            modified = np.asarray(solve(original, fields).trajectory)
        except Exception as exc:
            row["engine_error"] = _error(exc)
        try:
            # the baseline judges the same modified path with no constraint: a moved path costs the
            # safety and sanity checks more than an unmoved one, and that is not this type's check
            same_path = partial(observe, original, modified, scene, [])
            t, t0 = paired(partial(observe, original, modified, scene, [record]), same_path, repeats)
            row["observe_us"], row["oneshot_us"] = 1e6 * t, 1e6 * (t - t0)
            # as the agents judge: one Observer per request (its set-up: the reference after the shape
            # edits, the original's clearances), then one observation per attempt
            judge, bare = Observer(original, scene, [record]), Observer(original, scene, [])
            t, t0 = paired(partial(judge.observe, modified), partial(bare.observe, modified), repeats)
            row["check_us"], row["check_ratio"] = 1e6 * (t - t0), (t / t0 if t0 > 0 else None)
            build, build_bare = (
                partial(Observer, original, scene, [record]),
                partial(Observer, original, scene, []),
            )
            t, t0 = paired(build, build_bare, repeats)
            row["setup_us"] = 1e6 * (t - t0)
        except Exception as exc:
            row["check_error"] = _error(exc)
        out["types"][name] = row
    return out


# -- printing -------------------------------------------------------------------------------------
def _pct(a: int, b: int) -> str:
    return f"{100.0 * a / b:.0f} %" if b else "-"


def _counts(c: Mapping[str, int]) -> str:
    return " ".join(f"{k}={c[k]}" for k in OUTCOMES if c.get(k)) or "-"


def print_set(summary: Mapping[str, Any], failures: int) -> None:
    o = summary["overall"]
    print(f"\n## {summary['set']}: {o['items']} instructions")
    print(
        f"exact parses: {o['exact']}/{o['items']} = {_pct(o['exact'], o['items'])}; "
        f"parse crashes: {o['parse_crashes']}"
    )
    print(
        f"end to end (parse exact, asks for something): {o['done_exact']}/{o['ran_exact']} done "
        f"({_counts(o['e2e_exact'])}); all parsed: {_counts(o['e2e_all'])}"
    )
    if "e2e_expected" in o:
        print(f"end to end from the expected records: {_counts(o['e2e_expected'])} of {o['expected_ran']}")
    print(f"silent wrong answers (goal 0): {o['silent_wrong']} (false successes {o['false_success']})")
    print(f"conflicts proved: {o['proved']}")
    print()
    print(
        "| kind | items | exact | e2e done / ran (exact parses) | e2e outcomes (exact) | from expected "
        "| silent |"
    )
    print("|---|---|---|---|---|---|---|")
    for kind, b in summary["per_kind"].items():
        print(
            f"| {kind} | {b['items']} | {b['exact']} ({_pct(b['exact'], b['items'])}) | "
            f"{b['done_exact']}/{b['ran_exact']} | {_counts(b['e2e_exact'])} | "
            f"{_counts(b.get('e2e_expected', {}))} | {b['silent_wrong']} |"
        )
    if summary["checker_rules_failed_on_successes"]:
        print(f"\nchecker rules failed on gelato's successes: {summary['checker_rules_failed_on_successes']}")
    if summary["unchecked_types"]:
        print(f"constraint types the checker does not judge: {summary['unchecked_types']}")
    shown = 0
    for it in summary["items"]:
        if shown >= failures:
            break
        runs = [("parse", it["run"]), ("expected", it["expected_run"])]
        bad = [(w, r) for w, r in runs if r and r["outcome"] in ("false_success", "crash", "not_done")]
        if it["silent_wrong"] or bad:
            shown += 1
            print(
                f"  #{it['id']} {it['instruction']!r} [{it['scene']}] exact={it['exact']} "
                f"parsed {it['parsed']}"
            )
            for w, r in bad:
                why = r["error"] or "; ".join(r["failed_rules"][:2] or r["gelato_failures"][:2])
                print(f"      {w}: {r['outcome']}: {why[:300]}")


def print_costs(costs: Mapping[str, Any]) -> None:
    print(
        f"\n## cost at N = {costs['n']} ({costs['scene']}, median of {costs['repeats']}; "
        "goal <= 1000 us each)"
    )
    if "error" in costs:
        print(f"baseline failed: {costs['error']}")
        return
    b = costs["baseline_us"]
    print(
        f"baselines: observe with no constraint {b['observe']:.0f} us, "
        f"solve under no fields {b['solve']:.0f} us"
    )
    print(
        "\n| type | check per observation (us, minus baseline) | observe ratio | judge set-up, once per "
        "request (us) | one-shot observe() (us) | engine edit (us, minus baseline) | solve ratio |"
    )
    print("|---|---|---|---|---|---|---|")
    for name, row in costs["types"].items():
        check = f"{row['check_us']:.0f}" if "check_us" in row else f"error: {row.get('check_error', '')[:60]}"
        engine = (
            f"{row['engine_us']:.0f}" if "engine_us" in row else f"error: {row.get('engine_error', '')[:60]}"
        )
        cr = f"{row['check_ratio']:.2f}" if row.get("check_ratio") else "-"
        er = f"{row['engine_ratio']:.2f}" if row.get("engine_ratio") else "-"
        setup = f"{row['setup_us']:.0f}" if "setup_us" in row else "-"
        oneshot = f"{row['oneshot_us']:.0f}" if "oneshot_us" in row else "-"
        print(f"| {name} | {check} | {cr} | {setup} | {oneshot} | {engine} | {er} |")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sets", nargs="*", default=list(SETS), choices=list(SETS))
    parser.add_argument("--no-expected", action="store_true", help="skip the runs from the expected records")
    parser.add_argument("--no-cost", action="store_true", help="skip the cost table")
    parser.add_argument("--repeats", type=int, default=30, help="timing repeats (median)")
    parser.add_argument("--failures", type=int, default=0, metavar="N", help="list N problem items per set")
    parser.add_argument("--checker", type=Path, default=DEFAULT_CHECKER)
    parser.add_argument("--path", choices=list(PATHS), default="across", help="the path every item reshapes")
    parser.add_argument("--json", type=Path, metavar="OUT")
    args = parser.parse_args(argv)
    print(f"gelato {getattr(gelato, '__version__', '?')} from {Path(gelato.__file__).parent}")
    checker = load_checker(args.checker)
    report: dict[str, Any] = {"path": args.path, "sets": []}
    for name in args.sets:
        start = time.perf_counter()
        results, _ = score_set(SETS[name], checker, expected=not args.no_expected, route=args.path)
        summary = summarise(name, results)
        summary["seconds"] = time.perf_counter() - start
        print_set(summary, args.failures)
        print(f"({summary['seconds']:.0f} s)")
        report["sets"].append(summary)
    if not args.no_cost:
        report["cost"] = measure_costs(args.repeats)
        print_costs(report["cost"])
    write_report(args.json, report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
