"""``gelato serve --processes N``: N server processes on one listening socket (pre-fork), supervised.

The compiled kernels hold the interpreter lock, so the threads of one server share one core; more
throughput on more cores needs more processes. The supervisor binds the socket, then forks the
workers before anything else starts threads; each worker warms its own kernels and accepts from the
shared socket (the kernel hands each connection to one of them). The supervisor itself serves nothing:

* **stopping** — SIGINT or SIGTERM to the supervisor sends one SIGTERM to each worker, which finishes
  the requests it has (uvicorn's graceful shutdown) and exits; the supervisor waits for all of them.
  Each worker runs in its own process group, so a Ctrl-C at the terminal reaches the supervisor alone
  (a second signal would make uvicorn drop the requests in flight).
* **no orphans** — each worker asks Linux for SIGTERM when its supervisor dies (``PR_SET_PDEATHSIG``),
  so a supervisor killed with SIGKILL leaves no server behind.
* **a worker that dies** (a crash, the out-of-memory killer) is replaced, at most
  :data:`MAX_RESTARTS` times in :data:`RESTART_WINDOW_S`; past that the supervisor stops the rest and
  exits with status 1.
* **no lost signal** — the stop signals are blocked while a worker is forked: the supervisor records
  the pid before a stop can run, and the worker installs its own handling before one can reach it.

Linux and other systems with ``fork``; where there is none (Windows), ``--processes`` above 1 is
refused.
"""

from __future__ import annotations

import collections
import contextlib
import ctypes
import os
import signal
import sys
import time
from collections.abc import Callable
from types import FrameType

__all__ = ["MAX_RESTARTS", "RESTART_WINDOW_S", "supervise"]

MAX_RESTARTS = 5  #: replacements of dead workers allowed within RESTART_WINDOW_S
RESTART_WINDOW_S = 60.0
_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    """SIGTERM to this process when the process that forked it dies (Linux; elsewhere nothing)."""
    if not sys.platform.startswith("linux"):
        return
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _fork_worker(index: int, run: Callable[[int], int], parent: int) -> int:
    """Fork one worker; called with the stop signals blocked, so that neither the supervisor (between
    the fork and recording the pid) nor the worker (before its own handlers) can lose one."""
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid:
        return pid
    status = 1
    try:  # the worker: never returns into the supervisor's code
        os.setpgid(0, 0)
        for sig in _STOP_SIGNALS:
            signal.signal(sig, signal.SIG_DFL)  # a stop before uvicorn's handlers ends the worker
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOP_SIGNALS)  # a pending one is delivered here
        _die_with_parent()
        if os.getppid() != parent:  # the supervisor died before the request above took effect
            os._exit(0)
        status = run(index)
    except BaseException as exc:  # one sentence, then out
        print(f"gelato serve: worker {index} failed: {exc}", file=sys.stderr, flush=True)
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)


def supervise(processes: int, run: Callable[[int], int], echo: Callable[[str], None]) -> int:
    """Run ``run(index)`` in ``processes`` forked workers until SIGINT / SIGTERM; the exit status.

    ``run`` serves the already-bound socket and returns the worker's exit status (0 after a clean
    stop). Returns 0 when every worker stopped cleanly on request, 1 otherwise.
    """
    parent = os.getpid()
    workers: dict[int, int] = {}  # pid -> index
    stopping = False
    restarts: collections.deque[float] = collections.deque()

    def stop(sig: int, frame: FrameType | None) -> None:
        nonlocal stopping
        stopping = True
        for pid in list(workers):
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGTERM)

    def spawn(index: int) -> None:
        signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
        try:
            if not stopping:  # a stop that came first forks nothing more
                workers[_fork_worker(index, run, parent)] = index
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOP_SIGNALS)  # a pending stop runs here

    previous = {sig: signal.signal(sig, stop) for sig in _STOP_SIGNALS}
    failed = False
    try:
        for index in range(1, processes + 1):
            spawn(index)
        while workers:
            try:
                pid, status = os.wait()
            except ChildProcessError:
                break
            index = workers.pop(pid, 0)
            if not index:
                continue
            code = os.waitstatus_to_exitcode(status)
            if stopping:  # our SIGTERM may end a worker before its server has its own handlers
                failed |= code not in (0, -signal.SIGTERM)
                continue
            now = time.monotonic()
            while restarts and now - restarts[0] > RESTART_WINDOW_S:
                restarts.popleft()
            how = f"was killed by signal {-code}" if code < 0 else f"exited with status {code}"
            if len(restarts) >= MAX_RESTARTS:
                echo(
                    f"gelato serve: worker {index} (pid {pid}) {how}, the {MAX_RESTARTS + 1}th in "
                    f"{RESTART_WINDOW_S:.0f} s; stopping"
                )
                failed = True
                stop(signal.SIGTERM, None)
                continue
            restarts.append(now)
            echo(f"gelato serve: worker {index} (pid {pid}) {how}; starting another")
            spawn(index)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for pid in workers:  # only if the loop above was left by an exception
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
    return 1 if failed else 0
