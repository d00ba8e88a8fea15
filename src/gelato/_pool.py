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

:class:`RayPool` has the same interface on Ray (the ``ray`` extra): a local Ray on the loopback address
alone by default, or a running cluster. :data:`EXECUTORS` is the one table of executors and
:func:`make_executor` picks one by name (``gelato eval`` / ``gelato dataset generate --executor``).
"""

from __future__ import annotations

import collections
import contextlib
import importlib
import importlib.util
import itertools
import logging
import multiprocessing
import os
import signal
import socket
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from types import TracebackType
from typing import Any, Protocol, TypeVar

from gelato.errors import GelatoError, InputError

__all__ = [
    "EXECUTORS",
    "Executor",
    "RayPool",
    "WorkerError",
    "WorkerPool",
    "make_executor",
    "start_method",
]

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

    name = "process"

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


class Executor(Protocol):
    """What :data:`EXECUTORS` make: a context manager whose ``imap`` maps a function over tasks.

    Results come lazily and in task order, a few tasks per worker ahead of the one awaited (so memory
    stays bounded whatever the number of tasks); an exception of the function is raised as it is; a
    worker that dies is a :class:`WorkerError`. ``workers`` is known once the block is entered.
    """

    workers: int
    name: str

    def __enter__(self) -> Executor: ...

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None: ...

    def imap(self, func: Callable[[T], R], tasks: Iterable[T]) -> Iterator[R]: ...


#: The environment of a local Ray. Ray's own node-address lookup answers 127.0.0.1 when its
#: "cluster" mode is off, as it always is on macOS and Windows; on Linux it is on, and Ray replaces a
#: given ``_node_ip_address="127.0.0.1"`` by the address that reaches other machines (ray 2.61: the GCS,
#: the raylet and each worker then listen on every interface, the runtime-env agent on that address).
#: And no usage statistics are collected or sent.
LOCAL_RAY_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_USAGE_STATS_ENABLED": "0"}
LOOPBACK = "127.0.0.1"
#: Ray's default shared-memory store claims 30 % of the machine's memory; these tasks pass kilobytes.
LOCAL_OBJECT_STORE_BYTES = 512 * 2**20
_RAY_INSTALL = "the Ray executor needs the package 'ray', which is not installed: install gelato[ray]"
#: how long a cluster's head may take to accept a connection (Ray itself retries for minutes)
CONNECT_TIMEOUT_S = 5.0


def _apply(func: Callable[[T], R], task: T) -> R:
    return func(task)


def _import_modules(names: Sequence[str]) -> None:
    """A task that imports the ``preload`` modules, so each worker does it while the caller warms up."""
    for name in names:
        importlib.import_module(name)


def _check_reachable(address: str) -> None:
    """Fail at once when nothing listens at ``HOST:PORT``: ``ray.init`` would retry for minutes."""
    if address == "auto":
        return  # Ray looks for a cluster started on this machine itself
    host, sep, port = address.split("://")[-1].rpartition(":")
    if not sep or not host or not port.isdigit():
        raise InputError(f"--address {address!r} is not HOST:PORT of a Ray cluster's head (or auto)")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        raise InputError(
            f"no Ray cluster answers at {address} ({exc.strerror or exc}); give the HOST:PORT of a running "
            "cluster's head, or leave out --address for a local Ray"
        ) from None


def _is_loopback(address: str) -> bool:
    host = address.split("://")[-1].rsplit(":", 1)[0].strip("[]")
    return host in ("localhost", "::1") or host.startswith("127.")


def _describe_ray_error(exc: BaseException) -> str:
    name = type(exc).__name__
    return {
        "WorkerCrashedError": "it crashed or was killed, possibly by the out-of-memory killer",
        "OutOfMemoryError": "Ray's memory monitor killed it: the node ran out of memory",
        "NodeDiedError": "its Ray node died",
        "LocalRayletDiedError": "the local Ray node died",
    }.get(name, name)


class RayPool:
    """Run one function over many tasks on Ray, results in task order: :class:`WorkerPool` on Ray.

    Without ``address`` a local Ray is started for the block and shut down after it, with ``workers``
    CPUs, on the loopback address alone (:data:`LOCAL_RAY_ENV`, node IP 127.0.0.1; no dashboard, so
    its agent opens no port, and no client server); the node's address is checked once it runs. With
    ``address`` (``HOST:PORT`` of a cluster's head, or ``auto``) the block connects to that cluster and
    only disconnects afterwards; gelato must be installed on its nodes. When this process already runs Ray
    (its own ``ray.init``), that Ray is used and left running.

    Each task is one Ray task of one CPU that is never retried (``max_retries=0``): a worker that dies
    is a :class:`WorkerError`, and no task runs twice.

    Args:
        workers: CPUs of the local Ray, and tasks running at once (None: every core here; on a
            cluster, the cluster's CPUs).
        what: what the tasks do, for the error message ("evaluating samples").
        preload: modules each worker imports as soon as it starts.
        address: a running Ray cluster (None: a local Ray).
    """

    name = "ray"

    def __init__(
        self,
        workers: int | None = None,
        *,
        what: str = "running tasks",
        preload: Sequence[str] = (),
        address: str | None = None,
    ) -> None:
        if workers is not None and workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        if importlib.util.find_spec("ray") is None:
            raise InputError(_RAY_INSTALL)
        self.workers = workers or 0
        self._asked = workers
        self.what = what
        self.address = address
        self._preload = list(preload)
        self._ray: Any = None
        self._owned = False
        self._undo = contextlib.ExitStack()  # what entering changed in this process (environment)
        self._remote: Any = None
        self._warming: list[Any] = []  # the preload tasks; held only so that they are not cancelled

    def __enter__(self) -> RayPool:
        try:
            # a cluster on this machine (a loopback address) is reached on the loopback address too
            ray = self._ray = _import_ray(
                self._undo if self.address is None or _is_loopback(self.address) else None
            )
            if not ray.is_initialized():
                self._owned = True
                self._init(ray)
            cpus = int(ray.cluster_resources().get("CPU", 1)) if self.address is not None else 0
            self.workers = self._asked or cpus or os.cpu_count() or 1
            self._remote = ray.remote(num_cpus=1, max_retries=0)(_apply)
            if self._preload:
                warm = ray.remote(num_cpus=1, max_retries=0)(_import_modules)
                self._warming = [warm.remote(self._preload) for _ in range(self.workers)]
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _init(self, ray: Any) -> None:
        common: dict[str, Any] = {"log_to_driver": True, "configure_logging": False}
        if self.address is not None:
            _check_reachable(self.address)
            try:
                ray.init(address=self.address, **common)
            except ConnectionError as exc:  # "auto" without a cluster, among others
                raise InputError(f"cannot connect to the Ray cluster at {self.address}: {exc}") from None
            return
        ray.init(
            address="local",  # a new local Ray, even when RAY_ADDRESS names a running one
            num_cpus=self._asked or os.cpu_count() or 1,
            include_dashboard=False,
            _node_ip_address=LOOPBACK,
            object_store_memory=LOCAL_OBJECT_STORE_BYTES,
            **common,
        )
        node_ip = ray.util.get_node_ip_address()
        if node_ip != LOOPBACK:
            raise GelatoError(
                f"the local Ray runs on {node_ip}, not on the loopback address {LOOPBACK}; "
                "this Ray version does not keep to it, so use --executor process"
            )

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        ray, self._ray, self._remote, self._warming = self._ray, None, None, []
        try:
            if ray is not None and self._owned and ray.is_initialized():
                _shutdown(ray)
        finally:
            self._owned = False
            self._undo.close()

    def imap(self, func: Callable[[T], R], tasks: Iterable[T]) -> Iterator[R]:
        """``func(task)`` for every task, lazily and in task order (see :meth:`WorkerPool.imap`).

        Raises:
            WorkerError: a Ray worker or node died; a local Ray is then shut down on leaving the block.
        """
        if self._ray is None:
            raise RuntimeError("RayPool.imap outside its with block")
        ray = self._ray
        remote = self._remote.options(name=getattr(func, "__name__", "task"))  # its name in logs, ps
        todo = iter(tasks)
        pending: collections.deque[Any] = collections.deque()
        try:
            for task in itertools.islice(todo, LOOKAHEAD_PER_WORKER * self.workers):
                pending.append(remote.remote(func, task))
            while pending:
                ref = pending.popleft()
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayTaskError as exc:
                    cause = getattr(exc, "cause", None)
                    if isinstance(cause, Exception) and not isinstance(cause, ray.exceptions.RayError):
                        raise cause from exc  # the function's own exception, as the process pool raises it
                    raise
                except ray.exceptions.RayError as exc:
                    log.debug("Ray task failed: %s", exc)
                    raise WorkerError(
                        f"a Ray worker died ({_describe_ray_error(exc)}) while {self.what}; rerun with "
                        "--executor process --workers 1 to do the work in this process"
                    ) from exc
                pending.extend(remote.remote(func, task) for task in itertools.islice(todo, 1))
                yield result
        finally:
            # The tasks still in flight (at most the lookahead) are left to finish and their results
            # dropped, never ``ray.cancel``-ed: a cancel that races with the task's completion aborts
            # this process inside Ray (ray-project/ray#54846, still in Ray 2.61). They keep their CPUs
            # until they finish or the block ends (a local Ray is shut down; on a cluster the job ends
            # when this process disconnects), so a later imap in the same block may wait for them.
            pending.clear()


def _import_ray(loopback: contextlib.ExitStack | None) -> Any:
    """``import ray``; with ``loopback``, under :data:`LOCAL_RAY_ENV` until that stack is closed."""
    if loopback is not None:
        saved = {key: os.environ.get(key) for key in LOCAL_RAY_ENV}
        os.environ.update(LOCAL_RAY_ENV)
        loopback.callback(_restore_env, saved)
    try:
        ray = importlib.import_module("ray")
    except ImportError:
        raise InputError(_RAY_INSTALL) from None
    if loopback is not None:
        # ray imported before (by the caller) read the setting then; its processes read the environment
        constants = importlib.import_module("ray._private.ray_constants")
        if getattr(constants, "ENABLE_RAY_CLUSTER", False):
            setattr(constants, "ENABLE_RAY_CLUSTER", False)  # noqa: B010
            loopback.callback(setattr, constants, "ENABLE_RAY_CLUSTER", True)
    return ray


def _restore_env(saved: dict[str, str | None]) -> None:
    for key, value in saved.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value


def _shutdown(ray: Any) -> None:
    """Stop the Ray this process started, waiting for its processes where this Ray version can."""
    try:
        ray.shutdown(wait_for_processes=True)
    except TypeError:
        ray.shutdown()


def _process_pool(workers: int | None, *, what: str, preload: Sequence[str], address: str | None) -> Executor:
    if address is not None:
        raise InputError(f"--address {address} names a Ray cluster; it applies to --executor ray only")
    return WorkerPool(workers or 1, what=what, preload=preload)


def _ray_pool(workers: int | None, *, what: str, preload: Sequence[str], address: str | None) -> Executor:
    return RayPool(workers, what=what, preload=preload, address=address)


#: executor name -> factory ``(workers, *, what, preload, address)``: the one table of executors.
EXECUTORS: dict[str, Callable[..., Executor]] = {"process": _process_pool, "ray": _ray_pool}


def make_executor(
    name: str,
    workers: int | None,
    *,
    what: str = "running tasks",
    preload: Sequence[str] = (),
    address: str | None = None,
) -> Executor:
    """The executor ``name`` (``process``: :class:`WorkerPool`, ``ray``: :class:`RayPool`).

    Raises:
        InputError: an unknown name (the message lists every executor), or ``address`` without Ray.
    """
    if name not in EXECUTORS:
        raise InputError(f"unknown executor {name!r}; executors: {', '.join(EXECUTORS)}")
    return EXECUTORS[name](workers, what=what, preload=preload, address=address)
