"""The edits of issue #21 (docs/edits.md) from one clause, or from a change and its condition.

A clause is read here before the rest of the grammar sees it (as :mod:`gelato.language.path_edits`
reads the ends of the path):

- **stop** — a stop word with an object: "stop 10 cm before the mug", "come to a halt near the flour
  bag", "don't go past the teddy bear", "don't go any further once you're close to the X" (with "at the
  end" it is a decelerate profile instead; "stop there" after a condition stops at the condition's object);
- **not_over** — a negated "over / above" with an object ("do not fly over the X", "avoid crossing
  over the X", "stay out of the space above the X", "go around the X instead of over it"), or one refused
  otherwise: after a contrast ("steer around the X rather than flying over it") or as the space over the
  object kept out of ("stay out of the region over the X", "the area directly above the X is off limits");
- **bound** — a limit of the workspace with no object: "never go higher than 1.25 m", "stay below
  96 cm", "never exceed a height of 1.3 m", "keep the height between 1.0 and 1.3 m" (two), "x
  positive", "keep y between -0.3 and 0.3", "stay in the first quadrant" (two);
- **pattern** — "zigzag with 3 cm amplitude", "move in a sinusoidal pattern with 3 cm amplitude over 4
  periods", "weave left and right by 2 cm"; never limited to an object or a part of the path;
- **turn_speed / smooth_corners** — a speed change in the turns ("slow down in the sharp turns", "at
  every corner sharper than 90°, go 30 % slower"), or corners made round ("round the corners");
- **climb** — a speed change on rising / falling parts ("go slower uphill", "whenever you move
  upwards go 0.1 m/s faster");
- **section** — a speed change after / until passing an object ("keep 0.1 m/s after passing the red
  bowl", "move slowly until you have passed the mug", "before passing the X, move at 5 cm/s", "when you
  are past the X, slow down");
- **extend** — going on after the goal ("go 15 cm to the left after reaching the goal", "overshoot the
  goal by 30 cm", "continue 20 cm further");
- **profile** ``trapezoidal`` and ``constant_acceleration`` ("use a trapezoidal velocity profile",
  "accelerate at a constant 0.3 m/s²": an acceleration, never a constant speed).

A clause that only says *when* or *where* ("when descending", "where the path turns by more than 45
degrees", "once past the kettle", "after reaching the goal", "if you come within 5 cm of the vase") is
a :class:`Condition` for the change of the clause next to it (:func:`combine`; the discourse pairs
them, :mod:`gelato.language.discourse_edits`). What these words cannot say is a :class:`NotAnEdit`
with the reason, never a silent change; a value no record takes (an angle of 400°, a negative
amplitude) is a :class:`~gelato.errors.ConstraintError`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from gelato.errors import ConstraintError
from gelato.language.action_words import SPEED_SUBJECT
from gelato.language.amounts import NUMBER_WORDS, RELATIVE_AFTER, Amount
from gelato.language.clauses import Clause, Item, Mention
from gelato.language.drafts import _BEYOND
from gelato.language.edit_words import (
    CONTINUE,
    PASSING,
    SIGNS,
    SMOOTHING_WITH_TURNS,
    SPEED_ADDING,
    SPEED_SUBTRACTING,
    UNIFORMLY,
)
from gelato.language.function_words import MOVERS
from gelato.language.lexicon import Action

__all__ = [
    "Condition",
    "Edit",
    "NotAnEdit",
    "Reading",
    "SpeedChange",
    "combine",
    "condition_of",
    "going_on_words",
    "leading_slope",
    "passed",
    "read_edits",
    "speed_change",
    "speed_where",
    "whole_path_only",
]

#: marks that state something (an unused one is reported, never dropped); axes are neutral words
STRONG_MARKS = ("stop", "turn", "smoothing", "slope", "pattern", "lateral", "not_over", "quadrant", "limit")
#: "over"-like words: negated with an object they are "never over it" (not_over)
_OVER = frozenset(["over", "above", "on top of", "atop", "right above", "right over", "directly above",
                   "over the top of", "across the top of",
                   "directly over"])  # fmt: skip
#: locatives that compare a coordinate with a number ("higher than 1.25 m", "stay below 96 cm")
_ABOVE_WORDS = frozenset(["above", "over", "higher than", "atop", "on top of", "exceed", "exceeds"])
_BELOW_WORDS = frozenset(["below", "under", "beneath", "underneath", "lower than"])
_OPPOSITE = {"left": "right", "right": "left", "front": "back", "back": "front", "up": "down", "down": "up"}
#: a number after one of these is a change, not a limit ("above by 0.2")
_CHANGE_BEFORE = frozenset(["by"])
#: verbs of arriving: with a time word they belong to the condition ("until you reach the laptop")
_ARRIVING = frozenset(["reach", "go to", "come to", "get to", "getting to", "move to", "head to",
                       "make your way to", "approach", "approaching", "near", "close to", "close",
                       "nearby", "next to", "close by", "toward", "towards", "hit", "hits", "arrive at",
                       "arrives at", "arrived at", "make it to", "gets to", "reaches"])  # fmt: skip
#: vague amounts: "by a few centimetres" says no number
_VAGUE = (("a", "few", "centimetres"), ("a", "few", "centimeters"), ("a", "few", "cm"), ("a", "few", "mm"),
          ("a", "few", "millimetres"), ("a", "few", "millimeters"), ("a", "little", "bit"), ("a", "bit"),
          ("a", "little"), ("some", "distance"), ("a", "short", "distance"), ("a", "few", "inches"),
          ("a", "couple", "of", "centimetres"), ("a", "couple", "of", "centimeters"), ("a", "little", "more"),
          ("a", "bit", "more"), ("some", "more"))  # fmt: skip
_ACCELERATING = frozenset(["accelerate", "accelerating", "accelerates", "speed up", "speeding up",
                           "speeds up",
                           "pick up speed", "picking up speed", "increase the speed", "increase speed",
                           "increasing speed", "increasing the speed", "gain speed",
                           "build up speed", *SPEED_SUBJECT["faster"]])  # fmt: skip
_DECELERATING = frozenset(["decelerate", "decelerating", "decelerates", "slow down", "slowing down",
                           "slows down",
                           "brake", "braking", "reduce the speed", "reduce speed", "decrease the speed",
                           "decrease speed", "decreasing speed", "reducing speed", "lose speed",
                           *SPEED_SUBJECT["slower"]])  # fmt: skip


class NotAnEdit(Exception):
    """The clause asks for an edit of issue #21 in a way no record says; ``reason`` is reported."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


@dataclass(frozen=True)
class Condition:
    """When or where on the path a change applies, as a clause says it.

    ``kind``: ``beyond`` (after the goal), ``object`` (``event`` ``after`` / ``until`` passing the
    object, or None: when near it, ``within`` metres), ``slope`` (``rising`` / ``falling``) or ``turns``
    (sharper than ``angle`` degrees).
    """

    kind: str
    event: str | None = None
    mention: Mention | None = None
    within: float | None = None
    slope: str | None = None
    angle: float | None = None


@dataclass
class Edit:
    """One record read from a clause (its target still a mention)."""

    type: str
    direction: str | None
    fields: dict[str, Any] = field(default_factory=dict)
    intensity: float | None = None
    mention: Mention | None = None


@dataclass
class Reading:
    """What a clause (or a change with its condition) gives: records, and notes for ``unsupported``."""

    edits: list[Edit]
    notes: list[str] = field(default_factory=list)
    rest: list[int] = field(default_factory=list)  #: actions left to the ordinary grammar ("go left")


@dataclass(frozen=True)
class SpeedChange:
    """A speed change as a clause states it: a direction, a factor, a speed (m/s) or a delta (m/s)."""

    direction: str | None
    factor: float | None = None
    speed: float | None = None
    delta: float | None = None
    intensity: float | None = None
    index: int | None = None  #: the action it comes from


# -- small readers -----------------------------------------------------------------------------------


def _objects(clause: Clause) -> list[Mention]:
    """Mentions that name objects: in an object slot or definite, not "with the gripper", not the path,
    not a verb after a time word ("after *reaching* the goal")."""
    return [
        m for m in clause.mentions
        if not (m.soft or m.vague) and (m.anchored or m.definite or m.anaphor) and not _verb_phrase(m)
    ]  # fmt: skip


#: a rate said with its adjective ("at a fixed rate", "at a steady pace"): how a change goes, no object
_RATE_NOUNS = frozenset(["rate", "pace"])
_RATE_ADJECTIVES = frozenset(["fixed", "constant", "steady", "even", "uniform", "same", "regular"])


def _verb_phrase(m: Mention) -> bool:
    if not m.names and len(m.phrase) == 2 and m.phrase[0] in _RATE_ADJECTIVES and m.phrase[1] in _RATE_NOUNS:
        return True
    if m.anaphor:
        return m.word in ("the same", "same")  # "at the same rate"
    return not m.names and all(w.endswith("ing") or w in PASSING for w in m.phrase)


def _there(m: Mention) -> bool:
    """ "there", "here": the place a condition names, when a clause has one."""
    return bool(m.anaphor) and m.word in ("there", "here", "right there")


#: pronouns that refer back to the turns or slopes a condition just named ("the tight corners: take *them*
#: slowly", "the descents, go down *them* faster")
_BACK_TO_PARTS = frozenset(["them", "those", "these", "they", "it", "that", "there", "here", "right there"])


def _of_the_part(m: Mention) -> bool:
    """A pronoun that, after a condition of turns or slopes, is those parts of the path (no object)."""
    return bool(m.anaphor) and m.word in _BACK_TO_PARTS


def _negated(clause: Clause) -> bool:
    return clause.negations % 2 == 1


def _has(words: Sequence[str], phrase: Sequence[str]) -> bool:
    first = phrase[0]
    if first not in words:
        return False
    n = len(phrase)
    return any(w == first and tuple(words[i : i + n]) == tuple(phrase) for i, w in enumerate(words))


