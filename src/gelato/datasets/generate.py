"""``generate_dataset``: one kind of synthetic dataset into a folder (``manifest.json`` + ``samples.jsonl``).

Deterministic: the same kind, ``n``, seed and options give the same bytes in both files (the manifest
holds no time stamp or path).
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Iterator
from typing import Any, Protocol

from gelato._pool import Executor, make_executor
from gelato._version import __version__
from gelato.datasets.household_dataset import HouseholdGenerator
from gelato.datasets.io import encode_sample, prepare_output_dir, write_lines, write_manifest
from gelato.datasets.latte import LatteConfig, LatteGenerator
from gelato.datasets.splits import assign_splits, split_counts
from gelato.errors import InputError

__all__ = [
    "FORMAT",
    "GENERATORS",
    "KINDS",
    "Generator",
    "default_workers",
    "generate_dataset",
    "make_generator",
]

log = logging.getLogger(__name__)

FORMAT = "gelato-dataset/1"


class Generator(Protocol):
    """A dataset kind: ``draw(seed, index)`` is a pure function of its arguments (None: dropped)."""

    kind: str
    may_drop: bool  #: whether ``draw`` may return None (then more indices than samples are drawn)

    def options(self) -> dict[str, Any]: ...

    def manifest_extra(self) -> dict[str, Any]: ...

    def draw(self, seed: int, index: int) -> dict[str, Any] | None: ...


#: kind -> factory taking ``fixed`` (LaTTe's corrected mode): the one table of dataset kinds.
GENERATORS: dict[str, Callable[[bool], Generator]] = {
    "ds1": lambda fixed: HouseholdGenerator("ds1"),
    "ds2": lambda fixed: HouseholdGenerator("ds2"),
    "ds3": lambda fixed: HouseholdGenerator("ds3"),
    "latte": lambda fixed: LatteGenerator(LatteConfig(mode="fixed" if fixed else "faithful")),
}
KINDS = tuple(GENERATORS)


def make_generator(kind: str, *, fixed: bool = False) -> Generator:
    """The generator of ``kind``; ``fixed`` applies to ``latte`` only."""
    if kind not in GENERATORS:
        raise InputError(f"unknown dataset kind {kind!r}; kinds: {', '.join(KINDS)}")
    if fixed and kind != "latte":
        raise InputError(f"--fixed corrects LaTTe's generator and applies only to 'latte', not {kind!r}")
    return GENERATORS[kind](fixed)


def _check_int(value: Any, what: str, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise InputError(f"{what} must be an integer of at least {low}, got {value!r}")
    return value


def _tags(sample: dict[str, Any]) -> list[str]:
    """What the manifest's ``tags`` counts: the categories, and for DS.2/3 ``feasible`` / ``infeasible``."""
    meta = sample.get("meta", {})
    tags = [meta["change_type"]] if "change_type" in meta else list(meta.get("categories", []))
    feasible = sample.get("expected", {}).get("feasible")
    if feasible is not None:
        tags.append("feasible" if feasible else "infeasible")
    return tags


def _draw_block(args: tuple[Generator, int, int, int]) -> list[tuple[str, list[str]] | None]:
    """Samples ``start .. stop − 1`` encoded as JSON (without id and split), with their tags."""
    generator, seed, start, stop = args
    out: list[tuple[str, list[str]] | None] = []
    for index in range(start, stop):
        sample = generator.draw(seed, index)
        out.append(None if sample is None else (encode_sample(sample), _tags(sample)))
    return out


def _kept(
    generator: Generator, n: int, seed: int, pool: Executor, block: int = 64
) -> Iterator[tuple[int, str, list[str]]]:
    """``(index, encoded body, tags)`` of the first ``n`` kept samples, in index order.

    Blocks of indices are drawn in parallel by ``pool`` (a :class:`~gelato._pool.WorkerPool` of more
    than one process, or Ray); the result does not depend on it. Blocks are handed out a few at a time,
    so the blocks drawn beyond the ``n``-th kept sample are at most a few per worker.
    """
    kept = index = 0
    with pool:
        while kept < n:
            count = n - kept if not generator.may_drop else int((n - kept) * 1.06) + block
            chunks = [
                (generator, seed, a, min(a + block, index + count))
                for a in range(index, index + count, block)
            ]
            for chunk, bodies in zip(chunks, pool.imap(_draw_block, chunks), strict=True):
                for offset, item in enumerate(bodies):
                    if kept < n and item is not None:
                        kept += 1
                        yield chunk[2] + offset, item[0], item[1]
                if kept >= n:
                    return
            index += count


