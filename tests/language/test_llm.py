"""The LLM backend against a real HTTP server on 127.0.0.1 replaying recorded answers."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gelato.errors import LLMError
from gelato.language import LLMConfig, parse_instruction, parse_instructions
from gelato.language.dispatch import LLMFallbackWarning
from tests.language.conftest import Reply


def _config(server, tmp_path: Path, **changes) -> LLMConfig:
    values = {
        "model": "recorded-model",
        "base_url": server.base_url,
        "api_key": "test-key",
        "timeout_s": 5.0,
        "retries": 2,
        "retry_delay_s": 0.0,
        "cache_dir": str(tmp_path / "cache"),
    }
    values.update(changes)
    return LLMConfig(**values)


def test_valid_answer_is_validated_and_sent_with_the_strict_schema(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["valid"]))
    text = "stay away from the vase and slow down a bit near the mug"
    out = parse_instruction(text, kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert [c["target"] for c in out["constraints"]] == ["vase", "white mug"]
    assert [c["order"] for c in out["constraints"]] == [0, 1]
    assert out["constraints"][1]["intensity"] == 0.7
    assert "min_distance" not in out["constraints"][0]  # nulls are dropped
    assert out["unsupported"] == []
    (body,) = llm_server.requests
    fmt = body["response_format"]
    assert fmt["type"] == "json_schema" and fmt["json_schema"]["strict"] is True
    assert body["model"] == "recorded-model" and body["temperature"] == 0.0
    user = body["messages"][1]["content"]
    assert text in user and all(name in user for name in kitchen.names)
    assert llm_server.headers[0]["authorization"] == "Bearer test-key"


def test_answers_are_cached_by_model_prompt_and_scene(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(*[Reply(recorded["valid"])] * 4)
    config = _config(llm_server, tmp_path)
    first = parse_instruction("avoid the vase", kitchen, backend="llm", llm_config=config)
    again = parse_instruction("avoid the vase", kitchen, backend="llm", llm_config=config)
    assert again == first and len(llm_server.requests) == 1
    assert len(list((tmp_path / "cache").rglob("*.json"))) == 1
    parse_instruction(
        "avoid the vase",
        kitchen,
        backend="llm",
        llm_config=_config(llm_server, tmp_path, model="another-model"),
    )
    smaller = kitchen.subset(["vase", "white mug"])
    parse_instruction("avoid the vase", smaller, backend="llm", llm_config=config)
    assert len(llm_server.requests) == 3  # a new model and a new scene are new keys
    parse_instruction(
        "avoid the vase", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path, use_cache=False)
    )
    assert len(llm_server.requests) == 4


@pytest.mark.parametrize(
    ("bad", "hint"),
    [("malformed", "not valid JSON"), ("schema_violating", "sideways"), ("unknown_object", "piano"),
     ("ambiguous_target", "ambiguous"), ("not_an_object", "JSON object")],
)  # fmt: skip
def test_an_invalid_answer_is_sent_back_and_retried(llm_server, kitchen, recorded, tmp_path, bad, hint):
    llm_server.queue(Reply(recorded[bad]), Reply(recorded["valid"]))
    out = parse_instruction(
        "stay away from the vase", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path)
    )
    assert out["constraints"][0]["target"] == "vase"
    assert len(llm_server.requests) == 2
    retry = llm_server.requests[1]["messages"]
    assert retry[-2] == {"role": "assistant", "content": recorded[bad]}
    assert hint in retry[-1]["content"] and "white mug" in retry[-1]["content"]


def test_still_invalid_after_the_retries_is_an_llm_error(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(*[Reply(recorded["unknown_object"])] * 3)
    with pytest.raises(LLMError, match=r"3 attempt\(s\).*piano"):
        parse_instruction("go to the piano", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert len(llm_server.requests) == 3
    assert not list((tmp_path / "cache").rglob("*.json"))  # failures are not cached


def test_fallback_to_the_embedded_parser_warns(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(*[Reply(recorded["malformed"])] * 3)
    with pytest.warns(LLMFallbackWarning, match="embedded parser"):
        out = parse_instruction(
            "stay away from the vase",
            kitchen,
            backend="llm",
            fallback=True,
            llm_config=_config(llm_server, tmp_path),
        )
    assert out == parse_instruction("stay away from the vase", kitchen)


def test_a_slow_server_times_out(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["valid"], delay_s=1.0))
    with pytest.raises(LLMError, match=r"no answer within 0\.2 s"):
        parse_instruction(
            "avoid the vase",
            kitchen,
            backend="llm",
            llm_config=_config(llm_server, tmp_path, timeout_s=0.2, retries=0),
        )


def test_http_500_is_retried_then_reported(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply("overloaded", status=500), Reply(recorded["valid"]))
    out = parse_instruction(
        "avoid the vase", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path)
    )
    assert out["constraints"][0]["target"] == "vase"
    llm_server.queue(*[Reply("overloaded", status=500)] * 2)
    with pytest.raises(LLMError, match="HTTP 500"):
        parse_instruction(
            "go left", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path, retries=1)
        )


def test_a_server_without_json_schema_gets_json_mode_and_the_schema_in_the_prompt(
    llm_server, kitchen, recorded, tmp_path
):
    llm_server.queue(Reply(recorded["fenced"], reject_json_schema=True))
    out = parse_instruction("go left", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert out["constraints"][0]["direction"] == "left"
    first, second = llm_server.requests
    assert first["response_format"]["type"] == "json_schema"
    assert second["response_format"]["type"] == "json_object"
    assert '"GelatoConstraints"' in second["messages"][1]["content"]


def test_targets_are_grounded_and_orders_renumbered(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["alias_target"]), Reply(recorded["reordered"]))
    out = parse_instruction("go to the cup", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert out["constraints"][0]["target"] == "white mug"
    out = parse_instruction(
        "slow down near the vase, but first go higher",
        kitchen,
        backend="llm",
        llm_config=_config(llm_server, tmp_path),
    )
    assert [(c["type"], c["order"]) for c in out["constraints"]] == [("cartesian", 0), ("speed", 1)]


def test_unsupported_parts_and_several_instructions(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["with_unsupported"]))
    out = parse_instructions(
        ["go faster", "do a spiral"], kitchen, backend="llm", llm_config=_config(llm_server, tmp_path)
    )
    assert out["unsupported"] == [{"text": "do a spiral", "reason": "no constraint type for a spiral"}]
    user = llm_server.requests[0]["messages"][1]["content"]
    assert "1. go faster" in user and "2. do a spiral" in user


def test_the_answer_is_data_never_executed(llm_server, kitchen, recorded, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    llm_server.queue(Reply(recorded["code_as_text"]))
    out = parse_instruction("hello", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert out["unsupported"][0]["text"].startswith("__import__")
    assert not (tmp_path / "PWNED").exists()


def test_config_from_environment_and_overrides():
    env = {
        "GELATO_LLM_BASE_URL": "http://localhost:11434/v1",
        "GELATO_LLM_MODEL": "llama3.1",
        "GELATO_LLM_TIMEOUT": "12.5",
        "GELATO_LLM_RETRIES": "4",
        "OPENAI_API_KEY": "k",
        "GELATO_LLM_NO_CACHE": "1",
        "GELATO_LLM_FORMAT": "json_object",
    }
    config = LLMConfig.from_env(env, model="qwen2.5", timeout_s=None)
    assert (config.base_url, config.model, config.timeout_s, config.retries) == (
        "http://localhost:11434/v1",
        "qwen2.5",
        12.5,
        4,
    )
    assert config.api_key == "k" and config.use_cache is False and config.response_format == "json_object"
    with pytest.raises(LLMError, match="GELATO_LLM_RETRIES"):
        LLMConfig.from_env({"GELATO_LLM_RETRIES": "many"})
    with pytest.raises(LLMError, match="formats"):
        LLMConfig(response_format="yaml")
    with pytest.raises(LLMError, match="unknown LLM option"):
        LLMConfig.from_env({}, temperture=0.1)


def test_missing_model_or_key_is_a_clear_error(kitchen, tmp_path):
    with pytest.raises(LLMError, match="GELATO_LLM_MODEL"):
        parse_instruction("go left", kitchen, backend="llm", llm_config=LLMConfig(cache_dir=str(tmp_path)))
    with pytest.raises(LLMError, match="GELATO_LLM_API_KEY"):
        parse_instruction(
            "go left",
            kitchen,
            backend="llm",
            llm_config=LLMConfig(model="gpt-4o-mini", cache_dir=str(tmp_path)),
        )


def test_mapping_config_is_accepted(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["fenced"]))
    cfg = {"model": "m", "base_url": llm_server.base_url, "cache_dir": str(tmp_path), "retry_delay_s": 0.0}
    out = parse_instruction("go left", kitchen, backend="llm", llm_config=cfg)
    assert json.loads(json.dumps(out))["constraints"][0]["type"] == "cartesian"


def test_whole_path_answers_are_validated_and_grounded(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["whole_path"]))
    text = ("move the goal 10 cm to the left, start next to the cup, keep a constant velocity of 0.2, "
            "slow down to a stop at the end, then hover for a few seconds")  # fmt: skip
    out = parse_instruction(text, kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    endpoint, beside, constant, stop = out["constraints"]
    assert (endpoint["type"], endpoint["end"], endpoint["direction"], endpoint["amount"]) == (
        "endpoint", "goal", "left", 0.1)  # fmt: skip
    assert (beside["end"], beside["target"], beside["relation"]) == ("start", "white mug", "next_to")
    assert (constant["kind"], constant["speed"]) == ("constant", 0.2)
    assert (stop["kind"], stop["stop"]) == ("decelerate", True)
    assert [u["text"] for u in out["unsupported"]] == ["then hover for a few seconds"]
    system = llm_server.requests[0]["messages"][0]["content"]
    assert '"endpoint"' in system and '"profile"' in system and "after the goal" in system
    schema = json.dumps(llm_server.requests[0]["response_format"]["json_schema"]["schema"])
    assert "EndpointConstraint" in schema and "ProfileConstraint" in schema


@pytest.mark.parametrize(
    ("bad", "hint"),
    [("endpoint_without_end", "end"), ("endpoint_direction_and_target", "not both"),
     ("profile_unknown_kind", "kind"), ("profile_speed_not_constant", "constant"), ("type_null", "type")],
)  # fmt: skip
def test_a_wrong_whole_path_answer_is_sent_back(llm_server, kitchen, recorded, tmp_path, bad, hint):
    llm_server.queue(Reply(recorded[bad]), Reply(recorded["whole_path"]))
    out = parse_instruction("move the goal", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert [c["type"] for c in out["constraints"]] == ["endpoint", "endpoint", "profile", "profile"]
    retry = llm_server.requests[1]["messages"]
    assert retry[-2] == {"role": "assistant", "content": recorded[bad]}
    assert hint in retry[-1]["content"]


def test_the_strict_schema_never_lets_the_type_be_null():
    from gelato.language.answers import strict_schema

    for name, definition in strict_schema()["$defs"].items():
        assert "null" not in json.dumps(definition["properties"]["type"]), name
