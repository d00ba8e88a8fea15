"""Whole-path edits: a clause about an end of the path or its speed profile -> endpoint / profile edits.

``shared/contracts.md``, "Edits of the path as a whole". A clause that names an end of the path
("the goal", "end", "start", "towards the end") or a speed profile ("constant", "gradually", "to a
stop", "0.2 m/s") is read here instead of as a local change:

- an end with a direction word moves that end: "move the goal 10 cm to the left" -> endpoint goal
  left 0.1; "end higher" -> goal up; "start further right" -> start right; "raise both ends";
- an end with an object moves the end onto or next to it: "end at the mug" -> goal at the mug,
  "finish next to the kettle" -> goal next to the kettle;
- speed over the whole path: "at a constant 0.2 m/s", "keep the speed constant", "keep a constant
  velocity of 0.2" (a bare number is m/s here) -> constant; "speed up towards the end", "gradually
  accelerate" -> accelerate; "slow down towards the end", "decelerate to a stop at the end" ->
  decelerate (``stop``); "start slowly", "slow down at the beginning" -> start_slow.

What these words cannot say is a :class:`NotAPathEdit` with the reason for ``unsupported``: a fast
start, a profile limited to an object, an end moved "closer to" an object (by how much?), a negated
edit. A clause with an end and no change ("At the end, ...") is a :class:`NeedsChange`: it says
where on the path the next change applies.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from gelato.language.clauses import Clause, Mention
from gelato.language.edit_words import SPEED_ADDING, SPEED_SUBTRACTING

__all__ = ["NeedsChange", "NotAPathEdit", "PathEdit", "edits_at_ends", "read_path_edits", "unused_amounts"]

#: an object phrase's cue -> the endpoint relation ("end at the mug", "finish next to the kettle").
RELATIONS: dict[str, str] = {
    **dict.fromkeys(["at", "on", "onto", "to", "in", "into", "on top of", "go to", "move to", "come to",
                     "head to", "head for", "reach", "over", "above", "right above", "right over", "atop",
                     "from", "inside", "inside of", "within"], "at"),
    **dict.fromkeys(["next to", "right next to", "beside", "by", "near", "nearby", "close to", "close by",
                     "close", "alongside", "by the side of", "in the vicinity of", "in the proximity of",
                     "around"], "next_to"),
}  # fmt: skip
_DIRECTION_OF = {"above": "up", "below": "down"}
_BESIDE = ("an end moves along a direction word or onto / next to an object, not to a side of it "
           "(say 'end next to the X' or 'move the goal 10 cm to the left')")  # fmt: skip
#: (end, speed direction) -> profile kind
_PROFILE_AT_END = {
    ("goal", "faster"): "accelerate",
    ("goal", "slower"): "decelerate",
    ("start", "slower"): "start_slow",
}
_PROFILE_DIRECTION = {
    "accelerate": "faster",
    "decelerate": "slower",
    "start_slow": "slower",
    "constant": None,
}


class NotAPathEdit(Exception):
    """The clause is about the whole path but no constraint type says it; ``reason`` is reported."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class NeedsChange(Exception):
    """The clause names an end of the path but no change ("At the end, ..."): a place for the next."""


@dataclass(frozen=True)
class PathEdit:
    """One endpoint or profile constraint read from a clause (its target still a mention)."""

    type: str  #: "endpoint" or "profile"
    direction: str | None
    fields: dict[str, Any] = field(default_factory=dict)
    intensity: float | None = None  #: the intensity word bound to its action, if any
    mention: Mention | None = None  #: the object an end moves onto / next to


def _expand(ends: Sequence[str]) -> list[str]:
    out: list[str] = []
    for end in ends:
        for e in ("start", "goal") if end == "both" else (end,):
            if e not in out:
                out.append(e)
    return out


def edits_at_ends(
    ctype: str, direction: str | None, amount: float | None, ends: Sequence[str]
) -> list[PathEdit]:
    """A global change already read, placed at ends of the path ("go faster, especially towards the
    end"): speed -> a profile, cartesian -> endpoint moves.

    Raises:
        NotAPathEdit: no whole-path type says it.
    """
    out = []
    for end in _expand(ends):
        if ctype == "speed" and (end, direction) in _PROFILE_AT_END:
            kind = _PROFILE_AT_END[(end, str(direction))]
            out.append(PathEdit("profile", _PROFILE_DIRECTION[kind], {"kind": kind}))
        elif ctype == "cartesian":
            fields: dict[str, Any] = {"end": end} | ({"amount": amount} if amount else {})
            out.append(PathEdit("endpoint", direction, fields))
        else:
            raise NotAPathEdit(f"no whole-path edit makes a {ctype} change at the {end}")
    return out


