"""The per-dataset sections of ``report.md`` (and their figures), built from result rows."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from gelato.evaluation import figures
from gelato.evaluation.aggregate import (
    AGENT_METHOD,
    Summary,
    as_number,
    best_agent,
    false_alarm_rate,
    feasible_rows,
    group_by,
    infeasible_rows,
    method_rows,
    rate,
    round_curve,
)
from gelato.evaluation.cases import EvalSettings
from gelato.evaluation.parser_match import MATCH_FIELDS
from gelato.evaluation.runner import EvalRun

__all__ = [
    "LATTE_PUBLISHED_ROWS",
    "NOT_APPLICABLE",
    "dataset_section",
    "fmt_diagnosis",
    "fmt_num",
    "fmt_pct",
    "table",
]

Row = dict[str, Any]

#: LaTTe's published numbers on its 100k test split (19,344 samples), ``shared/reference/latte-dataset.md``.
LATTE_PUBLISHED_ROWS: list[list[str]] = [
    ["LaTTe 100k test split (published)", "copy the input", "0.00437", "0.0271", "0.139", "3.57"],
    [
        "LaTTe 100k test split (published)",
        "best LaTTe model",
        "0.00224–0.00234",
        "≈0.022",
        "≈0.11",
        "2.33–2.47",
    ],
]
_BASELINES = ("gelato", "point-based", "once", "extract", "copy")


def fmt_pct(value: float | None) -> str:
    return "–" if value is None else f"{100.0 * value:.1f} %"


NOT_APPLICABLE = "—"  #: a method that cannot report conflicts has no diagnosis rate


def fmt_diagnosis(rows: Sequence[Mapping[str, Any]]) -> str:
    """The diagnosis rate of rows of infeasible samples; :data:`NOT_APPLICABLE` when none has one."""
    value = rate(rows, "diagnosed")
    return NOT_APPLICABLE if value is None and rows else fmt_pct(value)


def fmt_num(value: float | None, *, digits: int = 3, scale: float = 1.0) -> str:
    return "–" if value is None else f"{value * scale:.{digits}g}"


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """A markdown table, followed by an empty line."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return [*out, ""]


def _method_keys(rows: Sequence[Row]) -> list[tuple[str, str | None]]:
    keys: list[tuple[str, str | None]] = []
    for r in rows:
        m = str(r.get("method"))
        key = (m, str(r.get("agent"))) if m == AGENT_METHOD else (m, None)
        if m != "parser" and key not in keys:
            keys.append(key)
    return keys


def _methods_table(rows: Sequence[Row]) -> list[str]:
    body = []
    for method, agent in _method_keys(rows):
        s = Summary(method_rows(rows, method, agent))
        label = f"agent {agent} (alone)" if agent is not None else method
        body.append(
            [
                label,
                str(s.n),
                fmt_pct(s["success"]),
                fmt_pct(s["self_success"]),
                str(s.errors()),
                fmt_pct(s["penetrates"]),
                fmt_num(s.median("min_clearance")),
                f"{fmt_num(s.median('smoothness_before'))} → {fmt_num(s.median('smoothness'))}",
                fmt_num(s.median("deviation_rms")),
                fmt_num(s.median("elapsed_s"), scale=1e3),
                fmt_num(s["elapsed_s"], scale=1e3),
            ]
        )
    header = [
        "method",
        "n",
        "success",
        "self-reported",
        "errors",
        "penetrates",
        "min clearance (median)",
        "bending energy (median, before → after)",
        "deviation rms (median)",
        "ms/sample (median)",
        "ms (mean)",
    ]
    return table(header, body)