_PASSING_PHRASES = tuple(tuple(p.split()) for p in PASSING if " " in p)
_UNIFORMLY_PHRASES = tuple(tuple(p.split()) for p in UNIFORMLY if " " in p)


def _has_any(words: Sequence[str], phrases: Sequence[Sequence[str]]) -> bool:
    return any(_has(words, p) for p in phrases)


def _lengths(clause: Clause) -> list[tuple[Amount, str | None, str, str]]:
    return [a for a in clause.amounts if a[0].kind in ("length", "bare")]


_CONTINUE_BY_FIRST: dict[str, list[tuple[str, ...]]] = {}
for _phrase in CONTINUE:
    _CONTINUE_BY_FIRST.setdefault(_phrase[0], []).append(_phrase)


def going_on_words(words: Sequence[str], verbs: bool = False) -> bool:
    """Do the words say to go on ("carry on", "keep going", "continue"; not "go further" with ``verbs``)?"""
    for first in _CONTINUE_BY_FIRST.keys() & set(words):
        for phrase in _CONTINUE_BY_FIRST[first]:
            if (not verbs or phrase[-1] not in ("further", "farther")) and _has(words, phrase):
                return True
    return False


def _positive(value: float, what: str, clause: Clause) -> float:
    if value <= 0:
        raise ConstraintError(f"{what} must be above zero, got {value:g} m in {_quoted(clause)}")
    return value


def _quoted(clause: Clause) -> str:
    return "'" + " ".join(clause.words) + "'"


def _angle(clause: Clause) -> float | None:
    """Degrees a turn must exceed: "more than 45 degrees", "sharper than 90°" (a bare number after
    "than" in a clause about turns), or None. An angle outside (0, 180) is a ConstraintError."""
    value = None
    for amount, _, before, _ in clause.amounts:
        if amount.kind == "angle" or (amount.kind == "bare" and before == "than"):
            value = amount.value
            break
    if value is not None and not 0.0 < value < 180.0:
        raise ConstraintError(
            f"a turning angle is between 0 and 180 degrees, got {value:g} in {_quoted(clause)}"
        )
    return value


def speed_change(clause: Clause) -> SpeedChange | None:
    """The speed change a clause states ("go 20 % faster", "keep 0.1 m/s", "go 0.1 m/s faster",
    "slow to half speed"), or None."""
    speed = [(i, a) for i, a in enumerate(clause.actions) if a.type == "speed"]
    amounts = [a for a in clause.amounts if a[0].kind in ("speed", "percent", "factor", "half")]
    if not speed and not any(a[0].kind == "speed" for a in amounts):
        return None
    index, action = speed[0] if speed else (None, None)
    direction = action.direction if action is not None else None
    if direction is not None and clause.inverted:
        direction = "faster" if direction == "slower" else "slower"
    factor = action.factor if action is not None and not clause.inverted else None
    absolute = delta = None
    for amount, _, before, after in amounts:
        kind, value = amount.kind, amount.value
        if value <= 0:
            raise ConstraintError(f"a speed or a speed factor must be above zero, got {value:g} in "
                                  f"{_quoted(clause)}")  # fmt: skip
        if kind == "speed" and direction is None and (before in SPEED_ADDING or before in SPEED_SUBTRACTING):
            direction, delta = ("faster" if before in SPEED_ADDING else "slower"), value  # "add 5 cm/s"
        elif kind == "speed":
            if direction is not None and (
                before in _CHANGE_BEFORE or after in ("faster", "slower", "quicker", "more", "less")
            ):
                delta = value
            else:
                absolute = value
        elif direction is None:
            continue
        elif kind == "percent":
            whole = after not in RELATIVE_AFTER and (
                before in ("to", "at") or after in ("speed", "pace", "of", "the")
            )
            factor = value if whole else (1 - value if direction == "slower" else 1 + value)
        elif kind == "factor":
            factor = 1.0 / value if direction == "slower" and value > 1 else value
        elif kind == "half":
            factor = 0.5 if direction == "slower" else 1.5
    if factor is not None:
        if factor <= 0:
            raise ConstraintError(f"a speed factor must be above zero, got {factor:g} in {_quoted(clause)}")
        factor = round(factor, 6)
        if factor == 1.0:
            factor = None
        else:
            direction = "faster" if factor > 1 else "slower"
    intensity = clause.action_intensity[index] if index is not None else None
    return SpeedChange(direction, factor, absolute, delta, intensity, index)


def _other_actions(clause: Clause, change: SpeedChange | None, cond: Condition | None) -> list[int]:
    """Actions of the clause that are neither its speed change nor part of its condition."""
    out = []
    for i, (a, phrase) in enumerate(zip(clause.actions, clause.action_phrases, strict=True)):
        if a.type == "speed":
            continue
        if (
            cond is not None
            and cond.kind in ("object", "beyond")
            and (phrase in _ARRIVING or a.kind == "weak" or (cond.event == "after" and phrase in _PASSED))
        ):
            continue  # "until you reach the laptop", "once you come close to the basket", "once clear of it"
        if (
            cond is not None
            and cond.kind == "object"
            and cond.within is not None
            and a.type == "distance"
            and phrase == ""
        ):
            continue  # "once you are within 5 cm of the glass": the condition's distance, no change
        if (
            cond is not None
            and cond.kind == "slope"
            and a.type in ("cartesian", "above", "below")
            and (a.direction in ("up", "down", None))
        ):
            continue  # "whenever you move upwards"
        out.append(i)
    return out


def _passing(clause: Clause) -> bool:
    words = clause.words
    return any(w in PASSING for w in words) or _has_any(words, _PASSING_PHRASES)


#: words of arriving at the end of the path ("when you reach the end", "once you get to the goal")
_ARRIVAL_WORDS = frozenset(["reach", "reaching", "reached", "reaches", "arrive", "arriving", "arrived",
                            "arrives", "get", "getting", "got", "at", "hit", "hitting", "finish", "finishing",
                            "finished", "end"])  # fmt: skip


def _arrives(clause: Clause) -> bool:
    return any(w in _ARRIVAL_WORDS for w in clause.words) or any(
        p in ("reach", "go to", "come to", "get to", "getting to") for p in clause.action_phrases
    )


def _beyond_goal(clause: Clause) -> bool:
    """ "after reaching the goal", "once at the goal", "past the goal", "overshoot", "extend the path"."""
    if clause.unsupported == _BEYOND:
        return clause.unsupported_phrase not in ("before the start", "before starting", "prepend")
    ends = set(clause.ends)
    if "goal" not in ends and "both" not in ends:
        return _arrived_alone(clause)
    if clause.time == "after":
        return True
    if _ADDING.intersection(clause.words) and _lengths(clause) and _AT_THE_END.intersection(clause.words):
        return True  # "add 10 cm to the end of the path", "tack an extra 10 cm onto the end"
    if clause.connective in ("when", "whenever", "once", "every time") and _arrives(clause):
        return True
    words = clause.words
    return any(w in _OVERSHOOT for w in words)


#: verbs of adding a length to an end ("*add* 10 cm to the end", "*tack* 12 cm onto the end")
_ADDING = frozenset(["add", "adding", "tack", "tack on", "append", "attach", "stick", "put", "bolt"])
_AT_THE_END = frozenset(["to", "at", "onto", "on"])
#: words of going beyond a named end ("overrun the end point by 25 mm", "past the goal")
_OVERSHOOT = frozenset(["past", "beyond", "overshoot", "overshoots", "overshooting", "overrun", "overruns",
                        "overrunning", "overtravel"])  # fmt: skip


def _arrived_alone(clause: Clause) -> bool:
    """ "after arriving", "once you have arrived", "having arrived": arriving with no place named is
    arriving at the goal (a verb of arriving and nothing else)."""
    if clause.time != "after" and clause.connective not in ("when", "whenever", "once"):
        return False
    if _objects(clause) or clause.actions or clause.amounts or clause.profile or clause.halt:
        return False
    words = [w for w in clause.words if w not in ("after", "once", "when", "whenever", "having", "you",
                                                   "have", "you've", "it", "has", "the", "robot", "arm",
                                                   "gripper", "is", "are", "finally", "there")]  # fmt: skip
    return bool(words) and all(w in _ARRIVED for w in words)


#: verbs of arriving that need no place ("after arriving")
_ARRIVED = frozenset(["arrive", "arriving", "arrived", "arrives", "finish", "finishing", "finished",
                      "done", "there"])  # fmt: skip


def condition_of(clause: Clause) -> Condition | None:
    """When / where the clause says a change applies, or None (see :class:`Condition`)."""
    slopes = clause.marked("slope")
    if slopes:
        return Condition("slope", slope=str(slopes[0].value))
    if clause.marked("turn") or any(i.text in SMOOTHING_WITH_TURNS for i in clause.marked("smoothing")):
        return Condition("turns", angle=_angle(clause))
    if _beyond_goal(clause):
        return Condition("beyond")
    objects = _objects(clause)
    if objects:
        event: str | None = None
        if clause.time == "after" or _from_on(clause, objects[0]) or passed(clause, objects[0]):
            event = "after"
        elif clause.time == "until" or (clause.time == "before" and _passing(clause)):
            event = "until"
        elif not (clause.subordinate or clause.time):
            return None  # "slow down near the mug": a place, not a condition
        within = None
        for amount, bound, _, _ in _lengths(clause):
            if bound != "min" and amount.value > 0:
                within = amount.value
                break
        return Condition("object", event, objects[0], within)
    vertical = [a for a in clause.actions if a.type == "cartesian" and a.direction in ("up", "down")]
    if clause.subordinate and vertical and not _lengths(clause):
        return Condition("slope", slope="rising" if vertical[0].direction == "up" else "falling")
    return None


