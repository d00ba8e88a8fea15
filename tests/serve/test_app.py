"""Every endpoint answers what its command prints or writes: /health, /schema, /parse, /reshape, /docs."""

from __future__ import annotations

import json
import re
import threading
from pathlib import Path
from typing import Any

import pytest

from gelato.cli.main import main
from gelato.constraints import constraint_json_schema
from tests.serve.conftest import assert_error, assert_next_works, serving, wait_ready


def _run_cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    with pytest.raises(SystemExit) as info:
        main(list(args))
    out, _ = capsys.readouterr()
    return int(info.value.code or 0), out


def test_health_is_ready_and_shows_the_pool_and_limits(client) -> None:
    health = wait_ready(client)
    assert health["status"] == "ready" and health["ready"] is True
    assert health["warmup_s"] > 0 and health["warmup_error"] is None
    assert health["backend"] == "embedded"
    assert health["pool"]["workers"] == 2 and health["pool"]["max_queue"] == 16
    assert health["limits"]["max_waypoints"] == 10_000 and health["limits"]["timeout_s"] == 30.0


def test_schema_is_what_gelato_schema_prints(client, capsys) -> None:
    code, out = _run_cli(capsys, "schema")
    assert code == 0
    assert client.get("/schema").json() == json.loads(out) == constraint_json_schema()
    assert client.get("/schema", params={"item": "true"}).json() == constraint_json_schema(as_list=False)


def test_parse_is_what_gelato_parse_prints(client, capsys, demo_body, tmp_path: Path) -> None:
    path = tmp_path / "sample.json"
    path.write_text(json.dumps(demo_body))
    code, out = _run_cli(capsys, "parse", str(path), "--compact")
    response = client.post("/parse", json=demo_body)
    assert response.status_code == 200 and code == 0
    assert response.json() == json.loads(out)
    assert [c["target"] for c in response.json()["constraints"]] == ["red bowl", "table", "vase"]
    scene_only = {"objects": demo_body["objects"], "instructions": ["go left", "slow down near the vase"]}
    parsed = client.post("/parse", json=scene_only).json()
    assert [c["order"] for c in parsed["constraints"]] == [0, 1]


def _without_time(out: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in out.items() if k != "elapsed_s"}


def test_reshape_answers_the_out_json_of_gelato_reshape(client, capsys, demo_body, tmp_path: Path) -> None:
    demo_body["robot"] = {"model": "panda", "base_position": [0.0, -0.4, 0.7]}
    demo_body["orientations_xyzw"] = [[1.0, 0.0, 0.0, 0.0]] * len(demo_body["trajectory"])
    path, out = tmp_path / "sample.json", tmp_path / "OUT.json"
    path.write_text(json.dumps(demo_body))
    code, _ = _run_cli(capsys, "reshape", str(path), "--out", str(out), "-q")
    response = client.post("/reshape", json=demo_body)
    assert response.status_code == 200 and response.headers["content-type"] == "application/json"
    spans = dict(part.strip().split(";dur=") for part in response.headers["server-timing"].split(","))
    assert list(spans) == ["read", "queue", "job", "return"] and float(spans["job"]) > 0
    answer = response.json()
    assert _without_time(answer) == _without_time(json.loads(out.read_text()))
    assert code == 0 and answer["success"] is True and answer["complete"] is True
    assert answer["robot"]["model"] == "panda" and len(answer["orientations_xyzw"]) == 40
    assert len(answer["trajectory"]) == len(demo_body["trajectory"])