def _agents(
    name: str, rows: Sequence[Row], rounds: int, out: Path, draw: bool
) -> tuple[list[str], dict[str, Path]]:
    agents = group_by(method_rows(rows, AGENT_METHOD), "agent")
    gel = method_rows(rows, "gelato")
    if not agents or not gel:
        return [], {}
    lines = ['### Agents: one iteration vs after refinement (Fig. "agent1")', ""]
    body = [
        [
            a,
            fmt_pct(rate(v, "success_r1")),
            fmt_pct(rate(v, f"success_r{rounds}")),
            fmt_num(Summary(v)["rounds"]),
        ]
        for a, v in agents.items()
    ]
    lines += table(["agent", "round 1", f"after refinement (≤ {rounds} rounds)", "rounds run (mean)"], body)
    best = best_agent(rows, rounds)
    curves = {"multi-agent system": round_curve(gel, rounds)}
    if best is not None:
        curves[f"best single agent ({best})"] = round_curve(agents[best], rounds)
    lines += ['### Best single agent vs the multi-agent system (Fig. "agent2")', ""]
    lines += table(
        ["", *[f"≤ {k} round{'s' * (k > 1)}" for k in range(1, rounds + 1)]],
        [[k, *map(fmt_pct, v)] for k, v in curves.items()],
    )
    paths: dict[str, Path] = {}
    if draw:
        names = list(agents)
        paths[f"{name}-agent1"] = figures.bar_groups(
            out / f"{name}-agent1.png",
            names,
            {
                "single iteration": [rate(agents[a], "success_r1") for a in names],
                "after refinement": [rate(agents[a], f"success_r{rounds}") for a in names],
            },
            title=f"{name}: success per agent",
            ylabel="success rate",
        )
        paths[f"{name}-agent2"] = figures.curves(
            out / f"{name}-agent2.png",
            list(range(1, rounds + 1)),
            curves,
            title=f"{name}: single vs multi-agent",
        )
        lines += [f"![agents]({name}-agent1.png) ![rounds]({name}-agent2.png)", ""]
    return lines, paths


def _geo(name: str, rows: Sequence[Row], out: Path, draw: bool) -> tuple[list[str], dict[str, Path]]:
    gel, pb = method_rows(rows, "gelato"), method_rows(rows, "point-based")
    if not gel or not pb:
        return [], {}

    def numbers(rs: Sequence[Mapping[str, Any]]) -> list[float | None]:
        closer = [r for r in rs if as_number(r.get("has_closer"))]
        return [rate(rs), rate(closer), rate(closer, "penetrates"), Summary(rs)["speed_zone_share"]]

    labels = ["success", "success on closer", "penetration on closer", "speed changed in intended zone"]
    series = {"geometry-aware": numbers(gel), "point-based": numbers(pb)}
    n_closer = sum(1 for r in gel if as_number(r.get("has_closer")))
    n_speed = sum(1 for r in gel if as_number(r.get("speed_zone_share")) is not None)
    lines = [
        '### Geometry-aware vs point-based (Fig. "geo")',
        "",
        f"{n_closer} samples with a `closer` command, {n_speed} with a speed command near an object "
        "(zone: within `within`, else 0.15 m, of the target's real surface; changed: ≥ 5 %).",
        "",
    ]
    lines += table(["", *labels], [[k, *map(fmt_pct, v)] for k, v in series.items()])
    paths = {}
    if draw:
        paths[f"{name}-geo"] = figures.bar_groups(
            out / f"{name}-geo.png",
            [label.replace(" on ", "\non ").replace(" in ", "\nin ") for label in labels],
            series,
            title=f"{name}: geometry-aware vs point-based",
            ylabel="rate",
        )
        lines += [f"![geo]({name}-geo.png)", ""]
    return lines, paths


def _groups(rows: Sequence[Row], key: str, title: str, methods: Sequence[str] = _BASELINES) -> list[str]:
    present = [m for m in methods if method_rows(rows, m)]
    groups = group_by(method_rows(rows, present[0]) if present else [], key)
    groups.pop("", None)
    if not present or len(groups) < 2:
        return []
    body = []
    for g in sorted(groups):
        ids = {r["id"] for r in groups[g]}
        body.append(
            [
                g,
                str(len(ids)),
                *[fmt_pct(rate([r for r in method_rows(rows, m) if r["id"] in ids])) for m in present],
            ]
        )
    return [f"### Success by {title}", "", *table([title, "n", *present], body)]


def _diagnosing(rows: Sequence[Row]) -> list[str]:
    """The methods of ``rows`` that report conflicts (their rows carry ``n_conflicts``)."""
    return [
        m
        for m in _BASELINES
        if any(as_number(r.get("n_conflicts")) is not None for r in method_rows(rows, m))
    ]


