"""Running the methods over a dataset: one sample at a time, in a process pool, rows in sample order.

A sample whose evaluation raises is not fatal: a :class:`~gelato.errors.GelatoError` (bad sample, a
target the scene does not have) becomes an error row for every method, and any other exception (a
bug) too, logged with its type, so one bad line does not lose a 10,000-sample run. The report counts
both.

With ``workers > 1`` the samples go in chunks to a :class:`~gelato._pool.WorkerPool` (fresh worker
processes from a fork server, never a fork of this process, which may run numba's OpenMP threads).
While the workers start, this process evaluates one sample, so the kernels are compiled and cached on
disk once and every worker only loads them. A worker that dies is a
:class:`~gelato._pool.WorkerError`, not a hang. With ``workers = 1`` everything runs in the calling
process. ``executor="ray"`` hands the same chunks to Ray instead (:class:`~gelato._pool.RayPool`: a
local Ray on 127.0.0.1, or a cluster at ``address``); the rows are the same.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from gelato._pool import make_executor
from gelato.errors import GelatoError, ValidationError
from gelato.evaluation.cases import EvalSettings, SampleCase
from gelato.evaluation.methods import METHODS

__all__ = ["EvalRun", "check_methods", "evaluate_one", "evaluate_samples"]

log = logging.getLogger(__name__)

Row = dict[str, Any]


@dataclass(frozen=True)
class EvalRun:
    """The rows of a run and how long it took.

    Attributes:
        rows: one dict per sample x method (x agent), in sample order.
        n_samples: samples evaluated.
        wall_s: wall time of the evaluation (the warm-up sample excluded), seconds.
        workers: processes used (Ray: tasks at once).
        executor: ``process`` or ``ray`` (:data:`gelato._pool.EXECUTORS`).
    """

    rows: list[Row]
    n_samples: int
    wall_s: float
    workers: int
    executor: str = "process"

    @property
    def samples_per_s(self) -> float:
        return self.n_samples / max(self.wall_s, 1e-9)


def check_methods(names: Sequence[str]) -> tuple[str, ...]:
    """Validated method names (unknown ones list every valid name)."""
    out = []
    for name in names:
        key = name.strip().lower()
        if key not in METHODS:
            raise ValidationError(f"unknown method {name!r}; methods: {', '.join(METHODS)}")
        if key not in out:
            out.append(key)
    if not out:
        raise ValidationError(f"no method selected; methods: {', '.join(METHODS)}")
    return tuple(out)


def _error_rows(raw: Row, settings: EvalSettings, message: str) -> list[Row]:
    return [
        {
            "id": str(raw.get("id", "?")), "split": raw.get("split", ""), "kind": settings.kind,
            "method": m, "agent": "", "ok": False, "error": message, "success": False,
        }
        for m in settings.methods
    ]  # fmt: skip


def evaluate_one(raw: Row, settings: EvalSettings) -> list[Row]:
    """Every method of ``settings`` on one sample dict."""
    try:
        case = SampleCase(raw, settings)
    except GelatoError as exc:
        return _error_rows(raw, settings, f"bad sample: {exc}")
    rows: list[Row] = []
    for name in settings.methods:
        try:
            rows.extend(METHODS[name](case, settings))
        except GelatoError as exc:
            rows.append(case.row(name, case.original, 0.0, error=f"{type(exc).__name__}: {exc}"))
        except Exception as exc:  # a bug: keep the run going, but say so
            log.exception("method %s failed on sample %s", name, case.id)
            rows.append(
                case.base_row(name) | {"ok": False, "error": f"internal error {type(exc).__name__}: {exc}"}
            )
    return rows


#: loggers whose level a worker takes from the caller (``gelato eval`` quiets the engine's warnings about
#: unsafe intermediate paths, which are results here); a worker process does not inherit it
_WORKER_LOGGERS = ("gelato.engine",)


def _evaluate_chunk(args: tuple[list[Row], EvalSettings, tuple[int, ...]]) -> list[list[Row]]:
    samples, settings, levels = args
    for name, level in zip(_WORKER_LOGGERS, levels, strict=True):
        logging.getLogger(name).setLevel(level)
    return [evaluate_one(raw, settings) for raw in samples]


def _chunks(samples: Sequence[Row], size: int) -> Iterator[list[Row]]:
    for a in range(0, len(samples), size):
        yield list(samples[a : a + size])


#: below this many samples the default is one worker: a fork-server worker takes about 2.5 s to start
SMALL_RUN = 32


def evaluate_samples(
    samples: Sequence[Row],
    settings: EvalSettings,
    *,
    workers: int | None = None,
    chunk_size: int = 8,
    progress: Callable[[int], None] | None = None,
    executor: str = "process",
    address: str | None = None,
) -> EvalRun:
    """Evaluate every method of ``settings`` on ``samples``.

    Args:
        samples: sample dicts (``samples.jsonl`` lines or OVITA files).
        settings: the methods and their options.
        workers: processes (default: every core, or 1 for fewer than ``SMALL_RUN`` samples, where
            starting worker processes would cost more than they save); 1 runs in this process.
        chunk_size: samples per task handed to a worker.
        progress: called with the number of samples finished after each task.
        executor: ``process`` (the worker pool) or ``ray``; on Ray, ``workers`` is the local Ray's
            CPUs, and with ``address`` (a running cluster) None means the cluster's CPUs.
        address: the Ray cluster to use (``executor="ray"`` only; None: a local Ray).

    Raises:
        WorkerError: a worker process died (killed, crashed); no rows are returned.
        InputError: an unknown executor, ``address`` without Ray, or Ray not installed.
    """
    if workers is None and address is None:
        workers = 1 if len(samples) < SMALL_RUN else (os.cpu_count() or 1)
    if workers is not None:
        workers = min(max(1, int(workers)), max(1, len(samples)))
    rows: list[Row] = []
    levels = tuple(logging.getLogger(name).level for name in _WORKER_LOGGERS)
    tasks = [(chunk, settings, levels) for chunk in _chunks(samples, chunk_size)]
    pool = make_executor(executor, workers, what="evaluating samples", preload=(__name__,), address=address)
    with pool:  # workers start
        if samples:
            evaluate_one(samples[0], settings)  # warm-up: compile and cache the kernels the workers load
        t0 = time.perf_counter()
        for (chunk, _, _), per_sample in zip(tasks, pool.imap(_evaluate_chunk, tasks), strict=True):
            for sample_rows in per_sample:
                rows.extend(sample_rows)
            if progress is not None:
                progress(len(chunk))
    wall = time.perf_counter() - t0
    log.info(
        "%d samples in %.2f s (%.1f samples/s, %d workers, %s)",
        len(samples),
        wall,
        len(samples) / max(wall, 1e-9),
        pool.workers,
        pool.name,
    )
    return EvalRun(rows, len(samples), wall, pool.workers, pool.name)