def leading_slope(clause: Clause) -> Condition | None:
    """ "going down, ...", "moving upwards, ...", "lifting, ...": a participle of moving up or down and
    nothing else, opening its sentence before a change, says when the change applies (as "when going
    down"); the discourse asks only of a clause that opens its sentence (after a change, "go left, going
    down" is a second move)."""
    if clause.connective or clause.participle or not clause.words or not clause.words[0].endswith("ing"):
        return None
    if clause.mentions or clause.amounts or clause.marks or clause.ends or clause.negations or clause.time:
        return None
    vertical = {
        a.direction for a in clause.actions if a.type == "cartesian" and a.direction in ("up", "down")
    }
    if len(vertical) != 1 or len(clause.actions) != len(vertical):
        return None
    return Condition("slope", slope="rising" if vertical == {"up"} else "falling")


#: cues of an object already passed ("when you are *past* the mug", "once you have *cleared* it")
_PASSED = frozenset(["past", "passed", "gone past", "went past", "got past", "moved past", "driven past",
                     "cleared", "beyond", "gone by", "went by", "left behind", "clear of",
                     "well clear of"])  # fmt: skip


#: the robot having an object behind it ("once the sofa is *behind the gripper*"): passed
_BEHIND_THE_ROBOT = tuple(("behind", *who.split()) for who in ("us", "me", "it", *MOVERS))
#: verbs of staying ("while *staying* clear of the X"): keeping away, not passing
_STAYING = frozenset(["stay", "staying", "stays", "keep", "keeping", "keeps", "remain", "remaining",
                      "remains"])  # fmt: skip


def passed(clause: Clause, mention: Mention) -> bool:
    """ "when you are past the white mug", "if you have passed the kettle": after passing it (but "when
    passing the kettle" is near it; "once the kettle is behind you" is after it)."""
    behind = any(_has(clause.words[mention.end :], who) for who in _BEHIND_THE_ROBOT)
    fronted = mention.cue in _PASSED and clause.words[:1] == [mention.cue]  # "past the vase, speed up"
    if mention.cue in ("clear of", "well clear of") and _STAYING.intersection(clause.words):
        return False  # "while staying clear of the X": keeping away (a change), not having passed it
    return (clause.subordinate and (mention.cue in _PASSED or behind)) or (fronted and not clause.actions)


def _from_on(clause: Clause, mention: Mention) -> bool:
    """ "from the vase on", "from the kettle onwards": after passing it."""
    if mention.cue != "from":
        return False
    after = clause.words[mention.end : mention.end + 1]
    last = clause.words[mention.end - 1 : mention.end] if mention.end > mention.start + 1 else []
    # "onwards" may end the noun phrase itself ("from the kettle onwards")
    return any(w in ("on", "onwards", "onward") for w in (*after, *last))


#: verbs of leaving something as it is ("keep the corners", "preserve the bends"): no condition of a change
_KEEPING = frozenset(["keep", "keeping", "preserve", "preserving", "retain", "retaining", "spare",
                      "sparing"])  # fmt: skip


def condition_only(clause: Clause, cond: Condition) -> bool:
    """Does the clause say nothing but its condition ("when descending", "after reaching the goal")?"""
    if speed_change(clause) is not None or clause.marked("stop", "pattern", "not_over", "limit", "quadrant"):
        return False
    if clause.marked("smoothing") and cond.kind != "turns":
        return False
    if clause.profile or clause.halt or clause.unsupported not in (None, _BEYOND):
        return False
    if _KEEPING.intersection(clause.words):
        return False  # "(smooth the path,) keep the corners": what to leave as it is, not where
    if cond.kind == "turns" and clause.content:
        return False  # "give the corners a radius": a word no table knows says more than where
    if (
        cond.kind == "beyond"
        and clause.unsupported == _BEYOND
        and clause.unsupported_phrase in ("overshoot", "extend", "extend the path", "extension", "append")
    ):
        return False  # "overshoot the goal by 30 cm" is the extension itself
    if cond.kind == "beyond" and going_on_words(clause.words):
        return False
    if _other_actions(clause, None, cond):
        return False
    return not (cond.kind != "object" and _lengths(clause) and cond.kind != "turns")


# -- the records -----------------------------------------------------------------------------------------


#: words that say the path ends before its goal ("finish early", "end the motion prematurely")
_EARLY = frozenset(["early", "earlier", "sooner", "prematurely", "short", "already", "immediately"])


def _ends_only(clause: Clause) -> bool:
    """ "end the motion", "finish the path", "finish early": the goal as a verb, and nothing else."""
    return (
        set(clause.ends) == {"goal"}
        and not (clause.actions or clause.amounts or clause.profile or clause.halt or clause.time)
        and not _objects(clause)
        and all(w in _EARLY for w in clause.content)
    )


#: "don't go any further than the vase": with an object and no number, a stop there
_NO_FURTHER = frozenset(["further than", "farther than", "past", "beyond"])


def _no_further(clause: Clause) -> bool:
    if _lengths(clause) or not _objects(clause):
        return False
    words = clause.words
    bounded = [it.text for it in clause.items if it.category in ("bound", "cue", "time")]
    if any(t in ("no further than", "no farther than") for t in bounded):
        return True
    return (
        _negated(clause)
        and any(t in _NO_FURTHER for t in bounded)
        and not clause.actions
        and ("go" in words or "move" in words or "get" in words or "travel" in words)
    )


#: "(not) any further": going on, said as a distance word with no object of its own
_FURTHER_WORDS = frozenset(["further", "farther", "any further", "any farther"])


def _no_going_on(clause: Clause) -> bool:
    """ "don't go any further (once you're close to the X)", "do not move farther": a negated going on
    with no length and no object of its own (an object follows a time word, if any) — a stop."""
    if not _negated(clause) or _lengths(clause) or clause.ends or clause.profile:
        return False
    further = [
        a for a, p in zip(clause.actions, clause.action_phrases, strict=True)
        if a.type == "distance" and a.direction == "farther" and (p in _FURTHER_WORDS or p == "")
    ]  # fmt: skip
    others = [
        a for a in clause.actions if a not in further and not (a.type == "distance" and a.kind == "weak")
    ]
    if not further or others:
        return False  # "don't go further left": a move; "once you're close to": the time's place
    times = [it.start for it in clause.items if it.category == "time"] + ([0] if clause.subordinate else [])
    return all(times and m.start > min(times) for m in _objects(clause))


def _stop(clause: Clause, cond: Condition | None, own: Condition | None = None) -> Reading | None:
    stops = clause.marked("stop")
    halted = clause.halt and (_objects(clause) or (cond is not None and cond.kind == "object"))
    if not stops and not halted and not _no_further(clause) and not _no_going_on(clause):
        return None
    if clause.duration:
        return None  # "stop for two seconds": a pause, reported as a duration
    for item in stops:  # "stop accelerating near the vase": the speed stops changing, no stop
        k = clause.items.index(item) + 1
        nxt = clause.items[k] if k < len(clause.items) else None
        if nxt is not None and (
            nxt.category == "profile"
            or (nxt.category == "action" and isinstance(nxt.value, Action) and nxt.value.type == "speed")
        ):
            raise NotAnEdit(f"'{item.text} {nxt.text}' says a change should end; no record says that")
    objects = _objects(clause)
    if cond is not None and cond.kind == "object" and all(_there(m) for m in objects):
        # "if you get within 4 cm of the glass, stop (right) there": the condition's object
        objects = [cond.mention] if cond.mention is not None else objects
    if not objects:
        if set(clause.ends) & {"goal", "both"}:
            return None  # "stop at the end": a decelerate profile to a stop
        raise NotAnEdit(
            "says to stop but not where (say 'stop when you get near the X'; 'stop at the end' slows "
            "down to a stop at the goal)"
        )
    fields: dict[str, Any] = {}
    for amount, bound, _, _ in _lengths(clause):
        if bound != "min":
            fields["within"] = _positive(amount.value, "the distance to stop at", clause)
            break
    if "within" not in fields and cond is not None and cond.within is not None:
        fields["within"] = cond.within
    notes = _speed_notes(clause, "a stop")
    return Reading([Edit("stop", None, fields, clause.intensity, objects[0])], notes)


#: verbs of the path ending (as the goal's words: "end", "finish", "terminate")
_END_VERBS = frozenset(["end", "ends", "finish", "finishes", "terminate", "terminates", "cease", "ceases",
                        "conclude", "concludes"])  # fmt: skip
#: words of coming near (or to) an object after a time word ("once the gripper is near the vise")
_NEAR_WORDS = frozenset(["near", "nears", "nearing", "close", "close to", "closer", "next to", "approach",
                         "approaches", "approaching", "within", "reach", "reaches", "reaching",
                         "gets near", "comes near", "get near", "come near"])  # fmt: skip


#: the distance words of a length from an object ("5 cm from the X", "5 cm away from the X")
_AT_DISTANCE = frozenset(["", "away", "away from", "short of"])


def _ending_near(clause: Clause) -> Reading | None:
    """ "the motion should end once the gripper is near the vise", "finish when you come close to the
    X", "terminate 5 cm from the X": the path ends (a verb of ending) where it comes near an object — a
    stop there, not something after the goal."""
    items = clause.items
    verb = next((k for k, it in enumerate(items) if it.category == "end" and it.text in _END_VERBS), None)
    if verb is None or _negated(clause) or clause.profile or clause.marked(*STRONG_MARKS):
        return None
    if verb + 1 < len(items) and items[verb + 1].text in ("of", "point", "position"):
        return None  # "the end of the path": a noun, not a verb
    objects = [m for m in _objects(clause) if m.start > items[verb].start]
    if not objects:
        return None
    words = clause.words
    start = items[verb].start
    timed = any(it.category == "time" and it.value == "after" and it.start > start for it in items)
    near = any(w in _NEAR_WORDS for w in words) or any(p in _NEAR_WORDS for p in clause.action_phrases)
    lengths = [a for a, bound, _, _ in _lengths(clause) if bound != "min" and a.value > 0]
    early = bool(_EARLY.intersection(words))  # "finish early near the X": before the goal, so a stop
    if not (near or lengths or early) or not (timed or lengths or clause.subordinate or early):
        return None  # ("finish early at the X": where it ends early, whatever the preposition)
    others = [
        a for a, p in zip(clause.actions, clause.action_phrases, strict=True)
        if not (a.type == "distance" and (a.kind == "weak" or (lengths and p in _AT_DISTANCE)))
    ]  # fmt: skip
    if others:
        return None  # "finish 5 cm above the mug": the goal placed there (endpoint), not a stop
    fields: dict[str, Any] = {}
    if lengths:
        fields["within"] = lengths[0].value
    return Reading([Edit("stop", None, fields, clause.intensity, objects[0])])