def _feasibility(rows: Sequence[Row]) -> list[str]:
    """Success on the feasible samples and diagnosis of the infeasible ones, per method."""
    keys = _method_keys(rows)
    first = method_rows(rows, *keys[0]) if keys else []
    n_ok, n_bad = len(feasible_rows(first)), len(infeasible_rows(first))
    if not n_bad:
        return []
    body = []
    for method, agent in keys:
        mine = method_rows(rows, method, agent)
        ok, bad = feasible_rows(mine), infeasible_rows(mine)
        alarm = false_alarm_rate(ok)
        body.append(
            [
                f"agent {agent} (alone)" if agent is not None else method,
                fmt_pct(rate(ok)),
                fmt_diagnosis(bad),
                NOT_APPLICABLE if alarm is None else fmt_pct(alarm),
                fmt_pct(rate(mine)),
            ]
        )
    header = [
        "method",
        f"success, feasible (n={n_ok})",
        f"diagnosed, infeasible (n={n_bad})",
        "conflict reported on a feasible sample",
        f"success, all (n={n_ok + n_bad})",
    ]
    return [
        "### Feasible and infeasible samples",
        "",
        f"{n_ok} samples are feasible by construction and {n_bad} "
        f"({fmt_pct(n_bad / max(n_ok + n_bad, 1))}) were built so that their constraints cannot all hold "
        "(`expected.feasible = false`, the proof in `expected.conflicts`). A method *diagnoses* such a "
        "sample when it reports failure and one of its conflicts names exactly one proved group "
        f"(its parser's constraints mapped onto the expected ones); {NOT_APPLICABLE}: the method cannot "
        "report conflicts.",
        "",
        *table(header, body),
    ]


def _feasibility_groups(rows: Sequence[Row], key: str, title: str) -> list[str]:
    """Success on feasible samples and diagnosis of infeasible ones, per group of ``key``."""
    present = [m for m in _BASELINES if method_rows(rows, m)]
    if not present or not infeasible_rows(method_rows(rows, present[0])):
        return []
    groups = group_by(method_rows(rows, present[0]), key)
    groups.pop("", None)
    diagnosing = _diagnosing(rows)
    body = []
    for g in sorted(groups):
        ids = {r["id"] for r in groups[g]}
        ok = {m: feasible_rows(r for r in method_rows(rows, m) if r["id"] in ids) for m in present}
        bad = {m: infeasible_rows(r for r in method_rows(rows, m) if r["id"] in ids) for m in present}
        first = present[0]
        body.append(
            [
                g,
                str(len(ok[first])),
                *[fmt_pct(rate(ok[m])) for m in present],
                str(len(bad[first])),
                *[fmt_diagnosis(bad[m]) if bad[m] else "–" for m in diagnosing],
            ]
        )
    header = [title, "feasible n", *present, "infeasible n", *[f"{m} diagnosed" for m in diagnosing]]
    return [
        f"### Success on feasible samples and diagnosis of infeasible ones, by {title}",
        "",
        *table(header, body),
    ]


def _diagnosis_by_family(rows: Sequence[Row]) -> list[str]:
    """The diagnosis rate per infeasible family (the sample's deliberate interaction)."""
    diagnosing = _diagnosing(rows)
    present = [m for m in _BASELINES if method_rows(rows, m)]
    bad = infeasible_rows(method_rows(rows, present[0])) if present else []
    if not diagnosing or not bad:
        return []
    families = group_by(bad, "interaction")
    body = []
    for family in sorted(families):
        ids = {r["id"] for r in families[family]}
        body.append(
            [
                family,
                str(len(ids)),
                *[
                    fmt_diagnosis([r for r in infeasible_rows(method_rows(rows, m)) if r["id"] in ids])
                    for m in diagnosing
                ],
            ]
        )
    return [
        "### Diagnosis of infeasible samples, by family",
        "",
        *table(["family", "n", *[f"{m} diagnosed" for m in diagnosing]], body),
    ]


