"""``report.md``, ``results.csv`` and the figures of an evaluation run over one or more datasets.

The report opens with the headline tables (across datasets), then one section per dataset: success
by method, success on the feasible samples and diagnosis of the infeasible ones (DS.2/3), the agents
(Fig. "agent1"/"agent2"), geometry-aware vs point-based (Fig. "geo"), success by category and by
target range (and, for DS.2/3, feasible success and diagnosis by category, number of commands and
deliberate interaction), the parser's field-by-field match, LaTTe's metrics where the dataset has
ground-truth trajectories, the errors, and the time per sample.
"""

from __future__ import annotations

import csv
import platform
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gelato._version import __version__
from gelato.evaluation import sections
from gelato.evaluation.aggregate import (
    Summary,
    best_agent,
    feasible_rows,
    infeasible_rows,
    method_rows,
    rate,
    round_curve,
)
from gelato.evaluation.cases import EvalSettings
from gelato.evaluation.runner import EvalRun
from gelato.evaluation.sections import fmt_diagnosis, fmt_num, fmt_pct, table

__all__ = ["DatasetResult", "headline_rows", "latte_headline_rows", "write_report"]

Row = dict[str, Any]


@dataclass(frozen=True)
class DatasetResult:
    """One dataset's evaluation: where it came from and its rows.

    Attributes:
        name: a short label (the folder's name).
        manifest: the dataset's manifest.
        split: the split evaluated (``all``, ``train``, ``val``, ``test``).
        settings: what ran.
        run: the rows and the timing.
    """

    name: str
    manifest: dict[str, Any]
    split: str
    settings: EvalSettings
    run: EvalRun


def write_csv(path: Path, results: Sequence[DatasetResult]) -> Path:
    """All rows of all datasets, one line each, with a ``dataset`` column first (union of the columns)."""
    columns: list[str] = ["dataset"]
    for res in results:
        for row in res.run.rows:
            columns.extend(k for k in row if k not in columns)
    with path.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns, restval="", extrasaction="ignore")
        writer.writeheader()
        for res in results:
            for row in res.run.rows:
                writer.writerow({"dataset": res.name, **_cells(row)})
    return path


def _cells(row: Row) -> Row:
    return {k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()}


def headline_rows(results: Sequence[DatasetResult]) -> list[list[str]]:
    """Per dataset: success of the system (1 round -> 3 rounds), the best single agent, the baselines."""
    out = []
    for res in results:
        rows = res.run.rows
        gel = method_rows(rows, "gelato")
        if not gel:
            continue
        curve = round_curve(gel, res.settings.rounds)
        best = best_agent(rows, res.settings.rounds)
        best_rate = (
            rate(method_rows(rows, "agent", best), f"success_r{res.settings.rounds}") if best else None
        )
        parser = method_rows(rows, "parser")
        out.append(
            [
                res.name,
                str(len(gel)),
                f"{fmt_pct(curve[0])} → {fmt_pct(curve[-1])}",
                f"{fmt_pct(best_rate)} ({best})" if best else "–",
                fmt_pct(rate(method_rows(rows, "point-based"))),
                fmt_pct(rate(method_rows(rows, "once"))),
                fmt_pct(rate(method_rows(rows, "extract"))),
                fmt_pct(rate(method_rows(rows, "copy"))),
                fmt_pct(rate(parser, "parse_exact")),
                fmt_num(Summary(gel).median("elapsed_s"), scale=1e3, digits=3),
                fmt_num(res.run.samples_per_s, digits=3),
                fmt_pct(rate(feasible_rows(gel))),
                fmt_diagnosis(infeasible_rows(gel)),
            ]
        )
    return out


HEADLINE_HEADER = [
    "dataset", "samples", "gelato (1 → 3 rounds)", "best single agent", "point-based", "one pass",
    "ExTraCT-style", "copy input", "parser exact", "ms/sample (median)", "samples/s (all methods)",
    "gelato on feasible samples", "gelato diagnosed (infeasible samples)",
]  # fmt: skip


def latte_headline_rows(results: Sequence[DatasetResult]) -> list[list[str]]:
    """LaTTe's metrics of the preset, the copy baseline and LaTTe's published numbers."""
    out = []
    for res in results:
        rows = res.run.rows
        if not any("mse" in r for r in rows):
            continue
        for method in ("latte", "latte-agents", "extract", "copy"):
            s = Summary(method_rows(rows, method))
            if s.n and s["mse"] is not None:
                out.append(
                    [f"{res.name} ({res.split}, n={s.n})", method]
                    + [fmt_num(s[k], digits=3) for k in ("mse", "mae", "dfd", "dtw")]
                )
    if out:
        out.extend(sections.LATTE_PUBLISHED_ROWS)
    return out


def _preamble(results: Sequence[DatasetResult], command: str | None, provenance: str | None) -> list[str]:
    lines = ["# gelato evaluation report", ""]
    if command:
        lines += ["Produced by:", "", "```", command, "```", ""]
    if provenance:
        lines += [f"at {provenance}.", ""]
    workers = sorted({r.run.workers for r in results})
    lines += [
        f"gelato {__version__}, Python {platform.python_version()}, {platform.machine()}; "
        f"workers: {', '.join(map(str, workers))}. Embedded parser (no LLM). Every method is judged by the "
        "same observer against the dataset's *expected* constraints (see `docs/evaluation.md`).",
        "",
    ]
    head = headline_rows(results)
    if head:
        lines += ["## Headline: success rate", "", *table(HEADLINE_HEADER, head)]
    latte = latte_headline_rows(results)
    if latte:
        lines += [
            "## Headline: LaTTe metrics (waypoints 1..39, 4-D, against the ground truth)",
            "",
            *table(["dataset", "method", "MSE", "MAE", "DFD", "DTW"], latte),
        ]
    return lines


def write_report(
    out_dir: str | Path,
    results: Sequence[DatasetResult],
    *,
    command: str | None = None,
    provenance: str | None = None,
    figures: bool = True,
) -> dict[str, Path]:
    """Write ``report.md``, ``results.csv`` and the figures into ``out_dir``; return their paths by name."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {"csv": write_csv(out / "results.csv", results)}
    lines = _preamble(results, command, provenance)
    for res in results:
        body, figs = sections.dataset_section(
            res.name, res.manifest, res.split, res.settings, res.run, out, figures
        )
        lines += body
        paths.update(figs)
    report = out / "report.md"
    report.write_text("\n".join(lines).rstrip() + "\n", encoding="utf-8")
    paths["report"] = report
    return paths
