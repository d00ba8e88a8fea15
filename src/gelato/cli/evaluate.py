"""``gelato eval DIR [DIR ...] --out REPORT_DIR``: evaluate gelato and its baselines, write the report.

Writes ``REPORT_DIR/report.md``, ``REPORT_DIR/results.csv`` (one row per sample x method/agent) and
the figures (PNG). Exit status 0 when the report is written — failing samples are results, not
errors; 2 for bad input (no such folder, an unknown method or split) or a worker that died.
``--executor ray`` runs the samples on Ray (a local Ray on 127.0.0.1, or ``--address`` a cluster).
"""

from __future__ import annotations

import logging
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any

import click

from gelato.cli._common import executor_options
from gelato.errors import InputError

_SPLITS = ("auto", "all", "train", "val", "test")


def _split_for(kind: str, split: str) -> str:
    """``auto``: LaTTe's test split (where its published numbers were measured), every sample otherwise."""
    if split != "auto":
        return split
    return "test" if kind == "latte" else "all"


def _methods(text: str | None) -> list[str] | None:
    if text is None:
        return None
    return [m for part in text.split(",") for m in [part.strip()] if m]


@click.command(name="eval")
@click.argument("dirs", nargs=-1, required=True, type=click.Path(path_type=Path), metavar="DIR [DIR ...]")
@click.option(
    "--out",
    "out_dir",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Report folder (created; report.md, results.csv and the figures are replaced).",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="Processes evaluating samples (Ray: the local Ray's CPUs) [default: every core; one for fewer "
    "than 32 samples; a cluster's CPUs with --address].",
)
@executor_options("run")
@click.option(
    "--limit",
    type=click.IntRange(min=1),
    default=None,
    help="Evaluate only the first N samples of each dataset (after the split).",
)
@click.option(
    "--methods",
    "methods_text",
    default=None,
    metavar="M1,M2,...",
    help="Comma-separated methods [default: by dataset kind; see docs/evaluation.md].",
)
@click.option(
    "--split",
    type=click.Choice(_SPLITS),
    default="auto",
    show_default=True,
    help="Which split to evaluate; auto = test for latte, all samples otherwise.",
)
@click.option(
    "--rounds",
    type=click.IntRange(min=1),
    default=3,
    show_default=True,
    help="Rounds of agents + refinement at most.",
)
@click.option("--no-figures", is_flag=True, help="Skip the PNG figures.")
@click.option("-q", "--quiet", is_flag=True, help="No progress bar and no summary.")
def evaluate(
    dirs: tuple[Path, ...],
    out_dir: Path,
    workers: int | None,
    executor: str,
    address: str | None,
    limit: int | None,
    methods_text: str | None,
    split: str,
    rounds: int,
    no_figures: bool,
    quiet: bool,
) -> int:
    """Evaluate gelato and its baselines on dataset folders (gelato dataset generate, or OVITA JSON files)."""
    from gelato.datasets import load_dataset
    from gelato.evaluation import (
        DatasetResult,
        EvalSettings,
        check_methods,
        default_methods,
    )
    from gelato.evaluation.report import HEADLINE_HEADER, headline_rows, latte_headline_rows, write_report

    if not logging.getLogger().isEnabledFor(logging.INFO):
        # unsafe intermediate paths of point-based runs are results here, not warnings
        logging.getLogger("gelato.engine").setLevel(logging.ERROR)
    if address is not None and executor != "ray":
        raise InputError(f"--address {address} names a Ray cluster; it applies to --executor ray only")
    requested = _methods(methods_text)
    if requested is not None:
        check_methods(requested)
    for d in dirs:
        if out_dir.resolve() == d.resolve():
            raise InputError(f"--out {out_dir} is the dataset folder itself; choose another report folder")
    show = not quiet and sys.stderr.isatty()
    results = []
    for folder in dirs:
        manifest, samples = load_dataset(folder)
        kind = str(manifest.get("kind", "unknown"))
        chosen = _split_for(kind, split)
        picked = samples if chosen == "all" else samples.split(chosen)
        items = []
        for sample in picked:
            items.append(sample)
            if limit is not None and len(items) >= limit:
                break
        if not items:
            raise InputError(f"{folder}: no samples in split {chosen!r}; try --split all")
        settings = EvalSettings(
            methods=check_methods(requested) if requested else default_methods(kind),
            kind=kind,
            speed_shift=float(manifest.get("speed_shift") or 0.0),
            rounds=rounds,
        )
        run = _run(folder.name, items, settings, show, workers=workers, executor=executor, address=address)
        results.append(DatasetResult(folder.name or str(folder), manifest, chosen, settings, run))
        if not quiet:
            click.echo(
                f"{folder}: {run.n_samples} samples x {len(settings.methods)} methods in {run.wall_s:.1f} s "
                f"({run.samples_per_s:.1f} samples/s, {run.workers} workers"
                + (", Ray)" if run.executor == "ray" else ")"),
                err=True,
            )
    command = "gelato " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if sys.argv[1:] else None
    paths = write_report(out_dir, results, command=command, provenance=_commit(), figures=not no_figures)
    if not quiet:
        head = headline_rows(results)
        if head:
            click.echo(" | ".join(HEADLINE_HEADER))
            for row in head:
                click.echo(" | ".join(row))
        for row in latte_headline_rows(results):
            click.echo(" | ".join(row))
        click.echo(f"wrote {paths['report']} and {paths['csv']} ({len(paths) - 2} figures)")
    return 0


def _commit() -> str | None:
    """The git commit of the gelato checkout that ran (None outside a git checkout)."""
    try:
        out = subprocess.run(
            ["git", "-C", str(Path(__file__).resolve().parent), "rev-parse", "--short", "HEAD"],
            capture_output=True, text=True, timeout=5, check=False,
        )  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    return f"gelato commit {out.stdout.strip()}" if out.returncode == 0 and out.stdout.strip() else None


def _run(name: str, items: list[dict[str, Any]], settings: Any, show: bool, **pool: Any) -> Any:
    """``evaluate_samples`` with ``pool``: ``workers`` (None: the default), ``executor``, ``address``."""
    from gelato.evaluation import evaluate_samples

    if not show:
        return evaluate_samples(items, settings, **pool)
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
               TimeRemainingColumn())  # fmt: skip
    with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(name, total=len(items))
        return evaluate_samples(items, settings, progress=lambda k: bar.advance(task, k), **pool)
