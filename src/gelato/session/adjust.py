"""The words of a session and what "more", "less" and "keep" do to constraint records.

Three small tables and three pure functions, so that the session itself only sequences turns:

- :data:`COMMANDS` — ``undo``, ``redo``, ``reset``, ``quit``, ``help`` and their spellings;
- :data:`ADJUSTMENTS` — "more", "a bit more", "less", "too much", ... as ``(kind, fraction)``;
- :func:`scaled` — one constraint at a higher or lower intensity (and its amounts scaled to match);
- :func:`hold_from` — what of an earlier turn a later turn must keep, as constraints of the
  absolute kind (``max_distance``/``min_distance``, above/below, an end at an object), carried into
  the later solve at intensity 0: they hold a result in place, they do not push it further.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from gelato.scene import Scene

__all__ = [
    "ADJUSTMENTS",
    "CARRIED_KEY",
    "COMMANDS",
    "adjustment",
    "command",
    "hold_from",
    "hold_words",
    "normalise",
    "scaled",
]

Kind = Literal["more", "less"]

#: a carried constraint names the turn it keeps under this key (constraint records keep extra keys)
CARRIED_KEY = "carried_from"

#: session commands -> their spellings (normalised: lower case, no punctuation)
COMMANDS: dict[str, tuple[str, ...]] = {
    "undo": ("undo", "undo that", "go back", "back", "no undo that", "revert"),
    "redo": ("redo", "redo that"),
    "reset": ("reset", "start over", "start again", "from scratch"),
    "quit": ("quit", "exit", "q", "bye", "done"),
    "help": ("help", "h", "?"),
}

#: adjustment phrase -> (kind, fraction). "more" repeats the last instruction on the current result at
#: ``fraction`` of its intensity; "less" solves the last turn again from where it started at
#: ``1 - fraction`` of its intensity (it backs off that part of the change).
ADJUSTMENTS: dict[str, tuple[Kind, float]] = {
    "more": ("more", 1.0),
    "again": ("more", 1.0),
    "even more": ("more", 1.0),
    "more of that": ("more", 1.0),
    "keep going": ("more", 1.0),
    "a bit more": ("more", 0.5),
    "a little more": ("more", 0.5),
    "a little bit more": ("more", 0.5),
    "slightly more": ("more", 0.5),
    "a tad more": ("more", 0.5),
    "just a bit more": ("more", 0.5),
    "much more": ("more", 1.5),
    "a lot more": ("more", 1.5),
    "way more": ("more", 1.5),
    "less": ("less", 0.5),
    "too much": ("less", 0.5),
    "thats too much": ("less", 0.5),
    "that is too much": ("less", 0.5),
    "not so much": ("less", 0.5),
    "not that much": ("less", 0.5),
    "a bit less": ("less", 0.25),
    "a little less": ("less", 0.25),
    "slightly less": ("less", 0.25),
    "a bit too much": ("less", 0.25),
    "a little too much": ("less", 0.25),
    "slightly too much": ("less", 0.25),
    "much less": ("less", 0.75),
    "a lot less": ("less", 0.75),
    "way too much": ("less", 0.75),
    "far too much": ("less", 0.75),
}

_FILLERS = ("please", "ok", "okay", "hmm", "now", "yes", "go", "do it", "just")
_PUNCT = re.compile(r"[^a-z0-9? ]+")


def normalise(text: str) -> str:
    """Lower case, punctuation dropped (``that's`` -> ``thats``), spaces collapsed."""
    return " ".join(_PUNCT.sub(" ", text.lower().replace("'", "")).split())


def _strip_fillers(words: str) -> str:
    changed = True
    while changed and words:
        changed = False
        for filler in _FILLERS:
            for form in (f"{filler} ", f" {filler}"):
                if words.startswith(form) if form.endswith(" ") else words.endswith(form):
                    words = words[len(form) :] if form.endswith(" ") else words[: -len(form)]
                    changed = True
    return words.strip()


def command(text: str) -> str | None:
    """The session command ``text`` spells (``"undo"``, ...), or None."""
    words = normalise(text)
    words = words[3:] if words.startswith("no ") else words  # "no, undo that"
    for name, spellings in COMMANDS.items():
        if words in spellings or _strip_fillers(words) in spellings:
            return name
    return None


def adjustment(text: str) -> tuple[Kind, float] | None:
    """``(kind, fraction)`` when the whole of ``text`` is an adjustment phrase ("a bit more"), else None.

    Only the whole text counts: "a bit more to the left" is an instruction, not an adjustment. A
    leading "no" goes with backing off ("no, too much") but not with "more" or "less" alone: "no
    more" says stop, not go on.
    """
    words = normalise(text)
    if words.startswith("no "):
        found = _lookup(words[3:])
        return found if found is not None and found[0] == "less" and words[3:] != "less" else None
    return _lookup(words)


def _lookup(words: str) -> tuple[Kind, float] | None:
    return ADJUSTMENTS.get(words) or ADJUSTMENTS.get(_strip_fillers(words))


# -- scaling ----------------------------------------------------------------------------------------
def scaled(
    c: Mapping[str, Any], k: float, k_absolute: float, absolute_from: Mapping[str, Any] | None = None
) -> dict[str, Any] | None:
    """Constraint ``c`` at ``k`` times its effect; None when it has nothing to scale.

    Relative parts (``intensity`` of the direction words, a Cartesian or endpoint ``amount``, a speed
    ``factor`` as ``factor ** k``) are multiplied by ``k``: a relative command is repeated on the
    current result. Absolute parts (``min_distance`` and above/below ``clearance`` grow, ``max_distance``
    shrinks) are multiplied by ``k_absolute`` (by its inverse for ``max_distance``): they are targets,
    so "more" moves the target. ``absolute_from`` (the same constraint as the last "more" asked it)
    is where the absolute parts are taken from, so that "more" after "more" keeps moving the target.
    An end moved onto an object and a constant speed have nothing to scale.
    """
    out = {key: v for key, v in c.items() if key != CARRIED_KEY}
    ctype = out.get("type")
    last = out if absolute_from is None or absolute_from.get("type") != ctype else dict(absolute_from)
    if ctype in ("above", "below"):
        out["intensity"] = min(float(last.get("intensity", 1.0)) * k_absolute, 10.0)
        if last.get("clearance") is not None:
            out["clearance"] = float(last["clearance"]) * k_absolute
        return out
    if ctype == "endpoint" and out.get("target") is not None:
        return None
    if ctype == "profile" and out.get("kind") == "constant":
        return None
    out["intensity"] = min(float(out.get("intensity", 1.0)) * k, 10.0)
    if out.get("amount") is not None:
        out["amount"] = float(out["amount"]) * k
    if out.get("factor") is not None:
        out["factor"] = float(out["factor"]) ** k
    if last.get("min_distance") is not None:
        out["min_distance"] = float(last["min_distance"]) * k_absolute
    if last.get("max_distance") is not None:
        out["max_distance"] = float(last["max_distance"]) / k_absolute
    return out


# -- holds ------------------------------------------------------------------------------------------
def _distances(scene: Scene, target: str, positions: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(scene.object(target).primitive.signed_distance(positions), dtype=float)


def hold_from(
    c: Mapping[str, Any],
    turn: int,
    result: NDArray[np.float64],
    scene: Scene,
    *,
    nearest: Any,
    slack_m: float,
    start: NDArray[np.float64] | None = None,
) -> dict[str, Any] | None:
    """What a later turn must keep of constraint ``c`` met by ``result`` (turn ``turn``), or None.

    - ``distance`` closer: ``max_distance`` = the largest distance among the waypoints of ``result``
      nearest the target (``nearest``: the observer's :class:`~gelato.agents.ObserverConfig`, its
      stretch of ``nearest_length_m``, as the later turn's observer takes it on ``result``; a bare
      count: that many), plus ``slack_m``. With ``start`` (the path turn ``turn`` started from) and a
      config: no more than the mean ``c``'s own check from ``start`` accepts — the hold lets the mean
      rise to its bound, and over a 20 cm stretch the farthest waypoint sits well above the mean, so a
      bound past it would let a later turn keep the hold and still undo a small turn — and never below
      that farthest distance minus ``metric_tolerance_m`` (``result`` itself still meets it);
      farther: ``min_distance`` = the smallest distance of any waypoint, minus ``slack_m`` (never below
      the constraint's own metric);
    - ``above``/``below`` and an end ``at``/``next_to`` an object: the constraint itself (they are
      absolute already);
    - Cartesian shifts, speeds, profiles and ends moved by an amount: None. They are relative to the
      path they were applied to and have no absolute form; a later turn keeps them anyway unless it
      asks otherwise (its springs hold the current path, its speeds and ends are held unless it
      changes them), and the session's ``kept`` checks tell when it did not.

    A hold has intensity 0 (it pushes nothing) and carries ``carried_from: turn``.
    """
    ctype = c.get("type")
    hold: dict[str, Any] | None = None
    if ctype == "distance":
        d = _distances(scene, str(c["target"]), result[:, :3])
        if isinstance(nearest, int):
            nearest_d = np.sort(d)[: max(1, min(nearest, len(d)))]
        else:
            from gelato.agents.checks import nearest_stretch
            from gelato.trajectory.spacing import local_spacing

            nearest_d = d[nearest_stretch(d, local_spacing(result[:, :3]), nearest)]
        hold = {"type": "distance", "direction": c["direction"], "target": c["target"]}
        if c["direction"] == "closer":
            bound = float(nearest_d.max()) + slack_m
            if start is not None and not isinstance(nearest, int):
                from gelato.agents.observer import constraint_checks

                own = next(
                    k for k in constraint_checks(start, result, scene, [c], nearest) if k.kind == "distance"
                )
                floor = float(nearest_d.max()) - nearest.metric_tolerance_m
                bound = min(bound, max(own.before - own.threshold, floor))
            if c.get("max_distance") is not None:
                bound = min(bound, float(c["max_distance"]))
            hold["max_distance"] = bound
            if c.get("min_distance") is not None:
                hold["min_distance"] = float(c["min_distance"])
        else:
            bound = max(float(d.min()) - slack_m, 0.0)
            if c.get("min_distance") is not None:
                bound = max(bound, float(c["min_distance"]))
            hold["min_distance"] = bound
            if c.get("max_distance") is not None:
                hold["max_distance"] = max(float(c["max_distance"]), bound)
        hold["intensity"] = 0.0
    elif ctype in ("above", "below") or (ctype == "endpoint" and c.get("target") is not None):
        hold = {k: v for k, v in c.items() if k not in ("order", "importance", CARRIED_KEY)}
    if hold is None:
        return None
    hold[CARRIED_KEY] = turn
    hold["text"] = f"kept from turn {turn}" + (f": {c['text']}" if c.get("text") else "")
    return hold


def hold_words(c: Mapping[str, Any]) -> str:
    """A carried constraint in plain words: "keep turn 0: within 0.083 m of 'red bowl'"."""
    parts = []
    if c.get("type") == "distance":
        if c.get("max_distance") is not None:
            parts.append(f"within {float(c['max_distance']):.3g} m of {c['target']!r}")
        if c.get("min_distance") is not None:
            parts.append(f"at least {float(c['min_distance']):.3g} m from {c['target']!r}")
    elif c.get("type") in ("above", "below"):
        parts.append(f"{c['type']} {c['target']!r}")
    elif c.get("type") == "endpoint":
        parts.append(
            f"the {c.get('end')} {str(c.get('relation', 'at')).replace('_', ' ')} {c.get('target')!r}"
        )
    return f"keep turn {c.get(CARRIED_KEY)}: " + (" and ".join(parts) or str(c.get("type")))
