"""The grammar's verbs and direction words: :class:`Action` and the one table :data:`ACTIONS`.

Each phrase names a constraint type and a direction; its kind says how a clause reads it:

- ``strong``: states a change by itself ("closer", "slow down", "left"); its object, if any, comes
  from a preposition ("closer *to* the vase").
- ``direct``: a transitive verb whose object follows it ("approach the vase", "avoid the mug").
- ``weak``: a locative ("near", "close to", "above") that is the clause's action only when nothing
  stronger is there ("go near the vase"); next to a stronger action it only says where ("slow down
  near the vase"), and inside a "when/while" clause it is always a place.
- ``adverb``: a manner word ("slowly", "quickly") that adds a speed change to the clause's main
  action ("slowly approach the mug" -> closer + slower near the mug).
- ``noun``: a room-to-keep noun ("give the vase more *room*", "keep a *gap* of 10 cm from the cup"):
  the change when the clause states no other one; next to one it only qualifies it ("pass under the
  shelf with room to spare" is just "below").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["ACTIONS", "MANNERS", "SPEED_SUBJECT", "Action"]


@dataclass(frozen=True)
class Action:
    """A change the phrase asks for: constraint ``type`` and ``direction`` (None for above/below)."""

    type: str
    direction: str | None
    kind: str = "strong"  #: strong | direct | weak | adverb | noun (see the module docstring)
    factor: float | None = None  #: speed multiplier the phrase itself states ("half speed")
    negator: bool = False  #: "avoid": negates another action of its clause instead of adding one
    manner: bool = False  #: "be careful": next to a change of the same kind, only that change's manner


def _actions(ctype: str, table: Mapping[str, tuple[str | None, str]]) -> dict[str, Action]:
    return {phrase: Action(ctype, direction, kind) for phrase, (direction, kind) in table.items()}


# fmt: off
# -- distance ------------------------------------------------------------------------------------
_DISTANCE = {
    # closer
    "closer": ("closer", "strong"), "nearer": ("closer", "strong"), "more closely": ("closer", "strong"),
    "keep a smaller distance": ("closer", "strong"), "keep a shorter distance": ("closer", "strong"),
    "a smaller distance": ("closer", "strong"), "a shorter distance": ("closer", "strong"),
    "approach": ("closer", "direct"), "approaching": ("closer", "direct"), "hug": ("closer", "direct"),
    "hugging": ("closer", "direct"), "touch": ("closer", "direct"), "touching": ("closer", "direct"),
    "bump into": ("closer", "direct"), "bumping into": ("closer", "direct"), "hit": ("closer", "direct"),
    "hitting": ("closer", "direct"), "collide with": ("closer", "direct"), "reach": ("closer", "direct"),
    "brush": ("closer", "direct"), "graze": ("closer", "direct"), "run into": ("closer", "direct"),
    "crash into": ("closer", "direct"), "knock into": ("closer", "direct"),
    "bump": ("closer", "direct"), "bump against": ("closer", "direct"), "knock over": ("closer", "direct"),
    "knock down": ("closer", "direct"), "tip over": ("closer", "direct"),
    "near": ("closer", "weak"), "nearby": ("closer", "weak"), "close to": ("closer", "weak"),
    "close by": ("closer", "weak"), "close": ("closer", "weak"), "next to": ("closer", "weak"),
    "right next to": ("closer", "weak"), "beside": ("closer", "weak"), "alongside": ("closer", "weak"),
    "toward": ("closer", "weak"), "towards": ("closer", "weak"), "go to": ("closer", "weak"),
    "move to": ("closer", "weak"), "head to": ("closer", "weak"), "head for": ("closer", "weak"),
    "head towards": ("closer", "weak"), "come to": ("closer", "weak"),
    "in the direction of": ("closer", "weak"), "in the general direction of": ("closer", "weak"),
    "get to": ("closer", "weak"), "getting to": ("closer", "weak"), "make your way to": ("closer", "weak"),
    # farther
    "further": ("farther", "strong"), "farther": ("farther", "strong"), "away": ("farther", "strong"),
    "further away": ("farther", "strong"), "farther away": ("farther", "strong"),
    "far away": ("farther", "strong"), "far from": ("farther", "strong"), "away from": ("farther", "strong"),
    "keep a bigger distance": ("farther", "strong"), "keep a larger distance": ("farther", "strong"),
    "keep a greater distance": ("farther", "strong"), "a bigger distance": ("farther", "strong"),
    "a larger distance": ("farther", "strong"), "a greater distance": ("farther", "strong"),
    "keep a safe distance": ("farther", "strong"), "keep your distance": ("farther", "strong"),
    "keep a distance": ("farther", "strong"), "keep distance": ("farther", "strong"),
    "keep at a distance": ("farther", "strong"), "at a distance": ("farther", "strong"),
    "at arm's length": ("farther", "strong"), "at arms length": ("farther", "strong"),
    "at a safe distance": ("farther", "strong"),
    "a safe distance": ("farther", "strong"), "safe distance": ("farther", "strong"),
    "clear of": ("farther", "strong"), "well clear of": ("farther", "strong"),
    "a wide berth": ("farther", "strong"), "wide berth": ("farther", "strong"),
    "more distance": ("farther", "strong"), "distance": ("farther", "strong"),
    "increase the distance": ("farther", "strong"),
    "increase your distance": ("farther", "strong"), "increase distance": ("farther", "strong"),
    "less distance": ("closer", "strong"), "reduce the distance": ("closer", "strong"),
    "reduce your distance": ("closer", "strong"), "decrease the distance": ("closer", "strong"),
    "shorten the distance": ("closer", "strong"), "close the distance": ("closer", "strong"),
    "cut the distance": ("closer", "strong"), "cut your distance": ("closer", "strong"),
    "cut down the distance": ("closer", "strong"),
    "back off": ("farther", "strong"), "back away": ("farther", "strong"),
    "distance yourself": ("farther", "strong"), "out of the way of": ("farther", "strong"),
    "room": ("farther", "noun"), "space": ("farther", "noun"), "gap": ("farther", "noun"),
    "margin": ("farther", "noun"), "safety margin": ("farther", "noun"), "safe margin": ("farther", "noun"),
    "buffer": ("farther", "noun"), "leeway": ("farther", "noun"), "clearance": ("farther", "noun"),
    "berth": ("farther", "noun"), "a wider berth": ("farther", "noun"), "a bigger berth": ("farther", "noun"),
    "a larger berth": ("farther", "noun"), "wider berth": ("farther", "noun"),
    "avoid": ("farther", "direct"), "avoiding": ("farther", "direct"), "dodge": ("farther", "direct"),
    "evade": ("farther", "direct"), "stay off": ("farther", "direct"), "keep off": ("farther", "direct"),
}

# -- speed ---------------------------------------------------------------------------------------
_SPEED = {
    "faster": ("faster", "strong"), "fast": ("faster", "strong"), "quicker": ("faster", "strong"),
    "quick": ("faster", "strong"), "speedier": ("faster", "strong"), "more quickly": ("faster", "strong"),
    "speed up": ("faster", "strong"), "speeding up": ("faster", "strong"),
    "increase the speed": ("faster", "strong"), "increase speed": ("faster", "strong"),
    "increase your speed": ("faster", "strong"), "increase the velocity": ("faster", "strong"),
    "raise the speed": ("faster", "strong"), "accelerate": ("faster", "strong"),
    "hurry": ("faster", "strong"), "hurry up": ("faster", "strong"), "rush": ("faster", "strong"),
    "pick up the pace": ("faster", "strong"), "pick up speed": ("faster", "strong"),
    "step on it": ("faster", "strong"), "get a move on": ("faster", "strong"), "race": ("faster", "strong"),
    "full speed": ("faster", "strong"), "top speed": ("faster", "strong"), "max speed": ("faster", "strong"),
    "maximum speed": ("faster", "strong"), "full throttle": ("faster", "strong"),
    "slower": ("slower", "strong"), "slow": ("slower", "strong"), "slow down": ("slower", "strong"),
    "slowing down": ("slower", "strong"), "more slowly": ("slower", "strong"),
    "less fast": ("slower", "strong"), "reduce the speed": ("slower", "strong"),
    "reduce speed": ("slower", "strong"), "reduce your speed": ("slower", "strong"),
    "decrease the speed": ("slower", "strong"), "decrease speed": ("slower", "strong"),
    "decrease your speed": ("slower", "strong"), "lower the speed": ("slower", "strong"),
    "cut the speed": ("slower", "strong"), "cut speed": ("slower", "strong"),
    "cut your speed": ("slower", "strong"), "cut the velocity": ("slower", "strong"),
    "cut the pace": ("slower", "strong"), "cut back the speed": ("slower", "strong"),
    "cut back on the speed": ("slower", "strong"), "cut back on speed": ("slower", "strong"),
    "lower your speed": ("slower", "strong"), "reduce the velocity": ("slower", "strong"),
    "decelerate": ("slower", "strong"), "take it easy": ("slower", "strong"),
    "ease off": ("slower", "strong"),
    "ease up": ("slower", "strong"), "brake": ("slower", "strong"), "be gentle": ("slower", "strong"),
    "be careful": ("slower", "strong"), "careful": ("slower", "strong"), "crawl": ("slower", "strong"),
    "creep": ("slower", "strong"), "not so fast": ("slower", "strong"),
    "slow right down": ("slower", "strong"), "gentler": ("slower", "strong"),
    "more gently": ("slower", "strong"),
    "more carefully": ("slower", "strong"), "more cautiously": ("slower", "strong"),
    "calmer": ("slower", "strong"), "more calmly": ("slower", "strong"),
    "speed low": ("slower", "strong"), "low speed": ("slower", "strong"), "slow speed": ("slower", "strong"),
    "reduced speed": ("slower", "strong"), "speed high": ("faster", "strong"),
    "high speed": ("faster", "strong"), "higher speed": ("faster", "strong"),
    "lower speed": ("slower", "strong"),
    "quickly": ("faster", "adverb"), "rapidly": ("faster", "adverb"), "swiftly": ("faster", "adverb"),
    "speedily": ("faster", "adverb"), "hastily": ("faster", "adverb"),
    "slowly": ("slower", "adverb"), "carefully": ("slower", "adverb"), "gently": ("slower", "adverb"),
    "cautiously": ("slower", "adverb"), "gingerly": ("slower", "adverb"), "leisurely": ("slower", "adverb"),
    "with care": ("slower", "adverb"), "with caution": ("slower", "adverb"),
    "safe speed": ("slower", "strong"), "a safe speed": ("slower", "strong"),
    "safe pace": ("slower", "strong"), "under control": ("slower", "strong"),
    "in check": ("slower", "strong"),
    "moderate speed": ("slower", "strong"), "moderate pace": ("slower", "strong"),
    "leisurely pace": ("slower", "strong"), "gentle pace": ("slower", "strong"),
    "careful pace": ("slower", "strong"), "brisk pace": ("faster", "strong"), "brisk": ("faster", "strong"),
    "briskly": ("faster", "adverb"), "in a hurry": ("faster", "strong"), "in a rush": ("faster", "strong"),
    # participles and third persons ("go to the front decelerating to 0 speed", "... while braking")
    "accelerating": ("faster", "strong"), "accelerates": ("faster", "strong"),
    "speeds up": ("faster", "strong"), "hurrying": ("faster", "strong"), "rushing": ("faster", "strong"),
    "increasing the speed": ("faster", "strong"), "increasing speed": ("faster", "strong"),
    "increasing your speed": ("faster", "strong"), "raising the speed": ("faster", "strong"),
    "picking up the pace": ("faster", "strong"), "picking up speed": ("faster", "strong"),
    "decelerating": ("slower", "strong"), "decelerates": ("slower", "strong"),
    "slowing": ("slower", "strong"), "slows": ("slower", "strong"), "slows down": ("slower", "strong"),
    "braking": ("slower", "strong"), "easing off": ("slower", "strong"), "easing up": ("slower", "strong"),
    "reducing the speed": ("slower", "strong"), "reducing speed": ("slower", "strong"),
    "reducing your speed": ("slower", "strong"), "decreasing the speed": ("slower", "strong"),
    "decreasing speed": ("slower", "strong"), "lowering the speed": ("slower", "strong"),
    "cutting the speed": ("slower", "strong"), "cutting speed": ("slower", "strong"),
    "crawling": ("slower", "strong"), "creeping": ("slower", "strong"),
}

#: phrases that state a speed multiplier; the direction follows from the factor.
_SPEED_FACTORS = {
    "half speed": 0.5, "half the speed": 0.5, "quarter speed": 0.25, "a quarter of the speed": 0.25,
    "double speed": 2.0, "double the speed": 2.0, "twice the speed": 2.0, "triple the speed": 3.0,
    "half as fast": 0.5, "twice as fast": 2.0, "three times as fast": 3.0, "double as fast": 2.0,
    "half pace": 0.5, "half the pace": 0.5, "halve the speed": 0.5, "halve speed": 0.5,
    "halve your speed": 0.5, "halve the pace": 0.5, "halve the velocity": 0.5, "double your speed": 2.0,
    "double the pace": 2.0, "double the velocity": 2.0, "cut the speed in half": 0.5,
    "cut speed in half": 0.5, "cut your speed in half": 0.5, "cut the pace in half": 0.5,
    "cut the velocity in half": 0.5, "halving the speed": 0.5,
    # fractions of the speed ("three quarters of the speed", "two thirds of your pace")
    **{f"{fraction}{of}{noun}": factor
       for fraction, factor in (("a third", 1 / 3), ("one third", 1 / 3), ("two thirds", 2 / 3),
                                ("one quarter", 0.25), ("three quarters", 0.75), ("three quarter", 0.75),
                                ("one half", 0.5), ("a half", 0.5))
       for of in (" of the ", " of your ", " of its ", " ") for noun in ("speed", "pace", "velocity")},
}

#: phrases that scale the distance to an object: the direction follows from the factor, which no field
#: of a distance takes (it is reported).
_DISTANCE_FACTORS = {
    f"{verb} {the}{noun}{tail}": factor
    for verb, tail, factor in (("halve", "", 0.5), ("halving", "", 0.5), ("cut", " in half", 0.5),
                               ("double", "", 2.0), ("doubling", "", 2.0), ("triple", "", 3.0))
    for the in ("the ", "your ") for noun in ("distance", "gap", "clearance", "spacing")
}

# -- cartesian -----------------------------------------------------------------------------------
_CARTESIAN = {
    "left": ("left", "strong"), "leftward": ("left", "strong"), "leftwards": ("left", "strong"),
    "left side": ("left", "strong"), "left hand side": ("left", "strong"),
    "right": ("right", "strong"), "rightward": ("right", "strong"), "rightwards": ("right", "strong"),
    "right side": ("right", "strong"), "right hand side": ("right", "strong"),
    "front": ("front", "strong"), "in front": ("front", "strong"), "forward": ("front", "strong"),
    "forwards": ("front", "strong"), "ahead": ("front", "strong"), "front side": ("front", "strong"),
    "back": ("back", "strong"), "backward": ("back", "strong"), "backwards": ("back", "strong"),
    "back side": ("back", "strong"), "rear": ("back", "strong"), "behind": ("back", "strong"),
    "up": ("up", "strong"), "upward": ("up", "strong"), "upwards": ("up", "strong"),
    "higher": ("up", "strong"), "high": ("up", "strong"), "top": ("up", "strong"),
    "upper part": ("up", "strong"), "top part": ("up", "strong"), "upper side": ("up", "strong"),
    "raise": ("up", "strong"), "lift": ("up", "strong"), "elevate": ("up", "strong"),
    **{f"{verb} {the}{noun}": (direction, "strong") for verb, direction in
       (("increase", "up"), ("raise", "up"), ("gain", "up"), ("more", "up"), ("decrease", "down"),
        ("reduce", "down"), ("lower", "down"), ("lose", "down"), ("less", "down"))
       for the in ("", "the ", "your ") for noun in ("height", "altitude", "elevation")},
    "ascend": ("up", "strong"), "climb": ("up", "strong"), "rise": ("up", "strong"),
    "down": ("down", "strong"), "downward": ("down", "strong"), "downwards": ("down", "strong"),
    "lower": ("down", "strong"), "low": ("down", "strong"), "bottom": ("down", "strong"),
    "bottom part": ("down", "strong"), "lower part": ("down", "strong"), "descend": ("down", "strong"),
    "drop": ("down", "strong"), "drop down": ("down", "strong"), "sink": ("down", "strong"),
    # LaTTe's generator glues "go"/"stay" to "down" without a space
    "godown": ("down", "strong"), "staydown": ("down", "strong"),
}

#: the speed as the subject of a verb of rising or falling ("the speed should rise", "the velocity drops"): a
#: speed change, never a motion up or down
_SPEED_SUBJECT_VERBS = {
    "faster": ("rise", "rises", "rising", "increase", "increases", "increasing", "grow", "grows", "growing",
               "go up", "goes up", "going up", "climb", "climbs", "climbing", "build up", "builds up"),
    "slower": ("fall", "falls", "falling", "drop", "drops", "dropping", "decrease", "decreases", "decreasing",
               "go down", "goes down", "going down", "shrink", "shrinks", "diminish", "diminishes", "decline",
               "declines", "declining", "sink", "sinks", "die down", "dies down"),
}
_SPEED_SUBJECT = {
    f"{noun} {modal}{verb}": (direction, "strong")
    for direction, verbs in _SPEED_SUBJECT_VERBS.items() for verb in verbs
    for noun in ("speed", "velocity", "pace")
    for modal in ("", "should ", "must ", "will ", "has to ", "needs to ", "ought to ", "is to ", "to ",
                  "can ", "may ", "keeps ", "is ")
}
#: those phrases by the direction they change the speed in
SPEED_SUBJECT: dict[str, frozenset[str]] = {
    d: frozenset(p for p, (direction, _) in _SPEED_SUBJECT.items() if direction == d)
    for d in _SPEED_SUBJECT_VERBS
}

#: the speed as the object of a verb of raising or lowering ("bump up the speed", "drop the pace", "dial down
#: your velocity"): a speed change, never a move up or down
_SPEED_OBJECT_VERBS = {
    "faster": ("raise", "increase", "boost", "bump up", "crank up", "turn up", "push up", "step up",
               "kick up",
               "jack up", "dial up", "up", "amp up", "notch up", "pump up"),
    "slower": ("lower", "reduce", "decrease", "drop", "cut", "bring down", "turn down", "dial down",
               "tone down", "knock down", "take down", "trim", "scale back", "scale down", "throttle back",
               "throttle down", "dial back", "wind down", "back off"),
}
_SPEED_OBJECT = {
    f"{verb} {det}{noun}": (direction, "strong")
    for direction, verbs in _SPEED_OBJECT_VERBS.items() for verb in verbs
    for det in ("", "the ", "your ", "its ", "our ", "my ") for noun in ("speed", "velocity", "pace")
} | {
    f"{verb} {det}{noun} down": ("slower", "strong")  # "keep the speed down": low
    for verb in ("keep", "hold", "keeping", "holding") for det in ("", "the ", "your ", "its ")
    for noun in ("speed", "velocity", "pace")
}

_ABOVE_BELOW = {
    "above": ("above", "weak"), "over": ("above", "weak"), "on top of": ("above", "weak"),
    "right above": ("above", "weak"), "atop": ("above", "weak"), "higher than": ("above", "weak"),
    "right over": ("above", "weak"), "over the top of": ("above", "weak"),
    "across the top of": ("above", "weak"),
    "directly above": ("above", "weak"), "directly over": ("above", "weak"),
    "below": ("below", "weak"), "under": ("below", "weak"), "beneath": ("below", "weak"),
    "underneath": ("below", "weak"), "lower than": ("below", "weak"), "right below": ("below", "weak"),
    "right under": ("below", "weak"),
}

#: phrase -> :class:`Action`: the one table of verbs and direction words.
ACTIONS: dict[str, Action] = {
    **_actions("distance", _DISTANCE),
    **_actions("speed", _SPEED),
    **_actions("speed", _SPEED_SUBJECT),
    **_actions("speed", _SPEED_OBJECT),
    **{p: Action("speed", "slower" if f < 1 else "faster", factor=f) for p, f in _SPEED_FACTORS.items()},
    **{p: Action("distance", "closer" if f < 1 else "farther", factor=f)
       for p, f in _DISTANCE_FACTORS.items()},
    **_actions("cartesian", _CARTESIAN),
    **{p: Action(t, None, kind) for p, (t, kind) in _ABOVE_BELOW.items()},
}
for _word in ("avoid", "avoiding"):
    ACTIONS[_word] = Action("distance", "farther", "direct", negator=True)
#: a way to move rather than a change of its own: "be careful and slow down near the vase" is one
#: slow-down, "be careful." alone a global one ("hurry up", "take it easy" do ask for a change).
MANNERS = frozenset(["be careful", "careful", "be gentle", "take care", "be cautious"])
for _word in MANNERS:
    ACTIONS[_word] = Action("speed", "slower", manner=True)

# fmt: on
