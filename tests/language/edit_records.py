"""What the edit tests share: the edit scenes and a parse's records without their bookkeeping."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gelato
from gelato.language.normalise import normalise
from gelato.language.tokens import tokenize

SCENES = Path(__file__).parent / "data" / "edits_scenes"
#: the fields no edit test judges: where the words were, their order and weight
BOOKKEEPING = ("text", "order", "importance", "intensity", "stop")


def edit_scene(name: str) -> Any:
    """One scene of ``data/edits_scenes`` by file stem ("kitchen")."""
    return gelato.load_scene(SCENES / f"{name}.json")


def edit_scenes() -> dict[str, Any]:
    """The scenes of ``data/edits_scenes`` by file stem."""
    return {p.stem: gelato.load_scene(p) for p in sorted(SCENES.glob("*.json"))}


def records(out: dict[str, Any]) -> list[dict[str, Any]]:
    """Each constraint of a parse without its bookkeeping fields (:data:`BOOKKEEPING`)."""
    return [{k: v for k, v in c.items() if k not in BOOKKEEPING} for c in out["constraints"]]


def normalised_words(text: str, objects: Sequence[str] = ()) -> str:
    """The normalised words of ``text``, with ``objects`` the words of scene objects."""

    def object_words(words: Sequence[str]) -> set[int]:
        return {k for k, w in enumerate(words) if w in objects}

    return " ".join(t.text for t in normalise(tokenize(text), object_words) if t.kind != "punct")


def fits(expected: dict[str, Any], got: dict[str, Any]) -> bool:
    """Every field of ``expected`` is ``got``'s (floats to pytest's default tolerance)."""
    import pytest

    return all(got.get(k) == pytest.approx(v) if isinstance(v, float) else got.get(k) == v
               for k, v in expected.items())  # fmt: skip


def assert_only(out: dict[str, Any], expected: Sequence[dict[str, Any]]) -> None:
    """The parse reported nothing unsupported, and each record fits one expected dict (in order)."""
    assert out["unsupported"] == [], out["unsupported"]
    got = records(out)
    assert len(got) == len(expected), got
    for e, g in zip(expected, got, strict=True):
        assert fits(e, g), (e, g)


def assert_reported(out: dict[str, Any], allowed: Sequence[str] = ()) -> None:
    """Something was reported unsupported, and no record but those of the ``allowed`` types was made."""
    assert out["unsupported"], records(out)
    assert all(r["type"] in allowed for r in records(out)), records(out)
