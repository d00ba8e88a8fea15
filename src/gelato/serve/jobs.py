"""The work behind each endpoint, as plain functions from request bytes to answer bytes.

Each runs in a worker thread (:mod:`gelato.serve.workers`): decoding the body, the limit checks, the
pipeline and encoding the answer all happen off the event loop. They do what the commands do —
``POST /parse`` is ``gelato parse``, ``POST /reshape`` is ``gelato reshape`` and answers its OUT.json —
and raise what the commands raise (:class:`~gelato.errors.GelatoError` for bad input); the app turns
that into a status and one sentence.
"""

from __future__ import annotations

import json
import threading
import warnings
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from gelato._jsonio import _finite
from gelato.errors import InputError
from gelato.serve.limits import Limits, check_limits, decode_json

__all__ = [
    "SOURCE",
    "Answer",
    "collect_warnings",
    "instruction_of",
    "parse_job",
    "reshape_job",
    "warm_up",
]

#: how error messages name the request body (the commands name the file)
SOURCE = "request body"


@dataclass(frozen=True)
class Answer:
    """A job's answer: the JSON bytes and the warnings raised while computing them (as sentences)."""

    body: bytes
    warnings: tuple[str, ...] = field(default=())


def _dumps(data: Any) -> bytes:
    """Compact JSON; as write_json writes OUT.json, non-finite floats as null (the rare slow path)."""
    try:
        text = json.dumps(data, allow_nan=False, separators=(",", ":"))
    except ValueError:
        text = json.dumps(_finite(data), allow_nan=False, separators=(",", ":"))
    return text.encode("utf-8")


# ---- warnings of one job ------------------------------------------------------------------------------
# warnings.catch_warnings swaps process-wide state and is not safe with several threads, so the
# server installs one showwarning that hands a warning to the job running on the current thread.

_local = threading.local()
_install_lock = threading.Lock()


def _showwarning(message: Any, category: Any, filename: str, lineno: int, file: Any = None, line: Any = None):
    sink = getattr(_local, "sink", None)
    if sink is not None:
        sink.append(" ".join(str(message).split()))
        return
    _showwarning.wrapped(message, category, filename, lineno, file, line)  # type: ignore[attr-defined]


def _install() -> None:
    with _install_lock:
        if warnings.showwarning is not _showwarning:
            _showwarning.wrapped = warnings.showwarning  # type: ignore[attr-defined]
            warnings.showwarning = _showwarning
        # a warning repeated by a later request is still that request's news: never deduplicate
        from gelato.language.dispatch import LLMFallbackWarning

        if not any(f[0] == "always" and f[2] is LLMFallbackWarning for f in warnings.filters):
            warnings.filterwarnings("always", category=LLMFallbackWarning)


@contextmanager
def collect_warnings() -> Iterator[list[str]]:
    """Collect, as sentences, the warnings raised on this thread inside the block."""
    _install()
    sink: list[str] = []
    _local.sink = sink
    try:
        yield sink
    finally:
        _local.sink = None


# ---- the endpoints' work --------------------------------------------------------------------------


def _texts(data: Mapping[str, Any]) -> list[str] | None:
    """The instruction strings of a body (``instructions`` before ``instruction``, as samples are read)."""
    if "instructions" in data:
        items = data["instructions"]
        if not isinstance(items, list) or not all(isinstance(i, str) for i in items):
            raise InputError(f"{SOURCE}: 'instructions' must be a list of strings")
        return list(items)
    if "instruction" in data:
        if not isinstance(data["instruction"], str):
            raise InputError(f"{SOURCE}: 'instruction' must be a string")
        return [data["instruction"]]
    return None


