"""The executors: the table, and Ray (``--executor ray``) against a local Ray of 2 CPUs.

Ray gives the rows and bytes of the process pool, listens and talks on 127.0.0.1 only (read from
``/proc/net`` and, where it is installed, ``ss``), a worker that dies is one sentence and exit status 2
(never a hang), and no Ray process outlives its command. Without the ``ray`` extra, ``--executor ray`` is
one sentence naming it. One local Ray serves the in-process tests and, through ``--address``, the
``gelato eval`` command (a Ray starts in about 10 s here); the command whose worker is killed starts its
own local Ray.
"""

from __future__ import annotations

import csv
import importlib.util
import ipaddress
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

import pytest

from gelato._pool import EXECUTORS, RayPool, WorkerError, make_executor
from gelato.cli.main import main
from gelato.datasets import generate_dataset, load_dataset
from gelato.errors import InputError
from gelato.evaluation import EvalSettings, default_methods, evaluate_samples

from .processes import descendants, gone, needs_proc

TIMEOUT_S = 240
TIME_COLUMNS = ("elapsed_s",)  #: the only results.csv column that depends on the run
needs_ray = pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="needs the ray extra")
RAY_DIED = (
    "gelato: a Ray worker died (it crashed or was killed, possibly by the out-of-memory killer) while "
    "evaluating samples; rerun with --executor process --workers 1 to do the work in this process."
)


def _gelato(*args: str) -> list[str]:
    return [sys.executable, "-m", "gelato.cli.main", *args]


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert rows
    return [{k: v for k, v in row.items() if k not in TIME_COLUMNS} for row in rows]


def _square(value: int) -> int:
    time.sleep(0.1 if value % 3 == 0 else 0.0)
    return value * value


def _fails_on_two(value: int) -> int:
    if value == 2:
        raise KeyError("two")
    return value


def _dies_on_five(value: int) -> int:
    if value == 5:
        os._exit(3)
    return value


# ---- without Ray (these run first: they hide the package while no Ray runs in this process) ----------


def test_the_table_names_every_executor() -> None:
    assert list(EXECUTORS) == ["process", "ray"]
    with pytest.raises(InputError, match=r"unknown executor 'dask'; executors: process, ray"):
        make_executor("dask", 2)
    with pytest.raises(InputError, match=r"--address 127.0.0.1:6379 names a Ray cluster; .*--executor ray"):
        make_executor("process", 2, address="127.0.0.1:6379")