def _parser(rows: Sequence[Row]) -> list[str]:
    parsed = [r for r in method_rows(rows, "parser") if as_number(r.get("parse_n_expected"))]
    if not parsed:
        return []
    total = sum(as_number(r["parse_n_expected"]) or 0.0 for r in parsed)
    per_field = [
        fmt_pct(sum(as_number(r.get(f"parse_{f}")) or 0.0 for r in parsed) / total) for f in MATCH_FIELDS
    ]
    errors = sum(1 for r in parsed if not as_number(r.get("ok")))
    lines = [
        "### Parser: exact match per field against `expected.constraints`",
        "",
        f"{len(parsed)} samples, {int(total)} expected constraints; the parser raised on {errors}.",
        "",
    ]
    lines += table(
        [*MATCH_FIELDS, "count", "exact (sample)"],
        [[*per_field, fmt_pct(rate(parsed, "parse_count")), fmt_pct(rate(parsed, "parse_exact"))]],
    )
    return lines


#: what each ablation of the LaTTe preset takes away (``docs/evaluation.md``)
_ABLATIONS = {
    "latte-no-radius": "R replaced by its mean 0.6",
    "latte-no-intensity": "every intensity set to 1 (0.7 / 1.5 ignored)",
    "latte-no-spacing": "the speed change no longer scales with the waypoint spacing L̄",
    "latte-ovita-speed": "the engine's multiplicative speed factor on OVITA-shifted speeds (no lift)",
}


def _ablation(rows: Sequence[Row]) -> list[str]:
    full = Summary(method_rows(rows, "latte"))
    if not full.n or full["mse"] is None:
        return []
    body = [
        ["full preset", "–", fmt_num(full["mse"]), "–", fmt_num(full["mse_xyz"]), fmt_num(full["mse_speed"])]
    ]
    for name, what in _ABLATIONS.items():
        s = Summary(method_rows(rows, name))
        if s.n and s["mse"] is not None and full["mse"]:
            delta = f"{s['mse'] / full['mse']:.2f}×"
            body.append(
                [name, what, fmt_num(s["mse"]), delta, fmt_num(s["mse_xyz"]), fmt_num(s["mse_speed"])]
            )
    if len(body) == 1:
        return []
    header = ["preset", "what is removed", "MSE", "MSE / full", "MSE xyz", "MSE speed"]
    return [
        "#### What R, the intensity weights and the speed mapping contribute (ablation)",
        "",
        *table(header, body),
    ]


def _defects(rows: Sequence[Row], keys: Sequence[tuple[str, str | None]]) -> list[str]:
    """MSE on the samples the reference generator handles as its text says, and on those it does not."""
    first = method_rows(rows, keys[0][0], keys[0][1])
    hit = {r["id"] for r in first if r.get("defects")}
    if not hit:
        return []
    kinds = sorted({str(r["defects"]) for r in first if r.get("defects")})
    body = []
    for m, a in keys:
        mine = method_rows(rows, m, a)
        clean = Summary([r for r in mine if r["id"] not in hit])["mse"]
        by_kind = [fmt_num(Summary([r for r in mine if r.get("defects") == k])["mse"]) for k in kinds]
        body.append([m if a is None else f"{m} {a}", fmt_num(Summary(mine)["mse"]), fmt_num(clean), *by_kind])
    counts = {k: sum(1 for r in first if r.get("defects") == k) for k in kinds}
    header = ["method", "MSE (all)", f"MSE without defect (n={len(first) - len(hit)})",
              *[f"{k} (n={counts[k]})" for k in kinds]]  # fmt: skip
    return [
        "#### The reference generator's defects",
        "",
        "In `faithful` mode the ground truth keeps the reference generator's defects "
        "(`shared/reference/latte-dataset.md`): e.g. a global speed command with an intensity word "
        "leaves the trajectory unchanged, while every method here changes the speed as the text asks.",
        "",
        *table(header, body),
    ]