def _speed_notes(clause: Clause, what: str) -> list[str]:
    return [
        f"{a.value:g} m/s has no field in {what}; kept without it"
        for a, *_ in clause.amounts
        if a.kind == "speed"
    ]


def _not_over(clause: Clause, cond: Condition | None = None, own: Condition | None = None) -> Reading | None:
    objects = _objects(clause)
    marked = bool(clause.marked("not_over"))
    if not objects and marked:  # "..., not over it": the pronoun right after the mark
        k = clause.marks[-1] + 1
        if k < len(clause.items) and clause.items[k].category == "anaphor":
            it = clause.items[k]
            objects = [Mention(anaphor=str(it.value), word=it.text, start=it.start, end=it.end)]
    if not objects:
        return None
    over = any(
        it.category == "action"
        and isinstance(it.value, Action)
        and it.value.type == "above"
        and it.text in _OVER
        for it in clause.items
    )
    refused = _refused_over(clause)
    if not (marked or refused or (over and (_negated(clause) or _no_before_over(clause)))):
        return None
    if marked and _negated(clause):  # "no need to avoid flying over the vase": the "never over" taken back
        raise NotAnEdit(
            "a negated 'not over' says what not to do; say 'do not fly over the X' or 'pass over it'"
        )
    if clause.marked("axis"):
        return None  # "never go above the shelf height": a height, not the footprint
    if _lengths(clause):
        return None  # "never come within 5 cm above the vase": a distance, not a footprint
    others = [a for a in clause.actions if a.type not in ("above", "below", "distance")]
    if others and not (marked or refused):
        return None
    return Reading([Edit("not_over", None, {}, clause.intensity, objects[0])])


#: the way refused, after the one asked for ("around the X *instead of* flying over it")
_CONTRASTS = (("instead", "of"), ("rather", "than"))
#: words of moving between a contrast and its "over" ("instead of *flying* over it")
_MOVING = frozenset(["go", "going", "pass", "passing", "fly", "flying", "move", "moving", "travel",
                     "travelling", "traveling", "cross", "crossing", "head", "heading", "cut", "cutting",
                     "sweep", "sweeping", "swing", "swinging", "hover", "hovering", "straight", "directly",
                     "right", "just", "to"])  # fmt: skip
#: nouns of the space over an object ("the *region* directly over the sock")
_SPACES = frozenset(["space", "area", "region", "zone", "airspace", "volume", "air", "column", "part"])
#: words before such a space that keep the path out of it ("stay *out* of the region over the X")
_KEEP_OUT = frozenset(["out", "avoid", "avoiding", "clear", "off", "away", "leave", "bypass", "shun"])
#: words after the object that forbid its space ("the area above the sock is *off limits*")
_FORBIDDING = (("off", "limits"), ("forbidden",), ("prohibited",), ("out", "of", "bounds"), ("no", "go"),
               ("banned",), ("restricted",), ("taboo",), ("not", "allowed"), ("disallowed",),
               ("not", "permitted"), ("excluded",), ("closed",), ("blocked",), ("a", "no", "fly", "zone"),
               ("no", "fly"), ("to", "be", "avoided"), ("must", "stay", "empty"), ("must", "stay", "clear"),
               ("must", "be", "avoided"), ("should", "be", "avoided"), ("must", "stay", "free"))  # fmt: skip


def _refused_over(clause: Clause) -> bool:
    """An "over" the clause refuses without a negation: after a contrast ("go around the X instead of
    (flying) over it", "rather than over the top of it"), or as the space over the object kept out of
    ("stay out of the region over the X", "the area directly above the X is off limits")."""
    words = clause.words
    for it in clause.items:
        if not (it.category == "action" and isinstance(it.value, Action) and it.value.type == "above"):
            continue
        if it.text not in _OVER:
            continue
        k = it.start
        while k > 0 and words[k - 1] in _MOVING:
            k -= 1
        if k >= 2 and (words[k - 2], words[k - 1]) in _CONTRASTS:
            return True
        if it.start == 0 or words[it.start - 1] not in _SPACES:
            continue
        before = words[: it.start - 1]
        if any(w in _KEEP_OUT for w in before) or any(_has(words[it.end :], p) for p in _FORBIDDING):
            return True
    return False


def _plain_no(words: Sequence[str]) -> bool:
    """A "no" that negates ("no higher than 1 m"), not one of a bound's words ("no more than 1.2 m")."""
    return any(
        w == "no" and (k + 1 >= len(words) or words[k + 1] not in ("more", "less", "fewer"))
        for k, w in enumerate(words)
    )


def _no_before_over(clause: Clause) -> bool:
    """ "no flying over the keyboard", "no passing above the X": "no" with a verb before an "over"."""
    words = clause.words
    return bool(words) and words[0] in ("no", "without") and len(words) > 2 and words[1].endswith("ing")


def _comparisons(clause: Clause) -> list[tuple[int, str]]:
    """(item index, side) of the words comparing a coordinate with a number: "above" -> "above"."""
    out = []
    for k, it in enumerate(clause.items):
        text = it.text
        if it.category == "action" and isinstance(it.value, Action) and it.value.type in ("above", "below"):
            side = "above" if it.value.type == "above" else "below"
        elif it.category == "bound" and text in ("over", "under"):
            side = "above" if text == "over" else "below"
        elif (it.category == "limit" and text in ("exceed", "exceeds")) or text in _ABOVE_WORDS:
            side = "above"
        elif text in _BELOW_WORDS:
            side = "below"
        else:
            continue
        out.append((k, side))
    return out


def _number_after(clause: Clause, k: int, skip: Sequence[str] = ()) -> Amount | None:
    """The length (or bare number) right after item ``k``, past words like "a height of", "x =" ."""
    items = clause.items
    j = k + 1
    while j < len(items) and (items[j].text in skip or items[j].category in ("determiner",)):
        j += 1
    if j < len(items) and items[j].category == "amount":
        amount = items[j].value
        if isinstance(amount, Amount) and amount.kind in ("length", "bare"):
            return amount
    return None


#: words between a comparison and its number ("higher than a height of 1.3 m", "forward than x = 0.6")
_HEIGHT_SKIP = ("a height of", "the height of", "height of", "height", "the height", "altitude",
                "an altitude of", "x", "y", "z", "=", "the", "a", "of", "level", "a level of", "the level of",
                "zero")  # fmt: skip


#: the height's zero, when the scene has no object by that name ("40 cm off the floor")
_GROUND = frozenset(["floor", "ground"])
#: words after a length measured from the ground ("25 cm *clear of* the floor"): with no bound word, at
#: least that high; or near it ("within 30 cm *of* the floor"... has its bound word) at most that high
_FROM_GROUND = frozenset(["off", "above", "over", "from", "clear of", "well clear of", "away from", "clear",
                          "up from", "up off"])  # fmt: skip
_NEAR_GROUND = frozenset(["close to", "near", "next to"])


def _ground(m: Mention) -> bool:
    """ "the floor", "floor level", "the ground plane": the height zero, no object."""
    if m.names or m.anaphor or not m.phrase or m.phrase[0] not in _GROUND:
        return False
    return all(w in ("level", "surface", "plane") for w in m.phrase[1:])


#: nouns of a side of the allowed space ("the left edge of the allowed area is y = 0.3")
_EDGE_NOUNS = frozenset(["edge", "edges", "boundary", "border", "limit", "bound", "wall"])
#: words of the allowed space and of the plane that bounds it: no object
_AREA_WORDS = frozenset(["line", "plane", "area", "region", "workspace", "zone", "space", "volume", "box",
                         "allowed", "permitted", "permissible", "working", "work", "safe",
                         "operating"])  # fmt: skip


def _edge_bound(clause: Clause) -> Reading | None:
    """ "the line y = 0.3 is the left edge of the allowed area", "the right boundary is at x = -0.2": the
    coordinate along that side's axis may not go beyond the number (a bound with a direction)."""
    words = clause.words
    phrases = zip(clause.actions, clause.action_starts, clause.action_phrases, strict=True)
    sides = [
        a.direction for a, start, p in phrases
        if a.type == "cartesian" and words[start + len(p.split()) : start + len(p.split()) + 1] in
        [[n] for n in _EDGE_NOUNS]
    ]  # fmt: skip
    numbers = [a for a, *_ in clause.amounts if a.kind in ("length", "bare")]
    if len(sides) != 1 or len(numbers) != 1 or len(clause.actions) != 1 or clause.negations:
        return None
    if any(m.names or m.anaphor or not _AREA_WORDS.issuperset(m.phrase) for m in clause.mentions):
        return None
    return Reading([Edit("bound", str(sides[0]), {"limit": numbers[0].value}, clause.intensity)])


#: why a bound limited to an object or a part of the path is refused
_BOUND_EVERYWHERE = (
    "a bound is a limit of the whole workspace; it cannot be limited to the neighbourhood of an object or to "
    "a part of the path"
)


