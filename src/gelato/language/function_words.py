"""The small words around a change and its object: how strongly, whether negated or excessive,
how important, bounded how, which noun phrase names an object, and which words carry nothing.
"""

from __future__ import annotations

__all__ = [
    "ANAPHORS",
    "BOUNDS",
    "CUES",
    "DETERMINERS",
    "EMPHASIS",
    "FILLERS",
    "HEDGES",
    "ING_NOUNS",
    "INTENSITY",
    "MOVERS",
    "NEGATIONS",
    "PLURAL_DETERMINERS",
    "REGION_NOUNS",
    "TOO",
]

# fmt: off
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
     "doesn't", "doesnt", "does not", "under no circumstances", "no part of", "no portion of",
     "no section of", "no point of", "no stretch of"]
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
MOVERS = ("you", "yourself", "the path", "the trajectory", "the route", "the motion", "the robot",
           "the arm", "the gripper", "the end effector", "the effector", "the tool", "the hand", "the tcp",
           "the tool tip", "the tip", "your path", "your trajectory", "your arm", "your gripper", "your hand",
           "the robot arm", "the robotic arm", "the manipulator")  # fmt: skip
#: prepositions and verbs after which a noun phrase names an object (the place of the change).
CUES = frozenset(
    ["to", "from", "of", "at", "by", "around", "past", "pass", "passing", "passes", "by the side of",
     "in the proximity of", "in the surrounding of", "in the surroundings of", "in the vicinity of",
     "in the area of", "in the neighbourhood of", "in the neighborhood of", "with", "into", "onto", "on",
     "inside", "inside of", "passed", "gone past", "went past", "gone by", "went by", "got past",
     "getting past", "moved past", "driven past", "cleared",
     "than", "about", "along", "across", "through", "for", "give", "giving", "round", "go past",
     "going past", "go by", "going by", "pass by", "passing by", "get past"]
    # "keep 20 cm between the gripper and the vase": the distance from the robot (or its path) to X
    + [f"between {mover} and" for mover in MOVERS]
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
     # "confine the motion to the first quadrant", "limit z to 1.2 m"
     "confine", "confined", "restrict", "restricted", "constrain", "constrained",
     "limit", "cap", "clamp",
     # "once the X is behind you / the robot": passed (PASSING), no move back
     "behind us", "behind me", "behind it", *(f"behind {mover}" for mover in MOVERS),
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
     # "over the full length of the path": the whole path
     *(f"{over} the {whole}length{of}" for over in ("over", "along", "across", "for", "throughout")
       for whole in ("", "full ", "whole ", "entire ") for of in ("", " of the path", " of the trajectory",
                                                                  " of the motion", " of the route")),
     # "where it currently ends", "where the path finishes now": the end of the path as it is
     *(f"{where} {subject} {now}{verb}{later}"
       for where in ("where", "the point where", "the place where")
       for subject in ("it", "the path", "the trajectory", "the motion", "the route", "you")
       for verb in ("ends", "finishes", "stops", "terminates", "starts", "begins", "end", "finish", "stop",
                    "start", "begin")
       for now, later in (("", ""), ("currently ", ""), ("now ", ""), ("presently ", ""), ("", " now"),
                          ("", " currently"), ("", " at the moment"))),
     "than it does now", "than now", "than currently", "than it currently does", "than before",
     "than it is now", "from its current position", "from where it is", "from where it is now",
     "never stop", "don't stop", "do not stop", "without stopping", "no stopping", "keep moving",
     "don't pause", "without pausing", "never pause",
     "its current position", "than the original", "than originally", "than the current one", "you've",
     "we've", "i've", "another", "a further", "an additional", "additional", "velocity profile",
     "speed profile", "a velocity profile", "a speed profile", "profile", "=", "carry on", "carry on going",
     "run on", "roll on",
     "a few centimetres", "a few centimeters", "a few cm", "a few millimetres", "a few millimeters",
     "a few mm", "a few inches", "a couple of centimetres", "a couple of centimeters", "a couple of cm",
     "a few more centimetres", "a few more centimeters", "some centimetres", "some centimeters",
     "keep going straight", "continue straight", "carry on straight", "straight on", "keep straight on",
     "going straight", "go straight on", "until you reach the goal", "until you reach the end",
     "until you get to the goal", "until you get to the end", "until reaching the goal",
     "until reaching the end",
     "until the goal", "till the goal", "until you arrive at the goal", "up to the goal", "up to the end",
     "all the way to the goal", "an extra"]
)

#: nouns for the space around an object ("in close *vicinity* of the mug", "the *area* around the vase"):
#: never objects themselves; the object follows them.
REGION_NOUNS = frozenset(
    ["vicinity", "proximity", "neighbourhood", "neighborhood", "surroundings", "surrounding", "area",
     "region", "zone", "side", "sides", "perimeter", "periphery", "environment", "presence", "outskirts",
     "direction", "immediate vicinity", "general area", "general direction", "spot", "location",
     "position", "place", "circumference", "outline", "boundary", "border", "airspace", "volume"]
)  # fmt: skip

#: words in -ing that are nouns or prepositions, never a verb's form ("the ceiling", "during", "the
#: timing"): they open no participle clause, and may head a noun phrase
ING_NOUNS = frozenset(
    ["thing", "something", "anything", "nothing", "everything", "during", "according", "including",
     "excluding", "regarding", "concerning", "considering", "following", "notwithstanding", "pending",
     "barring", "morning", "evening", "ceiling", "building", "string", "spring", "railing", "painting",
     "drawing", "clothing", "bedding", "pudding", "icing", "topping", "lighting", "seating", "shelving",
     "flooring", "packaging", "wedding", "sibling", "darling", "duckling", "sapling", "awning", "opening",
     "landing", "housing", "setting", "settings", "bearing", "fitting", "casing", "tubing", "wiring",
     "ring", "king", "wing", "sing", "sling", "bring", "swing", "timing", "spacing", "padding",
     "fencing", "tiling", "plating", "coating", "stuffing", "filling"]
)

# fmt: on
