"""The real ``gelato serve`` process: 127.0.0.1 only, ready after its warm-up, answers, stops cleanly."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import httpx
import pytest

from gelato.demo import demo_sample, demo_trajectory

READY_TIMEOUT_S = 90.0  # a cold numba cache compiles the kernels during the warm-up


def _socket_inodes(pid: int) -> set[str]:
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[len("socket:[") : -1])
    return inodes


def _listening(pid: int | None = None, port: int | None = None) -> list[tuple[str, int]]:
    """(hex local address, port) of the TCP sockets listening, of process ``pid`` and / or on ``port``."""
    owned = _socket_inodes(pid) if pid is not None else None
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            address, hex_port = fields[1].split(":")
            if fields[3] != "0A":  # 0A: LISTEN
                continue
            if (owned is None or fields[9] in owned) and (port is None or int(hex_port, 16) == port):
                found.append((address, int(hex_port, 16)))
    return found


def _children(pid: int) -> list[int]:
    kids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            kids.append(int(stat.parent.name))
    return kids


def _wait_ready(url: str, proc: subprocess.Popen[str], processes: int = 1) -> dict[str, Any]:
    """Until ``processes`` different server processes have answered /health ready (each answer is
    one process's: a process still warming up answers 503 to a request that lands on it)."""
    deadline = time.monotonic() + READY_TIMEOUT_S
    ready: dict[int, dict[str, Any]] = {}
    while time.monotonic() < deadline:
        assert proc.poll() is None, "the server exited during its warm-up"
        response = httpx.get(f"{url}/health", timeout=5)
        if response.status_code == 200:
            body = dict(response.json())
            ready[body["process"]["pid"]] = body
            if len(ready) >= processes:
                return body
            continue
        assert response.status_code == 503 and response.json()["status"] == "warming up"
        time.sleep(0.1)
    raise AssertionError(f"{len(ready)} of {processes} processes ready after {READY_TIMEOUT_S} s")


def _start(*options: str) -> tuple[subprocess.Popen[str], str, int]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "gelato.cli.main", "serve", "--port", "0", *options],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()  # "gelato serve: http://127.0.0.1:PORT (API docs at /docs) — ..."
    if not line.startswith("gelato serve: http://127.0.0.1:"):
        proc.kill()
        raise AssertionError(line + (proc.stderr.read() if proc.stderr else ""))
    url = line.split()[2]
    return proc, url, int(url.rsplit(":", 1)[1])


def _stopped_cleanly(proc: subprocess.Popen[str], port: int, stop: signal.Signals | None) -> None:
    try:
        if stop is not None:
            proc.send_signal(stop)
        out_text, err_text = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, err_text
    assert out_text.strip().endswith("gelato serve: stopped"), out_text
    assert not err_text.strip(), err_text
    assert _listening(port=port) == []
    assert not Path(f"/proc/{proc.pid}").exists()


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc")
def test_the_real_server_on_loopback_answers_and_stops_on_sigterm() -> None:
    proc, url, port = _start("--timeout-s", "2")
    try:
        assert proc.stdout is not None
        health = _wait_ready(url, proc)
        assert health["ready"] and health["limits"]["timeout_s"] == 2.0
        assert proc.stdout.readline().startswith("gelato serve: ready (kernels warm in ")
        # every socket the process listens on is 127.0.0.1:PORT, and nothing else listens on PORT
        assert _listening(pid=proc.pid) == [("0100007F", port)]
        assert _listening(port=port) == [("0100007F", port)]
        assert _children(proc.pid) == []

        with httpx.Client(base_url=url, timeout=30) as client:
            body = dict(demo_sample().raw)
            out = client.post("/reshape", json=body)
            assert out.status_code == 200 and out.json()["success"] is True
            assert client.post("/parse", json=body).json()["constraints"][0]["target"] == "red bowl"
            assert client.get("/schema").status_code == 200 and client.get("/docs").status_code == 200
            bad = client.post("/reshape", content=b'{"objects": [')
            assert bad.status_code == 400 and bad.json()["error"].startswith("malformed JSON")
            assert client.post("/reshape", json=body).status_code == 200
        # a body that stops arriving is 408 within the time limit (2 s), and the server goes on
        with socket.create_connection(("127.0.0.1", port), timeout=10) as raw:
            raw.sendall(
                b"POST /reshape HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                b"Content-Length: 1000\r\n\r\n" + b'{"objects": '
            )
            answer = b""
            while chunk := raw.recv(65536):  # the server closes the connection after its answer
                answer += chunk
            answer = answer.decode()
        assert answer.startswith("HTTP/1.1 408"), answer
        assert "did not arrive within" in answer
        assert httpx.get(f"{url}/health", timeout=5).status_code == 200
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    _stopped_cleanly(proc, port, signal.SIGTERM)


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc")
def test_ctrl_c_mid_request_lets_it_finish_and_stops_cleanly() -> None:
    proc, url, port = _start()
    try:
        _wait_ready(url, proc)
        body = {**dict(demo_sample().raw), "trajectory": demo_trajectory(3000).to_list()}  # ~0.5 s
        answers: list[httpx.Response] = []
        request = threading.Thread(
            target=lambda: answers.append(httpx.post(f"{url}/reshape", json=body, timeout=60))
        )
        request.start()
        deadline = time.monotonic() + 30
        while httpx.get(f"{url}/health", timeout=5).json()["pool"]["running"] == 0:
            assert time.monotonic() < deadline and request.is_alive(), "the reshape never started"
            time.sleep(0.01)
        proc.send_signal(signal.SIGINT)
        request.join(30)
        assert answers and answers[0].status_code == 200 and len(answers[0].json()["trajectory"]) == 3000
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    _stopped_cleanly(proc, port, None)


