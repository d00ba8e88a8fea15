"""LaTTe's template grammar: the command strings of its synthetic dataset, with their quirks.

A change type is drawn uniformly from dist / speed / cartesian, then one string uniformly among *all*
strings of that type for the scene's objects. The strings are never listed: each type is a product of
independent slots (plus a few fixed phrases), so a uniform string is drawn by counting — a family
with probability proportional to its number of strings, then each slot uniformly.

* dist: ``{stay, pass, walk, drive} + intensity + {closer to the, further away from the} + OBJ``
  (4·6·2·M strings) or ``keep a {smaller, bigger} distance from the OBJ`` (2·M).
* speed: a head, ``{walk, drive, go} + intensity + {faster, slower}`` (36) or ``{reduce, increase} the
  speed`` (2), times a tail: ``{when, while} passing {close to, next to, near, nearby} the OBJ`` (8·M),
  ``[{when, while} passing] {in the surrounding of, in the proximity of} the OBJ`` (6·M) or nothing
  (1: a global command, which keeps the head's trailing space, "walk faster ").
* cartesian: ``{stay on the, go to the, nothing} + {left, right, front, back, top, upper part,
  bottom part, bottom}`` (24) or ``{go, stay} down`` (2).

Quirks of the real samples are kept: "stay very closer to the X", "walk very faster", the trailing
space. Intensity weights: "a bit" / "a little" 0.7, "much" / "a lot" / "very" 1.5, none 1.0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CARTESIAN_WORDS", "CHANGE_TYPES", "INTENSITY", "LatteCommand", "draw_command"]

#: intensity slot text (with its trailing space) -> weight w
INTENSITY: dict[str, float] = {
    "a bit ": 0.7,
    "a little ": 0.7,
    "much ": 1.5,
    "a lot ": 1.5,
    "very ": 1.5,
    "": 1.0,
}
_DIST_VERBS = ("stay ", "pass ", "walk ", "drive ")
_DIST_CHANGES = {"closer to the ": -1.0, "further away from the ": 1.0}
_DIST_KEEP = {"keep a smaller distance from the ": -1.0, "keep a bigger distance from the ": 1.0}
_SPEED_VERBS = ("walk ", "drive ", "go ")
_SPEED_CHANGES = {"faster ": 1.0, "slower ": -1.0}
_SPEED_PHRASES = {"reduce the speed ": -1.0, "increase the speed ": 1.0}
_PASSING = ("when passing ", "while passing ")
_NEAR = ("close to the ", "next to the ", "near the ", "nearby the ")  # always after when/while passing
_AROUND = ("in the surrounding of the ", "in the proximity of the ")  # when/while passing optional
_CARTESIAN_VERBS = ("stay on the ", "go to the ", "")
_DOWN_VERBS = ("go ", "stay ")

#: LaTTe's direction words -> (gelato direction, unit push in LaTTe's frame: right +x, front +y, up +z)
CARTESIAN_WORDS: dict[str, tuple[str, tuple[float, float, float]]] = {
    "left": ("left", (-1.0, 0.0, 0.0)),
    "right": ("right", (1.0, 0.0, 0.0)),
    "front": ("front", (0.0, 1.0, 0.0)),
    "back": ("back", (0.0, -1.0, 0.0)),
    "top": ("up", (0.0, 0.0, 1.0)),
    "upper part": ("up", (0.0, 0.0, 1.0)),
    "bottom part": ("down", (0.0, 0.0, -1.0)),
    "bottom": ("down", (0.0, 0.0, -1.0)),
    "down": ("down", (0.0, 0.0, -1.0)),
}
CHANGE_TYPES = ("dist", "speed", "cartesian")


@dataclass(frozen=True)
class LatteCommand:
    """One drawn command and what it means.

    Attributes:
        change_type: ``dist``, ``speed`` or ``cartesian`` (LaTTe's names).
        text: the exact string, quirks included.
        sign: ``s``: −1 closer / smaller / slower / reduce, +1 farther / bigger / faster / increase.
        weight: ``w`` from the intensity slot (1.0 where the template has none).
        target: index of the referenced object, or None (cartesian, global speed).
        intensity_word: the intensity slot's word ("" when none or no slot).
        has_intensity_slot: the template has an intensity slot (speed: the walk/drive/go heads).
        direction: cartesian only: the gelato direction word (up for top / upper part, ...).
        push: cartesian only: the unit push ``(3,)``.
    """

    change_type: str
    text: str
    sign: float = 1.0
    weight: float = 1.0
    target: int | None = None
    intensity_word: str = ""
    has_intensity_slot: bool = False
    direction: str | None = None
    push: tuple[float, float, float] | None = None


def _pick(rng: np.random.Generator, options: tuple[str, ...] | list[str]) -> str:
    return options[int(rng.integers(len(options)))]


def _draw_dist(rng: np.random.Generator, names: list[str]) -> LatteCommand:
    m = len(names)
    target = int(rng.integers(m))
    n_verb_family = len(_DIST_VERBS) * len(INTENSITY) * len(_DIST_CHANGES) * m
    n_keep_family = len(_DIST_KEEP) * m
    if rng.integers(n_verb_family + n_keep_family) < n_verb_family:
        verb, word, change = (
            _pick(rng, _DIST_VERBS),
            _pick(rng, list(INTENSITY)),
            _pick(rng, list(_DIST_CHANGES)),
        )
        return LatteCommand(
            "dist",
            verb + word + change + names[target],
            _DIST_CHANGES[change],
            INTENSITY[word],
            target,
            word.strip(),
            True,
        )
    keep = _pick(rng, list(_DIST_KEEP))
    return LatteCommand("dist", keep + names[target], _DIST_KEEP[keep], 1.0, target)


def _draw_speed(rng: np.random.Generator, names: list[str]) -> LatteCommand:
    m = len(names)
    n_verb_heads = len(_SPEED_VERBS) * len(INTENSITY) * len(_SPEED_CHANGES)
    if rng.integers(n_verb_heads + len(_SPEED_PHRASES)) < n_verb_heads:
        word, change = _pick(rng, list(INTENSITY)), _pick(rng, list(_SPEED_CHANGES))
        head, sign, weight, slot = (
            _pick(rng, _SPEED_VERBS) + word + change,
            _SPEED_CHANGES[change],
            INTENSITY[word],
            True,
        )
    else:
        phrase = _pick(rng, list(_SPEED_PHRASES))
        head, sign, weight, slot, word = phrase, _SPEED_PHRASES[phrase], 1.0, False, ""
    n_near = len(_PASSING) * len(_NEAR) * m
    n_around = (len(_PASSING) + 1) * len(_AROUND) * m
    tail = int(rng.integers(n_near + n_around + 1))
    if tail == n_near + n_around:  # the global command: no spatial part
        return LatteCommand("speed", head, sign, weight, None, word.strip(), slot)
    target = int(rng.integers(m))
    if tail < n_near:
        spatial = _pick(rng, _PASSING) + _pick(rng, _NEAR)
    else:
        spatial = _pick(rng, (*_PASSING, "")) + _pick(rng, _AROUND)
    return LatteCommand("speed", head + spatial + names[target], sign, weight, target, word.strip(), slot)


def _draw_cartesian(rng: np.random.Generator, names: list[str]) -> LatteCommand:
    words = [w for w in CARTESIAN_WORDS if w != "down"]
    n_main = len(_CARTESIAN_VERBS) * len(words)
    if rng.integers(n_main + len(_DOWN_VERBS)) < n_main:
        word = _pick(rng, words)
        text = _pick(rng, _CARTESIAN_VERBS) + word
    else:
        word = "down"
        text = _pick(rng, _DOWN_VERBS) + word
    direction, push = CARTESIAN_WORDS[word]
    return LatteCommand("cartesian", text, direction=direction, push=push)


_DRAW = {"dist": _draw_dist, "speed": _draw_speed, "cartesian": _draw_cartesian}


def draw_command(rng: np.random.Generator, names: list[str]) -> LatteCommand:
    """A change type uniformly, then a uniform string of that type over the objects ``names``."""
    return _DRAW[CHANGE_TYPES[int(rng.integers(len(CHANGE_TYPES)))]](rng, names)
