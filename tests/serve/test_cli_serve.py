"""The command's refusals — no extra, a remote host, a busy port, bad LLM options — exit 2 with one
sentence before anything listens; they need neither FastAPI nor httpx.
"""

from __future__ import annotations

import socket
import sys

import pytest

from gelato.cli.main import main
from gelato.cli.serve import is_loopback
from tests.serve.conftest import HAVE_SERVE

#: the refusals after the check for the extra itself
needs_serve = pytest.mark.skipif(not HAVE_SERVE, reason="needs the serve extra (and httpx)")


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    with pytest.raises(SystemExit) as info:
        main(list(args))
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err  # one sentence
    return int(info.value.code or 0), err


def test_without_the_extra_it_is_one_sentence_and_exit_2(capsys, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "fastapi", None)  # find_spec answers None: not installed
    code, err = _run(capsys, "serve")
    assert code == 2 and "fastapi is not installed; install gelato[serve]" in err


@needs_serve
@pytest.mark.parametrize("host", ["0.0.0.0", "::", "192.168.1.20", "example.org"])
def test_a_remote_host_is_refused_without_allow_remote(capsys, host: str) -> None:
    code, err = _run(capsys, "serve", "--host", host, "--port", "0")
    assert code == 2 and f"refusing to listen on {host}" in err and "--allow-remote" in err


@needs_serve
def test_a_busy_port_is_one_sentence_and_exit_2(capsys) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        code, err = _run(capsys, "serve", "--port", str(port))
    assert code == 2 and f"port {port} on 127.0.0.1 is in use" in err


@needs_serve
def test_bad_llm_options_are_refused_at_start_up(capsys) -> None:
    code, err = _run(capsys, "serve", "--port", "0", "--llm", "--llm-retries", "-1")
    assert code == 2 and "retries" in err


@needs_serve
def test_the_listening_socket_is_tcp_so_answers_go_out_without_nagle_delay() -> None:
    from gelato.cli.serve import _bind

    with _bind("127.0.0.1", 0) as sock:  # asyncio sets TCP_NODELAY only on IPPROTO_TCP sockets' connections
        assert sock.proto == socket.IPPROTO_TCP and sock.getsockname()[0] == "127.0.0.1"


def test_loopback_hosts() -> None:
    assert all(is_loopback(h) for h in ("127.0.0.1", "127.1.2.3", "::1", "[::1]", "localhost"))
    assert not any(is_loopback(h) for h in ("0.0.0.0", "::", "10.0.0.1", "example.org", ""))


def test_help_lists_serve(capsys) -> None:
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    out = capsys.readouterr().out
    assert info.value.code == 0 and "serve" in out and "/reshape" in out
