"""Every bad input of the command line is a 4xx with one sentence here, and the next request works.

One test per kind: each asserts the status, the one-sentence ``error`` (and a word of it that says
what was wrong), and that a good reshape right after still answers 200.
"""

from __future__ import annotations

import json
import socket
from typing import Any

import pytest

from tests.serve.conftest import (
    assert_error,
    assert_next_works,
    kitchen_body,
    llm_language,
    serving,
)


def _post(client, body: Any, path: str = "/reshape", **kwargs: Any):
    if isinstance(body, bytes):
        return client.post(path, content=body, headers={"content-type": "application/json"}, **kwargs)
    return client.post(path, json=body, **kwargs)


@pytest.mark.parametrize(
    ("body", "words"),
    [
        (b'{"objects": [', "malformed JSON at line 1"),
        (b'{"objects": [], "trajectory": [[0, 0, 0, NaN], [1, 0, 0, 1]]}', "NaN is not a number"),
        (b'{"objects": [], "trajectory": [[0, 0, 0, Infinity], [1, 0, 0, 1]]}', "Infinity is not a number"),
        (b"", "empty"),
        (b"\xff\xfe{}", "not UTF-8"),
        (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    ],
    ids=["malformed", "nan", "infinity", "empty", "not-utf8", "too-deep"],
)
@pytest.mark.parametrize("path", ["/reshape", "/parse"])
def test_malformed_json_is_400(client, body: bytes, words: str, path: str) -> None:
    assert_error(_post(client, body, path), 400, words)
    assert_next_works(client)


def test_a_body_that_is_not_an_object_is_422(client) -> None:
    assert_error(_post(client, [1, 2]), 422, "must be a JSON object", "not a list")
    assert_error(_post(client, "a string", "/parse"), 422, "not a string")
    assert_next_works(client)


@pytest.mark.parametrize(
    ("trajectory", "words"),
    [
        ([[0.0, 0.0, 1.0, 0.2]], "at least 2 waypoints, got 1"),
        ([], "at least 2 waypoints, got 0"),
        ([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]], "[x, y, z, v]"),
        ([[0.0, 0.0, "up", 0.2], [1.0, 0.0, 1.0, 0.2]], "rows of numbers"),
        ("diagonal", "rows of numbers"),
    ],
    ids=["one-waypoint", "none", "three-columns", "a-word", "not-a-list"],
)
def test_too_few_or_malformed_waypoints_are_422(client, demo_body, trajectory, words: str) -> None:
    assert_error(_post(client, {**demo_body, "trajectory": trajectory}), 422, words)
    assert_next_works(client)


def test_a_number_too_large_for_a_float_is_422(client, demo_body) -> None:
    text = json.dumps(demo_body).replace("[-0.6, -0.05, 1.0, 0.05]", "[-0.6, -0.05, 1.0, 1e999]", 1)
    assert "1e999" in text  # JSON's reader makes it an infinite speed
    assert_error(_post(client, text.encode()), 422, "finite")
    far = text.replace("1e999", "0.05").replace("[-0.6, -0.05, 1.0,", "[-0.6, -0.05, 1e999,", 1)
    assert_error(
        _post(client, far.encode()), 422, "coordinate or an object's size is inf m", "at most 1000 m"
    )
    assert_next_works(client)


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("[-0.6, -0.05, 1.0, 0.05]", "[-0.6, -0.05, 1.0, 1{zeros}]"),
        ('"radius": 0.08', '"radius": 1{zeros}'),
        ('"size": [1.2, 0.8, 0.04]', '"size": [1{zeros}, 0.8, 0.04]'),
    ],
    ids=["speed", "radius", "size"],
)
def test_an_integer_too_large_for_a_float_is_422(client, demo_body, old: str, new: str) -> None:
    text = json.dumps(demo_body)
    assert old in text
    body = text.replace(old, new.format(zeros="0" * 400), 1).encode()
    assert_error(_post(client, body), 422, "401 digits is too large for a 64-bit float")
    assert_next_works(client)


def test_a_missing_trajectory_or_scene_is_422(client, demo_body) -> None:
    assert_error(_post(client, {"objects": demo_body["objects"]}), 422, "no 'trajectory'")
    assert_error(_post(client, {"trajectory": demo_body["trajectory"]}), 422, "no 'objects'")
    bad_object = {**demo_body, "objects": [{"name": "ball", "shape": "sphere", "position": [0, 0, 0]}]}
    assert_error(_post(client, bad_object), 422, "ball")
    assert_error(_post(client, {**demo_body, "objects": [{"shape": "sphere"}]}), 422, "name")
    assert_next_works(client)


@pytest.mark.parametrize("path", ["/reshape", "/parse"])
def test_an_unknown_object_is_422_naming_the_objects(client, demo_body, path: str) -> None:
    body = {**demo_body, "instruction": "move closer to the piano"}
    assert_error(_post(client, body, path), 422, "no object 'piano'", "red bowl")
    assert_next_works(client)


@pytest.mark.parametrize("path", ["/reshape", "/parse"])
def test_an_ambiguous_object_is_422_naming_the_candidates(client, demo_body, path: str) -> None:
    body = {**demo_body, "instruction": "move closer to the bowl"}
    assert_error(_post(client, body, path), 422, "ambiguous", "red bowl", "blue bowl")
    assert_next_works(client)


@pytest.mark.parametrize("path", ["/reshape", "/parse"])
def test_no_or_an_empty_instruction_is_422(client, demo_body, path: str) -> None:
    del demo_body["instruction"]
    assert_error(_post(client, demo_body, path), 422, "no", "instruction")
    assert_error(_post(client, {**demo_body, "instruction": "   "}, path), 422, "instruction")
    assert_error(_post(client, {**demo_body, "instruction": 7}, path), 422, "must be a string")
    assert_error(_post(client, {**demo_body, "instructions": ["go left", 3]}, path), 422, "list of strings")
    assert_next_works(client)