def parse_job(body: bytes, limits: Limits, language: Mapping[str, Any]) -> Answer:
    """``POST /parse``: a scene or sample with an instruction -> ``{"constraints", "unsupported"}``."""
    from gelato.language import parse_instructions
    from gelato.scene import scene_from_dict

    data = check_limits(decode_json(body), limits)
    scene = scene_from_dict(data, source=SOURCE)
    texts = _texts(data)
    if texts is None:
        raise InputError(
            f"{SOURCE} has no 'instruction' or 'instructions'; add one, e.g. "
            '"instruction": "slow down near the vase"'
        )
    with collect_warnings() as caught:
        result = parse_instructions(texts, scene, **language)
    return Answer(_dumps(result), tuple(caught))


def instruction_of(data: Mapping[str, Any], sample: Any) -> str | list[Any]:
    """What a ``POST /reshape`` body asks to solve: its ``constraints`` list, else its instruction(s).

    A ``constraints`` list (as ``gelato reshape --constraints`` reads) is solved without parsing; a
    ``constraints`` string is an OVITA sample's free-text notes and is ignored, as the sample reader
    keeps it. Both a list and an instruction is refused: the body must say which one it means.
    """
    constraints = data.get("constraints")
    has_text = "instruction" in data or "instructions" in data
    if isinstance(constraints, list):
        if has_text:
            raise InputError(
                f"{SOURCE} has both a 'constraints' list and an instruction; give one of them (a "
                "'constraints' list is solved as it is, without parsing)"
            )
        if not all(isinstance(c, Mapping) for c in constraints):
            raise InputError(f"{SOURCE}: 'constraints' must be a list of constraint objects (GET /schema)")
        return constraints
    if constraints is not None and not isinstance(constraints, str):
        raise InputError(
            f"{SOURCE}: 'constraints' must be a list of constraint objects (GET /schema), or an OVITA "
            "sample's free-text notes"
        )
    instruction = sample.instruction
    if instruction is None or (isinstance(instruction, str) and not instruction.strip()):
        raise InputError(
            f"{SOURCE} has no instruction; add 'instruction', 'instructions' or a 'constraints' list"
        )
    return instruction


def reshape_job(
    body: bytes,
    limits: Limits,
    language: Mapping[str, Any],
    *,
    agents: Sequence[str] | None = None,
    rounds: int = 3,
    robot: str | None = None,
) -> Answer:
    """``POST /reshape``: a sample -> the OUT.json ``gelato reshape`` writes for it.

    With ``robot`` (the request's ``?robot=panda``) the result is judged on that arm, placed by the
    sample's ``robot`` entry, as ``gelato reshape --robot`` does: reach, joint limits and the whole arm's
    clearance to the objects.

    The agents of a round run one after the other here (``concurrent=False``; the same result as the
    command's threads): the server's concurrency is its worker pool, no more threads than that.
    """
    import gelato
    from gelato.sample import sample_from_dict

    data = check_limits(decode_json(body), limits)
    sample = sample_from_dict(data, source=SOURCE)
    instruction = instruction_of(data, sample)
    arm: dict[str, Any] = {}
    if robot is not None:
        from gelato.api import with_robot

        arm["observer"] = with_robot(
            None,
            robot,
            sample.orientations_xyzw,
            sample.robot,
            scene=sample.scene,
            original_joints=sample.original_joints,
        )
    with collect_warnings() as caught:
        result = gelato.reshape(
            sample.trajectory,
            sample.scene,
            instruction,
            agents=agents,
            rounds=rounds,
            concurrent=False,
            **arm,
            **language,
        )
    out = result.to_dict()
    out.update(sample.carried_over())  # as `gelato reshape` does: the robot entry, the orientations
    return Answer(_dumps(out), tuple(caught))


def warm_up() -> float:
    """One small reshape (the built-in demo) so the compiled kernels are loaded; return its seconds.

    Uses the embedded parser whatever the server's backend: warming up never calls an LLM.
    """
    import time

    import gelato
    from gelato.demo import DEMO_INSTRUCTION, demo_sample

    t0 = time.perf_counter()
    sample = demo_sample()
    gelato.reshape(sample.trajectory, sample.scene, DEMO_INSTRUCTION, concurrent=False)
    return time.perf_counter() - t0