#: words after a speed in m/s that make it a change of the speed ("go 5 cm/s faster")
_COMPARATIVES = frozenset(["faster", "slower", "quicker", "more", "less", "extra"])


def _speed_delta(before: str, after: str) -> bool:
    """Is a speed in m/s, with the words around it, a change of the speed ("by 5 cm/s", "add 5 cm/s",
    "go 5 cm/s faster") rather than a speed to keep ("at 5 cm/s", "speed up to 0.5 m/s")?"""
    return before == "by" or before in SPEED_ADDING or before in SPEED_SUBTRACTING or after in _COMPARATIVES


def _profiles(clause: Clause, ends: Sequence[str], objects: Sequence[Mention]) -> list[PathEdit]:
    speed = [(i, a) for i, a in enumerate(clause.actions) if a.type == "speed"]
    direction = speed[0][1].direction if speed else None
    intensity = clause.action_intensity[speed[0][0]] if speed else None
    speeds = [a.value for a, *_ in clause.amounts if a.kind == "speed"]
    bare = [a.value for a, *_ in clause.amounts if a.kind == "bare"]
    if any(a.kind == "speed" and _speed_delta(before, after) for a, _, before, after in clause.amounts):
        raise NotAPathEdit("a speed changed by an amount in m/s has no field (say 'at 0.2 m/s' or 'by 30%')")
    if objects and not clause.halt:
        raise NotAPathEdit(
            "a speed profile runs over the whole path; it cannot be limited to an object "
            "(say 'slow down near the X' for a local change)"
        )
    if objects:
        raise NotAPathEdit("the path can only come to a stop at its goal (speeds stay positive elsewhere)")
    kinds: list[str] = []
    # "speed up to 0.5 m/s": a speed in m/s over the whole path is a constant one
    constant = speeds or (bare and not speed)
    if "constant" in clause.profile or (constant and not ends and not clause.halt):
        kinds = ["constant"]
    elif "accelerate" in clause.profile:
        kinds = ["accelerate"]
    elif "decelerate" in clause.profile or clause.halt:
        if "start" in ends and "goal" not in ends:
            raise NotAPathEdit("the path can only come to a stop at its goal, not at its start")
        kinds = ["decelerate"]
    elif ends and direction is not None:
        for end in ends:
            kind = _PROFILE_AT_END.get((end, direction))
            if kind is None:
                raise NotAPathEdit(f"no speed profile goes {direction} at the {end} (supported: start "
                                   "slowly, speed up or slow down towards the end, constant)")  # fmt: skip
            kinds.append(kind)
    elif "gradual" in clause.profile and direction is not None:
        kinds = ["accelerate" if direction == "faster" else "decelerate"]
    else:
        raise NotAPathEdit("says how the speed changes along the path, but not which way")
    if ends and kinds in (["constant"], ["accelerate"]) and set(ends) == {"start"}:
        raise NotAPathEdit(f"a {kinds[0]} speed only at the start has no speed profile")
    edits = []
    for kind in kinds:
        fields: dict[str, Any] = {"kind": kind}
        if kind == "constant":
            if len(set(speeds)) > 1:  # "a constant speed of 0.2 m/s and a constant speed of 0.3 m/s"
                raise NotAPathEdit("two different constant speeds; say which one is meant")
            value = (
                speeds[0] if speeds else (bare[0] if bare and (clause.speed_word or clause.profile) else None)
            )
            if value is not None and value > 0:
                fields["speed"] = value
        if kind == "decelerate" and clause.halt:
            fields["stop"] = True
        edits.append(PathEdit("profile", _PROFILE_DIRECTION[kind], fields, intensity))
    return edits