def _bound(clause: Clause, cond: Condition | None = None, own: Condition | None = None) -> Reading | None:
    edge = _edge_bound(clause)
    if edge is not None:
        return edge
    grounded = any(it.category == "word" and it.text in _GROUND for it in clause.items)
    real = [m for m in clause.mentions if not m.vague and not _sign_phrase(m) and not _ground(m)]
    if real:
        if _compared_number(clause):  # "never go higher than 1.2 m near the kettle / until the drill"
            raise NotAnEdit(_BOUND_EVERYWHERE)
        return None
    words = clause.words
    negated = _negated(clause) or _plain_no(words)
    if clause.marked("pattern", "lateral", "turn", "slope", "stop", "smoothing"):
        return None
    quadrants = clause.marked("quadrant")
    if quadrants:
        if _outside(clause):
            raise NotAnEdit(
                "the space outside a quadrant is three quadrants, which no bound expresses; say which "
                "quadrant (or which side of an axis) to stay in"
            )
        xb, yb = _pair(quadrants[0].value)
        return Reading([_axis_bound("x", str(xb), 0.0), _axis_bound("y", str(yb), 0.0)])
    further = _further_than(clause, negated)
    if further:
        return Reading(further)
    axes = clause.marked("axis")
    axis = str(axes[0].value) if axes else None
    if axis in ("x", "y", "z"):
        named: list[Item] = []  # each axis once ("y must go from y = -0.2 to y = 0.25" names y twice)
        for it in axes:
            if str(it.value) in ("x", "y", "z") and all(n.value != it.value for n in named):
                named.append(it)
        readings = [_axis_reading(clause, it, negated) for it in named]  # "keep x and y positive": each
        if len(named) == 1 or any(r is None for r in readings):
            return readings[0]
        return Reading([e for r in readings if r is not None for e in r.edits])
    edits: list[Edit] = []
    limits = [(k, it) for k, it in enumerate(clause.items) if it.category == "limit" and it.text not in
              ("exceed", "exceeds")]  # fmt: skip
    for k, it in limits:  # "the maximum height is 1.1 m", "a ceiling of 1.2 m"
        amount = _number_after(clause, k, skip=("is", "of", "at", "be", "should be", "to", *_HEIGHT_SKIP))
        if amount is not None:
            edits.append(Edit("bound", str(it.value), {"limit": amount.value}))
    ranges = [it for it in clause.items if it.category == "range"]
    heights = (
        "height",
        "altitude",
        "elevation",
        "high",
        "tall",
        "off the floor",
        "above the floor",
        "off the ground",
        "above the ground",
    )
    if ranges and (axis == "height" or any(w in words for w in heights) or _range_then(clause, heights)):
        lo, hi = _pair(ranges[0].value)
        edits += [Edit("bound", "down", {"limit": lo}), Edit("bound", "up", {"limit": hi})]
    for amount, bound, _, after in _lengths(clause):  # "stay at least 0.8 m high"
        high = after in ("high", "up", "tall", "in height", "above the floor")
        if grounded and (after in _FROM_GROUND or after in _NEAR_GROUND or (after == "of" and bound)):
            high = True  # "at least 40 cm off the floor": a height above zero
            if bound is None:  # "keep a good 25 cm clear of the floor": away from it, at least that
                bound = "max" if after in _NEAR_GROUND else "min"
        if axis == "height" and not _objects(clause):
            high = True  # "height no more than 0.7 m", "the height must be at least 0.8 m"
        if bound is not None and high:
            up = (bound == "max") != negated
            edits.append(Edit("bound", "up" if up else "down", {"limit": amount.value}))
    for k, side in _comparisons(clause):
        before = clause.items[k - 1].text if k > 0 else ""
        if before in _CHANGE_BEFORE:
            continue
        amount = _number_after(clause, k, skip=_HEIGHT_SKIP)
        if amount is None:
            continue
        up = (side == "below") != negated  # stay below L / never above L: the path may not go above L
        edits.append(Edit("bound", "up" if up else "down", {"limit": amount.value}))
    if not edits:
        return None
    edits = _unique(edits)
    _all_numbers_used(clause, edits)
    return Reading(edits)


def _all_numbers_used(clause: Clause, edits: Sequence[Edit]) -> None:
    """A height bound that leaves a number of its clause unread says less than was asked ("within 0.9 to 1.2
    m" read as "within 0.9 m"), and two limits on one side say two things ("within 0.9 up to 1.2 m"):
    refused, never a silent bound.

    Raises:
        NotAnEdit: a length or bare number of the clause is none of the bounds' limits, or two bounds limit
            the same side.
    """
    used = {round(float(v), 9) for e in edits for k, v in e.fields.items() if k in ("limit", "min", "max")}
    left = [a.value for a, *_ in _lengths(clause) if round(a.value, 9) not in used]
    sides = [(e.direction, e.fields.get("axis"), "min" in e.fields, "max" in e.fields) for e in edits]
    if left or len(set(sides)) < len(sides):
        raise NotAnEdit(
            "a bound takes one limit per side, and every number said is one (say 'between A and B')"
        )


#: words of keeping out of a region ("stay *out of* the third quadrant", "*avoid* the second quadrant")
_OUT_OF = frozenset(["out", "outside", "avoid", "avoiding", "away", "clear", "off"])
#: words of leaving a region ("never *leave* the first quadrant": stay in it)
_LEAVING = frozenset(["leave", "leaving", "leaves", "exit", "exiting", "exits", "quit", "escape"])


def _outside(clause: Clause) -> bool:
    """Does the clause keep the path out of the region it names ("stay out of the third quadrant", "never
    enter the second quadrant", "not in the fourth quadrant"), rather than in it ("never leave the first
    quadrant" is in it)?"""
    words = set(clause.words)
    out = bool(words & _OUT_OF) or any(p in ("avoid", "avoiding", "away from", "clear of") for p in
                                       clause.action_phrases)  # fmt: skip
    if words & _LEAVING:
        out = not out
    return out != _negated(clause)


def _range_then(clause: Clause, words: Sequence[str]) -> bool:
    """Is a range followed by one of ``words`` ("between 1.0 m and 1.25 m high", "... above the floor")?"""
    for it in clause.items:
        if it.category == "range":
            after = " ".join(clause.words[it.end : it.end + 3])
            if any(after == w or after.startswith(w + " ") for w in words):
                return True
    return False


def _pair(value: object) -> tuple[Any, Any]:
    """The two values a quadrant ("min", "min") or a range (low, high) item carries."""
    assert isinstance(value, tuple) and len(value) == 2
    return value[0], value[1]


def _further_than(clause: Clause, negated: bool) -> list[Edit]:
    """ "never go further forward than x = 0.6": a limit along a direction word; "stay behind x = 0.8",
    "stay to the left of y = 0.3": the side of a coordinate."""
    items = clause.items
    out = []
    for k, it in enumerate(items):
        if not (it.category == "action" and isinstance(it.value, Action) and it.value.type == "cartesian"):
            continue
        j = k + 1
        while j < len(items) and items[j].text in ("of", "the"):
            j += 1
        if j < len(items) and items[j].category == "axis" and str(items[j].value) in ("x", "y", "z"):
            amount = _number_after(clause, j, skip=_HEIGHT_SKIP)
            if amount is not None:
                direction = str(it.value.direction)
                out.append(
                    Edit("bound", direction if negated else _OPPOSITE[direction], {"limit": amount.value})
                )
    if out:
        return out
    for k, it in enumerate(items):
        if not (it.category == "action" and isinstance(it.value, Action) and it.value.type == "cartesian"):
            continue
        if k == 0 or items[k - 1].text not in ("further", "farther", "more", "any further", "any farther"):
            continue
        if k + 1 >= len(items) or items[k + 1].text != "than":
            continue
        amount = _number_after(clause, k + 1, skip=_HEIGHT_SKIP)
        if amount is None:
            continue
        direction = str(it.value.direction)
        out.append(Edit("bound", direction if negated else _OPPOSITE[direction], {"limit": amount.value}))
    return out


def _sign_phrase(m: Mention) -> bool:
    """ "(only) positive (y values)": words of a sign, not an object."""
    return (
        not m.names
        and not m.anaphor
        and all(w in SIGNS or w in NUMBER_WORDS or w in ("only", "strictly", "values") for w in m.phrase)
    )  # "greater than zero": a number word, not an object


def _compared_number(clause: Clause) -> bool:
    """Does a comparison word stand right before a number ("higher than 1.2 m ... near the kettle"), and
    not before a distance ("stay under 10 cm from the mug")?"""
    items = clause.items
    for k, _ in _comparisons(clause):
        amount = _number_after(clause, k, skip=_HEIGHT_SKIP)
        if amount is None:
            continue
        j = next((i for i, it in enumerate(items) if it.start == amount.start), None)
        after = items[j + 1] if j is not None and j + 1 < len(items) else None
        if after is not None and after.text in ("from", "of", "to", "away from", "between"):
            continue
        if j is not None and items[j].end > amount.end:
            continue  # "over 5 cm of clearance": a measure of room, not a coordinate
        return True
    return False


def _axis_bound(axis: str, side: str, value: float) -> Edit:
    return Edit("bound", None, {"axis": axis, side: value})


