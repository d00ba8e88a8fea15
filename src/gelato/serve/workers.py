"""The server's bounded worker pool: requests' work runs here, off the event loop.

``workers`` threads take jobs from a queue that holds at most ``max_queue`` waiting ones; a job offered
beyond that is refused at once (the server answers 503), so neither threads nor waiting requests grow
without bound. A job whose request ran out of time is *abandoned*: if it had not started it never
runs; if it had, Python cannot stop a thread, so it runs to its end, its result is dropped and it
keeps its worker until then (the bound holds). Jobs share no mutable state, so dropping one is safe.

The threads are daemons: a server stopped while an abandoned job still runs exits without waiting
for it (the job writes nothing).
"""

from __future__ import annotations

import logging
import queue
import threading
from collections.abc import Callable
from concurrent.futures import Future
from dataclasses import dataclass
from typing import Any, TypeVar

__all__ = ["PoolStats", "WorkerPool"]

logger = logging.getLogger(__name__)

T = TypeVar("T")


@dataclass(frozen=True)
class PoolStats:
    """A snapshot of the pool (``GET /health`` shows it).

    Attributes:
        workers: threads, the most jobs that run at once.
        max_queue: the most jobs that wait for a thread.
        running: jobs running now (abandoned ones included).
        queued: jobs waiting for a thread.
        abandoned: running jobs whose request has already been answered (over time).
        done: jobs finished (or dropped before they ran) since the start.
    """

    workers: int
    max_queue: int
    running: int
    queued: int
    abandoned: int
    done: int


class WorkerPool:
    """``workers`` daemon threads and a queue of at most ``max_queue`` waiting jobs."""

    def __init__(self, workers: int, max_queue: int, name: str = "gelato-serve") -> None:
        if workers < 1 or max_queue < 0:
            raise ValueError("a worker pool needs at least 1 worker and a queue bound of at least 0")
        self.workers = workers
        self.max_queue = max_queue
        self._name = name
        self._jobs: queue.SimpleQueue[tuple[Future[Any], Callable[[], Any]] | None] = queue.SimpleQueue()
        self._lock = threading.Lock()
        self._pending = 0  # queued + running; changed under the lock
        self._running: set[Future[Any]] = set()
        self._abandoned: set[Future[Any]] = set()
        self._done = 0
        self._threads: list[threading.Thread] = []

    def start(self) -> WorkerPool:
        for i in range(self.workers):
            thread = threading.Thread(target=self._work, name=f"{self._name}-{i}", daemon=True)
            thread.start()
            self._threads.append(thread)
        return self

    def stop(self) -> None:
        """Drop the waiting jobs and let each thread end after its current one (does not wait)."""
        while True:
            try:
                item = self._jobs.get_nowait()
            except queue.Empty:
                break
            if item is not None:
                item[0].cancel()
        for _ in self._threads:
            self._jobs.put(None)
        self._threads.clear()

    def try_submit(self, fn: Callable[[], T]) -> Future[T] | None:
        """Queue ``fn``; None when ``workers + max_queue`` jobs are already running or waiting."""
        with self._lock:
            if self._pending >= self.workers + self.max_queue:
                return None
            self._pending += 1
        future: Future[T] = Future()
        future.add_done_callback(self._finished)
        self._jobs.put((future, fn))
        return future

    def abandon(self, future: Future[Any]) -> None:
        """The request of ``future`` has been answered without it: drop its result, cancel it if waiting."""
        if future.cancel():
            return
        with self._lock:
            if not future.done():
                self._abandoned.add(future)

    def stats(self) -> PoolStats:
        with self._lock:
            return PoolStats(
                workers=self.workers,
                max_queue=self.max_queue,
                running=len(self._running),
                queued=self._pending - len(self._running),
                abandoned=len(self._abandoned),
                done=self._done,
            )

    def _finished(self, future: Future[Any]) -> None:
        with self._lock:
            self._pending -= 1
            self._done += 1
            self._running.discard(future)
            self._abandoned.discard(future)

    def _work(self) -> None:
        while True:
            item = self._jobs.get()
            if item is None:
                return
            future, fn = item
            with self._lock:
                if not future.set_running_or_notify_cancel():
                    continue  # cancelled while it waited: it never runs
                self._running.add(future)
            try:
                result = fn()
            except BaseException as exc:
                future.set_exception(exc)
            else:
                future.set_result(result)
