"""LaTTe's command grammar: every string it can produce for a set of object names, with its meaning.

The grammar (``shared/reference/latte-dataset.md``), written here from its description:

- distance: {stay, pass, walk, drive} + intensity + {closer to the, further away from the} + OBJ, and
  "keep a smaller / bigger distance from the OBJ";
- speed: {walk, drive, go} + intensity + {faster, slower}, or {reduce, increase} the speed; then
  nothing (a global change, with LaTTe's trailing space), or {when, while} passing + {close to, next
  to, near, nearby} the OBJ, or (optionally after when/while passing) {in the surrounding, in the
  proximity} of the OBJ;
- cartesian: {stay on the, go to the, nothing} + {left, right, front, back, top, upper part, bottom,
  bottom part}, and "go down" / "stay down" (LaTTe's generator writes these without the space,
  "godown"; both spellings are produced).

Intensity words: "a bit", "a little" -> 0.7; "much", "a lot", "very" -> 1.5; none -> 1.0 (so "very
closer" and "walk very faster" occur, as in LaTTe's samples).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["LATTE_INTENSITY", "LatteCommand", "latte_commands"]

#: LaTTe's intensity words (with their trailing space) -> weight.
LATTE_INTENSITY: dict[str, float] = {
    "a bit ": 0.7, "a little ": 0.7, "much ": 1.5, "a lot ": 1.5, "very ": 1.5, "": 1.0,
}  # fmt: skip
_DIST_VERBS = ("stay ", "pass ", "walk ", "drive ")
_DIST_CHANGES = {"closer to the ": "closer", "further away from the ": "farther"}
_DIST_KEEP = {"keep a smaller distance from the ": "closer", "keep a bigger distance from the ": "farther"}
_SPEED_VERBS = ("walk ", "drive ", "go ")
_SPEED_CHANGES = {"faster ": "faster", "slower ": "slower"}
_SPEED_PLAIN = {"reduce the speed ": "slower", "increase the speed ": "faster"}
_PASSING = ("when passing ", "while passing ")
_NEAR = ("close to the ", "next to the ", "near the ", "nearby the ")
_AROUND = ("in the surrounding of the ", "in the proximity of the ")
_CART_VERBS = ("stay on the ", "go to the ", "")
_CART_WORDS = {
    "left": "left",
    "right": "right",
    "front": "front",
    "back": "back",
    "top": "up",
    "upper part": "up",
    "bottom": "down",
    "bottom part": "down",
}
_DOWN = {"go down": "down", "stay down": "down", "godown": "down", "staydown": "down"}


@dataclass(frozen=True)
class LatteCommand:
    """One grammar string and the constraint it means."""

    text: str
    kind: str  #: dist | speed | cartesian
    expected: dict[str, Any]


def _speed_places(names: Sequence[str]) -> Iterator[tuple[str, str | None]]:
    yield "", None
    for name in names:
        for passing in _PASSING:
            for near in _NEAR:
                yield passing + near + name, name
        for passing in (*_PASSING, ""):
            for around in _AROUND:
                yield passing + around + name, name


def latte_commands(names: Sequence[str]) -> Iterator[LatteCommand]:
    """Every string of the grammar for these object names (dist, then speed, then cartesian)."""
    for name in names:
        for verb in _DIST_VERBS:
            for word, weight in LATTE_INTENSITY.items():
                for change, direction in _DIST_CHANGES.items():
                    yield LatteCommand(
                        verb + word + change + name,
                        "dist",
                        {"type": "distance", "direction": direction, "target": name, "intensity": weight},
                    )
        for change, direction in _DIST_KEEP.items():
            yield LatteCommand(
                change + name,
                "dist",
                {"type": "distance", "direction": direction, "target": name, "intensity": 1.0},
            )
    heads = [
        (verb + word + change, direction, weight)
        for verb in _SPEED_VERBS
        for word, weight in LATTE_INTENSITY.items()
        for change, direction in _SPEED_CHANGES.items()
    ]
    heads += [(change, direction, 1.0) for change, direction in _SPEED_PLAIN.items()]
    for place, target in _speed_places(names):
        for head, direction, weight in heads:
            expected: dict[str, Any] = {"type": "speed", "direction": direction, "intensity": weight}
            if target is not None:
                expected["target"] = target
            yield LatteCommand(head + place, "speed", expected)
    for verb in _CART_VERBS:
        for word, direction in _CART_WORDS.items():
            yield LatteCommand(
                verb + word, "cartesian", {"type": "cartesian", "direction": direction, "intensity": 1.0}
            )
    for text, direction in _DOWN.items():
        yield LatteCommand(text, "cartesian", {"type": "cartesian", "direction": direction, "intensity": 1.0})