@pytest.mark.parametrize("command", ["eval", "dataset"])
def test_without_the_extra_executor_ray_is_one_sentence_and_exit_2(
    command: str, ds1_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails, as without the extra
    out = tmp_path / "out"
    args = {
        "eval": ["eval", str(ds1_dir), "--out", str(out), "-q", "--no-figures"],
        "dataset": ["dataset", "generate", "ds1", "--n", "5", "--out", str(out)],
    }[command]
    with pytest.raises(SystemExit) as info:
        main([*args, "--executor", "ray"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "gelato: the Ray executor needs the package 'ray', which is not installed: install gelato[ray]."
    ]
    assert not out.exists()


def test_address_without_ray_is_a_usage_error(ds1_dir: Path, tmp_path: Path, capsys) -> None:
    with pytest.raises(SystemExit) as info:
        main(["eval", str(ds1_dir), "--out", str(tmp_path / "r"), "--address", "127.0.0.1:6379", "-q"])
    assert info.value.code == 2
    assert "it applies to --executor ray only" in capsys.readouterr().err


@needs_ray
def test_an_address_where_no_cluster_answers_is_one_sentence_at_once(
    ds1_dir: Path, tmp_path: Path, capsys
) -> None:
    with socket.socket() as probe:  # a port nothing listens on
        probe.bind(("127.0.0.1", 0))
        address = f"127.0.0.1:{probe.getsockname()[1]}"
    started = time.monotonic()
    with pytest.raises(SystemExit) as info:
        main(["eval", str(ds1_dir), "--out", str(tmp_path / "r"), "--executor", "ray", "--address", address])
    assert info.value.code == 2 and time.monotonic() - started < 30  # ray.init alone retries for minutes
    assert (
        capsys.readouterr()
        .err.strip()
        .splitlines()[-1]
        .startswith(f"gelato: no Ray cluster answers at {address} (Connection refused)")
    )
    assert not (tmp_path / "r").exists()


# ---- sockets and processes ---------------------------------------------------------------------------


class Socket(NamedTuple):
    pid: int
    name: str  #: the process's name (``gcs_server``, ``raylet``, ``ray::IDLE``, ...)
    protocol: str  #: ``tcp``, ``tcp6``, ``udp``, ``udp6``
    ip: str
    port: int
    remote: str | None  #: the peer's address of a connected socket; None for a listening (bound) one


def _ip(hex_ip: str) -> str:
    """An address of ``/proc/net/*``: 32-bit words printed in this machine's byte order."""
    raw = bytes.fromhex(hex_ip)
    if sys.byteorder == "little":
        raw = b"".join(raw[i : i + 4][::-1] for i in range(0, len(raw), 4))
    return socket.inet_ntop(socket.AF_INET if len(raw) == 4 else socket.AF_INET6, raw)


def _is_loopback(ip: str) -> bool:
    address = ipaddress.ip_address(ip)
    mapped = getattr(address, "ipv4_mapped", None)  # ::ffff:127.0.0.1, a dual-stack socket's view
    return address.is_loopback or (mapped is not None and mapped.is_loopback)


def _inet_sockets(pids: set[int]) -> list[Socket]:
    """Every TCP and UDP socket the processes hold, listening or connected (TIME_WAIT and the like aside)."""
    owner: dict[str, int] = {}
    for pid in pids:
        try:
            for fd in os.listdir(f"/proc/{pid}/fd"):
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
                if link.startswith("socket:["):
                    owner[link[8:-1]] = pid
        except OSError:  # gone meanwhile
            continue
    found = []
    for protocol in ("tcp", "tcp6", "udp", "udp6"):
        lines = Path(f"/proc/net/{protocol}").read_text().splitlines()[1:]
        for line in lines:
            fields = line.split()
            local, remote, state, inode = fields[1], fields[2], fields[3], fields[9]
            if inode not in owner:
                continue
            ip, port = _ip(local.split(":")[0]), int(local.split(":")[1], 16)
            peer_ip, peer_port = _ip(remote.split(":")[0]), int(remote.split(":")[1], 16)
            listening = state == "0A" if protocol.startswith("tcp") else peer_port == 0
            if not listening and not (protocol.startswith("tcp") and state == "01"):
                continue
            pid = owner[inode]
            found.append(Socket(pid, _comm(pid) or "?", protocol, ip, port, None if listening else peer_ip))
    return found


def _ss_listening(pids: set[int]) -> list[tuple[str, str]]:
    """``(local address, process)`` of the listening sockets ``ss -ltnup`` shows for the processes."""
    done = subprocess.run(["ss", "-Hltnup"], capture_output=True, text=True, timeout=30, check=True)
    out = []
    for line in done.stdout.splitlines():
        owners = {int(p) for p in re.findall(r"pid=(\d+)", line)}
        if owners & pids:
            out.append((line.split()[4], line.split()[-1]))
    return out


def _comm(pid: int) -> str | None:
    try:
        return Path(f"/proc/{pid}/comm").read_text().strip()
    except OSError:
        return None


def _ray_processes_below(root: int) -> set[int]:
    """Ray's processes below ``root``: its executables, its Python services, its workers (``ray::``)."""
    found = set()
    for pid in descendants(root):
        try:
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            continue
        if b"ray" in cmdline:
            found.add(pid)
    return found


# ---- one local Ray for the in-process tests ----------------------------------------------------------


@pytest.fixture(scope="module")
def local_ray() -> Iterator[RayPool]:
    """A local Ray of 2 CPUs, started as ``--executor ray`` starts it; every Ray process gone after it."""
    seen: set[int] = set()
    with RayPool(2, what="testing the Ray executor") as pool:
        yield pool
        seen = _ray_processes_below(os.getpid())
    assert seen and gone(seen, within_s=30)


@needs_ray
def test_results_come_in_task_order_and_a_task_error_as_it_is(local_ray: RayPool) -> None:
    assert local_ray.workers == 2
    assert list(local_ray.imap(_square, range(12))) == [v * v for v in range(12)]
    with pytest.raises(KeyError, match="two"):
        list(local_ray.imap(_fails_on_two, range(6)))


@needs_ray
def test_an_error_or_an_early_stop_cancels_no_task(local_ray: RayPool, monkeypatch) -> None:
    """``ray.cancel`` racing with a finishing task aborts the driver inside Ray 2.61 (it killed a CI run
    here): the tasks in flight are left to finish, never cancelled, and the pool goes on working."""
    import ray

    cancelled: list[object] = []
    monkeypatch.setattr(ray, "cancel", lambda ref, **kw: cancelled.append(ref))
    for _ in range(20):  # each error leaves tasks in flight, some of them finishing just then
        with pytest.raises(KeyError, match="two"):
            list(local_ray.imap(_fails_on_two, range(12)))
    stopped = local_ray.imap(_square, range(12))
    assert [next(stopped), next(stopped)] == [0, 1]
    stopped.close()  # the caller stops reading
    assert cancelled == []
    assert list(local_ray.imap(_square, range(5))) == [0, 1, 4, 9, 16]


@needs_ray
@needs_proc
def test_the_local_ray_listens_and_talks_on_127_0_0_1_only(local_ray: RayPool) -> None:
    import ray

    assert list(local_ray.imap(_square, range(4))) == [0, 1, 4, 9]  # the workers run and hold their ports
    pids = {os.getpid()} | descendants(os.getpid())
    sockets = _inet_sockets(pids)
    listening = [s for s in sockets if s.remote is None]
    gcs_port = int(ray.get_runtime_context().gcs_address.rsplit(":", 1)[1])
    assert gcs_port in {s.port for s in listening}, listening
    assert {"gcs_server", "raylet"} <= {s.name for s in listening}, listening
    assert [s for s in listening if not _is_loopback(s.ip)] == []
    assert [s for s in sockets if s.remote is not None and not _is_loopback(s.remote)] == []
    if shutil.which("ss"):
        seen = _ss_listening(pids)
        assert seen
        bad = [(addr, proc) for addr, proc in seen if not _is_loopback(addr.rsplit(":", 1)[0].strip("[]"))]
        assert bad == []


@needs_ray
def test_a_task_that_kills_its_worker_is_an_error_not_a_hang(local_ray: RayPool) -> None:
    with pytest.raises(WorkerError) as info:
        list(local_ray.imap(_dies_on_five, range(20)))
    message = str(info.value)
    assert message.startswith("a Ray worker died (it crashed or was killed") and "\n" not in message
    assert "while testing the Ray executor; rerun with --executor process --workers 1" in message
    assert list(local_ray.imap(_square, range(3))) == [0, 1, 4]  # Ray replaced the worker


@needs_ray
def test_evaluation_gives_the_rows_of_the_process_pool(
    local_ray: RayPool, ds1_dir: Path, latte_dir: Path
) -> None:
    for folder, methods in ((ds1_dir, None), (latte_dir, ("latte", "extract", "copy"))):
        manifest, samples = load_dataset(folder)
        kind = str(manifest["kind"])
        settings = EvalSettings(
            methods=methods or default_methods(kind),
            kind=kind,
            speed_shift=float(manifest.get("speed_shift") or 0.0),
        )
        items = list(samples)[:20]
        here = evaluate_samples(items, settings, workers=1)
        on_ray = evaluate_samples(items, settings, workers=2, executor="ray", chunk_size=4)
        assert on_ray.executor == "ray" and on_ray.workers == 2
        strip = [{k: v for k, v in r.items() if k not in TIME_COLUMNS} for r in here.rows]
        assert [{k: v for k, v in r.items() if k not in TIME_COLUMNS} for r in on_ray.rows] == strip


@needs_ray
@pytest.mark.parametrize(("kind", "n"), [("latte", 150), ("ds2", 70)])
def test_datasets_have_the_bytes_of_the_process_pool(
    local_ray: RayPool, tmp_path: Path, kind: str, n: int
) -> None:
    generate_dataset(kind, n, 7, tmp_path / "one", workers=1)
    generate_dataset(kind, n, 7, tmp_path / "ray", workers=2, executor="ray")
    for name in ("manifest.json", "samples.jsonl"):
        assert (tmp_path / "ray" / name).read_bytes() == (tmp_path / "one" / name).read_bytes()


# ---- the commands, in subprocesses with a time limit ---------------------------------------------


def _watch(
    proc: subprocess.Popen[str], until: float, kill_task: str | None = None
) -> tuple[dict[int, str | None], int | None]:
    """The processes seen below ``proc`` while it runs, with their names; with ``kill_task``, SIGKILL the
    first Ray worker running that task (its process title is ``ray::TASK``) and return its pid too."""
    seen: dict[int, str | None] = {}
    victim = None
    while proc.poll() is None and time.monotonic() < until:
        for pid in descendants(proc.pid):  # the name again each time: a child seen between its fork
            seen[pid] = _comm(pid) or seen.get(pid)  # and its exec still has its parent's ("python3")
        if kill_task is not None and victim is None:
            for pid in sorted(seen):
                try:
                    title = Path(f"/proc/{pid}/cmdline").read_bytes()
                except OSError:
                    continue
                if title.startswith(f"ray::{kill_task}".encode()):
                    os.kill(pid, signal.SIGKILL)
                    victim = pid
                    break
        time.sleep(0.02)
    return seen, victim


@needs_ray
@needs_proc
@pytest.mark.timeout(TIMEOUT_S + 60)
def test_gelato_eval_on_a_cluster_writes_the_rows_of_the_process_pool(
    local_ray: RayPool, ds1_dir: Path, tmp_path: Path
) -> None:
    import ray

    with pytest.raises(SystemExit) as info:
        main(["eval", str(ds1_dir), "--out", str(tmp_path / "one"), "--workers", "1", "-q", "--no-figures"])
    assert info.value.code in (0, None)
    address = ray.get_runtime_context().gcs_address  # this process's local Ray, as a cluster
    command = _gelato("eval", str(ds1_dir), "--out", str(tmp_path / "ray"), "--executor", "ray",
                      "--address", address, "--no-figures")  # fmt: skip
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        seen, _ = _watch(proc, time.monotonic() + TIMEOUT_S)
        _, err = proc.communicate(timeout=TIMEOUT_S)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, err
    assert "2 workers, Ray)" in err  # the cluster's CPUs
    assert _rows(tmp_path / "ray" / "results.csv") == _rows(tmp_path / "one" / "results.csv")
    assert gone(set(seen))  # the command started no Ray process of its own
    assert list(local_ray.imap(_square, range(3))) == [0, 1, 4]  # and left the cluster running


@pytest.fixture(scope="module")
def ds1_40(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ds1-seed11") / "ds1"
    generate_dataset("ds1", n=40, seed=11, out_dir=out, workers=1)
    return out


@needs_ray
@needs_proc
@pytest.mark.timeout(TIMEOUT_S + 60)
def test_a_killed_ray_worker_is_one_sentence_exit_2_and_no_process_left(ds1_40: Path, tmp_path: Path) -> None:
    out = tmp_path / "report"
    command = _gelato("eval", str(ds1_40), "--out", str(out), "--executor", "ray", "--workers", "2", "-q",
                      "--no-figures")  # fmt: skip
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        seen, victim = _watch(proc, time.monotonic() + TIMEOUT_S, kill_task="_evaluate_chunk")
        _, err = proc.communicate(timeout=TIMEOUT_S)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert victim is not None, "no Ray worker ran _evaluate_chunk"
    assert proc.returncode == 2, err
    assert err.strip().splitlines()[-1] == RAY_DIED
    assert not (out / "results.csv").exists()
    assert {"gcs_server", "raylet"} <= set(seen.values()), seen
    assert gone(set(seen), within_s=30)