def test_reshape_takes_instructions_constraints_agents_and_rounds(client, demo_body) -> None:
    del demo_body["instruction"]
    several = client.post("/reshape", json={**demo_body, "instructions": ["go higher", "slow down"]})
    assert several.status_code == 200 and len(several.json()["constraints"]) == 2
    constraints = [
        {"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0, "factor": 0.5}
    ]
    given = client.post(
        "/reshape", json={**demo_body, "constraints": constraints}, params={"agents": "parallel", "rounds": 1}
    )
    assert given.status_code == 200, given.text
    out = given.json()
    assert out["constraints"][0]["factor"] == 0.5 and [a["name"] for a in out["agents"]] == ["parallel"]
    assert out["success"] is True
    ovita_notes = {**demo_body, "instruction": "go higher", "constraints": "stay above the table"}
    assert client.post("/reshape", json=ovita_notes).status_code == 200  # OVITA's notes are not a list


def test_reshape_not_satisfied_is_200_with_success_in_the_body(client, demo_body) -> None:
    response = client.post("/reshape", json={**demo_body, "instruction": "execute a spiral"})
    assert response.status_code == 200
    out = response.json()
    assert out["success"] is False and out["complete"] is False
    assert out["unsupported"][0]["text"] == "execute a spiral"
    partly = client.post("/reshape", json={**demo_body, "instruction": "go higher and execute a spiral"})
    assert partly.status_code == 200 and partly.json()["success"] is True
    assert partly.json()["complete"] is False


def test_the_docs_page_works_offline(client) -> None:
    page = client.get("/docs")
    assert page.status_code == 200 and "swagger-ui" in page.text
    assets = re.findall(r'(?:src|href)="([^"]+)"', page.text)
    assert assets and all(a.startswith("/") for a in assets), assets  # no CDN
    for asset in assets:
        assert client.get(asset).status_code == 200, asset
    spec = client.get("/openapi.json").json()
    assert set(spec["paths"]) == {"/health", "/schema", "/parse", "/reshape"}
    reshape = spec["paths"]["/reshape"]["post"]
    assert "requestBody" in reshape and {"413", "422", "503", "504"} <= set(reshape["responses"])
    assert {p["name"] for p in reshape["parameters"]} == {"agents", "rounds", "robot"}


def test_while_warming_up_health_and_reshape_say_503_and_parse_works(demo_body) -> None:
    release = threading.Event()

    def slow_warmup() -> float:
        assert release.wait(30)
        return 0.5

    with serving(warmup=slow_warmup, wait=False) as c:
        health = c.get("/health")
        assert health.status_code == 503 and health.json()["ready"] is False
        assert health.headers["retry-after"] == "1"
        assert_error(c.post("/reshape", json=demo_body), 503, "warming up")
        assert c.post("/parse", json=demo_body).status_code == 200
        release.set()
        assert wait_ready(c)["warmup_s"] == 0.5
        assert_next_works(c)


def test_a_failed_warm_up_is_reported_and_the_server_still_serves(demo_body) -> None:
    def broken() -> float:
        raise RuntimeError("no kernels today")

    with serving(warmup=broken) as c:
        health = wait_ready(c)
        assert health["ready"] is True and "no kernels today" in health["warmup_error"]
        assert_next_works(c)


def test_on_ready_hears_the_warm_up_seconds() -> None:
    heard: list[Any] = []
    with serving(warmup=lambda: 0.25, on_ready=lambda s, e: heard.append((s, e))):
        pass
    assert heard == [(0.25, None)]


def test_reshape_with_a_robot_in_the_request_judges_the_whole_arm(client) -> None:
    pytest.importorskip("coal")
    from gelato.demo import bottle_sample

    body = bottle_sample(0.08)
    response = client.post(
        "/reshape", json=body, params={"agents": "parallel", "rounds": 1, "robot": "panda"}
    )
    assert response.status_code == 200
    out = response.json()
    arm = next(c for c in out["sanity"] if c["kind"] == "arm_clearance")
    assert out["success"] is False and arm["passed"] is False and "red bottle" in arm["detail"]
    assert out["objects"][1]["name"] == "red bottle" and out["robot"]["model"] == "panda"
    plain = client.post("/reshape", json=body, params={"agents": "parallel", "rounds": 1}).json()
    assert plain["success"] is True and not any(c["kind"] == "arm_clearance" for c in plain["sanity"])
    wrong = client.post("/reshape", json=body, params={"robot": "ur5"})
    assert wrong.status_code in (400, 422) and "ur5" in wrong.text
