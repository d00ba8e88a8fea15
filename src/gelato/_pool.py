"""Worker processes for the dataset and evaluation stages: results in task order, a dead worker an error.

Workers are started by ``forkserver`` (``spawn`` where the platform has none), never by a bare ``fork``
of the calling process: that process may already run numba's OpenMP threading layer (a ``prange`` kernel
on a large batch starts it), GNU OpenMP is not fork-safe, and numba terminates a forked child ("fork()
called from a process already using GNU OpenMP, this is unsafe") as soon as the child enters a parallel
region. ``multiprocessing.Pool`` then replaced the dead workers with new dying ones and waited for ever.
The fork server is a fresh interpreter that imports the ``preload`` modules once and forks each worker
from itself; a worker then loads the compiled kernels from numba's on-disk cache (``cache=True``), which
takes well under a second, not a compile. Entering the pool starts the workers in a background thread,
so the caller's own warm-up (the evaluation's first sample, which compiles and caches the kernels on a
first run) overlaps their start.

:class:`concurrent.futures.ProcessPoolExecutor` notices a worker that dies (killed, a segfault,
``os._exit``) and fails every pending task; :class:`WorkerPool` turns that into a
:class:`WorkerError` instead of a hang, and leaves no worker behind.
"""

from __future__ import annotations

import collections
import itertools
import logging
import multiprocessing
import signal
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from types import TracebackType
from typing import TypeVar

from gelato.errors import GelatoError

__all__ = ["WorkerError", "WorkerPool", "start_method"]

log = logging.getLogger(__name__)

T = TypeVar("T")
R = TypeVar("R")

#: Tasks handed out ahead of the one whose result is awaited, per worker: enough to keep every worker
#: busy, few enough that a generator stopping early wastes little work.
LOOKAHEAD_PER_WORKER = 2


class WorkerError(GelatoError):
    """A worker process died (killed, crashed, out of memory) before it returned its results."""


def start_method() -> str:
    """``forkserver`` where the platform has it (Linux, macOS), else ``spawn``; never ``fork``."""
    return "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"


def _init_worker() -> None:
    # Ctrl-C reaches every process of the terminal's group; the parent alone decides to stop.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _ready() -> None:
    """A task that does nothing: handing one to each worker starts it."""


def _describe_exit(code: int | None) -> str:
    if code is None or code == 0:
        return "without an exit status"
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        hint = {"SIGKILL": ", often the out-of-memory killer", "SIGSEGV": ", a crash"}.get(name, "")
        return f"killed by {name}{hint}"
    return f"exit status {code}"


class WorkerPool:
    """Run one function over many tasks in ``workers`` processes, results in task order.

    With ``workers == 1`` every task runs in the calling process and no process is started. Use it as
    a context manager; entering the block starts the workers in the background (the caller can do
    other work meanwhile), leaving it stops them.

    Args:
        workers: processes (at least 1).
        what: what the tasks do, for the error message ("evaluating samples").
        preload: modules the fork server imports before forking the workers (the module of the task
            function, so each worker does not import it again).
    """

    def __init__(self, workers: int, *, what: str = "running tasks", preload: Sequence[str] = ()) -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.workers = workers
        self.what = what
        self._preload = list(preload)
        self._executor: ProcessPoolExecutor | None = None
        self._starting: threading.Thread | None = None

    def __enter__(self) -> WorkerPool:
        if self.workers > 1:
            method = start_method()
            context = multiprocessing.get_context(method)
            if method == "forkserver" and self._preload:
                context.set_forkserver_preload(self._preload)  # no effect once the server runs
            self._executor = ProcessPoolExecutor(self.workers, mp_context=context, initializer=_init_worker)
            # a worker starts when it gets its first task, and the first one also waits for the fork
            # server to import the preload modules: begin now, while the caller warms up
            self._starting = threading.Thread(
                target=_start_workers, args=(self._executor, self.workers), name="gelato-pool-start"
            )
            self._starting.start()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._executor is not None:
            self._started()
            # pending tasks are dropped; running ones finish (one chunk each), then every worker exits
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None

    def _started(self) -> None:
        if self._starting is not None:
            self._starting.join()
            self._starting = None

    def imap(self, func: Callable[[T], R], tasks: Iterable[T]) -> Iterator[R]:
        """``func(task)`` for every task, lazily and in task order.

        ``func`` and the tasks must pickle (a module-level function and plain data) when
        ``workers > 1``. An exception raised by ``func`` is re-raised here as it is.

        Raises:
            WorkerError: a worker process died; the pool is stopped and every worker is gone.
        """
        if self._executor is None:
            if self.workers > 1:
                raise RuntimeError("WorkerPool.imap outside its with block")
            yield from map(func, tasks)
            return
        executor = self._executor
        todo = iter(tasks)
        pending: collections.deque[Future[R]] = collections.deque()
        try:
            for task in itertools.islice(todo, LOOKAHEAD_PER_WORKER * self.workers):
                pending.append(executor.submit(func, task))
            while pending:
                result = pending.popleft().result()
                pending.extend(executor.submit(func, task) for task in itertools.islice(todo, 1))
                yield result
        except BrokenProcessPool as exc:
            raise self._died() from exc
        finally:
            for future in pending:
                future.cancel()

    def _died(self) -> WorkerError:
        """The error for a pool whose worker died, once every worker has been stopped and reaped."""
        executor = self._executor
        assert executor is not None
        self._started()
        # ProcessPoolExecutor keeps its processes in a private dict; read it only for the message
        processes = dict(getattr(executor, "_processes", None) or {})
        executor.shutdown(wait=True, cancel_futures=True)
        self._executor = None
        codes = [p.exitcode for p in processes.values()]
        dead = [c for c in codes if c not in (None, 0, -signal.SIGTERM)] or [c for c in codes if c]
        detail = _describe_exit(dead[0] if dead else None)
        log.debug("exit codes of the workers: %s", codes)
        return WorkerError(
            f"a worker process died ({detail}) while {self.what}; rerun with --workers 1 to do the "
            "work in this process"
        )


def _start_workers(executor: ProcessPoolExecutor, workers: int) -> None:
    try:
        for _ in range(workers):
            executor.submit(_ready)
    except (BrokenProcessPool, RuntimeError):  # a worker died already, or the pool was shut down
        pass  # WorkerPool.imap reports it
