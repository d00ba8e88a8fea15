"""The limits: body size (413), counts (422), busy (503 + Retry-After), over time (504, abandoned safely).

Slow work is a slow LLM (the replaying server waits before it answers), so the timings do not depend
on how fast this machine solves.
"""

from __future__ import annotations

import json
import threading
from typing import Any

import pytest

from gelato.serve import Limits
from gelato.serve.app import ServeConfig
from tests.serve.conftest import (
    Reply,
    assert_error,
    assert_next_works,
    kitchen_body,
    llm_language,
    serving,
    wait_until,
)


@pytest.fixture(scope="module")
def strict():
    limits = Limits(
        max_body_bytes=8_000,
        max_waypoints=20,
        max_objects=5,
        max_instruction_chars=60,
        max_constraints=2,
        max_coordinate_m=10.0,
        max_path_length_m=3.0,
    )
    with serving(ServeConfig(limits=limits)) as c:
        yield c


def _small(body: dict[str, Any]) -> dict[str, Any]:
    """The demo sample cut to 20 waypoints and 5 objects: inside the strict limits."""
    return {**body, "trajectory": body["trajectory"][::2], "objects": body["objects"][:5],
            "instruction": "move closer to the red bowl"}  # fmt: skip


def test_a_body_over_the_size_limit_is_413(strict, demo_body) -> None:
    big = json.dumps({**demo_body, "attributes": "x" * 10_000}).encode()
    assert_error(strict.post("/reshape", content=big), 413, "larger than", "8000 bytes")
    chunked = strict.post("/parse", content=(big[i : i + 1000] for i in range(0, len(big), 1000)))
    assert_error(chunked, 413, "8000 bytes")  # no Content-Length: counted while it arrives
    assert_next_works(strict, _small(demo_body))


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"trajectory": [[0.01 * i, 0.0, 1.0, 0.2] for i in range(21)]}, ("21 waypoints", "at most 20")),
        ("objects", ("8 objects", "at most 5")),
        ({"instruction": "move closer to the red bowl " * 3}, ("84 characters", "at most 60")),
        ({"instruction": None, "instructions": ["go up " * 6, "go left " * 6]}, ("at most 60",)),
        ({"instruction": None, "constraints": [{"type": "cartesian", "direction": "up", "intensity": 1}] * 3},
         ("3 constraints", "at most 2")),
        ({"trajectory": [[0.0, 0.0, 1.0, 0.2], [12.5, 0.0, 1.0, 0.2]]}, ("size is 12.5 m",
                                                                         "at most 10 m")),
        ({"objects": [{"name": "far", "x": 0.0, "y": -40.0, "z": 0.0}]}, ("40 m", "at most 10 m")),
        ({"objects": [{"name": "moon", "shape": "sphere", "position": [0, 0, 0], "radius": 20}]},
         ("20 m", "at most 10 m")),
        ({"trajectory": [[(-1.0) ** i, 0.0, 1.0, 0.2] for i in range(4)]}, ("6 m long", "at most 3 m")),
    ],
    ids=["waypoints", "objects", "instruction", "instructions", "constraints", "coordinate", "object-far",
         "object-size", "path-length"],
)  # fmt: skip
def test_counts_over_a_limit_are_422_before_any_work(strict, demo_body, change: Any, words: tuple) -> None:
    body = _small(demo_body)
    if change == "objects":
        body["objects"] = demo_body["objects"]
    else:
        body.update(change)
        body = {k: v for k, v in body.items() if v is not None}
    for path in ("/reshape", "/parse"):
        assert_error(strict.post(path, json=body), 422, *words)
    assert_next_works(strict, _small(demo_body))


def _in_thread(fn: Any) -> tuple[threading.Thread, list[Any]]:
    out: list[Any] = []
    thread = threading.Thread(target=lambda: out.append(fn()), daemon=True)
    thread.start()
    return thread, out


def test_beyond_the_queue_bound_is_503_with_retry_after(llm_server, recorded) -> None:
    llm_server.queue(Reply(recorded["valid"], delay_s=1.5), Reply(recorded["valid"]))
    config = ServeConfig(max_concurrency=1, max_queue=1, language=llm_language(llm_server.base_url))
    with serving(config) as c:
        first, first_out = _in_thread(lambda: c.post("/parse", json=kitchen_body()))
        wait_until(lambda: c.get("/health").json()["pool"]["running"] == 1)
        second, second_out = _in_thread(lambda: c.post("/parse", json=kitchen_body()))
        wait_until(lambda: c.get("/health").json()["pool"]["queued"] == 1)
        third = c.post("/parse", json=kitchen_body())
        assert_error(third, 503, "busy", "1 requests computing, 1 waiting")
        assert third.headers["retry-after"] == "1"
        first.join(20)
        second.join(20)
        assert first_out[0].status_code == 200 and second_out[0].status_code == 200  # the queue was served
        assert c.get("/health").json()["pool"] | {"done": 0} == {
            "workers": 1, "max_queue": 1, "running": 0, "queued": 0, "abandoned": 0, "done": 0,
        }  # fmt: skip


def test_over_time_is_504_and_the_work_is_abandoned_safely(llm_server, recorded, demo_body) -> None:
    llm_server.queue(Reply(recorded["valid"], delay_s=2.0), Reply(recorded["valid"]))
    config = ServeConfig(
        limits=Limits(timeout_s=0.5),
        max_concurrency=1,
        max_queue=4,
        language=llm_language(llm_server.base_url),
    )
    with serving(config) as c:
        running, running_out = _in_thread(lambda: c.post("/parse", json=kitchen_body()))
        wait_until(lambda: c.get("/health").json()["pool"]["running"] == 1)
        waiting = c.post("/parse", json=kitchen_body())  # queued behind it, out of time before it starts
        running.join(10)
        assert_error(running_out[0], 504, "longer than this server's limit of 0.5 s", "abandoned")
        assert_error(waiting, 504, "0.5 s")
        pool = c.get("/health").json()["pool"]
        assert pool["abandoned"] == 1 and pool["running"] == 1 and pool["queued"] == 0
        wait_until(lambda: c.get("/health").json()["pool"]["running"] == 0)
        assert c.get("/health").json()["pool"]["abandoned"] == 0
        assert len(llm_server.requests) == 1  # the one that waited never ran
        response = c.post("/parse", json=kitchen_body())  # the next one gets the second reply
        assert response.status_code == 200, response.text
        body = {**demo_body, "instruction": None, "constraints": [{"type": "cartesian", "direction": "up",
                                                                     "intensity": 1.0}]}  # fmt: skip
        assert_next_works(c, {k: v for k, v in body.items() if v is not None})


def test_limits_must_be_positive() -> None:
    from gelato.errors import GelatoError

    with pytest.raises(GelatoError, match="timeout_s must be positive"):
        Limits(timeout_s=0)
    with pytest.raises(GelatoError, match="max_concurrency"):
        ServeConfig(max_concurrency=0)
