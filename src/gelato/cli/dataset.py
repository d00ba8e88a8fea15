"""``gelato dataset``: generate synthetic datasets (``generate``) and look into dataset folders (``info``)."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

import click

from gelato.cli._common import executor_options
from gelato.datasets import KINDS, generate_dataset, load_dataset
from gelato.errors import InputError


@click.group()
def dataset() -> None:
    """Generate synthetic datasets (ds1, ds2, ds3, latte) and inspect dataset folders."""


@dataset.command()
@click.argument("kind", type=click.Choice(KINDS), metavar="KIND")
@click.option(
    "--n",
    "n",
    type=click.IntRange(min=1),
    default=1000,
    show_default=True,
    help="Number of samples (latte: kept after its ±0.78 filter).",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Generation seed.")
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    required=True,
    help="Dataset folder to write (new or empty).",
)
@click.option("--force", is_flag=True, help="Replace manifest.json and samples.jsonl of a non-empty folder.")
@click.option("--fixed", is_flag=True, help="latte only: correct the reference generator's three defects.")
@click.option(
    "--split-seed",
    type=click.IntRange(min=0),
    default=42,
    show_default=True,
    help="Seed of the 70/20/10 train/test/val split.",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="Processes drawing samples (Ray: the local Ray's CPUs) [default: 1 below 1000 samples, else "
    "up to 4 cores]; the output does not depend on it.",
)
@executor_options("are drawn")
def generate(
    kind: str,
    n: int,
    seed: int,
    out_dir: Path,
    force: bool,
    fixed: bool,
    split_seed: int,
    workers: int | None,
    executor: str,
    address: str | None,
) -> int:
    """Write KIND's manifest.json and samples.jsonl into --out (same bytes for the same seed and options).

    KIND is ds1 (single commands), ds2 (separate commands), ds3 (one compound sentence) or latte
    (LaTTe's synthetic data, regenerated). Formats: docs/datasets.md.
    """
    if address is not None and executor != "ray":
        raise InputError(f"--address {address} names a Ray cluster; it applies to --executor ray only")
    pool: dict[str, Any] = {"workers": workers, "executor": executor, "address": address}
    started = time.perf_counter()
    if sys.stderr.isatty():
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task(f"{kind}", total=n)
            manifest = generate_dataset(
                kind,
                n,
                seed,
                out_dir,
                fixed=fixed,
                split_seed=split_seed,
                force=force,
                progress=lambda k: bar.advance(task, k),
                **pool,
            )
    else:
        manifest = generate_dataset(
            kind, n, seed, out_dir, fixed=fixed, split_seed=split_seed, force=force, **pool
        )
    elapsed = time.perf_counter() - started
    counts = manifest["counts"]
    rate = manifest["n"] / max(elapsed, 1e-9)
    extra = (
        f", mode {manifest['mode']}, speeds shifted by +{manifest['speed_shift']:g}"
        if kind == "latte"
        else ""
    )
    click.echo(
        f"wrote {manifest['n']} {kind} samples to {out_dir} (train {counts['train']}, val {counts['val']}, "
        f"test {counts['test']}{extra}) in {elapsed:.1f} s ({rate:.0f} samples/s)"
    )
    return 0


@dataset.command()
@click.argument("folder", type=click.Path(path_type=Path))
def info(folder: Path) -> int:
    """Print a dataset folder's manifest (without its options) and its sample count."""
    manifest, samples = load_dataset(folder)
    summary = {k: v for k, v in manifest.items() if k != "options"}
    summary["samples"] = len(samples)
    click.echo(json.dumps(summary, indent=2))
    return 0
