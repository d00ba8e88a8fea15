"""Natural sentences for constraint records: what a person would type to ask for each one.

:func:`render` turns a record (type, direction, target, intensity, metric fields) into a lower-case
clause such as "move a bit closer to the red bowl" or "keep at least 15 cm away from the vase";
:func:`dress` makes a typed instruction of it ("Please move a bit closer to the red bowl."). Templates
are one table keyed by (type, direction, variant); intensities use the words the constraints contract
maps to weights ("a bit / a little / slightly" 0.7, "much / a lot" 1.5), and a template without an
intensity slot is only used for plain (1.0) records.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["TEMPLATES", "dress", "format_length", "render", "variant_of"]

_CMP = {0.7: ("a bit ", "a little ", "slightly "), 1.5: ("much ", "a lot ")}  # before a comparative
_ADV = {0.7: (" a bit", " a little", " slightly"), 1.5: (" a lot",)}  # after a verb
_SLOTS = ("{cmp}", "{adv}")

#: direction -> (with "to": "to the left", bare adverb: "left", comparative or None)
_DIRECTION_WORDS: dict[str, tuple[str, str, str | None]] = {
    "left": ("to the left", "left", None),
    "right": ("to the right", "right", None),
    "front": ("to the front", "forward", None),
    "back": ("to the back", "backward", None),
    "up": ("up", "up", "higher"),
    "down": ("down", "down", "lower"),
}

_CARTESIAN_PLAIN = (
    "move {cmp}more {to}",
    "shift the path{adv} {to}",
    "go {bare}{adv}",
    "stay {cmp}more {to}",
    "keep {cmp}more {to}",
)
_CARTESIAN_VERTICAL = (
    "go {cmp}{comp}",
    "stay {cmp}{comp}",
    "move {cmp}{comp}",
    "shift the path{adv} {to}",
    "go {bare}{adv}",
    "move {bare}{adv}",
)
_CARTESIAN_TARGETED = (
    "move {cmp}more {to} near the {obj}",
    "shift the path{adv} {to} around the {obj}",
    "stay {cmp}more {to} next to the {obj}",
    "go {bare}{adv} when passing the {obj}",
)
_CARTESIAN_TARGETED_VERTICAL = (
    "go {cmp}{comp} when passing the {obj}",
    "stay {cmp}{comp} near the {obj}",
    "shift the path{adv} {to} around the {obj}",
    "go {bare}{adv} when passing the {obj}",
)
_CARTESIAN_AMOUNT = ("move {dist} {to}", "shift the path {dist} {to}", "move {bare} by {dist}")

#: (type, direction, variant) -> templates: the one table of phrasings.
TEMPLATES: dict[tuple[str, str, str], tuple[str, ...]] = {
    ("distance", "closer", "plain"): (
        "move {cmp}closer to the {obj}",
        "get {cmp}closer to the {obj}",
        "stay {cmp}closer to the {obj}",
        "pass {cmp}closer to the {obj}",
        "go {cmp}nearer to the {obj}",
        "bring the path {cmp}closer to the {obj}",
        "come {cmp}closer to the {obj}",
    ),
    ("distance", "closer", "max_distance"): (
        "pass within {dist} of the {obj}",
        "get within {dist} of the {obj}",
        "come to within {dist} of the {obj}",
        "stay no more than {dist} from the {obj}",
    ),
    ("distance", "farther", "plain"): (
        "stay {cmp}further away from the {obj}",
        "keep {cmp}farther from the {obj}",
        "move {cmp}further from the {obj}",
        "go {cmp}farther away from the {obj}",
        "give the {obj} {cmp}more room",
        "keep {cmp}more distance from the {obj}",
        "avoid the {obj}",
        "keep away from the {obj}",
        "don't get too close to the {obj}",
        "stay clear of the {obj}",
    ),
    ("distance", "farther", "min_distance"): (
        "keep at least {dist} away from the {obj}",
        "stay at least {dist} from the {obj}",
        "keep a distance of at least {dist} from the {obj}",
        "never come closer than {dist} to the {obj}",
        "keep {dist} or more between the path and the {obj}",
    ),
    ("speed", "slower", "targeted"): (
        "slow down{adv} near the {obj}",
        "go {cmp}slower when passing the {obj}",
        "move {cmp}more slowly around the {obj}",
        "reduce the speed{adv} next to the {obj}",
        "take it slow near the {obj}",
        "be careful and slow down by the {obj}",
    ),
    ("speed", "faster", "targeted"): (
        "speed up{adv} near the {obj}",
        "go {cmp}faster when passing the {obj}",
        "move {cmp}quicker past the {obj}",
        "increase the speed{adv} around the {obj}",
        "hurry past the {obj}",
    ),
    ("speed", "slower", "global"): (
        "slow down{adv}",
        "go {cmp}slower",
        "move {cmp}more slowly",
        "reduce the speed{adv}",
        "take it slow",
    ),
    ("speed", "faster", "global"): (
        "speed up{adv}",
        "go {cmp}faster",
        "move {cmp}quicker",
        "increase the speed{adv}",
        "hurry up",
    ),
    ("speed", "slower", "factor"): ("go {factor} near the {obj}", "move {factor} when passing the {obj}"),
    ("speed", "faster", "factor"): ("go {factor} near the {obj}", "move {factor} past the {obj}"),
    ("speed", "slower", "global_factor"): ("go {factor}", "move {factor} the whole way"),
    ("speed", "faster", "global_factor"): ("go {factor}", "move {factor} the whole way"),
    ("speed", "slower", "within"): (
        "slow down within {dist} of the {obj}",
        "go {cmp}slower within {dist} of the {obj}",
    ),
    ("speed", "faster", "within"): (
        "speed up within {dist} of the {obj}",
        "go {cmp}faster within {dist} of the {obj}",
    ),
    ("above", "up", "plain"): (
        "stay above the {obj}",
        "pass over the {obj}",
        "go over the {obj}",
        "keep above the {obj}",
        "fly over the {obj}",
    ),
    ("above", "up", "clearance"): (
        "pass at least {dist} above the {obj}",
        "go over the {obj} with {dist} of clearance",
        "stay {dist} above the {obj}",
    ),
    ("below", "down", "plain"): (
        "stay below the {obj}",
        "pass under the {obj}",
        "go underneath the {obj}",
        "keep below the {obj}",
    ),
    ("below", "down", "clearance"): (
        "stay at least {dist} below the {obj}",
        "pass under the {obj} with {dist} to spare",
    ),
}
for _d, (_to, _bare, _comp) in _DIRECTION_WORDS.items():
    TEMPLATES[("cartesian", _d, "plain")] = _CARTESIAN_VERTICAL if _comp else _CARTESIAN_PLAIN
    TEMPLATES[("cartesian", _d, "targeted")] = _CARTESIAN_TARGETED_VERTICAL if _comp else _CARTESIAN_TARGETED
    TEMPLATES[("cartesian", _d, "amount")] = _CARTESIAN_AMOUNT + (("go {dist} {comp}",) if _comp else ())


def format_length(rng: np.random.Generator, metres: float) -> str:
    """A length as people type it: "5 cm", "5cm", "5 centimeters" or "0.05 m"."""
    cm = round(metres * 100.0, 1)
    cm_text = f"{cm:g}"
    forms = (f"{cm_text} cm", f"{cm_text}cm", f"{cm_text} centimeters", f"{metres:g} m")
    return forms[int(rng.choice(4, p=[0.6, 0.15, 0.1, 0.15]))]


def _factor_phrase(factor: float) -> str:
    if factor < 1.0:
        special = {0.5: "at half speed", 0.25: "at a quarter of the speed"}
        return special.get(factor, f"at {round(factor * 100):d}% of the speed")
    special = {2.0: "twice as fast", 3.0: "three times as fast"}
    return special.get(factor, f"{round((factor - 1.0) * 100):d}% faster")


def variant_of(record: Mapping[str, Any]) -> str:
    """Which template family a record needs (``plain``, ``max_distance``, ``factor``, ...)."""
    kind = record["type"]
    if kind == "distance":
        return (
            "max_distance"
            if "max_distance" in record
            else "min_distance"
            if "min_distance" in record
            else "plain"
        )
    if kind == "cartesian":
        return "amount" if "amount" in record else "targeted" if record.get("target") else "plain"
    if kind == "speed":
        if "factor" in record:
            return "factor" if record.get("target") else "global_factor"
        if "within" in record:
            return "within"
        return "targeted" if record.get("target") else "global"
    return "clearance" if "clearance" in record else "plain"


def render(rng: np.random.Generator, record: Mapping[str, Any], reference: str | None = None) -> str:
    """A lower-case clause asking for ``record``; ``reference`` is how the target is called ("red bowl")."""
    kind = record["type"]
    direction = record.get("direction") or ("up" if kind == "above" else "down")
    templates = TEMPLATES[(kind, direction, variant_of(record))]
    intensity = float(record.get("intensity", 1.0))
    if intensity != 1.0:
        templates = tuple(t for t in templates if any(s in t for s in _SLOTS)) or templates
    template = templates[int(rng.integers(len(templates)))]
    words = {
        "cmp": "",
        "adv": "",
        "obj": reference or record.get("target") or "",
        "dist": "",
        "factor": "",
        "to": "",
        "bare": "",
        "comp": "",
    }
    if intensity in _CMP:
        words["cmp"] = _CMP[intensity][int(rng.integers(len(_CMP[intensity])))]
        words["adv"] = _ADV[intensity][int(rng.integers(len(_ADV[intensity])))]
    for key in ("max_distance", "min_distance", "amount", "within", "clearance"):
        if key in record:
            words["dist"] = format_length(rng, float(record[key]))
    if "factor" in record:
        words["factor"] = _factor_phrase(float(record["factor"]))
    if kind == "cartesian":
        to, bare, comp = _DIRECTION_WORDS[direction]
        words.update(to=to, bare=bare, comp=comp or bare)
    return template.format(**words)


_PREFIXES = ("", "please ", "now ", "could you ")
_PREFIX_P = (0.7, 0.15, 0.05, 0.1)


def dress(rng: np.random.Generator, clause: str) -> str:
    """A typed instruction from a clause: sometimes "please", a capital letter, a full stop or a "?"."""
    prefix = _PREFIXES[int(rng.choice(len(_PREFIXES), p=_PREFIX_P))]
    text = prefix + clause
    if rng.random() < 0.5:
        text = text[0].upper() + text[1:]
    if prefix == "could you ":
        return text + "?"
    return text + ("." if rng.random() < 0.3 else "")
