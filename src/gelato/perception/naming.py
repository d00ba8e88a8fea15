"""Words of the perception stage: the category -> primitive lexicon, colour names, object names.

A label (a mask's file stem such as ``red_bowl``) becomes a name (``red bowl``), a shape when one of
its words is in :data:`SHAPE_LEXICON`, and a colour when one of its words is in :data:`COLOR_RGB`.
Without a label an object is named by its colour and fitted shape (``red cylinder``).
"""

from __future__ import annotations

import colorsys
import re
from collections.abc import Iterable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "COLOR_RGB",
    "SHAPE_LEXICON",
    "SUPPORT_WORDS",
    "Label",
    "color_name",
    "parse_label",
    "unique_names",
]

#: category word -> primitive shape: the one table of that dispatch. Plurals are matched too.
SHAPE_LEXICON: dict[str, str] = {
    **dict.fromkeys(
        [
            "bowl",
            "cup",
            "mug",
            "can",
            "tin",
            "bottle",
            "glass",
            "jar",
            "vase",
            "pot",
            "candle",
            "plate",
            "tumbler",
            "thermos",
            "cylinder",
            "roll",
            "puck",
            "tube",
            "bucket",
            "beaker",
        ],
        "cylinder",
    ),
    **dict.fromkeys(
        [
            "ball",
            "orange",
            "apple",
            "sphere",
            "globe",
            "melon",
            "grapefruit",
            "lemon",
            "lime",
            "peach",
            "tomato",
            "marble",
            "onion",
        ],
        "sphere",
    ),
    **dict.fromkeys(
        [
            "book",
            "box",
            "cube",
            "block",
            "brick",
            "cuboid",
            "carton",
            "crate",
            "laptop",
            "phone",
            "case",
            "tray",
            "package",
            "drawer",
            "container",
            "board",
        ],
        "cuboid",
    ),
    **dict.fromkeys(["cone", "funnel", "pyramid"], "cone"),
    **dict.fromkeys(["capsule", "pill", "sausage"], "capsule"),
}

#: Labels naming the surface everything stands on; their points give the support plane.
SUPPORT_WORDS = frozenset({"table", "desk", "counter", "countertop", "workbench", "bench", "tabletop"})

#: colour name -> the sRGB (0-255) the renderer paints it with; naming maps back to these names.
COLOR_RGB: dict[str, tuple[int, int, int]] = {
    "red": (200, 30, 30),
    "orange": (240, 140, 20),
    "yellow": (230, 210, 30),
    "green": (40, 160, 60),
    "cyan": (30, 190, 200),
    "blue": (30, 80, 200),
    "purple": (130, 50, 180),
    "pink": (230, 80, 170),
    "brown": (140, 95, 55),
    "white": (235, 235, 235),
    "grey": (128, 128, 128),
    "black": (30, 30, 30),
}
_COLOR_SYNONYMS = {"gray": "grey", "violet": "purple", "magenta": "pink", "teal": "cyan"}

#: (upper hue bound in degrees, name) for saturated colours, in increasing order.
_HUE_BINS = (
    (15.0, "red"),
    (40.0, "orange"),
    (70.0, "yellow"),
    (165.0, "green"),
    (195.0, "cyan"),
    (255.0, "blue"),
    (290.0, "purple"),
    (345.0, "pink"),
    (360.0, "red"),
)


class Label(NamedTuple):
    """What a label says: the display name, and the shape / colour / category its words give (or None)."""

    name: str
    shape: str | None
    color: str | None
    category: str | None
    support: bool


def _words(label: str) -> list[str]:
    return [w for w in re.split(r"[\s_\-]+", label.strip().lower()) if w]


def _singular(word: str) -> str:
    for suffix, repl in (("ies", "y"), ("oes", "o"), ("xes", "x"), ("es", "e"), ("s", "")):
        if word.endswith(suffix) and len(word) > len(suffix) + 2:
            return word[: -len(suffix)] + repl
    return word


def parse_label(label: str) -> Label:
    """Read a mask label such as ``"red_bowl"`` or ``"coffee mug 2"``.

    The shape comes from the last word found in :data:`SHAPE_LEXICON` (``"orange ball"`` -> sphere:
    the head noun of an English noun phrase is last); a colour word that is not that noun is the colour.
    """
    words = _words(label)
    name = " ".join(words) if words else label.strip()
    shape = category = None
    head = -1
    for i, word in enumerate(words):
        for candidate in (word, _singular(word)):
            if candidate in SHAPE_LEXICON:
                shape, category, head = SHAPE_LEXICON[candidate], candidate, i
                break
    support = any(w in SUPPORT_WORDS or _singular(w) in SUPPORT_WORDS for w in words)
    color = None
    for i, word in enumerate(words):
        word = _COLOR_SYNONYMS.get(word, word)
        if word in COLOR_RGB and i != head:
            color = word
            break
    if support and shape is None:
        category = next(w for w in words if w in SUPPORT_WORDS or _singular(w) in SUPPORT_WORDS)
    return Label(name=name, shape=shape, color=color, category=category, support=support)


def color_name(rgb: NDArray[np.uint8] | NDArray[np.float64]) -> str:
    """Name of the colour of an object's points ``(N, 3)`` (0-255 RGB).

    Shading darkens surfaces turned away from the light, so the colour is judged from the brightest
    quarter of the points (closest to the albedo): grey levels by value, otherwise by hue.
    """
    rgb = np.asarray(rgb, dtype=np.float64).reshape(-1, 3) / 255.0
    if rgb.shape[0] == 0:
        return "grey"
    value = rgb.max(axis=1)
    bright = rgb[value >= np.quantile(value, 0.75)]
    r, g, b = np.median(bright, axis=0)
    hue, sat, val = colorsys.rgb_to_hsv(float(r), float(g), float(b))
    if val < 0.18:
        return "black"
    if sat < 0.25:
        return "white" if val > 0.75 else "grey"
    degrees = 360.0 * hue
    name = next(n for upper, n in _HUE_BINS if degrees < upper)
    if name in ("orange", "red") and val < 0.6 and 15.0 <= degrees < 45.0:
        return "brown"
    return name


def unique_names(names: Iterable[str]) -> list[str]:
    """Make names unique in order: the first keeps its name, repeats get `` 2``, `` 3``, ... ."""
    names = list(names)
    taken = set(names)
    seen: set[str] = set()
    out = []
    for name in names:
        if name not in seen:
            seen.add(name)
            out.append(name)
            continue
        k = 2
        while f"{name} {k}" in taken:
            k += 1
        candidate = f"{name} {k}"
        taken.add(candidate)
        seen.add(candidate)
        out.append(candidate)
    return out
