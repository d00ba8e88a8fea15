"""The embedded parser's word tables: which phrases carry which meaning.

Every table maps a phrase (lower-case words separated by spaces, as :mod:`gelato.language.tokens`
produces them) to its meaning. :func:`phrase_table` merges them into one lookup of word tuples that
the clause tagger matches longest-first, so "slow down" wins over "down" and "pick up the pace" over
"pick".

Kinds of action (the grammar's verbs and direction words):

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
from typing import Any

__all__ = [
    "ACTIONS",
    "ANAPHORS",
    "BOUNDS",
    "CONNECTIVES",
    "CUES",
    "DETERMINERS",
    "DURATIONS",
    "EMPHASIS",
    "FILLERS",
    "HALTS",
    "HEDGES",
    "INTENSITY",
    "MANNERS",
    "NEGATIONS",
    "PATH_ENDS",
    "PLURAL_DETERMINERS",
    "PROFILE_WORDS",
    "REGION_NOUNS",
    "SUBORDINATORS",
    "TIME_WORDS",
    "TOO",
    "UNSUPPORTED",
    "Action",
    "Entry",
    "phrase_table",
]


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
}

#: phrases that state a speed multiplier; the direction follows from the factor.
_SPEED_FACTORS = {
    "half speed": 0.5, "half the speed": 0.5, "quarter speed": 0.25, "a quarter of the speed": 0.25,
    "double speed": 2.0, "double the speed": 2.0, "twice the speed": 2.0, "triple the speed": 3.0,
    "half as fast": 0.5, "twice as fast": 2.0, "three times as fast": 3.0, "double as fast": 2.0,
    "half pace": 0.5, "half the pace": 0.5,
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

_ABOVE_BELOW = {
    "above": ("above", "weak"), "over": ("above", "weak"), "on top of": ("above", "weak"),
    "right above": ("above", "weak"), "atop": ("above", "weak"), "higher than": ("above", "weak"),
    "right over": ("above", "weak"),
    "below": ("below", "weak"), "under": ("below", "weak"), "beneath": ("below", "weak"),
    "underneath": ("below", "weak"), "lower than": ("below", "weak"), "right below": ("below", "weak"),
    "right under": ("below", "weak"),
}

#: phrase -> :class:`Action`: the one table of verbs and direction words.
ACTIONS: dict[str, Action] = {
    **_actions("distance", _DISTANCE),
    **_actions("speed", _SPEED),
    **{p: Action("speed", "slower" if f < 1 else "faster", factor=f) for p, f in _SPEED_FACTORS.items()},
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

# -- modifiers -----------------------------------------------------------------------------------
#: intensity phrases -> weight (LaTTe: 0.7 a bit / a little, 1.5 much / a lot / very).
INTENSITY: dict[str, float] = {
    **dict.fromkeys(
        ["a bit", "a little", "a little bit", "a tiny bit", "just a bit", "slightly", "somewhat", "a tad",
         "a touch", "marginally", "a bit more", "a little more", "mildly", "a smidge", "a hair",
         "kind of", "sort of"],
        0.7,
    ),
    **dict.fromkeys(
        ["much", "a lot", "very", "way", "far more", "much more", "a lot more", "way more", "considerably",
         "significantly", "substantially", "really", "extremely", "lots", "a great deal", "a whole lot",
         "greatly", "drastically", "dramatically", "hugely", "super", "as possible", "as much as possible",
         "by a lot", "a good deal", "noticeably", "very much", "much much", "extra", "extremely",
         "as you can", "as much as you can", "as far as you can"],
        1.5,
    ),
}

NEGATIONS = frozenset(
    ["don't", "dont", "do not", "never", "not", "don't ever", "mustn't", "must not", "shouldn't",
     "should not", "can't", "cannot", "won't", "will not", "without", "refrain from", "no need to",
     "under no circumstances"]
)
#: "too close", "overly fast": the stated change is excessive, so the wanted one is the opposite.
TOO = frozenset(["too", "overly", "excessively", "way too", "much too", "far too"])
#: explicit importance: these raise the clause's importance for the priority agents.
EMPHASIS = frozenset(
    ["above all", "most importantly", "most important", "importantly", "crucially", "critically",
     "it is crucial", "it's crucial", "it is critical", "it's critical", "it is important",
     "it's important", "whatever you do", "make sure", "make sure to", "be sure to", "absolutely",
     "especially", "in particular", "particularly", "at all costs", "first and foremost", "definitely",
     "by all means", "priority", "top priority", "essential", "it is essential", "it's essential",
     "at all cost", "no matter what", "important", "very important", "really important", "crucial",
     "critical", "vital", "it is really important", "it's really important", "it is very important",
     "it's very important", "it is vital", "it's vital"]
)
#: hedges lower the clause's importance.
HEDGES = frozenset(
    ["if possible", "if you can", "ideally", "maybe", "perhaps", "optionally", "preferably",
     "if it's possible", "when possible", "where possible", "if convenient", "possibly"]
)
#: bound words before a length: "at least 0.2 m" (min) / "within 0.3 m" (max).
BOUNDS: dict[str, str] = {
    **dict.fromkeys(
        ["at least", "no less than", "not less than", "minimum", "a minimum of", "more than",
         "no closer than", "not closer than", "never closer than", "further than", "farther than",
         "no nearer than", "at minimum", "upwards of", "in excess of"],
        "min",
    ),
    **dict.fromkeys(
        ["within", "at most", "no more than", "not more than", "less than", "up to", "no further than",
         "no farther than", "a maximum of", "maximum", "closer than", "nearer than", "at maximum"],
        "max",
    ),
}

#: what moves along the trajectory, as instructions call it ("the path", "the gripper", "you").
_MOVERS = ("you", "yourself", "the path", "the trajectory", "the route", "the motion", "the robot",
           "the arm", "the gripper", "the end effector", "the effector", "the tool", "the hand", "the tcp",
           "the tool tip", "the tip", "your path", "your trajectory", "your arm", "your gripper", "your hand",
           "the robot arm", "the robotic arm", "the manipulator")  # fmt: skip
#: prepositions and verbs after which a noun phrase names an object (the place of the change).
CUES = frozenset(
    ["to", "from", "of", "at", "by", "around", "past", "pass", "passing", "passes", "by the side of",
     "in the proximity of", "in the surrounding of", "in the surroundings of", "in the vicinity of",
     "in the area of", "in the neighbourhood of", "in the neighborhood of", "with", "into", "onto", "on",
     "inside", "inside of",
     "than", "about", "along", "across", "through", "for", "give", "giving", "round", "go past",
     "going past", "go by", "going by", "pass by", "passing by", "get past"]
    # "keep 20 cm between the gripper and the vase": the distance from the robot (or its path) to X
    + [f"between {mover} and" for mover in _MOVERS]
)
DETERMINERS = frozenset(
    ["the", "a", "an", "this", "that", "these", "those", "my", "your", "our", "its", "their", "any", "some",
     "both", "all", "each", "every", "the two", "both of the", "all the", "all of the", "each of the"]
)
#: determiners that make the noun phrase plural (every matching object).
PLURAL_DETERMINERS = frozenset(
    ["both", "all", "each", "every", "either", "neither", "any of the", "the two", "both of the", "all the",
     "all of the", "each of the", "these", "those"]
)
#: words that refer back to the latest object(s): "slow down there", "move away from it".
ANAPHORS: dict[str, str] = {
    "it": "one", "there": "one", "itself": "one", "that one": "one", "this one": "one",
    "the same object": "one", "the same one": "one", "the same": "one", "that object": "one",
    "them": "all", "they": "all", "both of them": "all", "each of them": "all", "all of them": "all",
}
#: words that carry no constraint (politeness, the robot, the path itself, generic verbs).
FILLERS = frozenset(
    ["please", "kindly", "pls", "plz", "you", "i", "we", "me", "us", "robot", "can", "could", "would",
     "will", "should", "must", "need", "needs", "want", "wants", "like", "try", "trying", "just", "now",
     "ok", "okay", "thanks", "thank", "go", "going", "goes", "move", "moving", "moves", "walk", "walking",
     "drive", "driving", "stay", "staying", "stays", "keep", "keeping", "remain", "remaining", "be",
     "being", "is", "are", "am", "get", "getting", "come", "coming", "fly", "flying", "head", "heading",
     "travel", "travelling", "traveling", "make", "let", "the path", "the trajectory", "the route",
     "the motion", "your path", "your trajectory", "the arm", "the gripper", "the robot", "yourself",
     "overall", "always", "everywhere", "throughout", "the whole way", "in general", "more", "again",
     "still", "i'd", "i'm", "you're", "we're", "you'll", "you'd", "it's", "so", "shift", "push", "bring",
     "steer", "proceed", "continue", "as", "side", "part", "lot", "whole", "entire", "path", "trajectory",
     "route", "motion", "speed", "pace", "velocity", "mode", "time", "sure", "want you to",
     "i want you to", "i'd like you to", "would you", "can you", "could you", "let's", "lets",
     "right now", "right away", "somewhat more", "instead", "wherever", "mostly", "generally", "ensure",
     "remember to", "do", "does", "doing", "in", "there is", "here", "whoa", "woah", "hey", "oh", "oops",
     "wow", "hmm", "uh", "um", "ah", "alright", "all right", "yes", "yeah", "sorry", "actually", "hi",
     "hello", "sir", "to spare", "plenty of", "enough", "end effector", "your end effector", "in the end",
     "at all times", "all the time", "the whole time", "the entire time", "all the way", "the entire way",
     "from start to finish", "from start to end", "from beginning to end", "from the start to the end",
     "from the beginning to the end", "from start to goal", "from the start to the goal",
     "until the end", "till the end", "until the very end", "to the very end", "right to the end",
     "all the way to the end", "all along", "along the way", "the whole path", "the entire path",
     "the rest of the way", "for the rest of the way", "the rest of the path", "for the rest of the path",
     "the rest of the trajectory", "for the rest of the trajectory", "the remainder of the path",
     "for the remainder of the path", "for the remainder", "from now on", "maintain", "maintaining",
     "have", "having", "has", "along the path", "along the trajectory", "along the route",
     "where it currently ends", "where it ends now", "where it now ends", "where it ends",
     "where it currently starts", "where it starts now", "where it now starts", "where it starts",
     "than it does now", "than now", "than currently", "than it currently does", "than before",
     "than it is now", "from its current position", "from where it is", "from where it is now",
     "never stop", "don't stop", "do not stop", "without stopping", "no stopping", "keep moving",
     "don't pause", "without pausing", "never pause",
     "its current position", "than the original", "than originally", "than the current one"]
)

# -- whole-path words ----------------------------------------------------------------------------
#: the ends of the path, as verbs ("end higher", "start further right") or nouns ("move the goal",
#: "slow down towards the end") -> "start", "goal" or "both". Never object names.
PATH_ENDS: dict[str, str] = {
    **dict.fromkeys(
        ["start", "starts", "the start", "starting point", "starting position", "starting pose",
         "starting location", "start point", "start position", "start pose", "start location",
         "initial point", "initial position", "initial pose", "initial location", "first point",
         "first waypoint", "first pose", "beginning", "begin", "begins", "start off", "starting off",
         "very start", "very beginning", "outset", "at first", "initially", "first part", "first half",
         "first section", "first stretch", "early part", "start of the path", "start of the trajectory",
         "start of the motion", "beginning of the path", "beginning of the trajectory",
         "beginning of the motion", "beginning of the movement", "start of the movement"],
        "start",
    ),
    **dict.fromkeys(
        ["end", "ends", "ending", "end point", "endpoint", "end position", "end pose", "end location",
         "goal", "goal point", "goal position", "goal pose", "goal location", "target position",
         "target point", "target pose", "target location", "final point", "final position", "final pose",
         "final location", "final waypoint", "last point", "last waypoint", "last pose", "finish",
         "finishes", "finish point", "finish position", "finishing point", "finishing position",
         "destination", "very end", "last part", "final part", "last section", "final section",
         "last stretch", "final stretch", "second half", "last bit", "final bit", "end of the path",
         "end of the trajectory", "end of the motion", "end of the movement", "end of the route",
         "goal of the path", "end of it", "arrival", "terminus", "terminate", "terminates", "end up",
         "ends up", "ending up", "finish up", "wind up", "winds up"],
        "goal",
    ),
    **dict.fromkeys(
        ["both ends", "either end", "both endpoints", "the two ends", "start and end", "start and goal",
         "start and finish", "beginning and end", "start and end points", "start and goal positions",
         "ends of the path", "both end points", "both the start and the end", "both the start and the goal"],
        "both",
    ),
}  # fmt: skip
#: "after" / "before" a time on the path: with the goal (the start) it is beyond the path.
TIME_WORDS: dict[str, str] = {
    **dict.fromkeys(["after", "once", "upon", "beyond", "after you", "once you", "as soon as"], "after"),
    **dict.fromkeys(["before", "prior to", "before you"], "before"),
}  # fmt: skip
#: words of a speed profile over the whole path: constant, or changing gradually.
PROFILE_WORDS: dict[str, str] = {
    **dict.fromkeys(
        ["constant", "steady", "uniform", "consistent", "unchanging", "unvarying", "same speed",
         "the same speed", "fixed speed", "even speed", "even pace", "an even pace", "constantly",
         "same pace", "the same pace", "evenly", "don't change speed", "don't change the speed",
         "don't change your speed", "do not change the speed", "do not change speed",
         "do not change your speed", "never change speed", "never change the speed", "without changing speed",
         "without changing the speed",
         "don't vary the speed", "don't vary speed", "do not vary the speed", "never vary the speed",
         "without varying the speed", "no change in speed", "no speed changes", "no changes in speed",
         "don't speed up or slow down", "neither speed up nor slow down", "same velocity", "constant rate",
         "unchanged speed", "at one speed", "a single speed"],
        "constant",
    ),
    **dict.fromkeys(
        ["gradually", "progressively", "increasingly", "steadily", "little by little", "bit by bit",
         "more and more", "step by step", "over time", "as you go", "as it goes", "as you go along",
         "as you move along", "gradual", "progressive", "smoothly ramp", "incrementally"],
        "gradual",
    ),
    **dict.fromkeys(["faster and faster", "quicker and quicker", "ramp up", "ramp up the speed",
                     "build up speed", "gain speed", "gather speed", "gaining speed"], "accelerate"),
    **dict.fromkeys(["slower and slower", "ramp down", "ramp down the speed", "wind down", "taper off",
                     "lose speed", "losing speed", "bleed off speed"], "decelerate"),
}  # fmt: skip
#: coming to rest (only ever at the goal: speeds stay positive elsewhere).
_HALT_ADJECTIVES = ("", "full ", "complete ", "gentle ", "smooth ", "soft ", "slow ", "gradual ",
                    "controlled ", "dead ", "clean ", "careful ", "total ")  # fmt: skip
HALTS = frozenset(
    [f"{verb}to a {adjective}{noun}" for verb in ("", "come ", "coming ", "comes ", "coast ", "slow ")
     for adjective in _HALT_ADJECTIVES for noun in ("stop", "halt", "standstill")]
    + ["to rest", "come to rest", "coming to rest", "to zero", "to zero speed", "until stopped",
       "until it stops", "until you stop", "a full stop", "a complete stop", "zero speed", "zero velocity",
       "until standstill", "to a stop"]
)  # fmt: skip
#: how long something lasts: no constraint type takes a duration.
DURATIONS = frozenset(
    ["a few seconds", "a couple of seconds", "a couple seconds", "some seconds", "several seconds",
     "a second", "a moment", "a few moments", "a while", "a little while", "a short while", "some time",
     "a short time", "a bit of time", "a brief moment", "briefly", "momentarily", "for a bit",
     "for a second", "for a moment", "for a while", "for some time", "a short pause", "a brief pause"]
)  # fmt: skip
#: nouns for the space around an object ("in close *vicinity* of the mug", "the *area* around the vase"):
#: never objects themselves; the object follows them.
REGION_NOUNS = frozenset(
    ["vicinity", "proximity", "neighbourhood", "neighborhood", "surroundings", "surrounding", "area",
     "region", "zone", "side", "sides", "perimeter", "periphery", "environment", "presence", "outskirts",
     "direction", "immediate vicinity", "general area", "general direction", "spot", "location",
     "position", "place", "circumference", "outline", "boundary", "border"]
)  # fmt: skip

#: clause connectives at which an instruction splits into clauses (punctuation splits too).
CONNECTIVES = frozenset(
    ["and", "but", "then", "and then", "but then", "while", "when", "whenever", "also", "and also",
     "plus", "afterwards", "after that", "and after that", "finally", "and finally", "lastly",
     "first", "firstly", "first of all", "secondly", "thirdly", "though", "although", "however",
     "meanwhile", "in addition", "additionally", "as well as", "whereas", "except", "except for",
     "apart from", "other than", "where", "subsequently", "thereafter", "or", "nor", "as well"]
)
#: connectives whose clause only says where the previous (or next) change applies.
SUBORDINATORS = frozenset(["while", "when", "whenever", "where", "except", "except for", "apart from",
                           "other than"])

#: clauses no constraint type can express -> the reason reported in ``unsupported``.
_WAYPOINTS = "the number of waypoints is fixed by the input trajectory"
_SHAPE = "no constraint type changes the path's curvature or smoothness"
_MANIPULATION = "grasping and manipulation are not trajectory constraints"
_STOP = "stopping or waiting is not a constraint type (speeds stay positive along the path)"
_DWELL = "no constraint type for dwelling, hovering or waiting (speeds stay positive along the path)"
_BEYOND = "the path ends at its goal and begins at its start: nothing can be added beyond them"
UNSUPPORTED: dict[str, str] = {
    **dict.fromkeys(["spiral", "spirals", "helix", "corkscrew", "spiralling", "spiraling", "swirl",
                     "swirls"], "no constraint type for a spiral"),
    **dict.fromkeys(["zigzag", "zig zag", "zigzags", "zigzagging", "back and forth", "side to side",
                     "wiggle", "oscillate", "wave", "waves", "waving", "sine wave", "weave", "wavy",
                     "serpentine", "meander", "meandering", "s curve", "s shape",
                     "s shaped", "wobble", "sway", "swerve", "slalom"],
                    "no constraint type for a zig-zag or oscillation"),
    **dict.fromkeys(["circle", "circles", "loop", "loops", "figure eight", "figure of eight", "orbit",
                     "circling", "looping", "circular", "semicircle", "semi circle", "half circle", "arc",
                     "arcs", "ellipse", "an oval", "figure 8", "square shape", "square path", "in a square",
                     "triangular", "rectangular", "star shape", "u turn", "loop the loop", "figure"],
                    "no constraint type for a loop, circle or other shape"),
    **dict.fromkeys(["rotate", "rotation", "rotating", "turn around", "spin", "spinning", "tilt",
                     "mirror", "flip", "degrees", "degree", "rotated", "mirrored", "mirror image",
                     "flipped", "flipping", "reflect", "reflected", "reflecting", "reflection", "upside down",
                     "transpose", "inverted", "invert", "swap", "turn the path", "pivot", "yaw",
                     "turn the whole path", "turn the entire path", "turn the trajectory",
                     "turn the whole trajectory",
                     "orientation"],
                    "no constraint type rotates or mirrors the path"),
    **dict.fromkeys(["waypoints", "waypoint", "more points", "fewer points", "resample", "points", "samples",
                     "sample points", "downsample", "upsample", "subsample", "densify", "resolution",
                     "interpolate", "discretize", "discretise", "keyframes"],
                    _WAYPOINTS),
    **dict.fromkeys(["smoother", "smooth", "sharper", "sharp", "straighter", "straight",
                     "curvy", "curvier", "corners", "corner", "turns", "curves", "curve", "jerky",
                     "straighten"], _SHAPE),
    **dict.fromkeys(["stop", "pause", "wait", "halt", "stand still", "freeze", "stop at", "stop by", "stops",
                     "stopping", "pausing", "waiting", "pauses"], _STOP),
    **dict.fromkeys(["linger", "lingering", "dwell", "dwelling", "idle", "hover in place", "hover there",
                     "hover still", "hovering in place", "stay still", "remain still", "hold still",
                     "keep still",
                     "sit still", "stay put", "hold position", "hold your position", "hold the position",
                     "loiter", "rest there", "stay there for"], _DWELL),
    **dict.fromkeys(["overshoot", "continue past", "go beyond", "go past the end", "extend the path",
                     "extend", "extension", "beyond the goal", "past the goal", "past the end",
                     "before the start", "before starting", "prepend", "append"], _BEYOND),
    **dict.fromkeys(["pick", "pick up", "grab", "grasp", "place", "put", "release", "open the gripper",
                     "close the gripper", "pour", "lift up", "hand over", "hold", "carry",
                     "throw", "press"], _MANIPULATION),
    **dict.fromkeys(["reverse", "in reverse", "return to the start", "go back to the start", "repeat",
                     "retrace"], "no constraint type reverses or repeats the path"),
    **dict.fromkeys(["between", "in between"], "no constraint type for passing between two objects"),
    **dict.fromkeys(["the middle", "the center", "the centre", "in the middle", "the edge", "the edges",
                     "halfway", "half way", "midway", "mid way", "midpoint", "mid point", "half of the way",
                     "part of the way", "partway", "part way"],
                    "no constraint type for a region of the workspace or the path ('the middle', 'the edge', "
                    "'halfway')"),
    **dict.fromkeys(["jump", "dance", "shake", "bounce", "hop", "vibrate"],
                    "no constraint type for that motion"),
    **dict.fromkeys(["diagonal", "diagonally"], "a diagonal is not one direction; say e.g. 'left and up'"),
    **dict.fromkeys(["shorter", "longer", "shorten", "lengthen"],
                    "no constraint type changes the path's length"),
}

# fmt: on


@dataclass(frozen=True)
class Entry:
    """One phrase's meaning: its ``category`` and a payload (an :class:`Action`, a weight, a reason)."""

    category: str
    value: Any = None


