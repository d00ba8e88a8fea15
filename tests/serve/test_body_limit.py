"""A body over the size limit: its 413 reaches a client that is still sending the body (issue #19).

The real ``gelato serve`` process on 127.0.0.1 with the default limit (4 MiB). Closing a connection
whose body was left unread makes the kernel reset it, so a client still sending saw ECONNRESET or EPIPE
instead of the 413; the server now reads such a body to its end (discarding it) before it answers.
``/parse`` answers before the warm-up has finished, so these tests do not wait for it.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import urllib.error
import urllib.request
from collections.abc import Iterable, Iterator
from typing import Any

import pytest

from gelato.demo import demo_sample

pytest.importorskip("fastapi")
pytest.importorskip("uvicorn")

LIMIT = 4 * 1024 * 1024  # gelato serve's default --max-body-bytes
BIG = 7_600_000  # the body of the report, about 1.8 times the limit
CHUNK = 64 * 1024
TIMEOUT_S = 20.0  # every socket operation of a test; each exchange takes well under a second


def _body(size: int) -> bytes:
    """A /parse body of exactly ``size`` bytes: the demo sample padded with an unused string."""
    sample = dict(demo_sample().raw)
    bare = len(json.dumps({**sample, "padding": ""}).encode())
    body = json.dumps({**sample, "padding": "x" * (size - bare)}).encode()
    assert len(body) == size
    return body


@pytest.fixture(scope="module")
def server() -> Iterator[tuple[str, int]]:
    """``gelato serve --port 0`` (127.0.0.1), its URL and port; stopped and reaped afterwards."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "gelato.cli.main", "serve", "--port", "0", "--timeout-s", str(TIMEOUT_S)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()  # "gelato serve: http://127.0.0.1:PORT (API docs at /docs) — ..."
        assert line.startswith("gelato serve: http://127.0.0.1:"), line
        url = line.split()[2]
        yield url, int(url.rsplit(":", 1)[1])
    finally:
        proc.terminate()
        try:
            proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()


def _exchange(port: int, head: bytes, body: Iterable[bytes]) -> bytes:
    """Send the head, then every piece of the body without waiting for an answer, then read to the end.

    A reset at any point (ECONNRESET, EPIPE) raises: the answer must arrive in full, then a clean close.
    """
    with socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT_S) as sock:
        sock.sendall(head)
        for piece in body:
            sock.sendall(piece)
        received = bytearray()
        while data := sock.recv(CHUNK):
            received += data
    return bytes(received)


def _post_head(length: int | None, extra: bytes = b"") -> bytes:
    framing = b"Transfer-Encoding: chunked" if length is None else b"Content-Length: %d" % length
    # Connection: close, so that the server closes after a 200 too and reading to the end is quick
    return (
        b"POST /parse HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        b"Connection: close\r\n%s\r\n%s\r\n" % (framing, extra)
    )


def _pieces(body: bytes) -> Iterator[bytes]:
    return (body[i : i + CHUNK] for i in range(0, len(body), CHUNK))


def _chunked(body: bytes) -> Iterator[bytes]:
    for piece in _pieces(body):
        yield b"%x\r\n%s\r\n" % (len(piece), piece)
    yield b"0\r\n\r\n"


def _response(raw: bytes) -> tuple[int, dict[str, str], bytes]:
    """Status, headers (lower-case names) and body of one whole HTTP/1.1 response."""
    head, sep, body = raw.partition(b"\r\n\r\n")
    assert sep, raw[:300]
    status_line, *lines = head.decode("latin-1").split("\r\n")
    assert status_line.startswith("HTTP/1.1 "), status_line
    headers = {}
    for line in lines:
        name, _, value = line.partition(":")
        headers[name.strip().lower()] = value.strip()
    assert int(headers["content-length"]) == len(body), (headers, body[:300])  # all of it, nothing more
    return int(status_line.split()[1]), headers, body


def _assert_413(status: int, content_type: str, body: bytes) -> None:
    """The documented refusal: 413 with exactly ``{"error": "one sentence"}`` naming the limit."""
    assert status == 413, (status, body[:300])
    assert content_type.startswith("application/json"), content_type
    answer: Any = json.loads(body)
    assert list(answer) == ["error"], answer
    sentence = answer["error"]
    assert sentence == f"the request body is larger than this server takes ({LIMIT} bytes).", sentence


def _assert_next_works(port: int) -> None:
    """The server goes on: a small /parse right after is answered 200."""
    small = _body(10_000)
    status, _, answer = _response(_exchange(port, _post_head(len(small)), [small]))
    assert status == 200, answer[:300]


def test_a_client_still_sending_a_body_over_the_limit_reads_the_413(server) -> None:
    _, port = server
    body = _body(BIG)
    status, headers, answer = _response(_exchange(port, _post_head(len(body)), _pieces(body)))
    _assert_413(status, headers["content-type"], answer)
    assert headers["connection"] == "close"
    _assert_next_works(port)


def test_one_byte_over_the_limit_is_413_and_the_limit_itself_is_served(server) -> None:
    _, port = server
    over = _body(LIMIT + 1)
    status, headers, answer = _response(_exchange(port, _post_head(len(over)), _pieces(over)))
    _assert_413(status, headers["content-type"], answer)
    at = _body(LIMIT)
    for head, pieces in ((_post_head(len(at)), _pieces(at)), (_post_head(None), _chunked(at))):
        status, headers, answer = _response(_exchange(port, head, pieces))
        assert status == 200, answer[:300]
        assert json.loads(answer)["constraints"], answer[:300]  # the demo instruction, parsed


def test_a_chunked_body_over_the_limit_gets_its_413(server) -> None:
    """No Content-Length: the size is counted as the body arrives, and the rest is read all the same."""
    _, port = server
    status, headers, answer = _response(_exchange(port, _post_head(None), _chunked(_body(BIG))))
    _assert_413(status, headers["content-type"], answer)
    _assert_next_works(port)


def test_urllib_posting_a_body_over_the_limit_gets_the_413(server) -> None:
    """A library client (urllib: no retry, no special handling of a reset) sees the 413 and its body."""
    url, _ = server
    request = urllib.request.Request(f"{url}/parse", data=_body(BIG), method="POST")
    with pytest.raises(urllib.error.HTTPError) as caught:
        urllib.request.urlopen(request, timeout=TIMEOUT_S)
    with caught.value as error:
        _assert_413(error.code, error.headers["content-type"], error.read())


def test_httpx_streaming_a_body_over_the_limit_gets_the_413(server) -> None:
    """httpx reads the answer even after a failed send (so this passed before the fix too): it stays so."""
    httpx = pytest.importorskip("httpx")
    url, _ = server
    body = _body(BIG)
    for content in (body, _pieces(body)):  # with a Content-Length, and chunked
        response = httpx.post(f"{url}/parse", content=content, timeout=TIMEOUT_S)
        _assert_413(response.status_code, response.headers["content-type"], response.content)


def test_a_client_waiting_for_100_continue_gets_the_413_without_sending_the_body(server) -> None:
    """The body is not read (reading would send "100 Continue" and ask for it): the 413 comes at once."""
    _, port = server
    head = _post_head(BIG, b"Expect: 100-continue\r\n")
    status, headers, answer = _response(_exchange(port, head, []))  # nothing sent: the answer comes first
    _assert_413(status, headers["content-type"], answer)
    _assert_next_works(port)
