"""Load test of ``gelato serve`` on 127.0.0.1: requests per second, p50 / p99 at concurrency 1, 4, 8, RSS.

A real server process (``gelato serve --port 0``, default options: 2 workers, a queue of 16) is started,
waited for until ``/health`` says ready, and sent a fixed number of ``POST /reshape`` requests at each
concurrency (that many client threads, each with its own keep-alive ``httpx.Client``), for two
samples: the built-in dinner table (N = 40 waypoints, M = 8 objects, three constraints) and the same
scene with a 1,000-waypoint path. Every answer must be 200 with ``success``; a 503 (queue full) is
counted. While the highest concurrency runs, a side thread times ``GET /health`` (the event loop's
liveness under load). The server's resident memory (VmRSS, and VmHWM, its peak) is read from /proc
before the first request and after the last.

Baselines measured in the same run:
- in-process: the same reshape called directly (``gelato.reshape(..., concurrent=False)``, what one
  worker runs), serially: its median and its rate;
- HTTP floor: ``GET /health`` round trips at concurrency 1 (no work: the cost of a request alone).

Ratios printed: the server's rate over the in-process rate; its p50 at concurrency 1 over the
in-process median (and the difference, the HTTP + JSON cost of one reshape).

The client threads share the machine's two cores with the server, as a caller on the same robot
computer would. Bounded: a fixed count of requests per level, a per-level time limit, and the server is
stopped with SIGTERM at the end (and killed if it does not stop).

With ``--server-args "--processes 2"`` the server is two pre-forked processes on one socket; RSS is
then the supervisor's and its workers' added up.

Run: python benchmarks/serve.py [--requests 80] [--large-requests 24] [--levels 1,4,8] [--skip-large]
[--server-args "--processes 2"]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import httpx
import numpy as np
from rich.console import Console
from rich.table import Table

import gelato
from gelato.demo import demo_sample, demo_trajectory

READY_TIMEOUT_S = 120.0
LEVEL_TIMEOUT_S = 300.0


@dataclass
class Level:
    """The answers of one concurrency level."""

    concurrency: int
    latencies_s: list[float] = field(default_factory=list)
    solve_s: list[float] = field(default_factory=list)  # OUT.json's elapsed_s: the pipeline in the worker
    timing_ms: list[dict[str, float]] = field(default_factory=list)  # the Server-Timing spans
    wall_s: float = 0.0
    busy: int = 0  # 503 answers
    failed: list[str] = field(default_factory=list)

    @property
    def rps(self) -> float:
        return len(self.latencies_s) / self.wall_s if self.wall_s else float("nan")

    def pct(self, q: float) -> float:
        return float(np.percentile(self.latencies_s, q)) if self.latencies_s else float("nan")


def _spans(header: str) -> dict[str, float]:
    """``read;dur=0.1, queue;dur=0.0, ...`` -> {"read": 0.1, "queue": 0.0, ...} (ms)."""
    out = {}
    for part in header.split(","):
        name, _, dur = part.strip().partition(";dur=")
        out[name] = float(dur)
    return out


def _median_spans(level: Level) -> dict[str, float]:
    return {k: float(np.median([t[k] for t in level.timing_ms])) for k in level.timing_ms[0]}


def _rss_kib(pid: int) -> dict[str, int]:
    """VmRSS and VmHWM of the server: the process and, with ``--processes``, its workers, added up."""
    pids = [pid]
    for stat in os.listdir("/proc"):
        if stat.isdigit():
            try:
                with open(f"/proc/{stat}/stat", encoding="ascii") as fh:
                    if int(fh.read().rsplit(")", 1)[1].split()[1]) == pid:
                        pids.append(int(stat))
            except OSError:
                continue
    fields = {"VmRSS": 0, "VmHWM": 0}
    for p in pids:
        with open(f"/proc/{p}/status", encoding="ascii") as status:
            for line in status:
                key, _, value = line.partition(":")
                if key in fields:
                    fields[key] += int(value.split()[0])
    return fields


def start_server(extra: list[str]) -> tuple[subprocess.Popen[str], str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "gelato.cli.main", "serve", "--port", "0", *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    if not line.startswith("gelato serve: http://127.0.0.1:"):
        proc.kill()
        raise SystemExit(f"the server did not start: {line}{proc.stderr.read() if proc.stderr else ''}")
    url = line.split()[2]
    deadline = time.monotonic() + READY_TIMEOUT_S
    while httpx.get(f"{url}/health", timeout=10).status_code != 200:
        if time.monotonic() > deadline or proc.poll() is not None:
            proc.kill()
            raise SystemExit("the server did not get ready")
        time.sleep(0.1)
    return proc, url


def stop_server(proc: subprocess.Popen[str]) -> int:
    proc.send_signal(signal.SIGTERM)
    try:
        proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
    return int(proc.returncode)


def run_level(url: str, body: bytes, concurrency: int, requests: int, path: str = "/reshape") -> Level:
    """``requests`` requests from ``concurrency`` threads; each thread takes the next until none is left."""
    level = Level(concurrency)
    lock = threading.Lock()
    left = [requests]
    deadline = time.monotonic() + LEVEL_TIMEOUT_S

    def worker() -> None:
        headers = {"content-type": "application/json"}
        with httpx.Client(base_url=url, timeout=60) as client:
            while time.monotonic() < deadline:
                with lock:
                    if left[0] == 0:
                        return
                    left[0] -= 1
                t0 = time.perf_counter()
                if path == "/health":
                    response = client.get(path)
                else:
                    response = client.post(path, content=body, headers=headers)
                elapsed = time.perf_counter() - t0
                with lock:
                    if response.status_code == 200:
                        level.latencies_s.append(elapsed)
                        if path != "/health":
                            level.solve_s.append(response.json()["elapsed_s"])
                            level.timing_ms.append(_spans(response.headers["server-timing"]))
                    elif response.status_code == 503:
                        level.busy += 1
                    else:
                        level.failed.append(f"{response.status_code} {response.text[:200]}")

    t0 = time.perf_counter()
    with ThreadPoolExecutor(concurrency) as pool:
        for future in [pool.submit(worker) for _ in range(concurrency)]:
            future.result()
    level.wall_s = time.perf_counter() - t0
    return level


def in_process(sample: Any, instruction: str, repeats: int) -> list[float]:
    gelato.reshape(sample.trajectory, sample.scene, instruction, concurrent=False)  # warm
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = gelato.reshape(sample.trajectory, sample.scene, instruction, concurrent=False)
        times.append(time.perf_counter() - t0)
        assert result.success
    return times


def health_while(url: str, stop: threading.Event, out: list[float]) -> None:
    with httpx.Client(base_url=url, timeout=30) as client:
        while not stop.is_set():
            t0 = time.perf_counter()
            client.get("/health")
            out.append(time.perf_counter() - t0)
            time.sleep(0.05)


def bench_case(
    console: Console, url: str, name: str, raw: dict[str, Any], levels: list[int], requests: int
) -> dict[str, Any]:
    sample = gelato.sample.sample_from_dict(raw)
    body = json.dumps(raw).encode()
    local = in_process(sample, raw["instruction"], max(10, requests // 4))
    local_median = statistics.median(local)
    floor = run_level(url, b"", 1, 2 * requests, path="/health")
    results = []
    liveness: list[float] = []
    for c in levels:
        stop = threading.Event()
        side = None
        if c == max(levels):
            side = threading.Thread(target=health_while, args=(url, stop, liveness), daemon=True)
            side.start()
        level = run_level(url, body, c, requests)
        stop.set()
        if side is not None:
            side.join(30)
        results.append(level)
    table = Table(title=f"{name}: POST /reshape ({len(body) / 1024:.1f} KiB body)", title_justify="left")
    for col in ("concurrency", "requests", "rps", "p50 ms", "p99 ms", "503", "rps / in-process",
                "p50 / in-process"):  # fmt: skip
        table.add_column(col, justify="right")
    local_rps = 1.0 / statistics.mean(local)
    for level in results:
        table.add_row(
            str(level.concurrency),
            str(len(level.latencies_s)),
            f"{level.rps:.1f}",
            f"{level.pct(50) * 1e3:.1f}",
            f"{level.pct(99) * 1e3:.1f}",
            str(level.busy),
            f"{level.rps / local_rps:.2f}x",
            f"{level.pct(50) / local_median:.2f}x",
        )
        for failure in level.failed[:3]:
            console.print(f"[red]failed[/]: {failure}")
    console.print(table)
    c1 = results[0]
    console.print(
        f"  in-process: median {local_median * 1e3:.1f} ms, {local_rps:.1f} reshapes/s (serial, one thread); "
        f"HTTP floor GET /health: p50 {floor.pct(50) * 1e3:.2f} ms, p99 {floor.pct(99) * 1e3:.2f} ms"
    )
    spans = _median_spans(c1)
    inside = sum(spans.values())
    console.print(
        f"  at concurrency {c1.concurrency}: p50 {(c1.pct(50) - local_median) * 1e3:+.1f} ms over the "
        f"in-process median. Inside the server (Server-Timing, medians): read the body "
        f"{spans['read']:.1f} ms, wait for a worker {spans['queue']:.1f} ms, the job {spans['job']:.1f} ms "
        f"(of which the pipeline {np.median(c1.solve_s) * 1e3:.1f} ms, OUT.json's elapsed_s), back to the "
        f"event loop {spans['return']:.1f} ms; outside it (sockets, the client) "
        f"{c1.pct(50) * 1e3 - inside:.1f} ms"
    )
    top = _median_spans(results[-1])
    console.print(
        f"  at concurrency {results[-1].concurrency}: a request waited {top['queue']:.0f} ms for a worker "
        f"(median), its job took {top['job']:.1f} ms"
    )
    if liveness:
        console.print(
            f"  GET /health while {max(levels)} clients reshape: "
            f"p50 {np.percentile(liveness, 50) * 1e3:.1f} ms, "
            f"p99 {np.percentile(liveness, 99) * 1e3:.1f} ms, max {max(liveness) * 1e3:.1f} ms "
            f"({len(liveness)} probes)"
        )
    return {"levels": results, "local_median_s": local_median}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--requests", type=int, default=80, help="requests per level (demo sample)")
    parser.add_argument("--large-requests", type=int, default=24, help="requests per level (N = 1000)")
    parser.add_argument("--levels", default="1,4,8")
    parser.add_argument("--skip-large", action="store_true")
    parser.add_argument("--server-args", default="", help="extra options of gelato serve")
    args = parser.parse_args()
    levels = [int(x) for x in args.levels.split(",")]
    console = Console(highlight=False)
    console.print(f"load average before: {os.getloadavg()[0]:.2f} (2 cores)")

    t0 = time.perf_counter()
    proc, url = start_server(args.server_args.split())
    console.print(f"server {url} ready in {time.perf_counter() - t0:.1f} s (process start + warm-up)")
    try:
        before = _rss_kib(proc.pid)
        raw = json.loads(json.dumps(dict(demo_sample().raw)))
        bench_case(console, url, "demo (N = 40, M = 8)", raw, levels, args.requests)
        if not args.skip_large:
            large = {**raw, "trajectory": demo_trajectory(1000).to_list()}
            bench_case(console, url, "large (N = 1000, M = 8)", large, levels, args.large_requests)
        after = _rss_kib(proc.pid)
        pool = httpx.get(f"{url}/health", timeout=10).json()["pool"]
    finally:
        code = stop_server(proc)
    console.print(
        f"server RSS: {before['VmRSS'] / 1024:.0f} MiB before the first request, "
        f"{after['VmRSS'] / 1024:.0f} MiB after the last ({after['VmRSS'] / before['VmRSS']:.2f}x); "
        f"peak {after['VmHWM'] / 1024:.0f} MiB"
    )
    console.print(
        f"requests done by the pool of the process that answered /health ({pool['done']}; one of "
        f"{args.server_args or 'one process'}); server exit status after SIGTERM: {code}"
    )
    console.print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
