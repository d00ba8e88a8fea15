"""The per-dataset sections of ``report.md`` (and their figures), built from result rows.

:func:`dataset_section` puts them together: the tables of every method, the agents, geometry-aware vs
point-based, success by group and the parser here; the feasibility sections in
:mod:`gelato.evaluation.sections_feasibility`, the LaTTe metrics in :mod:`gelato.evaluation.sections_latte`,
and the formats and tables they share in :mod:`gelato.evaluation.tables`.
"""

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
    group_by,
    method_rows,
    rate,
    round_curve,
)
from gelato.evaluation.cases import EvalSettings
from gelato.evaluation.parser_match import MATCH_FIELDS
from gelato.evaluation.runner import EvalRun
from gelato.evaluation.sections_feasibility import _diagnosis_by_family, _feasibility, _feasibility_groups
from gelato.evaluation.sections_latte import LATTE_PUBLISHED_ROWS, _latte
from gelato.evaluation.tables import (
    _BASELINES,
    NOT_APPLICABLE,
    Row,
    _method_keys,
    fmt_diagnosis,
    fmt_num,
    fmt_pct,
    table,
)

__all__ = [
    "LATTE_PUBLISHED_ROWS",
    "NOT_APPLICABLE",
    "dataset_section",
    "fmt_diagnosis",
    "fmt_num",
    "fmt_pct",
    "table",
]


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
