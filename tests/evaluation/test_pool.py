"""The worker pool: task order kept, never a fork of this process, a dead worker an error and no orphan."""

from __future__ import annotations

import os
import signal
import time

import numpy as np
import pytest

from gelato._pool import WorkerError, WorkerPool, start_method
from gelato.geometry import kernels

from .processes import gone, needs_proc, workers_below


def _square_after(task: tuple[int, float]) -> int:
    value, delay_s = task
    time.sleep(delay_s)
    return value * value


def _pid(_: int) -> int:
    return os.getpid()


def _dies_on_eight(value: int) -> int:
    if value == 8:
        os._exit(3)
    time.sleep(0.05)
    return value


def _kills_itself_on_eight(value: int) -> int:
    if value == 8:
        os.kill(os.getpid(), signal.SIGKILL)
    time.sleep(0.05)
    return value


def _fails_on_two(value: int) -> int:
    if value == 2:
        raise KeyError("two")
    return value


_POINTS = np.random.default_rng(0).normal(size=(kernels.PARALLEL_MIN_POINTS + 1, 3))


def _parallel_kernel(_: int) -> float:
    """A batch large enough for the ``prange`` kernel, which runs numba's threading layer."""
    sd = kernels.query_points(
        kernels.CODE_SPHERE, np.array([0.5, 0.0, 0.0]), np.eye(3), np.zeros(3), _POINTS
    )[2]
    return float(sd.sum())


def test_never_a_fork_of_this_process() -> None:
    assert start_method() in ("forkserver", "spawn")


def test_results_come_in_task_order_whatever_finishes_first() -> None:
    tasks = [(v, 0.2 if v % 3 == 0 else 0.0) for v in range(12)]
    with WorkerPool(2) as pool:
        assert list(pool.imap(_square_after, tasks)) == [v * v for v in range(12)]
        pids = set(pool.imap(_pid, range(8)))  # a second map on the same workers
    assert len(pids) <= 2 and os.getpid() not in pids


def test_one_worker_runs_in_this_process() -> None:
    with WorkerPool(1) as pool:
        assert set(pool.imap(_pid, range(3))) == {os.getpid()}


def test_an_exception_of_the_task_is_raised_as_it_is() -> None:
    with WorkerPool(2) as pool, pytest.raises(KeyError, match="two"):
        list(pool.imap(_fails_on_two, range(6)))


@pytest.mark.timeout(120)
def test_workers_run_parallel_kernels_after_this_process_did() -> None:
    # issue #10: once this process has run numba's OpenMP threads, a forked worker is terminated as it
    # enters a parallel region, and multiprocessing.Pool waited for ever for its replacements
    expected = _parallel_kernel(0)
    with WorkerPool(2) as pool:
        assert list(pool.imap(_parallel_kernel, range(4))) == [expected] * 4


@needs_proc
@pytest.mark.timeout(120)
@pytest.mark.parametrize(
    ("task", "detail"), [(_dies_on_eight, "exit status 3"), (_kills_itself_on_eight, "killed by SIGKILL")]
)
def test_a_dead_worker_is_an_error_and_leaves_no_process(task, detail) -> None:
    before = workers_below(os.getpid())
    seen: set[int] = set()
    with WorkerPool(2, what="testing the pool") as pool, pytest.raises(WorkerError) as info:
        for _ in pool.imap(task, range(40)):
            seen |= workers_below(os.getpid()) - before
    message = str(info.value)
    assert message.startswith(f"a worker process died ({detail}") and "while testing the pool" in message
    assert "--workers 1" in message and "\n" not in message
    assert seen and gone(seen)
    assert workers_below(os.getpid()) <= before