# ---- --processes N: pre-forked workers on one socket --------------------------------------------------


def _pids_answering(url: str, want: int, tries: int = 300) -> set[int]:
    """The worker pids that answer ``/health`` over new connections (the kernel spreads them)."""
    seen: set[int] = set()
    for _ in range(tries):
        with httpx.Client(timeout=5) as client:  # a new connection each time
            seen.add(int(client.get(f"{url}/health").json()["process"]["pid"]))
        if len(seen) >= want:
            break
    return seen


def _gone(pids: set[int], within_s: float) -> bool:
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        if not any(Path(f"/proc/{p}").exists() and "Z" not in _state(p) for p in pids):
            return True
        time.sleep(0.05)
    return False


def _state(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return "gone"


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc")
def test_processes_share_one_loopback_socket_and_stop_together() -> None:
    proc, url, port = _start("--processes", "2")
    try:
        assert proc.stdout is not None
        assert _wait_ready(url, proc, processes=2)["process"]["of"] == 2
        ready = sorted(proc.stdout.readline() for _ in range(2))
        assert all(
            " ready (kernels warm in " in line and line.startswith("gelato serve: worker ") for line in ready
        )
        workers = set(_children(proc.pid))
        assert len(workers) == 2
        assert _pids_answering(url, 2) == workers  # both serve; the supervisor serves nothing
        for pid in (proc.pid, *workers):  # one socket, inherited: 127.0.0.1:PORT only
            assert _listening(pid=pid) == [("0100007F", port)]
        body = dict(demo_sample().raw)
        assert httpx.post(f"{url}/reshape", json=body, timeout=30).json()["success"] is True
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    _stopped_cleanly(proc, port, signal.SIGTERM)
    assert _gone(workers, within_s=10)


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc")
def test_a_dead_worker_is_replaced_and_a_killed_supervisor_takes_its_workers() -> None:
    proc, url, port = _start("--processes", "2")
    try:
        _wait_ready(url, proc)
        first = set(_children(proc.pid))
        victim = min(first)
        os.kill(victim, signal.SIGKILL)  # the out-of-memory killer, say
        deadline = time.monotonic() + READY_TIMEOUT_S
        while True:
            now = set(_children(proc.pid)) - {victim}
            if len(now) == 2 and _pids_answering(url, 2) == now:
                break
            assert time.monotonic() < deadline, "no replacement worker answered"
            time.sleep(0.2)
        assert proc.poll() is None
        workers = now
        os.kill(proc.pid, signal.SIGKILL)  # no chance to stop them: they notice their parent died
        proc.wait(timeout=10)
        assert _gone(workers, within_s=15)
        assert _listening(port=port) == []
        assert proc.stderr is not None
        assert re.search(
            rf"worker [12] \(pid {victim}\) was killed by signal 9; starting another", proc.stderr.read()
        )
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for pid in _children(proc.pid):
            os.kill(pid, signal.SIGKILL)


def _wait_computing(url: str, jobs: int, within_s: float = 20.0) -> None:
    """Until the processes' /health (each answer is one process's) show ``jobs`` requests accepted
    (running or queued)."""
    running: dict[int, int] = {}
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        body = httpx.get(f"{url}/health", timeout=5).json()
        running[body["process"]["pid"]] = body["pool"]["running"] + body["pool"]["queued"]
        if sum(running.values()) >= jobs:
            return
        time.sleep(0.01)
    raise AssertionError(f"{jobs} requests never ran at once: {running}")


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc")
def test_ctrl_c_to_the_supervisor_lets_every_request_finish() -> None:
    proc, url, port = _start("--processes", "2")
    try:
        _wait_ready(url, proc, processes=2)  # a request on a process still warming up is refused
        body = {**dict(demo_sample().raw), "trajectory": demo_trajectory(8000).to_list()}  # ~0.8 s each
        answers: list[httpx.Response] = []
        requests = [
            threading.Thread(
                target=lambda: answers.append(httpx.post(f"{url}/reshape", json=body, timeout=60))
            )
            for _ in range(2)
        ]
        for r in requests:
            r.start()
        _wait_computing(url, 2)  # both have arrived and are computing (a fixed sleep lost one under load)
        proc.send_signal(
            signal.SIGINT
        )  # a terminal sends it to the supervisor's group: the workers have their own
        for r in requests:
            r.join(60)
        assert len(answers) == 2 and all(a.status_code == 200 for a in answers)
        assert all(len(a.json()["trajectory"]) == 8000 for a in answers)
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    _stopped_cleanly(proc, port, None)


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc")
def test_a_stop_during_start_up_is_still_a_clean_stop() -> None:
    """SIGTERM while the workers are still starting (before their servers handle signals): every worker
    ends, the supervisor says stopped and exits 0, nothing listens."""
    proc, _url, port = _start("--processes", "2")
    time.sleep(0.05)  # the workers exist, their servers do not yet
    workers = set(_children(proc.pid))
    _stopped_cleanly(proc, port, signal.SIGTERM)
    assert _gone(workers, within_s=10)