def _moves(clause: Clause, ends: Sequence[str]) -> list[PathEdit]:
    """An end moved along direction words: "move the goal 10 cm to the left", "end higher"."""
    lengths = [a.value for a, *_ in clause.amounts if a.kind in ("length", "bare") and a.value > 0]
    edits = []
    for i, action in enumerate(clause.actions):
        direction = _DIRECTION_OF.get(action.type, action.direction)
        if action.type not in ("cartesian", "above", "below") or direction is None:
            continue
        if action.type != "cartesian" and clause.own_mention(i) is not None:
            continue  # "end above the mug": onto the mug, not a direction
        for end in ends:
            fields: dict[str, Any] = {"end": end}
            if lengths:
                fields["amount"] = lengths[0]
            edits.append(PathEdit("endpoint", direction, fields, clause.action_intensity[i]))
    return edits


def _onto(clause: Clause, ends: Sequence[str], objects: Sequence[Mention]) -> list[PathEdit]:
    """An end moved onto / next to an object: "end at the mug", "finish next to the kettle"."""
    others = [a for a in clause.actions if a.kind != "weak" or a.type not in ("distance", "above")]
    if others or len(objects) != 1:
        what = "one object" if not others else "'at' or 'next to' an object"
        raise NotAPathEdit(f"an end of the path moves only by direction words or {what} "
                           "(say 'end at the X' or 'end next to the X')")  # fmt: skip
    relation = RELATIONS.get(objects[0].cue)
    if relation is None:
        raise NotAPathEdit(f"an end of the path moves 'at' or 'next to' an object, not '{objects[0].cue}' it")
    return [PathEdit("endpoint", None, {"end": end, "relation": relation}, None, objects[0]) for end in ends]


def read_path_edits(clause: Clause) -> list[PathEdit]:
    """The whole-path edits a clause asks for ([] when it is an ordinary, local change).

    Raises:
        NotAPathEdit: the clause is about the whole path in a way no constraint type expresses.
        NeedsChange: the clause names an end of the path and nothing else.
    """
    ends = _expand(clause.ends)
    # a bare phrase opening a clause ("have the path begin ...") names an object only if it grounds,
    # which the discourse checks; here only phrases in an object slot count
    objects = [m for m in clause.mentions if not (m.soft or m.vague) and (m.anchored or m.definite)]
    speeds = any(a.kind == "speed" for a, *_ in clause.amounts)
    # "the speed should be 0.3", "at a speed of 0.2": a bare number is m/s when only speed is named
    speeds |= clause.speed_word and not clause.actions and any(a.kind == "bare" for a, *_ in clause.amounts)
    speedish = bool(
        clause.profile or clause.halt or (ends and any(a.type == "speed" for a in clause.actions))
    )
    if speeds and not objects:
        speedish = True
    if not (speedish or ends):
        return []
    if clause.inverted:
        raise NotAPathEdit("a negated edit of the whole path says what not to do, not what to do")
    edits: list[PathEdit] = []
    if speedish:
        edits += _profiles(clause, ends, objects)
    moves = _moves(clause, ends) if ends else []
    if moves and objects:
        raise NotAPathEdit(_BESIDE)
    if moves:
        edits += moves
    elif ends and not speedish:
        if not objects and all(
            a.type == "distance" and (a.kind == "weak" or clause.own_mention(i) is None)
            for i, a in enumerate(clause.actions)
        ):
            raise NeedsChange()  # "the end", "towards the end", "when approaching the goal"
        edits += _onto(clause, ends, objects)
    return edits


def unused_amounts(clause: Clause, edits: Sequence[PathEdit]) -> list[str]:
    """Reasons for the amounts of a clause that none of its whole-path edits took ("speed up by 20 %
    towards the end": a profile has no factor), so nothing said is dropped silently."""
    taken = [v for e in edits for k, v in e.fields.items() if k in ("amount", "speed")]
    kinds = ", ".join(dict.fromkeys(str(e.fields.get("kind") or e.type) for e in edits))
    notes = []
    for amount, *_ in clause.amounts:
        if any(abs(amount.value - v) < 1e-12 for v in taken):
            continue
        unit = {"length": " m", "speed": " m/s", "percent": "", "bare": ""}.get(amount.kind, "")
        value = f"{100 * amount.value:g} %" if amount.kind == "percent" else f"{amount.value:g}{unit}"
        notes.append(f"{value} has no field in this whole-path edit; kept as plain '{kinds}'")
    return notes
