"""Words about the whole path rather than one place on it: its ends, a time on it, a speed profile,
coming to rest, and durations (which no constraint type takes).
"""

from __future__ import annotations

__all__ = ["DURATIONS", "HALTS", "PATH_ENDS", "PROFILE_WORDS", "TIME_WORDS"]

# fmt: off
#: the ends of the path, as verbs ("end higher", "start further right") or nouns ("move the goal",
#: "slow down towards the end") -> "start", "goal" or "both". Never object names.
PATH_ENDS: dict[str, str] = {
    **dict.fromkeys(
        ["start", "starts", "the start", "starting point", "starting position", "starting pose",
         "starting location", "start point", "start position", "start pose", "start location",
         "initial point", "initial position", "initial pose", "initial location", "first point",
         "first waypoint", "first pose", "beginning", "begin", "begins", "start off", "starting off",
         "starting", "very start", "very beginning", "outset", "at first", "initially", "first part",
         "first half",
         "first section", "first stretch", "early part", "start of the path", "start of the trajectory",
         "start of the motion", "beginning of the path", "beginning of the trajectory",
         "beginning of the motion", "beginning of the movement", "start of the movement", "set off",
         "sets off", "setting off", "move off", "moving off", "moves off", "get going", "getting going"],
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
         "ends up", "ending up", "finish up", "wind up", "winds up", "finishing", "finished", "you finish",
         "you are done", "you're done"],
        "goal",
    ),
    **dict.fromkeys(
        ["both ends", "either end", "both endpoints", "the two ends", "start and end", "start and goal",
         "start and finish", "beginning and end", "start and end points", "start and goal positions",
         "ends of the path", "both end points", "both the start and the end", "both the start and the goal"],
        "both",
    ),
}  # fmt: skip
#: "after" / "before" a time on the path: with the goal (the start) it is beyond the path; "until" (and
#: "after") with an object: a section of the path (:mod:`gelato.language.edit_clauses`).
TIME_WORDS: dict[str, str] = {
    **dict.fromkeys(
        ["after", "once", "upon", "beyond", "after you", "once you", "as soon as", "having"], "after"
    ),
    **dict.fromkeys(["before", "prior to", "before you"], "before"),
    **dict.fromkeys(["until", "till", "up until", "until you", "till you", "up to the point where",
                     "until the point where", "as long as you have not"], "until"),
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
                     "build up speed", "gain speed", "gather speed", "gaining speed", "ramping up",
                     "ramping up the speed", "building up speed", "gathering speed"], "accelerate"),
    **dict.fromkeys(["slower and slower", "ramp down", "ramp down the speed", "wind down", "taper off",
                     "lose speed", "losing speed", "bleed off speed", "ramping down",
                     "ramping down the speed", "winding down", "tapering off", "bleeding off speed"],
                    "decelerate"),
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

# fmt: on
