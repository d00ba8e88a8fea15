"""The edits of issue #21 end to end: what parses as asked is also done as asked.

Every item of the development set (``tests/language/data/edits_dev.json``) whose parse matches its
expectation and asks for something is run through ``gelato.reshape`` on the path across its scene of
``benchmarks/edits.py`` (two corners, a climb and a descent). Each must succeed *with the independent
checker's confirmation* (``tests/agents/independent.py``, written from ``docs/edits.md``) or prove a
conflict. One test per new kind (an item counts in each kind of its tags); a kind whose constraint type
gelato does not have yet (no observer check or no engine field) is an expected failure until it does.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

import pytest

import gelato

from .agents import independent
from .benchmark_modules import load_benchmark

DATA = Path(__file__).resolve().parents[1] / "tests" / "language" / "data"
KINDS = (
    "extend", "stop", "section", "not_over", "bound", "turn_speed", "smooth_corners", "climb", "profile",
    "pattern",
)  # fmt: skip
#: the record type behind each kind (the profile kinds of issue #21 are profiles)
TYPE_OF = {k: k for k in KINDS}


def _has(kind: str) -> bool:
    """Whether gelato has the type in the observer's and the engine's tables."""
    from gelato.agents import CHECKS
    from gelato.engine.fields import FIELD_BUILDERS

    return kind in CHECKS and kind in FIELD_BUILDERS


def _implemented(kind: str) -> bool:
    return _has(TYPE_OF[kind])


@cache
def _runs() -> tuple[list[tuple[dict[str, Any], Any]], int]:
    """Every dev item that parsed as asked and asks for something, with its run; and the item count."""
    bench = load_benchmark("edits")
    items = json.loads((DATA / "edits_dev.json").read_text(encoding="utf-8"))["items"]
    files = {
        name: json.loads((bench.SCENES / name).read_text(encoding="utf-8"))
        for name in {i["scene"] for i in items}
    }
    scenes = {name: gelato.scene.scene_from_dict(data) for name, data in files.items()}
    out = []
    for item in items:
        outcome = bench.open_ended.score_item(item, scenes[item["scene"]])
        parsed = outcome.parsed
        if not outcome.exact or not isinstance(parsed, dict) or not parsed.get("constraints"):
            continue
        run = bench.run_item(independent, files[item["scene"]], scenes[item["scene"]], parsed["constraints"])
        out.append((item, run))
    return out, len(items)


def _describe(item: dict[str, Any], run: Any) -> str:
    why = run.error or "; ".join(run.failed_rules[:3] or run.gelato_failures[:2]) or run.outcome
    return f"#{item['id']} {item['instruction']!r} [{item['scene']}]: {run.outcome}: {why[:400]}"


@pytest.mark.parametrize("kind", KINDS)
def test_what_parses_as_asked_is_done_as_asked(kind: str, request: pytest.FixtureRequest) -> None:
    if not _implemented(kind):
        request.applymarker(
            pytest.mark.xfail(reason=f"{kind!r} is not in gelato's CHECKS / FIELD_BUILDERS yet", strict=False)
        )
    runs, _ = _runs()
    mine = [(item, run) for item, run in runs if kind in item.get("tags", ())]
    if _implemented(kind):  # a combination with a type not there yet counts in that type's test
        mine = [(item, run) for item, run in mine if all(_has(c["type"]) for c in run.constraints)]
    if not mine:
        pytest.skip(f"no {kind!r} item of the development set parses as asked yet")
    problems = [_describe(item, run) for item, run in mine if run.outcome not in ("done", "proved")]
    done = sum(run.outcome == "done" for _, run in mine)
    assert not problems, f"{kind}: {done} done of {len(mine)}:\n" + "\n".join(problems)


def test_no_false_success_on_any_parsed_item() -> None:
    """Whatever the kind: a success gelato claims on an item that parsed as asked is confirmed."""
    runs, _ = _runs()
    false = [_describe(item, run) for item, run in runs if run.outcome == "false_success"]
    assert not false, "\n".join(false)