def phrase_table() -> dict[tuple[str, ...], Entry]:
    """All phrases as word tuples -> :class:`Entry`. Later categories never override earlier ones.

    Order of precedence for a phrase listed twice: unsupported, halt, duration, profile, action, end,
    time, bound, intensity, too, negation, emphasis, hedge, anaphor, determiner, cue, filler.
    """
    table: dict[tuple[str, ...], Entry] = {}

    def add(phrases: Any, category: str, value: Any = None) -> None:
        items = phrases.items() if isinstance(phrases, dict) else ((p, value) for p in phrases)
        for phrase, payload in items:
            table.setdefault(tuple(phrase.split()), Entry(category, payload))

    add(UNSUPPORTED, "unsupported")
    add(HALTS, "halt")
    add(DURATIONS, "duration")
    add(PROFILE_WORDS, "profile")
    add(ACTIONS, "action")
    add(PATH_ENDS, "end")
    add(TIME_WORDS, "time")
    add(BOUNDS, "bound")
    add(INTENSITY, "intensity")
    add(TOO, "too")
    add(NEGATIONS, "negation")
    add(EMPHASIS, "emphasis")
    add(HEDGES, "hedge")
    add(ANAPHORS, "anaphor")
    add(PLURAL_DETERMINERS, "determiner", True)
    add(DETERMINERS, "determiner", False)
    add(CUES, "cue")
    add(FILLERS, "filler")
    return table
