"""The language layer's entry points: ``parse_instruction`` / ``parse_instructions`` and the backends.

Both return ``{"constraints": [...], "unsupported": [...]}`` (``shared/contracts.md``): every
constraint validated by :func:`gelato.constraints.parse_constraints` against the scene's names and
dumped with :func:`gelato.constraints.constraints_to_dicts`, each with the ``text`` it came from and
its ``order``; every unsupported part as ``{"text", "reason"}``.
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from gelato.constraints import constraints_to_dicts, parse_constraints
from gelato.errors import InputError, LLMError
from gelato.language.edit_values import check_scene_values
from gelato.language.embedded import parse_embedded

__all__ = ["BACKENDS", "LLMFallbackWarning", "parse_instruction", "parse_instructions"]

log = logging.getLogger(__name__)


class LLMFallbackWarning(UserWarning):
    """The LLM backend failed and the embedded parser answered instead (``fallback=True``)."""


Parsed = tuple[list[dict[str, Any]], list[dict[str, str]]]  #: (constraint dicts, unsupported dicts)


def _embedded(texts: Sequence[str], scene: Any, llm_config: Any) -> Parsed:
    return parse_embedded(texts, scene)


def _llm(texts: Sequence[str], scene: Any, llm_config: Any) -> Parsed:
    from gelato.language.llm import parse_with_llm

    return parse_with_llm(texts, scene, llm_config)


#: backend name -> parser: the one table of that dispatch.
BACKENDS: dict[str, Callable[[Sequence[str], Any, Any], Parsed]] = {
    "embedded": _embedded,
    "llm": _llm,
}


def _names(scene: Any) -> list[str]:
    names = getattr(scene, "names", None)
    if names is None:
        objects = getattr(scene, "objects", scene)
        try:
            names = [o if isinstance(o, str) else o.name for o in objects]
        except (TypeError, AttributeError):
            raise InputError(
                f"parse_instruction needs a Scene (or a list of object names), got {type(scene).__name__}"
            ) from None
    return list(names)


def parse_instructions(
    texts: Sequence[str],
    scene: Any,
    *,
    backend: str = "embedded",
    llm_config: Any = None,
    fallback: bool = False,
) -> dict[str, Any]:
    """Several separate instructions (DS.2 style) -> one result; ``order`` continues across them.

    Args:
        texts: the instructions, in the user's order.
        scene: a :class:`~gelato.scene.Scene` (or a list of object names).
        backend: ``"embedded"`` (offline, the default) or ``"llm"``.
        llm_config: an :class:`~gelato.language.llm.LLMConfig` or a mapping of its fields; None reads
            the ``GELATO_LLM_*`` environment variables.
        fallback: with ``backend="llm"``, answer with the embedded parser (and a
            :class:`LLMFallbackWarning`) when the LLM fails, instead of raising :class:`LLMError`.

    Raises:
        InputError: an empty instruction, an unknown backend, or something that is not a scene.
        UnknownObjectError, AmbiguousObjectError: an object that is not exactly one scene object.
        ConstraintError: a value no record takes (an angle of 400 degrees, a negative amplitude, a bound
            more than 2 m outside the scene's objects).
        LLMError: the LLM backend failed (and ``fallback`` is off).
    """
    if isinstance(texts, str):
        texts = [texts]
    texts = list(texts)
    if not texts:
        raise InputError("no instruction given; say what to change, e.g. 'slow down near the vase'")
    if backend not in BACKENDS:
        raise InputError(f"unknown language backend {backend!r}; backends: {', '.join(BACKENDS)}")
    names = _names(scene)
    if isinstance(llm_config, Mapping):
        from gelato.language.llm import LLMConfig

        llm_config = LLMConfig.from_env(**dict(llm_config))
    try:
        constraints, unsupported = BACKENDS[backend](texts, scene, llm_config)
    except LLMError as exc:
        if not (fallback and backend == "llm"):
            raise
        message = f"the LLM backend failed ({exc}); using the embedded parser instead"
        log.info(message)  # the warning below is how callers (and the CLI) hear of it; no double report
        warnings.warn(message, LLMFallbackWarning, stacklevel=2)
        constraints, unsupported = BACKENDS["embedded"](texts, scene, None)
    records = parse_constraints(constraints, target_names=names)
    check_scene_values(records, scene)  # "never higher than 30 m" in a kitchen: a typo, not a bound
    dumped = [_readable(d) for d in constraints_to_dicts(records)]
    return {"constraints": dumped, "unsupported": [dict(u) for u in unsupported]}


_KEY_ORDER = ("type", "direction", "target", "intensity", "importance", "order")


def _readable(record: dict[str, Any]) -> dict[str, Any]:
    """The same dict with its keys in reading order: type, direction, target, ..., metric fields, text."""
    head = {k: record[k] for k in _KEY_ORDER if k in record}
    rest = {k: v for k, v in record.items() if k not in head and k != "text"}
    tail = {"text": record["text"]} if "text" in record else {}
    return {**head, **rest, **tail}


def parse_instruction(
    text: str,
    scene: Any,
    *,
    backend: str = "embedded",
    llm_config: Any = None,
    fallback: bool = False,
) -> dict[str, Any]:
    """Instruction text -> ``{"constraints": [...], "unsupported": [...]}`` (the ``gelato parse`` output).

    See :func:`parse_instructions` for the arguments and errors.

    Example:
        >>> parse_instruction("go left and avoid the vase", scene)["constraints"][1]["target"]
        'vase'
    """
    if not isinstance(text, str):
        raise InputError(f"an instruction must be text, got {type(text).__name__}")
    return parse_instructions([text], scene, backend=backend, llm_config=llm_config, fallback=fallback)
