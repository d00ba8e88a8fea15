"""The embedded parser's word tables: which phrases carry which meaning.

Every table maps a phrase (lower-case words separated by spaces, as :mod:`gelato.language.tokens`
produces them) to its meaning. :func:`phrase_table` merges them into one lookup of word tuples that
the clause tagger matches longest-first, so "slow down" wins over "down" and "pick up the pace" over
"pick".

The tables live by meaning: verbs and direction words in :mod:`gelato.language.action_words`, the
small words around a change and its object in :mod:`gelato.language.function_words`, words about the
whole path in :mod:`gelato.language.path_words`; this module holds the clause connectives, the phrases
no constraint type can express, and the merged lookup. Every table is importable from here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from gelato.language.action_words import ACTIONS, MANNERS, Action
from gelato.language.edit_words import (
    AXES,
    LATERAL,
    LIMITS,
    NOT_OVER,
    PATTERN_PARAMS,
    PATTERN_SPANS,
    PATTERNS,
    PROFILE_KINDS,
    QUADRANTS,
    SLOPES,
    SMOOTHING,
    STOPS,
    TURNS,
)
from gelato.language.function_words import (
    ANAPHORS,
    BOUNDS,
    CUES,
    DETERMINERS,
    EMPHASIS,
    FILLERS,
    HEDGES,
    INTENSITY,
    NEGATIONS,
    PLURAL_DETERMINERS,
    REGION_NOUNS,
    TOO,
)
from gelato.language.morphology import with_inflections
from gelato.language.path_words import DURATIONS, HALTS, PATH_ENDS, PROFILE_WORDS, TIME_WORDS

__all__ = [
    "ACTIONS",
    "ANAPHORS",
    "BOUNDS",
    "CONNECTIVES",
    "CUES",
    "DETERMINERS",
    "DURATIONS",
    "EDIT_CATEGORIES",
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


# fmt: off
#: clause connectives at which an instruction splits into clauses (punctuation splits too).
CONNECTIVES = frozenset(
    ["and", "but", "then", "and then", "but then", "while", "when", "whenever", "also", "and also",
     "plus", "afterwards", "after that", "and after that", "finally", "and finally", "lastly",
     "first", "firstly", "first of all", "secondly", "thirdly", "though", "although", "however",
     "meanwhile", "in addition", "additionally", "as well as", "whereas", "except", "except for",
     "apart from", "other than", "where", "subsequently", "thereafter", "or", "nor", "as well", "if",
     "wherever", "every time", "each time"]
)
#: connectives whose clause only says where the previous (or next) change applies.
SUBORDINATORS = frozenset(["while", "when", "whenever", "where", "except", "except for", "apart from",
                           "other than", "if", "wherever", "every time", "each time"])

#: clauses no constraint type can express -> the reason reported in ``unsupported``.
_WAYPOINTS = "the number of waypoints is fixed by the input trajectory"
_SHAPE = "no constraint type changes the path's curvature or smoothness"
_MANIPULATION = "grasping and manipulation are not trajectory constraints"
_STOP = "pausing or waiting is not a constraint type (speeds stay positive along the path)"
_DWELL = "no constraint type for dwelling, hovering or waiting (speeds stay positive along the path)"
_BEYOND = "the path ends at its goal and begins at its start: nothing can be added beyond them"
UNSUPPORTED: dict[str, str] = {
    **dict.fromkeys(["spiral", "spirals", "helix", "corkscrew", "spiralling", "spiraling", "swirl",
                     "swirls"], "no constraint type for a spiral"),
    **dict.fromkeys(["back and forth", "meander", "meandering", "s curve", "s shape", "s shaped", "wobble",
                     "sway", "swerve", "to and fro"],
                    "no constraint type for that oscillation (a zigzag or a sine across the path is one: "
                    "'zigzag with 2 cm amplitude')"),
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
    **dict.fromkeys(["straighter", "straight", "curvy", "curvier", "curve", "jerky", "straighten"], _SHAPE),
    **dict.fromkeys(["straights", "straight parts", "straight segments", "straight sections",
                     "straight stretches", "straight bits", "straightaways"],
                    "no constraint type changes the speed on the straight parts (in the turns it does: 'slow "
                    "down in the sharp turns')"),
    **dict.fromkeys(["pause", "wait", "stand still", "pausing", "waiting", "pauses", "waits",
                     "stop and wait", "stop and pause"], _STOP),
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
                     "retrace", "return", "returns", "returning", "go back to where",
                     "back to where you started",
                     "back to where it started", "back to where you began", "back to where you were",
                     "back to the beginning", "back to the starting point", "back to the start",
                     "where you started", "where it started", "where you began"],
                    "no constraint type reverses or repeats the path"),
    **dict.fromkeys(["between", "in between"], "no constraint type for passing between two objects"),
    **dict.fromkeys(["the middle", "the center", "the centre", "in the middle", "the edge", "the edges",
                     "halfway", "half way", "midway", "mid way", "midpoint", "mid point", "half of the way",
                     "part of the way", "partway", "part way"],
                    "no constraint type for a region of the workspace or the path ('the middle', 'the edge', "
                    "'halfway')"),
    **dict.fromkeys(["jump", "dance", "shake", "bounce", "hop", "vibrate"],
                    "no constraint type for that motion"),
    **dict.fromkeys(["diagonal", "diagonally"], "a diagonal is not one direction; say e.g. 'left and up'"),
    **dict.fromkeys(["shorter", "longer", "shorten", "lengthen", "elongate", "prolong", "truncate"],
                    "no constraint type changes the path's length"),
    # normalise_polite: "carry on as it was", "then resume normal speed" (dropped beside a change of a part)
    "resume normal speed": "the rest of the path keeps its speed anyway; there is nothing to change",
    # normalise_spec: "keep the endpoints fixed" (dropped beside edits that keep the ends)
    "endpoints fixed": "the ends of the path stay where they are unless an edit moves them",
    # a signed axis left after normalise_ros.signed_axes: no direction word of the scene lies along it, or a
    # part of the path along a horizontal axis ("+x segments")
    **dict.fromkeys(["+x", "-x", "+y", "-y", "+z", "-z"],
                    "no direction word of the scene's axes lies along this signed axis here"),
    **dict.fromkeys(["tool frame", "gripper frame", "camera frame", "sensor frame", "local frame",
                     "wrist frame", "hand frame", "body frame", "tool coordinates", "camera coordinates"],
                    "directions are read in the scene's frame; another frame (the tool's, a camera's) is not "
                    "known"),
}

# fmt: on

#: the categories of the words of issue #21 (:mod:`gelato.language.edit_words`), read by
#: :mod:`gelato.language.edit_clauses` rather than by the clause grammar.
EDIT_CATEGORIES = frozenset(
    [
        "not_over",
        "quadrant",
        "limit",
        "stop",
        "smoothing",
        "turn",
        "slope",
        "pattern",
        "pattern_param",
        "lateral",
        "axis",
    ]
)


@dataclass(frozen=True)
class Entry:
    """One phrase's meaning: its ``category`` and a payload (an :class:`Action`, a weight, a reason)."""

    category: str
    value: Any = None