def default_workers(n: int) -> int:
    """Processes used when not told: 1 below 1000 samples (start-up would dominate), else up to 4 cores."""
    return 1 if n < 1000 else max(1, min(4, os.cpu_count() or 1))


def generate_dataset(
    kind: str,
    n: int,
    seed: int,
    out_dir: str | os.PathLike[str],
    *,
    fixed: bool = False,
    split_seed: int = 42,
    force: bool = False,
    workers: int | None = None,
    progress: Callable[[int], None] | None = None,
    executor: str = "process",
    address: str | None = None,
) -> dict[str, Any]:
    """Write ``n`` samples of ``kind`` to ``out_dir``; return the manifest.

    Args:
        kind: ``ds1``, ``ds2``, ``ds3`` or ``latte``.
        n: number of samples (for ``latte``: kept after the ±0.78 filter).
        seed: generation seed (non-negative).
        out_dir: the dataset folder; must be empty or new unless ``force``.
        fixed: ``latte`` only: correct the reference generator's three defects.
        split_seed: seed of the 70/20/10 train/test/val permutation.
        force: replace ``manifest.json`` and ``samples.jsonl`` of a non-empty folder.
        workers: processes drawing samples (None: :func:`default_workers`; on a Ray cluster, its
            CPUs); the bytes written do not depend on it.
        progress: called with 1 after each sample (for a progress bar).
        executor: ``process`` (the worker pool) or ``ray`` (the same bytes).
        address: the Ray cluster to use (``executor="ray"`` only; None: a local Ray on 127.0.0.1).

    Raises:
        InputError: an unknown kind, a bad number, ``fixed`` with another kind, a folder that may
            not be written, an unknown executor, or Ray not installed.
        WorkerError: a worker died; nothing is written.
    """
    generator = make_generator(kind, fixed=fixed)
    _check_int(n, "the number of samples (--n)", 1)
    _check_int(seed, "the seed (--seed)", 0)
    _check_int(split_seed, "the split seed", 0)
    if workers is not None:
        workers = _check_int(workers, "the number of workers", 1)
    elif address is None:
        workers = default_workers(n)
    pool = make_executor(executor, workers, what="drawing samples", preload=(__name__,), address=address)
    path = prepare_output_dir(out_dir, force=force)
    splits = assign_splits(n, split_seed)
    started = time.perf_counter()
    stats = {"draws": 0, "dropped": 0}
    tags: dict[str, int] = {}

    def lines() -> Iterator[str]:
        for number, (index, body, sample_tags) in enumerate(_kept(generator, n, seed, pool)):
            stats.update(draws=index + 1, dropped=index + 1 - (number + 1))
            for tag in sample_tags:
                tags[tag] = tags.get(tag, 0) + 1
            yield f'{{"id":"{kind}-{number:06d}","split":"{splits[number]}",' + body[1:]
            if progress is not None:
                progress(1)

    written = write_lines(path, lines())
    elapsed = time.perf_counter() - started
    log.info(
        "%s: %d samples in %.2f s (%.0f samples/s, %d workers, %s)",
        kind,
        written,
        elapsed,
        written / max(elapsed, 1e-9),
        pool.workers,
        pool.name,
    )
    manifest = {
        "format": FORMAT,
        "kind": kind,
        "seed": seed,
        "n": written,
        "split_seed": split_seed,
        "counts": split_counts(written),
        "gelato_version": __version__,
        "options": generator.options(),
        **generator.manifest_extra(),
        **(stats if generator.may_drop else {}),
        "tags": dict(sorted(tags.items())),
    }
    write_manifest(path, manifest)
    return manifest