def _axis_reading(clause: Clause, axis_item: Item, negated: bool) -> Reading | None:
    """ "x positive", "keep x above 0", "keep y between -0.3 and 0.3", "keep z below 1.25"."""
    axis = str(axis_item.value)
    words = clause.words
    ranges = [it for it in clause.items if it.category == "range"]
    if ranges:
        lo, hi = _pair(ranges[0].value)
        return Reading([Edit("bound", None, {"axis": axis, "min": lo, "max": hi})])
    symmetric = _plus_or_minus(clause, axis_item)
    if symmetric is not None:  # "x within ±0.35 m", "keep y to plus or minus 0.2"
        return Reading([Edit("bound", None, {"axis": axis, "min": -symmetric, "max": symmetric})])
    side, rest = _sign_near(words, axis_item.start, axis_item.end)
    before = [w for w in words[: axis_item.start] if w != "the"][-1:]
    if (
        side is None
        and before
        and before[0] in _CAPPING
        and words[axis_item.end : axis_item.end + 1] in (["to"], ["at"])
    ):
        side, rest = "max", list(words[axis_item.end + 1 :])  # "limit z to 1.2 m", "cap x at 0.3"
    if side is None:
        return None
    if negated:
        side = "max" if side == "min" else "min"
    value = 0.0
    numbers = [a for a, *_ in clause.amounts if a.kind in ("length", "bare") and a.start >= axis_item.end]
    both = None if negated else _two_sides(clause, axis_item, numbers)
    if both is not None:  # "clamp y to min 0.1 / max 0.4", "x above 0.1 and below 0.3"
        lo, hi = both
        if lo > hi:
            raise ConstraintError(
                f"the lower bound {lo:g} m of {axis} is above its upper bound {hi:g} m in {_quoted(clause)}"
            )
        return Reading([Edit("bound", None, {"axis": axis, "min": lo, "max": hi})])
    if numbers:
        value = numbers[0].value
    elif rest and rest[0] not in ("zero", "0") and any(w in NUMBER_WORDS for w in rest[:1]):
        value = float(NUMBER_WORDS[rest[0]])
    return Reading([_axis_bound(axis, side, value)])


_PLUS_OR_MINUS = (("±",), ("plus", "or", "minus"), ("plus", "minus"))


def _plus_or_minus(clause: Clause, axis_item: Item) -> float | None:
    """The half width of a range around zero said after an axis ("x within ±0.35 m"), else None."""
    words = clause.words
    for a, *_ in clause.amounts:
        if a.kind not in ("length", "bare") or a.start < axis_item.end or a.value <= 0:
            continue
        if any(tuple(words[max(0, a.start - len(p)) : a.start]) == p for p in _PLUS_OR_MINUS):
            return a.value
    return None


def _two_sides(clause: Clause, axis_item: Item, numbers: Sequence[Amount]) -> tuple[float, float] | None:
    """The (min, max) of an axis when a comparison of each side comes after it with its own number
    ("y min 0.1 max 0.4", "x above 0.1 and below 0.3"), else None."""
    words = clause.words
    sides: dict[str, float] = {}
    for a in numbers:
        i = a.start
        found = None
        for length in range(min(5, i - axis_item.end), 0, -1):
            phrase = " ".join(words[i - length : i])
            if phrase in SIGNS:
                found = SIGNS[phrase]
                break
        if found is None or found in sides:
            return None
        sides[found] = a.value
    if set(sides) != {"min", "max"}:
        return None
    return sides["min"], sides["max"]


#: verbs that cap a coordinate at the number after "to" ("limit z to 1.2 m")
_CAPPING = frozenset(["limit", "cap", "clamp", "clip"])


def _sign_near(words: Sequence[str], start: int, end: int) -> tuple[str | None, list[str]]:
    """The comparison nearest an axis word ``words[start:end]``: after it ("x positive", "x > 0") or
    before it ("stay below z = 1.1", "only positive y values"), and the words after that comparison."""
    for lo, hi in ((end, len(words)), (0, start)):
        found = []
        for length in range(min(5, hi - lo), 0, -1):
            for i in range(lo, hi - length + 1):
                phrase = " ".join(words[i : i + length])
                if phrase in SIGNS:
                    found.append((i, length))
        if found:
            i, length = min(found, key=lambda f: (abs(f[0] - end) if lo >= end else start - f[0], -f[1]))
            return SIGNS[" ".join(words[i : i + length])], list(words[i + length :])
    return None, []


def _unique(edits: list[Edit]) -> list[Edit]:
    out: list[Edit] = []
    for e in edits:
        if not any(o.type == e.type and o.direction == e.direction and o.fields == e.fields for o in out):
            out.append(e)
    return out


#: why a pattern limited to a part of the path is refused
_PATTERN_EVERYWHERE = (
    "a zigzag or a sine runs along the whole path; it cannot be limited to the turns, the slopes or another "
    "part of it"
)


def _pattern(clause: Clause, cond: Condition | None = None, own: Condition | None = None) -> Reading | None:
    patterns = clause.marked("pattern")
    lateral = clause.marked("lateral")
    if not (patterns or lateral):
        return None
    if clause.marked("turn", "slope"):
        raise NotAnEdit(_PATTERN_EVERYWHERE)  # "zigzag in the turns", "weave on the way up"
    if _objects(clause):
        raise NotAnEdit(
            "a zigzag or a sine runs along the whole path; it cannot be limited to the neighbourhood of an "
            "object (say 'zigzag with 2 cm amplitude')"
        )
    if clause.ends:
        raise NotAnEdit("a zigzag or a sine runs along the whole path; it cannot be limited to a part of it")
    if clause.inverted:
        raise NotAnEdit("a negated pattern says what not to do, not what to do")
    kind = "zigzag" if any(p.value == "zigzag" for p in patterns) else "sine"
    fields: dict[str, Any] = {"kind": kind}
    notes: list[str] = []
    params = [(it, str(it.value)) for it in clause.marked("pattern_param")]

    def near(amount: Amount, what: str) -> bool:
        return any(p == what and (it.end == amount.start or it.start == amount.end or
                                  it.end + 1 == amount.start) for it, p in params)  # fmt: skip

    for amount, _, _, after in clause.amounts:
        if amount.kind == "length":
            if near(amount, "wavelength"):
                notes.append(f"a wavelength of {amount.value:g} m has no field (say how many periods)")
                continue
            width = near(amount, "width") or after in ("wide", "across")
            value = amount.value / 2 if width else amount.value
            if "amplitude" not in fields:
                fields["amplitude"] = _check_amplitude(value, clause)
        elif amount.kind == "bare" and (near(amount, "periods") or after in ("periods", "period", "cycles")):
            if amount.value <= 0:
                raise ConstraintError(f"a pattern needs a positive number of periods, got {amount.value:g} "
                                      f"in {_quoted(clause)}")  # fmt: skip
            fields["periods"] = amount.value
        elif amount.kind == "bare" and near(amount, "amplitude"):
            fields["amplitude"] = _check_amplitude(amount.value, clause)  # a bare number is metres
        elif amount.kind == "factor" and amount.value > 0 and "periods" not in fields:
            fields["periods"] = amount.value  # "zigzag three times"
        elif amount.kind == "bare":
            notes.append(f"{amount.value:g} has no field in a pattern (say '2 cm amplitude' or '3 periods')")
    for it, p in params:  # "three periods": number words are no amounts on their own
        if p == "periods" and "periods" not in fields and it.start > 0:
            word = clause.words[it.start - 1]
            if word in NUMBER_WORDS and NUMBER_WORDS[word] > 0:
                fields["periods"] = float(NUMBER_WORDS[word])
        spelled = _spelled_next_to(clause, it) if p == "amplitude" and "amplitude" not in fields else None
        if spelled == 0:
            _check_amplitude(0.0, clause)  # "zero amplitude", "an amplitude of zero": in any unit
        elif spelled is not None:
            notes.append(f"an amplitude of {spelled:g} has no unit (say '2 cm amplitude')")
    for amount, *_ in clause.amounts:
        if amount.kind not in ("length", "bare", "factor"):
            notes.append(f"{amount.value:g} has no field in a pattern")
    rest = [
        i for i, a in enumerate(clause.actions)
        if a.type in ("cartesian", "speed", "above", "below") and not lateral
    ]  # fmt: skip
    return Reading([Edit("pattern", None, fields, clause.intensity)], notes, rest)


def _spelled_next_to(clause: Clause, item: Item) -> float | None:
    """A spelled number with no unit right before ``item`` or after it (past "of"): "zero amplitude",
    "an amplitude of five" (number words are no amounts on their own), or None."""
    words = clause.words
    after = item.end + 1 if item.end < len(words) and words[item.end] == "of" else item.end
    near = [item.start - 1] if item.start > 0 else []
    near += [after] if after < len(words) else []
    taken = [(a.start, a.end) for a, *_ in clause.amounts]
    for k in near:
        if words[k] in NUMBER_WORDS and not any(start <= k < end for start, end in taken):
            return float(NUMBER_WORDS[words[k]])
    return None


def _check_amplitude(value: float, clause: Clause) -> float:
    if value <= 0:
        raise ConstraintError(
            f"a pattern's amplitude must be above zero, got {value:g} m in {_quoted(clause)}"
        )
    return value


def _turns(clause: Clause, cond: Condition | None, own: Condition | None) -> Reading | None:
    turns = cond if cond is not None and cond.kind == "turns" else None
    if turns is None and own is not None and own.kind == "turns":
        turns = own
    curves = _replaced_by_curves(clause)
    gentler = _made_gentler(clause)
    smoothing = bool(clause.marked("smoothing")) or _rounding(clause) or curves is not None or gentler
    if turns is None and not smoothing:
        return None
    objects = [m for m in _objects(clause) if curves is None or m.start < curves or m.names or m.anaphor]
    if curves is not None and turns is not None:  # "replace them with curves": "them" are the turns
        objects = [m for m in objects if not (m.anaphor and m.start < curves)]
    if turns is not None and turns is cond:  # "in the sharp turns, slow down there": "there" are the turns
        objects = [m for m in objects if not _of_the_part(m)]
    if objects:  # (the new shape "with a soft bend" is none)
        raise NotAnEdit("the turns of the path are its own; they cannot be limited to an object")
    change = None if gentler else speed_change(clause)
    if turns is not None and change is not None:
        reading = _turn_speed(turns, change)
        reading.rest = _other_actions(clause, change, None)
        return reading
    if (
        smoothing and clause.inverted
    ):  # "don't round the corners": what not to do (never "avoid sharp corners")
        raise NotAnEdit(
            "a negated smoothing says what not to do; no constraint type keeps the corners as they are"
        )
    if smoothing:
        if turns is None:  # "make the trajectory smoother": no type changes the smoothness as such
            raise NotAnEdit(
                "no constraint type changes the path's smoothness as such; corners can be rounded "
                "('smooth out the sharp corners')"
            )
        fields = {} if turns.angle is None else {"angle_deg": turns.angle}
        return Reading([Edit("smooth_corners", None, fields, clause.intensity)])
    avoided = clause.inverted or "no" in clause.words or any(p in ("avoid", "avoiding") for p in
                                                            clause.action_phrases)  # fmt: skip
    if turns is not None and change is None and avoided:  # "no sharp corners", "avoid sharp turns"
        fields = {} if turns.angle is None else {"angle_deg": turns.angle}
        return Reading([Edit("smooth_corners", None, fields, clause.intensity)])
    if turns is not None and change is None and condition_only(clause, turns):
        return None  # "where the path turns sharply": a condition for the change next to it
    raise NotAnEdit("says something about the turns of the path, but no constraint type says it that way")


