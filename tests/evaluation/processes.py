"""The process tree below a process, read from ``/proc``: which workers are still alive."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

__all__ = ["descendants", "gone", "needs_proc", "parent_of", "workers_below"]

needs_proc = pytest.mark.skipif(
    not Path("/proc/self/stat").exists(), reason="reads the process tree in /proc"
)


def _stat(pid: int) -> tuple[str, int] | None:
    """``(state, parent pid)`` of a process, None when it is gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return fields[0], int(fields[1])


def parent_of(pid: int) -> int | None:
    """The parent of a live process, None when it is gone."""
    stat = _stat(pid)
    return None if stat is None or stat[0] == "Z" else stat[1]


def descendants(root: int) -> set[int]:
    """Every live (not zombie) process below ``root``."""
    parents = {}
    for entry in Path("/proc").iterdir():
        stat = _stat(int(entry.name)) if entry.name.isdigit() else None
        if stat is not None and stat[0] != "Z":
            parents[int(entry.name)] = stat[1]
    found: set[int] = set()
    frontier = {root}
    while frontier:
        frontier = {pid for pid, ppid in parents.items() if ppid in frontier} - found
        found |= frontier
    return found


def workers_below(root: int) -> set[int]:
    """Processes below ``root`` other than multiprocessing's own helpers (fork server, resource tracker).

    The helpers are children of ``root`` and live as long as it does; a worker is forked from the fork
    server (so a grandchild), or spawned as a child that is not a helper.
    """

    def helper(pid: int) -> bool:
        try:
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            return False
        stat = _stat(pid)
        return (
            stat is not None
            and stat[1] == root
            and (b"forkserver" in cmdline or b"resource_tracker" in cmdline)
        )

    return {pid for pid in descendants(root) if not helper(pid)}


def _alive(pid: int) -> bool:
    stat = _stat(pid)
    return stat is not None and stat[0] != "Z"


def gone(pids: set[int], within_s: float = 10.0) -> bool:
    """Whether every process of ``pids`` has exited (waiting up to ``within_s``)."""
    deadline = time.monotonic() + within_s
    while any(_alive(pid) for pid in pids):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True