def _latte(name: str, rows: Sequence[Row], out: Path, draw: bool) -> tuple[list[str], dict[str, Path]]:
    keys = [(m, a) for m, a in _method_keys(rows) if any("mse" in r for r in method_rows(rows, m, a))]
    if not keys:
        return [], {}
    cols = [("mse", "MSE"), ("mae", "MAE"), ("dfd", "DFD"), ("dtw", "DTW")]
    lines = [
        "### LaTTe metrics (waypoints 1..39 against the ground truth; dataset units, speed shift cancels)",
        "",
    ]
    body = [
        [
            m if a is None else f"{m} {a}",
            str(Summary(method_rows(rows, m, a)).n),
            *[fmt_num(Summary(method_rows(rows, m, a))[k]) for k, _ in cols],
        ]
        for m, a in keys
    ]
    body += [[f"{r[1]} ({r[0]})", "19344", *r[2:]] for r in LATTE_PUBLISHED_ROWS]
    lines += table(["method", "n", *[c for _, c in cols]], body)
    lines += ["#### xyz vs speed", ""]
    split_cols = [f"{k}_{p}" for p in ("xyz", "speed") for k in ("mse", "mae", "dfd", "dtw")]
    body = [
        [m, *[fmt_num(Summary(method_rows(rows, m, a))[k]) for k in split_cols]] for m, a in keys if a is None
    ]
    lines += table(["method", *split_cols], body)
    lines += _ablation(rows)
    lines += _defects(rows, keys)
    types = sorted(group_by(method_rows(rows, keys[0][0]), "category"))
    lines += ["#### MSE by change type", ""]
    body = []
    for m, a in keys:
        mine = group_by(method_rows(rows, m, a), "category")
        body.append(
            [m if a is None else f"{m} {a}", *[fmt_num(Summary(mine.get(t, []))["mse"]) for t in types]]
        )
    lines += table(
        [
            "method",
            *[f"{t} (n={len(group_by(method_rows(rows, keys[0][0]), 'category')[t])})" for t in types],
        ],
        body,
    )
    paths = {}
    if draw:
        shown = [
            m
            for m, a in keys
            if a is None and m in ("latte", "latte-no-radius", "latte-no-intensity", "extract", "copy")
        ]
        series = {
            m: [Summary(group_by(method_rows(rows, m), "category").get(t, []))["mse"] for t in types]
            for m in shown
        }
        paths[f"{name}-latte"] = figures.bar_groups(
            out / f"{name}-latte.png",
            types,
            series,
            title=f"{name}: MSE by change type",
            ylabel="MSE",
            ylim=None,
            hline=(0.00224, "LaTTe published (all types)"),
        )
        lines += [f"![latte]({name}-latte.png)", ""]
    return lines, paths


def _errors(rows: Sequence[Row]) -> list[str]:
    body = []
    for method, agent in [("parser", None), *_method_keys(rows)]:
        s = Summary(method_rows(rows, method, agent))
        if s.errors():
            msgs = "; ".join(f"{m} (×{k})" for m, k in s.error_messages())
            body.append([method if agent is None else f"{method} {agent}", str(s.errors()), msgs])
    return ["### Errors", "", *table(["method", "rows", "most frequent"], body), ""] if body else []


def dataset_section(
    name: str,
    manifest: dict[str, Any],
    split: str,
    settings: EvalSettings,
    run: EvalRun,
    out: Path,
    draw: bool,
) -> tuple[list[str], dict[str, Path]]:
    """The markdown lines of one dataset and the figures written for it."""
    rows = run.rows
    lines = [
        f"## {name}: kind `{manifest.get('kind')}`, split `{split}`, {run.n_samples} samples",
        "",
        f"Evaluated in {run.wall_s:.1f} s with {run.workers} worker(s)"
        f"{' on Ray' if run.executor == 'ray' else ''}: {run.samples_per_s:.1f} samples/s "
        f"for the methods {', '.join(f'`{m}`' for m in settings.methods)}. Generator seed "
        f"{manifest.get('seed')}, speed shift {manifest.get('speed_shift')}"
        + (f", mode `{manifest['mode']}`" if "mode" in manifest else "")
        + ".",
        "",
        "### Success by method",
        "",
        *_methods_table(rows),
        "",
        *_feasibility(rows),
    ]
    paths: dict[str, Path] = {}
    for part in (
        _agents(name, rows, settings.rounds, out, draw),
        _geo(name, rows, out, draw),
        _latte(name, rows, out, draw),
    ):
        lines += part[0]
        paths.update(part[1])
    lines += _groups(rows, "category", "category")
    lines += _groups(rows, "n_constraints", "number of commands")
    lines += _groups(rows, "interaction", "deliberate interaction")
    lines += _feasibility_groups(rows, "category", "category")
    lines += _feasibility_groups(rows, "n_constraints", "number of commands")
    lines += _diagnosis_by_family(rows)
    lines += _groups(rows, "in_range", "target within the default 0.3 m range")
    lines += _parser(rows)
    lines += _errors(rows)
    return lines, paths