#: adjectives that, said of the turns after a verb of making, describe their shape ("make the bends
#: *gentler*")
_SHAPE_ADJECTIVES = frozenset(
    [
        "gentler",
        "gentle",
        "more gentle",
        "softer",
        "soft",
        "calmer",
        "milder",
        "more gradual",
        "gradual",
        "wider",
        "broader",
        "shallower",
    ]
)
#: verbs of making something so ("*make* the bends gentler", "*render* the corners softer")
_MAKING = frozenset(["make", "making", "render", "get", "let"])


def _made_gentler(clause: Clause) -> bool:
    """ "make the bends gentler", "render the corners more gradual": the turns made so are rounded (a
    shape), not taken slower (but "make the turns slower" is a speed)."""
    items = clause.items
    turns = [k for k, it in enumerate(items) if it.category == "turn"]
    if not turns or not any(w in _MAKING for w in clause.words[: items[turns[0]].start]):
        return False
    after = [it.text for it in items[turns[-1] + 1 :] if it.category not in ("determiner", "intensity")]
    return len(after) == 1 and after[0] in _SHAPE_ADJECTIVES


#: verbs of putting one shape in another's place ("replace the corners with curves")
_REPLACING = frozenset(["replace", "replacing", "substitute", "substituting", "swap", "swapping", "exchange",
                        "exchanging", "trade", "change", "changing", "turn", "turning", "convert",
                        "converting", "transform", "transforming", "make", "making"])  # fmt: skip
#: the words before the new shape ("... with / by / into gentle curves")
_REPLACED_BY = frozenset(["with", "by", "into", "to", "for"])
#: round shapes a corner becomes ("arcs", "curves"; "curves" is a turn word too)
_CURVES = frozenset(["curve", "curves", "arc", "arcs", "bend", "bends", "fillet", "fillets", "radius",
                     "radii", "rounded", "round", "curved", "arches", "sweep", "sweeps"])  # fmt: skip


def _replaced_by_curves(clause: Clause) -> int | None:
    """ "replace the sharp corners with gentle curves", "turn every corner into a soft bend": the turns,
    after a verb of replacing, become round shapes — corners rounded. The word index of "with"
    ("by", "into"), or None."""
    items = clause.items
    turns = [k for k, it in enumerate(items) if it.category == "turn"]
    # "(turns over 60 degrees:) replace them with gentle curves": the turns named before
    first = next((k for k in range(1, turns[0] if turns else len(items)) if _replaced_pronoun(items, k)), -1)
    if first < 0:
        if not turns or not any(w in _REPLACING for w in clause.words[: items[turns[0]].start]):
            return None
        first = turns[0]
    by = next((it.start for it in items[first + 1 :] if it.text in _REPLACED_BY), None)
    if by is None or not any(w in _CURVES for w in clause.words[by + 1 :]):
        return None
    return by


def _replaced_pronoun(items: Sequence[Item], k: int) -> bool:
    """Is ``items[k]`` "them" / "those" right after a verb of replacing ("replace them with curves")?"""
    return (
        items[k].category == "anaphor"
        and items[k].text in ("them", "those")
        and items[k - 1].text in _REPLACING
    )


def _new_shape_only(clause: Clause) -> bool:
    """Is the clause's only unsupported word the round shape corners are replaced by ("replace the
    corners with arcs": no arc of its own)?"""
    by = _replaced_by_curves(clause)
    unsupported = [it for it in clause.items if it.category == "unsupported"]
    return by is not None and all(it.start > by and it.text in _CURVES for it in unsupported)


def _rounding(clause: Clause) -> bool:
    """ "round any turn sharper than 50 degrees", "round off every bend": "round" as a verb whose object
    is the turns (elsewhere "round the vase" is "around" it)."""
    items = clause.items
    for k, it in enumerate(items[:-1]):
        if it.text in ("round", "round off", "round out"):
            j = k + 1
            while j < len(items) and items[j].category == "determiner":
                j += 1
            if j < len(items) and items[j].category == "turn":
                return True
    return False


def _climb(clause: Clause, cond: Condition | None, own: Condition | None) -> Reading | None:
    slope = cond if cond is not None and cond.kind == "slope" else None
    if slope is None and own is not None and own.kind == "slope":
        slope = own
    change = speed_change(clause)
    if slope is None and change is not None:
        slope = _climbing_slower(clause, change)
    if slope is None or change is None:
        return None
    if any(not (_of_the_part(m) and slope is cond) for m in _objects(clause)):  # "there": those slopes
        raise NotAnEdit(
            "the rising and falling parts are the path's own; they cannot be limited to an object"
        )
    reading = _climb_speed(slope, change)
    reading.rest = _other_actions(clause, change, slope)
    return reading


#: verbs of climbing or descending as such (not "go up", which moves the path)
_CLIMBING_VERBS = {"climb": "rising", "ascend": "rising", "descend": "falling"}
#: speed words that compare with the speed there was ("climb *more slowly*", "descend 20 % *faster*")
_COMPARED = frozenset(["slower", "faster", "quicker", "more slowly", "more quickly", "less quickly",
                       "less slowly", "more rapidly", "less rapidly", "more gently"])  # fmt: skip


def _climbing_slower(clause: Clause, change: SpeedChange) -> Condition | None:
    """ "climb 20 % more slowly", "descend faster": a verb of climbing (descending) alone, with a speed
    compared to the one there was, is a speed change on the rising (falling) parts (but "climb slowly",
    "climb 5 cm" move the path up)."""
    if change.direction is None or change.index is None or _lengths(clause) or _objects(clause):
        return None
    moves = [
        (a, p) for a, p in zip(clause.actions, clause.action_phrases, strict=True) if a.type != "speed"
    ]  # fmt: skip
    if len(moves) != 1 or moves[0][0].type != "cartesian":
        return None
    slope = _CLIMBING_VERBS.get(moves[0][1])
    compared = clause.action_phrases[change.index] in _COMPARED or change.factor is not None
    if slope is None or not compared:
        return None
    return Condition("slope", slope=slope)


def _turn_speed(turns: Condition, change: SpeedChange) -> Reading:
    """The turn_speed record of a speed change in the turns sharper than the condition's angle."""
    if change.direction is None:
        raise NotAnEdit("a speed in the turns changes by a factor or a direction, not to a speed in m/s")
    fields: dict[str, Any] = {}
    if turns.angle is not None:
        fields["angle_deg"] = turns.angle
    if change.factor is not None:
        fields["factor"] = change.factor
    notes = [] if change.delta is None else [f"{change.delta:g} m/s has no field in the turns; kept as "
                                             f"plain '{change.direction}'"]  # fmt: skip
    return Reading([Edit("turn_speed", change.direction, fields, change.intensity)], notes)


def _climb_speed(slope: Condition, change: SpeedChange) -> Reading:
    """The climb record of a speed change on the condition's rising or falling parts."""
    if change.direction is None:
        raise NotAnEdit("a speed on rising or falling parts changes by an amount or a factor, not to a speed")
    fields: dict[str, Any] = {"slope": slope.slope}
    if change.delta is not None:
        fields["delta"] = change.delta
    elif change.factor is not None:
        fields["factor"] = change.factor
    notes = [] if change.speed is None else [f"{change.speed:g} m/s has no field on a slope; kept as plain "
                                             f"'{change.direction}'"]  # fmt: skip
    return Reading([Edit("climb", change.direction, fields, change.intensity)], notes)


def speed_where(cond: Condition, change: SpeedChange) -> Reading | None:
    """The record a speed change already read takes in the turns or on the slopes a condition names
    ("slow down near the monitor | and in the sharp turns"), or None for other conditions.

    Raises:
        NotAnEdit: the change says no direction (a speed in m/s), which neither record takes.
    """
    if cond.kind == "turns":
        return _turn_speed(cond, change)
    if cond.kind == "slope":
        return _climb_speed(cond, change)
    return None


def _section(clause: Clause, cond: Condition | None, own: Condition | None) -> Reading | None:
    where = cond if cond is not None and cond.kind == "object" else None
    if own is not None and own.kind == "object" and where is None:
        where = own
    if where is None or where.event is None:
        return None
    change = speed_change(clause)
    if change is None:
        return None
    if _other_actions(clause, change, where):
        return None  # "after you reach the sofa, walk 1 m to the right": no type orders that
    if own is not None and where is not own and own.kind == "object":
        return None  # the change has an object of its own
    fields: dict[str, Any] = {"event": where.event}
    notes: list[str] = []
    if change.speed is not None:
        fields["speed"] = change.speed
    elif change.factor is not None:
        fields["factor"] = change.factor
    if change.delta is not None:
        notes.append(f"{change.delta:g} m/s has no field in a section; kept as plain '{change.direction}'")
    if where.within is not None:
        notes.append(
            f"a section starts at the closest approach to the object; {where.within:g} m has no field"
        )
    if change.direction is None and change.speed is None:
        return None
    return Reading([Edit("section", change.direction, fields, change.intensity, where.mention)], notes)