@pytest.mark.parametrize(
    ("constraints", "words"),
    [
        ([{"type": "spiral"}], "unknown type 'spiral'"),
        ([{"type": "distance", "direction": "closer", "target": "piano", "intensity": 1.0}], "piano"),
        ([{"type": "speed", "direction": "slower", "intensity": 1.0, "factor": -2}], "constraint 0"),
        ([{"type": "speed"}, "go left"], "list of constraint objects"),
        ({"type": "speed"}, "list of constraint objects"),
    ],
    ids=["unknown-type", "unknown-target", "bad-field", "mixed", "not-a-list"],
)
def test_malformed_constraints_are_422(client, demo_body, constraints: Any, words: str) -> None:
    del demo_body["instruction"]
    assert_error(_post(client, {**demo_body, "constraints": constraints}), 422, words)
    assert_next_works(client)


def test_constraints_and_an_instruction_together_are_422(client, demo_body) -> None:
    constraints = [{"type": "cartesian", "direction": "up", "intensity": 1.0}]
    assert_error(_post(client, {**demo_body, "constraints": constraints}), 422, "both", "one of them")
    assert_next_works(client)


def test_an_unsupported_request_is_404_or_405(client, demo_body) -> None:
    assert_error(client.get("/reshape/now"), 404, "no endpoint GET /reshape/now", "POST /reshape")
    assert_error(client.get("/reshape"), 405, "GET /reshape is not allowed", "POST /reshape")
    assert_error(client.post("/health"), 405, "GET /health")
    assert_error(client.delete("/schema"), 405, "GET /schema")
    # RFC 9110: a 405 names the methods the path takes (found by a schemathesis run)
    assert client.get("/reshape").headers["Allow"] == "POST"
    assert client.request("TRACE", "/health").headers["Allow"] == "GET"
    assert client.put("/parse").headers["Allow"] == "POST"
    assert_next_works(client)


@pytest.mark.parametrize(
    ("params", "words"),
    [
        ({"rounds": 0}, "'rounds'"),
        ({"rounds": "three"}, "'rounds'"),
        ({"agents": "parallel,telepathic"}, "unknown agent 'telepathic'"),
        ({"agents": "x" * 300}, "'agents'"),
    ],
    ids=["rounds-0", "rounds-word", "unknown-agent", "agents-too-long"],
)
def test_bad_options_are_422(client, demo_body, params: dict[str, Any], words: str) -> None:
    assert_error(_post(client, demo_body, params=params), 422, words)
    assert_next_works(client)


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_an_llm_that_is_down_is_502_and_the_server_goes_on() -> None:
    from gelato.serve.app import ServeConfig

    language = llm_language(f"http://127.0.0.1:{_closed_port()}/v1", timeout_s=2.0)
    with serving(ServeConfig(language=language)) as c:
        assert c.get("/health").json()["backend"] == "llm"
        for path in ("/parse", "/reshape", "/parse"):
            assert_error(_post(c, kitchen_body(), path), 502, "cannot connect", "127.0.0.1")
        constraints = [{"type": "cartesian", "direction": "up", "intensity": 1.0}]
        body = {k: v for k, v in kitchen_body().items() if k != "instruction"}
        assert c.post("/reshape", json={**body, "constraints": constraints}).status_code == 200  # no LLM


def test_an_llm_that_is_down_with_fallback_answers_200_and_says_so() -> None:
    from gelato.serve.app import ServeConfig

    language = llm_language(f"http://127.0.0.1:{_closed_port()}/v1", fallback=True, timeout_s=2.0)
    with serving(ServeConfig(language=language)) as c:
        for _ in range(2):  # the second request hears of it too (warnings are not deduplicated)
            response = c.post("/parse", json=kitchen_body())
            assert response.status_code == 200
            assert [x["target"] for x in response.json()["constraints"]] == ["vase", "white mug"]
            assert "embedded parser" in response.headers["x-gelato-warning"]


def test_an_llm_answer_is_parsed_as_the_command_does(llm_server, recorded) -> None:
    from gelato.serve.app import ServeConfig
    from tests.serve.conftest import Reply

    llm_server.queue(Reply(recorded["valid"]), Reply(recorded["unknown_object"]))
    with serving(ServeConfig(language=llm_language(llm_server.base_url))) as c:
        response = c.post("/reshape", json=kitchen_body())
        assert response.status_code == 200, response.text
        assert [x["target"] for x in response.json()["constraints"]] == ["vase", "white mug"]
        assert "x-gelato-warning" not in response.headers
        # a model that names an object the scene lacks is the model's failure, as in `gelato parse --llm`
        assert_error(c.post("/parse", json=kitchen_body()), 502, "no usable answer", "piano")


def test_an_unexpected_error_is_500_logged_and_the_next_request_works(
    client, demo_body, monkeypatch, caplog
) -> None:
    import gelato

    real = gelato.reshape
    calls = {"n": 0}

    def broken_once(*args: Any, **kwargs: Any) -> Any:
        calls["n"] += 1
        if calls["n"] == 1:
            raise ZeroDivisionError("a bug of ours")
        return real(*args, **kwargs)

    monkeypatch.setattr(gelato, "reshape", broken_once)
    with caplog.at_level("ERROR", logger="gelato.serve.app"):
        assert_error(_post(client, demo_body), 500, "internal error", "ZeroDivisionError", "a bug of ours")
    assert any(r.exc_info and r.exc_info[0] is ZeroDivisionError for r in caplog.records)
    assert_next_works(client)
