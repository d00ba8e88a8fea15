"""The LLM backend: any OpenAI-compatible chat endpoint, through the official ``openai`` client.

Works with OpenAI, DeepSeek, a local Ollama, vLLM or llama.cpp server — anything that speaks the
chat-completions protocol. Configuration comes from :class:`LLMConfig` (flags of ``gelato parse``)
or environment variables:

==========================  ===============================================================
``GELATO_LLM_BASE_URL``     endpoint, e.g. ``http://localhost:11434/v1`` (default: OpenAI's)
``GELATO_LLM_MODEL``        model name, e.g. ``gpt-4o-mini``, ``deepseek-chat``, ``llama3.1``
``GELATO_LLM_API_KEY``      API key (falls back to ``OPENAI_API_KEY``; local servers need none)
``GELATO_LLM_TIMEOUT``      seconds per request (default 60)
``GELATO_LLM_RETRIES``      extra attempts after a failure (default 2)
``GELATO_LLM_FORMAT``       ``auto`` | ``json_schema`` | ``json_object`` | ``text``
``GELATO_LLM_CACHE_DIR``    answer cache folder (default ``~/.cache/gelato/llm``)
``GELATO_LLM_NO_CACHE``     ``1`` to neither read nor write the cache
==========================  ===============================================================

One request asks for structured output with the answer's JSON Schema (``response_format``
``json_schema``, strict). A server that rejects it (HTTP 400/422) is asked again in JSON mode, then
as plain text, with the schema in the prompt. Every answer is validated and grounded
(:mod:`gelato.language.answers`); an invalid one is sent back with the error, up to ``retries``
times, as are timeouts, connection failures and HTTP 429/5xx. When no usable answer comes,
:class:`~gelato.errors.LLMError` says why. The answer is JSON data only: nothing in it is executed.
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields, replace
from typing import Any

from gelato.errors import LLMError
from gelato.language.answers import AnswerError, answer_schema, strict_schema, validate_answer
from gelato.language.cache import AnswerCache, cache_key, default_cache_dir
from gelato.language.grounding import Grounder
from gelato.language.templates import PROMPT_VERSION, instructions_block, render, scene_summary

__all__ = ["FORMATS", "LLMConfig", "parse_with_llm"]

log = logging.getLogger(__name__)

#: response formats, each falling back to the next when the server rejects it.
FORMATS = ("json_schema", "json_object", "text")


@dataclass(frozen=True)
class LLMConfig:
    """How to reach the model. ``None`` fields are read from the environment by :meth:`from_env`."""

    model: str | None = None
    base_url: str | None = None  #: None: the OpenAI API
    api_key: str | None = None
    timeout_s: float = 60.0  #: seconds per request
    retries: int = 2  #: extra attempts after an invalid answer or a transport failure
    retry_delay_s: float = 0.5  #: seconds before a retry after a transport failure (times the attempt)
    temperature: float = 0.0
    response_format: str = "auto"  #: auto (json_schema, then json_object, then text) or one of FORMATS
    use_cache: bool = True
    cache_dir: str | None = None  #: None: :func:`~gelato.language.cache.default_cache_dir`

    def __post_init__(self) -> None:
        if self.response_format not in ("auto", *FORMATS):
            raise LLMError(
                f"unknown response format {self.response_format!r}; formats: auto, {', '.join(FORMATS)}"
            )
        if self.timeout_s <= 0 or self.retries < 0 or self.retry_delay_s < 0:
            raise LLMError("the LLM timeout must be positive and retries / retry delay not negative")

    @classmethod
    def from_env(cls, environ: Mapping[str, str] | None = None, **overrides: Any) -> LLMConfig:
        """Defaults, then ``GELATO_LLM_*`` variables, then the non-None ``overrides`` (e.g. CLI flags)."""
        env = os.environ if environ is None else environ
        values: dict[str, Any] = {}
        for key, var in (
            ("base_url", "GELATO_LLM_BASE_URL"),
            ("model", "GELATO_LLM_MODEL"),
            ("response_format", "GELATO_LLM_FORMAT"),
            ("cache_dir", "GELATO_LLM_CACHE_DIR"),
        ):
            if env.get(var):
                values[key] = env[var]
        api_key = env.get("GELATO_LLM_API_KEY") or env.get("OPENAI_API_KEY")
        if api_key:
            values["api_key"] = api_key
        for name, var, kind in (
            ("timeout_s", "GELATO_LLM_TIMEOUT", float),
            ("retries", "GELATO_LLM_RETRIES", int),
        ):
            if env.get(var):
                try:
                    values[name] = kind(env[var])
                except ValueError:
                    raise LLMError(f"{var} must be a number, got {env[var]!r}") from None
        if env.get("GELATO_LLM_NO_CACHE", "").strip().lower() in ("1", "true", "yes"):
            values["use_cache"] = False
        known = {f.name for f in fields(cls)}
        unknown = set(overrides) - known
        if unknown:
            raise LLMError(f"unknown LLM option(s) {sorted(unknown)}; options: {', '.join(sorted(known))}")
        values.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**values)

    @property
    def where(self) -> str:
        return self.base_url or "the OpenAI API"


def _client(config: LLMConfig) -> Any:
    try:
        import openai
    except ImportError:
        raise LLMError("the LLM backend needs the 'openai' package: pip install 'gelato[llm]'") from None
    api_key = config.api_key
    if not api_key:
        if not config.base_url:
            raise LLMError(
                "no API key for the OpenAI API: set GELATO_LLM_API_KEY (or use --llm-base-url "
                "for a local server)"
            )
        api_key = "not-needed"  # local servers (Ollama, vLLM, llama.cpp) ignore it, the client wants one
    return openai.OpenAI(api_key=api_key, base_url=config.base_url, timeout=config.timeout_s, max_retries=0)


def _response_format(mode: str) -> dict[str, Any] | None:
    if mode == "json_schema":
        return {
            "type": "json_schema",
            "json_schema": {"name": "gelato_constraints", "strict": True, "schema": strict_schema()},
        }
    if mode == "json_object":
        return {"type": "json_object"}
    return None


def _user_message(base: str, mode: str) -> str:
    hint = "" if mode == "json_schema" else render("schema_hint", schema=json.dumps(answer_schema()))
    return base.replace("{schema_hint}", hint).strip()


def _complete(client: Any, config: LLMConfig, messages: list[dict[str, str]], mode: str) -> str | None:
    kwargs: dict[str, Any] = {"model": config.model, "messages": messages, "temperature": config.temperature}
    fmt = _response_format(mode)
    if fmt is not None:
        kwargs["response_format"] = fmt
    response = client.chat.completions.create(**kwargs)
    if not response.choices:
        return None
    message = response.choices[0].message
    refusal = getattr(message, "refusal", None)
    if refusal:
        return json.dumps({"refusal": refusal})
    content: str | None = message.content
    return content


def parse_with_llm(
    texts: Sequence[str], scene: Any, config: LLMConfig | None = None
) -> tuple[list[dict[str, Any]], list[dict[str, str]]]:
    """Instructions -> (constraint dicts, unsupported dicts) from the configured model.

    Raises:
        LLMError: no model configured, the server cannot be used, or no valid answer after the retries.
    """
    config = config if config is not None else LLMConfig.from_env()
    if not config.model:
        raise LLMError(
            "no LLM model configured: set GELATO_LLM_MODEL or pass --llm-model "
            "(e.g. gpt-4o-mini, deepseek-chat, llama3.1)"
        )
    grounder = Grounder.from_scene(scene)
    names = grounder.names
    objects, axes = scene_summary(scene)
    system = render("system")
    base = render(
        "user",
        objects=objects,
        axes=axes,
        instructions=instructions_block(list(texts)),
        schema_hint="{schema_hint}",
    )
    default_text = texts[0] if len(texts) == 1 else ""
    cache = AnswerCache(config.cache_dir or default_cache_dir()) if config.use_cache else None
    key = cache_key(
        model=config.model,
        base_url=config.base_url,
        prompt_version=PROMPT_VERSION,
        system=system,
        user=base,
        temperature=config.temperature,
        format=config.response_format,
    )
    if cache is not None:
        cached = cache.get(key)
        if cached is not None:
            try:
                result = validate_answer(json.dumps(cached), grounder, names, default_text)
                log.info("LLM answer from the cache (%s)", key[:12])
                return result
            except AnswerError as exc:
                log.warning("ignoring a cached LLM answer that no longer validates: %s", exc)
    modes = list(FORMATS) if config.response_format == "auto" else [config.response_format]
    mode = modes.pop(0)
    client = _client(config)  # a friendly LLMError when the llm extra is not installed
    import openai

    messages = [{"role": "system", "content": system}, {"role": "user", "content": _user_message(base, mode)}]
    attempts, last = 0, ""
    while attempts <= config.retries:
        try:
            content = _complete(client, config, messages, mode)
        except (openai.BadRequestError, openai.UnprocessableEntityError) as exc:
            if not modes:
                raise LLMError(f"{config.where} rejected the request ({_status(exc)})") from None
            log.info(
                "%s rejected response format %s (%s); trying %s", config.where, mode, _status(exc), modes[0]
            )
            mode = modes.pop(0)
            messages[1] = {"role": "user", "content": _user_message(base, mode)}
            continue
        except (openai.AuthenticationError, openai.PermissionDeniedError) as exc:
            raise LLMError(
                f"{config.where} refused the API key ({_status(exc)}); set GELATO_LLM_API_KEY"
            ) from None
        except openai.NotFoundError as exc:
            raise LLMError(
                f"{config.where} has no model {config.model!r} or no chat endpoint ({_status(exc)})"
            ) from None
        except openai.APITimeoutError:
            attempts, last = attempts + 1, f"no answer within {config.timeout_s:g} s"
            time.sleep(config.retry_delay_s * attempts)
            continue
        except openai.APIConnectionError as exc:
            attempts, last = attempts + 1, f"cannot connect ({exc})"
            time.sleep(config.retry_delay_s * attempts)
            continue
        except openai.APIError as exc:  # 429, 5xx, malformed responses
            attempts, last = attempts + 1, _status(exc)
            time.sleep(config.retry_delay_s * attempts)
            continue
        try:
            constraints, unsupported = validate_answer(content, grounder, names, default_text)
        except AnswerError as exc:
            attempts, last = attempts + 1, f"invalid answer: {exc}"
            log.info("LLM answer rejected (%s); attempt %d of %d", exc, attempts, config.retries + 1)
            messages = [
                *messages,
                {"role": "assistant", "content": content or ""},
                {"role": "user", "content": render("retry", error=str(exc), names=", ".join(names))},
            ]
            continue
        if cache is not None:
            cache.put(
                key,
                {
                    "constraints": constraints,
                    "unsupported": unsupported,
                    "model": config.model,
                    "prompt_version": PROMPT_VERSION,
                },
            )
        return constraints, unsupported
    raise LLMError(
        f"the language model {config.model!r} at {config.where} gave no usable answer after "
        f"{attempts} attempt(s): {last}"
    )


def _status(exc: Any) -> str:
    code = getattr(exc, "status_code", None)
    message = getattr(exc, "message", None) or str(exc)
    message = " ".join(str(message).split())[:300]
    return f"HTTP {code}: {message}" if code else message


def with_overrides(config: LLMConfig, **changes: Any) -> LLMConfig:
    """A copy of ``config`` with the non-None ``changes`` applied."""
    return replace(config, **{k: v for k, v in changes.items() if v is not None})