#: distance words that say to go on, with no object ("continue 20 cm further"; "" is a length alone)
_GOING_ON = frozenset(["further", "farther", "further away", "farther away", ""])


def _extend(clause: Clause, cond: Condition | None, own: Condition | None) -> Reading | None:
    beyond = (cond is not None and cond.kind == "beyond") or (own is not None and own.kind == "beyond")
    words = clause.words
    going_on = going_on_words(words)
    further = [
        i for i, (a, p) in enumerate(zip(clause.actions, clause.action_phrases, strict=True))
        if a.type == "distance" and a.direction == "farther" and p in ("further", "farther")
    ]  # fmt: skip
    moving = any(a.type in ("cartesian", "above", "below") for a in clause.actions)
    verb = going_on and going_on_words(words, verbs=True)
    if not beyond and not (verb and (further or (_lengths(clause) and not moving)) and not clause.ends):
        return None  # "continue 20 cm further" goes on; "continue 10 cm to the left" is a shift
    if _objects(clause) or clause.profile or clause.halt or speed_change(clause) is not None:
        return None
    if clause.unsupported not in (None, _BEYOND) or clause.inverted:
        return None
    moves = [
        a for i, a in enumerate(clause.actions)
        if a.type in ("cartesian", "above", "below") and i not in further
    ]  # fmt: skip
    # besides moves, only the words of going on ("further") and of arriving ("reach") may stand here
    others = [
        a for a, p in zip(clause.actions, clause.action_phrases, strict=True)
        if a.type not in ("cartesian", "above", "below")
        and not (a.type == "distance" and (p in _GOING_ON or p in _ARRIVING or a.kind == "weak"))
    ]  # fmt: skip
    if others:
        return None
    directions = list(dict.fromkeys(
        {"above": "up", "below": "down"}.get(a.type, a.direction) for a in moves
    ))  # fmt: skip
    if len(directions) > 1:
        raise NotAnEdit(
            "an extension after the goal goes one way (say 'go 10 cm to the left after the goal')"
        )
    explicit = clause.unsupported == _BEYOND or any(w in ("past", "beyond") for w in words)
    if not (directions or going_on or further or explicit or _lengths(clause)):
        return None  # "after reaching the goal": a condition for the change next to it
    fields: dict[str, Any] = {}
    for amount, _, before, _ in _lengths(clause):
        if amount.kind == "bare" and before not in ("by", "for"):
            continue
        fields["amount"] = _positive(amount.value, "the length to go on after the goal", clause)
        break
    notes = [f"{a.value:g} has no field in an extension" for a, *_ in clause.amounts
             if a.kind not in ("length", "bare")]  # fmt: skip
    direction = directions[0] if directions else None
    return Reading([Edit("extend", direction, fields, clause.intensity)], notes)


def _profile_kinds(
    clause: Clause, cond: Condition | None = None, own: Condition | None = None
) -> Reading | None:
    kinds = set(clause.profile)
    change = speed_change(clause)
    accelerations = [a.value for a, *_ in clause.amounts if a.kind == "acceleration"]
    uniformly = (
        any(w in UNIFORMLY for w in clause.words)
        or _has_any(clause.words, _UNIFORMLY_PHRASES)
        or "constant" in kinds
    )
    noun = _acceleration_noun(clause)
    if noun is not None and (uniformly or accelerations):
        # "the acceleration must be constant", "the deceleration should be a steady 0.2 m/s²": the rate of
        # change is what is constant (never the speed)
        kinds = (kinds - {"constant"}) | {noun}
    phrases = [p for a, p in zip(clause.actions, clause.action_phrases, strict=True) if a.type == "speed"]
    verb = next((p for p in phrases if p in _ACCELERATING or p in _DECELERATING), None)
    if "trapezoidal" in kinds:
        if _objects(clause) or clause.ends:
            raise NotAnEdit(
                "a trapezoidal profile runs over the whole path; it cannot be limited to part of it"
            )
        fields: dict[str, Any] = {"kind": "trapezoidal"}
        speeds = [a.value for a, *_ in clause.amounts if a.kind == "speed"]
        if speeds:
            fields["speed"] = _positive(speeds[0], "a cruise speed", clause)
        return Reading([Edit("profile", None, fields, clause.intensity)])
    direction = None
    if {"constant_acceleration", "constant_deceleration"} & kinds:
        direction = "slower" if "constant_deceleration" in kinds else "faster"
    elif accelerations or (
        verb is not None
        and uniformly
        and not clause.speed_word
        and not any(a.kind == "speed" for a, *_ in clause.amounts)
    ):
        if verb is None and change is None and not accelerations:
            return None
        direction = "slower" if verb in _DECELERATING else "faster"
        if verb is None and change is not None:
            direction = change.direction or "faster"
    else:
        return None
    if _objects(clause) or clause.ends:
        raise NotAnEdit(
            "a constant acceleration runs over the whole path; it cannot be limited to part of it"
        )
    if clause.inverted:
        raise NotAnEdit("a negated profile says what not to do, not what to do")
    fields = {"kind": "constant_acceleration"}
    if accelerations:  # "accelerate at -0.2 m/s²": a deceleration
        direction = "slower" if accelerations[0] < 0 else direction
        fields["acceleration"] = _positive(abs(accelerations[0]), "an acceleration", clause)
    notes = _speed_notes(clause, "a constant acceleration")
    rest = [i for i, a in enumerate(clause.actions) if a.type in ("cartesian", "above", "below")]
    return Reading([Edit("profile", direction, fields, clause.intensity)], notes, rest)


#: the rate of change named as a noun ("the *acceleration* should be steady") -> its profile kind
_ACCELERATION_NOUNS = {
    "acceleration": "constant_acceleration",
    "accel": "constant_acceleration",
    "deceleration": "constant_deceleration",
    "decel": "constant_deceleration",
}


def _acceleration_noun(clause: Clause) -> str | None:
    """The profile kind of an acceleration or deceleration named as a noun in the clause, or None (both
    named, or neither)."""
    kinds = {_ACCELERATION_NOUNS[w] for w in clause.words if w in _ACCELERATION_NOUNS}
    return next(iter(kinds)) if len(kinds) == 1 else None


def read_edits(clause: Clause) -> Reading | None:
    """The records of issue #21 one clause asks for, or None when it asks for none of them.

    Raises:
        NotAnEdit: the clause uses their words in a way no record says.
        ConstraintError: a value no record takes (an angle of 400°, a negative amplitude).
    """
    if clause.unsupported not in (None, _BEYOND) and not _new_shape_only(clause):
        return None  # "zigzag between the cushions", "pause at the kettle": unsupported as a whole
    if not _may_be_edit(clause):
        return None
    own = condition_of(clause)
    ending = _ending_near(clause)
    if ending is not None:
        return ending
    for reader in (_stop, _not_over, _pattern, _turns, _climb, _section, _extend, _profile_kinds, _bound):
        reading = reader(clause, None, own)
        if reading is not None:
            return reading
    return None


#: words that may start an edit of issue #21 without a mark ("continue", "uniformly", "past the goal")
_TRIGGERS = frozenset(
    ["continue", "continuing", "proceed", "overshoot", "overrun", "extend", "further", "farther", "past",
     "beyond", "on", "going", "moving", "travelling", "traveling", "constant", "rate", "onwards", "onward",
     "no", "without"]
    + [w for w in UNIFORMLY if " " not in w]
)  # fmt: skip


def _may_be_edit(clause: Clause) -> bool:
    """A quick test: could any reader take this clause? (Most clauses of the older types cannot.)"""
    return bool(
        clause.marks
        or clause.time
        or clause.ends
        or clause.halt
        or clause.profile
        or clause.negations
        or clause.subordinate
        or clause.unsupported
        or any(a.kind in ("length", "bare", "acceleration", "angle") for a, *_ in clause.amounts)
        or _TRIGGERS.intersection(clause.words)
        or _CLIMBING_VERBS.keys() & set(clause.action_phrases)
        or any(it.category == "range" for it in clause.items)
        or _refused_over(clause)
    )


def whole_path_only(change: Clause, cond: Condition) -> str | None:
    """Why ``change`` cannot take the turns or slopes ``cond`` names — a pattern or a bound holds along the
    whole path ("in the turns, zigzag", "on the way up, stay below 1.2 m") — or None."""
    if cond.kind not in ("slope", "turns"):
        return None
    if change.marked("pattern", "lateral"):
        return _PATTERN_EVERYWHERE
    if speed_change(change) is None and _bound(change) is not None:
        return _BOUND_EVERYWHERE
    return None


def combine(change: Clause, cond: Condition) -> Reading | None:
    """The records a change clause gives with a condition from the clause next to it ("stop" + "when
    you get near the red bowl", "speed up" + "while climbing", "after the goal" + "keep going 10 cm
    forward"), or None when they do not go together (the grammar reads both as usual)."""
    own = condition_of(change)
    if cond.kind == "object":
        if change.marked("stop") or (change.halt and not change.ends) or _no_going_on(change):
            return _stop(change, cond) if all(_there(m) for m in _objects(change)) else None
        if _ends_only(change) and cond.event is None and cond.mention is not None:
            # "end the motion when you get near the vise": stop there
            fields = {} if cond.within is None else {"within": cond.within}
            return Reading([Edit("stop", None, fields, change.intensity, cond.mention)])
        if any(not _there(m) for m in _objects(change)):
            return None  # "once past the kettle, slow down there": "there" is after the kettle
        return _section(change, cond, own)
    if cond.kind == "slope":
        return _climb(change, cond, own) if own is None else None
    if cond.kind == "turns":
        if (
            speed_change(change) is None
            and not change.marked("smoothing")
            and _replaced_by_curves(change) is None
        ):
            return None
        return _turns(change, cond, own)
    if cond.kind == "beyond":
        return _extend(change, cond, own)
    return None