def phrase_table() -> dict[tuple[str, ...], Entry]:
    """All phrases as word tuples -> :class:`Entry`. Later categories never override earlier ones.

    Order of precedence for a phrase listed twice: unsupported, the words of the edits of issue #21
    (not_over, quadrant, limit, stop, smoothing, turn, slope, pattern, pattern_param, lateral, axis),
    halt, duration, profile, action, end, time, bound, intensity, too, negation, emphasis, hedge,
    anaphor, determiner, cue, filler. Last, the inflected forms of the phrases that start with a verb
    (:func:`~gelato.language.morphology.with_inflections`: "lifting" as "lift", "slowed down" as "slow
    down"), each with its verb's meaning, where no table lists the form itself.
    """
    table: dict[tuple[str, ...], Entry] = {}

    def add(phrases: Any, category: str, value: Any = None) -> None:
        items = phrases.items() if isinstance(phrases, dict) else ((p, value) for p in phrases)
        for phrase, payload in items:
            table.setdefault(tuple(phrase.split()), Entry(category, payload))

    add(UNSUPPORTED, "unsupported")
    add(NOT_OVER, "not_over")
    add(QUADRANTS, "quadrant")
    add(LIMITS, "limit")
    add(STOPS, "stop")
    add(SMOOTHING, "smoothing")
    add(TURNS, "turn")
    add(SLOPES, "slope")
    add(PATTERNS, "pattern")
    add(PATTERN_PARAMS, "pattern_param")
    add(LATERAL, "lateral")
    add(AXES, "axis")
    add(PROFILE_KINDS, "profile")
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
    add(PATTERN_SPANS, "filler")
    for form, phrase in with_inflections(table).items():
        table.setdefault(form, table[phrase])
    return table
