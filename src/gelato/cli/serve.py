"""``gelato serve``: the pipeline as an HTTP JSON service on 127.0.0.1 (FastAPI + uvicorn)."""

from __future__ import annotations

import errno
import importlib.util
import ipaddress
import logging
import os
import signal
import socket
from types import FrameType
from typing import Any

import click

from gelato.cli._common import language_options, llm_options
from gelato.errors import InputError
from gelato.serve.limits import Limits

__all__ = ["DEFAULT_PORT", "is_loopback", "serve"]

DEFAULT_PORT = 8000
_DEFAULTS = Limits()


def is_loopback(host: str) -> bool:
    """``localhost`` or a loopback address (127.0.0.0/8, ::1): this machine only."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _bind(host: str, port: int) -> socket.socket:
    """A listening TCP socket on ``host:port``.

    Made with ``IPPROTO_TCP`` explicitly: asyncio sets ``TCP_NODELAY`` only on connections of such a
    socket, and without it every keep-alive answer waits ~40 ms for the client's delayed ACK (Nagle).
    """
    address = "127.0.0.1" if host == "localhost" else host.strip("[]")
    family = socket.AF_INET6 if ":" in address else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((address, port))
        sock.listen(128)
    except OSError as exc:
        sock.close()
        if exc.errno in (errno.EADDRINUSE,):
            raise InputError(
                f"port {port} on {address} is in use; choose another with --port (0 picks a free one)"
            ) from None
        raise InputError(f"cannot listen on {address}:{port} ({exc.strerror or exc})") from None
    return sock


def _server_class() -> Any:
    import uvicorn

    class Server(uvicorn.Server):
        """uvicorn's server, stopping on SIGINT / SIGTERM without re-raising the signal afterwards.

        (uvicorn re-raises it once shut down, which would turn a clean stop into exit status 130 or a
        death by SIGTERM.)
        """

        def handle_exit(self, sig: int, frame: FrameType | None) -> None:
            if self.should_exit and sig == signal.SIGINT:
                self.force_exit = True
            else:
                self.should_exit = True

    return Server


@click.command()
@click.option(
    "--host",
    default="127.0.0.1",
    show_default=True,
    help="Address to listen on; anything but a loopback address needs --allow-remote.",
)
@click.option(
    "--port",
    type=click.IntRange(0, 65535),
    default=DEFAULT_PORT,
    show_default=True,
    help="TCP port (0 picks a free one; the address is printed).",
)
@click.option(
    "--allow-remote",
    is_flag=True,
    help="Allow a --host other than 127.0.0.1 / ::1. The service has no authentication and no TLS: "
    "only behind a firewall or a proxy that provides them.",
)
@click.option(
    "--max-concurrency",
    type=click.IntRange(1, 64),
    default=2,
    show_default=True,
    help="Requests computed at once (worker threads).",
)
@click.option(
    "--processes",
    type=click.IntRange(1, 16),
    default=1,
    show_default=True,
    help="Server processes sharing the port, each with its own --max-concurrency threads and warm "
    "kernels: the kernels hold the interpreter lock, so more throughput on more cores needs more "
    "processes (about 200 MiB each).",
)
@click.option(
    "--max-queue",
    type=click.IntRange(0, 4096),
    default=16,
    show_default=True,
    help="Requests that may wait for a worker; beyond, 503 with Retry-After.",
)
@click.option(
    "--timeout-s",
    type=click.FloatRange(min=0.1),
    default=_DEFAULTS.timeout_s,
    show_default=True,
    help="Seconds from a request's arrival to its answer (504 past it; the work is abandoned).",
)
@click.option(
    "--max-body-bytes", type=click.IntRange(min=1), default=_DEFAULTS.max_body_bytes, show_default=True
)
@click.option(
    "--max-waypoints", type=click.IntRange(min=2), default=_DEFAULTS.max_waypoints, show_default=True
)
@click.option("--max-objects", type=click.IntRange(min=1), default=_DEFAULTS.max_objects, show_default=True)
@click.option(
    "--max-instruction-chars",
    type=click.IntRange(min=1),
    default=_DEFAULTS.max_instruction_chars,
    show_default=True,
)
@click.option(
    "--max-constraints", type=click.IntRange(min=1), default=_DEFAULTS.max_constraints, show_default=True
)
@click.option(
    "--max-coordinate-m",
    type=click.FloatRange(min=0.0, min_open=True),
    default=_DEFAULTS.max_coordinate_m,
    show_default=True,
)
@click.option(
    "--max-path-length-m",
    type=click.FloatRange(min=0.0, min_open=True),
    default=_DEFAULTS.max_path_length_m,
    show_default=True,
)
@llm_options
def serve(
    host: str,
    port: int,
    allow_remote: bool,
    max_concurrency: int,
    processes: int,
    max_queue: int,
    timeout_s: float,
    max_body_bytes: int,
    max_waypoints: int,
    max_objects: int,
    max_instruction_chars: int,
    max_constraints: int,
    max_coordinate_m: float,
    max_path_length_m: float,
    **llm: Any,
) -> int:
    """Serve the pipeline over HTTP: GET /health, GET /schema, POST /parse, POST /reshape, /docs.

    \b
    POST /reshape takes a sample (as `gelato reshape` reads it, with "instruction", "instructions"
    or a "constraints" list) and answers its OUT.json with status 200, satisfied or not ("success",
    "complete"); ?agents=a,b&rounds=N as the command's options. Bad input answers 4xx with
    {"error": "one sentence"}. The LLM options apply to every request. Listens on 127.0.0.1 unless
    told otherwise; Ctrl-C or SIGTERM stops it (exit status 0). Exit status 2 for bad options.
    """
    missing = [m for m in ("fastapi", "uvicorn") if importlib.util.find_spec(m) is None]
    if missing:
        raise InputError(
            f"{' and '.join(missing)} {'is' if len(missing) == 1 else 'are'} not installed; "
            "install gelato[serve] (pip install 'gelato[serve]')"
        )
    if not is_loopback(host) and not allow_remote:
        raise InputError(
            f"refusing to listen on {host}: the service has no authentication, so it listens on "
            "127.0.0.1 unless you pass --allow-remote"
        )
    if processes > 1 and not hasattr(os, "fork"):
        raise InputError("--processes above 1 needs fork(), which this system lacks; run one process")
    language = language_options(**llm)
    if language["backend"] == "llm" and importlib.util.find_spec("openai") is None:
        raise InputError("the LLM backend needs the openai package: install gelato[llm]")
    limits = Limits(
        max_body_bytes=max_body_bytes,
        max_waypoints=max_waypoints,
        max_objects=max_objects,
        max_instruction_chars=max_instruction_chars,
        max_constraints=max_constraints,
        max_coordinate_m=max_coordinate_m,
        max_path_length_m=max_path_length_m,
        timeout_s=timeout_s,
    )
    from gelato.serve.app import ServeConfig

    config = ServeConfig(limits, max_concurrency, max_queue, language, processes=processes)
    sock = _bind(host, port)
    bound_host, bound_port = sock.getsockname()[:2]
    shown = f"[{bound_host}]" if ":" in bound_host else bound_host
    if not is_loopback(host):
        click.echo(f"gelato serve: warning: listening on {host}, reachable from other machines", err=True)
    each = f" in {processes} processes" if processes > 1 else ""
    click.echo(
        f"gelato serve: http://{shown}:{bound_port} (API docs at /docs){each} — warming up the kernels; "
        "Ctrl-C stops"
    )
    try:
        if processes == 1:
            status = _run_server(sock, config, max_concurrency + max_queue, None)
        else:
            from gelato.serve.processes import supervise

            status = supervise(
                processes,
                lambda index: _run_server(sock, config, max_concurrency + max_queue, index),
                lambda line: click.echo(line, err=True),
            )
    finally:
        sock.close()
    click.echo("gelato serve: stopped")
    return status


def _run_server(sock: socket.socket, config: Any, bound: int, worker: int | None) -> int:
    """Serve the bound socket until SIGINT / SIGTERM (worker: its number among --processes, or None)."""
    import uvicorn

    from gelato.serve.app import create_app

    who = "" if worker is None else f"worker {worker} (pid {os.getpid()}) "

    def ready(seconds: float | None, error: str | None) -> None:
        if error is None:
            click.echo(f"gelato serve: {who}ready (kernels warm in {seconds:.1f} s)")
        else:
            click.echo(f"gelato serve: {who}warm-up failed ({error}); serving anyway", err=True)

    server = _server_class()(
        uvicorn.Config(
            create_app(config, on_ready=ready),
            log_config=None,  # gelato's logging (-v, --debug) decides what is shown
            access_log=logging.getLogger().getEffectiveLevel() <= logging.INFO,  # -v
            timeout_keep_alive=5,
            timeout_graceful_shutdown=5,
            # connections beyond these get uvicorn's own (plain-text) 503: the loop itself stays bounded
            limit_concurrency=4 * bound + 16,
        )
    )
    server.run(sockets=[sock])
    return 0
