"""Fixtures of the service tests: apps in-process (FastAPI's TestClient), bodies, a fake LLM server.

No model runs: the LLM backend talks to the replaying OpenAI-compatible server of the language tests,
on 127.0.0.1 at a free port.
"""

from __future__ import annotations

import importlib.util
import json
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import pytest

from gelato.demo import demo_sample
from tests.language.conftest import DATA, KITCHEN, Reply, llm_server

__all__ = ["KITCHEN", "Reply", "llm_server"]  # llm_server: the language tests' fixture

#: without the serve extra (FastAPI, uvicorn) or httpx only test_cli_serve.py runs: it checks the
#: one-sentence refusal of `gelato serve` itself
HAVE_SERVE = all(importlib.util.find_spec(m) is not None for m in ("fastapi", "uvicorn", "httpx"))
if not HAVE_SERVE:
    collect_ignore = ["test_app.py", "test_bad_input.py", "test_fuzz.py", "test_limits.py", "test_process.py"]

READY_TIMEOUT_S = 60.0  # a cold numba cache compiles the kernels during the first warm-up


def wait_ready(client: Any, timeout_s: float = READY_TIMEOUT_S) -> dict[str, Any]:
    deadline = time.monotonic() + timeout_s
    while True:
        response = client.get("/health")
        if response.status_code == 200:
            return dict(response.json())
        assert time.monotonic() < deadline, f"not ready after {timeout_s} s: {response.json()}"
        time.sleep(0.05)


@contextmanager
def serving(config: Any = None, wait: bool = True, **kwargs: Any) -> Iterator[Any]:
    """A TestClient over ``create_app(config, **kwargs)`` with its lifespan run; ready unless ``wait``."""
    from fastapi.testclient import TestClient

    from gelato.serve import create_app

    with TestClient(create_app(config, **kwargs), raise_server_exceptions=False) as client:
        if wait:
            wait_ready(client)
        yield client


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    """A ready app with the default configuration."""
    with serving() as c:
        yield c


@pytest.fixture
def demo_body() -> dict[str, Any]:
    """The built-in demo sample as a request body (a fresh copy each time)."""
    return json.loads(json.dumps(dict(demo_sample().raw)))


def kitchen_body(instruction: str = "stay away from the vase and slow down a bit near the mug") -> dict:
    n = 30
    trajectory = [[-0.5 + i / (n - 1), 0.05 + 0.2 * i / (n - 1), 1.0, 0.2] for i in range(n)]
    return {**json.loads(json.dumps(KITCHEN)), "trajectory": trajectory, "instruction": instruction}


def assert_error(response: Any, status: int, *words: str) -> str:
    """The response is ``status`` with exactly ``{"error": "one sentence"}`` holding ``words``."""
    assert response.status_code == status, (response.status_code, response.text)
    assert response.headers["content-type"].startswith("application/json")
    body = response.json()
    assert list(body) == ["error"], body
    sentence = body["error"]
    assert isinstance(sentence, str) and sentence.endswith("."), sentence
    assert "\n" not in sentence and "Traceback" not in sentence, sentence
    for word in words:
        assert word in sentence, (word, sentence)
    return str(sentence)


def assert_next_works(client: Any, body: dict[str, Any] | None = None) -> None:
    """A good reshape right after still answers 200 with an OUT.json."""
    response = client.post("/reshape", json=body or json.loads(json.dumps(dict(demo_sample().raw))))
    assert response.status_code == 200, response.text
    assert response.json()["success"] is True


@pytest.fixture(scope="session")
def recorded() -> dict[str, Any]:
    return dict(json.loads((DATA / "llm_recorded.json").read_text(encoding="utf-8"))["answers"])


def llm_language(base_url: str, fallback: bool = False, timeout_s: float = 10.0) -> dict[str, Any]:
    """The parser options ``gelato serve --llm`` builds, for a server at ``base_url``, no cache, no retry."""
    from gelato.language import LLMConfig

    config = LLMConfig(model="recorded", base_url=base_url, retries=0, use_cache=False, timeout_s=timeout_s)
    return {"backend": "llm", "llm_config": config, "fallback": fallback}


def wait_until(condition: Callable[[], bool], timeout_s: float = 20.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.02)
