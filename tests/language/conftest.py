"""Fixtures of the language tests: a small kitchen scene and a fake OpenAI-compatible server.

The server is a real HTTP server on 127.0.0.1 (a free port, in a thread) that speaks the
chat-completions protocol and replays recorded answers from ``data/llm_recorded.json``: no model
runs in these tests.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest

from gelato.scene import Scene, scene_from_dict

DATA = Path(__file__).parent / "data"

KITCHEN = {
    "objects": [
        {"name": "red bowl", "shape": "cylinder", "position": [0.1, 0.25, 0.78], "radius": 0.08,
         "height": 0.06, "attributes": {"color": "red"}},
        {"name": "blue bowl", "shape": "cylinder", "position": [-0.2, 0.3, 0.78], "radius": 0.08,
         "height": 0.06, "attributes": {"color": "blue"}},
        {"name": "vase", "shape": "cylinder", "position": [0.3, 0.1, 0.85], "radius": 0.05, "height": 0.25,
         "attributes": {"fragile": True}},
        {"name": "white mug", "shape": "cylinder", "position": [0.0, 0.0, 0.8], "radius": 0.04,
         "height": 0.1, "attributes": {"color": "white", "fragile": False}},
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.72], "size": [1.2, 0.8, 0.04],
         "attributes": {"fragile": False}},
    ]
}  # fmt: skip


@pytest.fixture(scope="session")
def kitchen() -> Scene:
    return scene_from_dict(KITCHEN)


@pytest.fixture(scope="session")
def recorded() -> dict[str, Any]:
    """Recorded model answers by name (each the raw message content a model returned)."""
    return json.loads((DATA / "llm_recorded.json").read_text(encoding="utf-8"))["answers"]


@dataclass
class Reply:
    """One scripted server reply."""

    content: str | None = None  #: the assistant message content (status 200)
    status: int = 200
    delay_s: float = 0.0
    reject_json_schema: bool = False  #: answer 400 to requests with response_format json_schema


class FakeOpenAI:
    """Replays :class:`Reply` objects in order and records every request body."""

    def __init__(self) -> None:
        self.replies: list[Reply] = []
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        self.lock = threading.Lock()
        self.base_url = ""

    def queue(self, *replies: Reply) -> None:
        self.replies.extend(replies)

    def next_reply(self, body: dict[str, Any]) -> Reply:
        with self.lock:
            if not self.replies:
                return Reply(status=500, content="no recorded answer left")
            reply = self.replies[0]
            fmt = (body.get("response_format") or {}).get("type")
            if reply.reject_json_schema and fmt == "json_schema":
                return Reply(
                    status=400, content="response_format json_schema is not supported by this server"
                )
            return self.replies.pop(0)


def _handler(fake: FakeOpenAI) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *args: Any) -> None:  # keep the test output quiet
            pass

        def do_POST(self) -> None:
            length = int(self.headers.get("Content-Length", "0"))
            body = json.loads(self.rfile.read(length) or b"{}")
            with fake.lock:
                fake.requests.append(body)
                fake.headers.append({k.lower(): v for k, v in self.headers.items()})
            if not self.path.endswith("/chat/completions"):
                self._send(404, {"error": {"message": f"no route {self.path}", "type": "not_found"}})
                return
            reply = fake.next_reply(body)
            if reply.delay_s:
                time.sleep(reply.delay_s)
            if reply.status != 200:
                self._send(
                    reply.status, {"error": {"message": reply.content or "error", "type": "server_error"}}
                )
                return
            self._send(200, {
                "id": f"chatcmpl-{len(fake.requests)}", "object": "chat.completion", "created": 0,
                "model": body.get("model", "recorded"),
                "choices": [{"index": 0, "finish_reason": "stop",
                             "message": {"role": "assistant", "content": reply.content}}],
                "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2},
            })  # fmt: skip

        def _send(self, status: int, payload: dict[str, Any]) -> None:
            data = json.dumps(payload).encode("utf-8")
            try:
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)
            except (BrokenPipeError, ConnectionResetError):  # the client gave up (timeout test)
                pass

    return Handler


@pytest.fixture
def llm_server() -> Iterator[FakeOpenAI]:
    """A fake OpenAI-compatible server on 127.0.0.1 at a free port; ``.base_url`` ends in ``/v1``."""
    fake = FakeOpenAI()
    server = ThreadingHTTPServer(("127.0.0.1", 0), _handler(fake))
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True)
    thread.start()
    fake.base_url = f"http://127.0.0.1:{server.server_address[1]}/v1"
    try:
        yield fake
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=5)


@pytest.fixture(scope="module")
def scenes() -> dict[str, Any]:
    """The edit scenes by file stem (a test module may define its own ``scenes``)."""
    from .edit_records import edit_scenes

    return edit_scenes()


@pytest.fixture(scope="module")
def edit_kitchen() -> Any:
    """The edit scenes' kitchen (``kitchen`` is the small scene above)."""
    from .edit_records import edit_scene

    return edit_scene("kitchen")
