"""Words of the edits beyond one constraint per object (issue #21, docs/edits.md): stopping early,
turns and corners, smoothing, slopes, patterns, never over an object, limits of the workspace,
going on after the goal.

Each table maps a phrase to its meaning; :func:`gelato.language.lexicon.phrase_table` merges them
under their own categories (``stop``, ``turn``, ``smoothing``, ``slope``, ``pattern``, ``pattern_param``,
``lateral``, ``not_over``, ``limit``, ``axis``, ``sign``, ``quadrant``), which the clause grammar leaves
to :mod:`gelato.language.edit_clauses`. A few words are read from the clause's words instead of being
tagged, because they are fillers elsewhere (``CONTINUE`` "keep going", ``PASSING`` "gone past").
"""

from __future__ import annotations

__all__ = [
    "AXES",
    "CONTINUE",
    "LATERAL",
    "LIMITS",
    "NOT_OVER",
    "PASSING",
    "PATTERNS",
    "PATTERN_PARAMS",
    "PATTERN_SPANS",
    "PROFILE_KINDS",
    "QUADRANTS",
    "SIGNS",
    "SLOPES",
    "SMOOTHING",
    "SPEED_ADDING",
    "SPEED_SUBTRACTING",
    "STOPS",
    "TURNS",
]

# fmt: off
#: stopping early (the path is cut where it comes near the object): "stop when you get near the X".
#: With "at the end" / "at the goal" these are a decelerate profile to a stop instead.
STOPS = frozenset(
    ["be at a standstill", "at a standstill",
     "stop", "stops", "halt", "halts", "stop moving", "stop the motion", "stop the path", "stop short of",
     "stop short", "come to a standstill", "cut the path off", "cut off the path", "cut the path short",
     "cut the trajectory off", "cut off the trajectory", "cut the trajectory short", "cut the motion short",
     "cut the motion off", "stop the movement",
     "stop the trajectory", "stop right", "don't go past", "do not go past", "never go past", "not go past",
     "don't go beyond", "do not go beyond", "never go beyond", "don't move past", "do not move past",
     "go no further than", "go no farther than", "go no further", "come no further than", "freeze",
     "stopping", "cease moving", "quit moving", "cease all motion", "stop all motion", "stop travelling",
     "stop traveling", "come to rest",
     # going on past an object refused ("don't continue past the toolbox", "never travel beyond it")
     *(f"{no} {verb} {past}" for no in ("don't", "do not", "never", "not")
       for verb in ("continue", "travel", "proceed", "carry on", "keep going", "keep moving", "get", "run")
       for past in ("past", "beyond"))]
)
#: turns of the path (nouns, and verbs of the path turning); "sharp" alone says the same.
TURNS = frozenset(
    ["turns", "turning", "corner", "corners", "bend", "bends", "curves", "kink", "kinks", "hairpin",
     "hairpins", "the turns", "each turn", "every turn", "a turn", "the turn", "each curve", "every curve",
     "sharp turn", "sharp turns", "sharp corner", "sharp corners", "sharp bend", "sharp bends",
     "sharp curves", "sharp curve", "tight turn", "tight turns", "tight corner", "tight corners",
     "tight bend", "tight bends", "tight curves", "abrupt turns", "abrupt corners", "abrupt bends",
     "changes direction", "change direction", "changes of direction", "change of direction",
     "direction changes", "changes its direction", "turns sharply", "turn sharply", "sharply", "sharp",
     "sharper", "kinked", "kinky", "angular", "jagged", "pointy", "abrupt",
     *(f"{det} {noun}" for det in ("any", "all", "all the", "those", "such", "these")
       for noun in ("turn", "turns", "corner", "corners", "bend", "bends", "curve", "curves")),
     "a curve", "the curve", "each bend", "every bend", "each corner", "every corner"]
)
#: making corners rounder (with a turn word: smooth_corners); with a speed change the turn word wins.
SMOOTHING = frozenset(
    ["smooth", "smooth out", "smoothen", "smoothen out", "smooth over", "smoother", "smoothed", "smoothing",
     "soften", "soften up", "softer", "remove", "get rid of", "eliminate", "take out", "iron out",
     "round off",
     "round out", "rounder", "rounded", "more rounded", "less abrupt", "less sharp", "less angular",
     "less jagged", "less pointy", "less kinked", "blend", "fillet", "ease out", "straighten out",
     "round the corners", "round the corner", "round the turns", "round the bends", "round the sharp corners",
     "round the sharp turns", "round the sharp bends", "round the curves", "round all the corners",
     "round all corners", "round every corner", "round each corner", "round corners", "round off the corners",
     "cut the corners", "cut corners", "cut the sharp corners", "cut across the corners",
     # the sharpness taken away ("take the sharpness out of the corners", "take the edge off the turns")
     "take the sharpness out of", "take the sharpness off", "take the edge off", "take the edges off",
     "remove the sharpness from", "remove the sharpness of", "reduce the sharpness of",
     "take out the sharpness of", "less sharpness in"]
)
#: the smoothing phrases that name their turns too ("round the corners")
SMOOTHING_WITH_TURNS = frozenset(p for p in SMOOTHING if p.startswith(("round ", "cut ")) and p not in
                                 ("round off", "round out"))
#: rising / falling parts of the path (a condition for speed changes: climb).
SLOPES: dict[str, str] = {
    **dict.fromkeys(
        ["uphill", "climbing", "climbs", "ascending", "ascends", "rising", "rises", "on the way up",
         "the way up", "ascent", "ascents", "incline", "inclines", "upslope", "upslopes", "upward slopes",
         "upward slope", "rising segments", "rising parts", "rising sections", "climbs up", "slopes up",
         "sloping up", "gaining height", "gains height", "gaining altitude", "going uphill", "goes uphill",
         "climbing up", "ascending parts", "ascending segments", "upward parts", "upward segments",
         "upward sections", "upward stretches", "as you climb", "as you ascend", "as you rise",
         "as you go up",
         "as you move up", "as it climbs", "as it rises", "as the path climbs", "as the path rises",
         "as the path goes up", "when you climb", "when you ascend", "while you climb", "while you ascend"],
        "rising",
    ),
    **dict.fromkeys(
        ["downhill", "descending", "descends", "falling", "falls", "sinking", "sinks", "on the way down",
         "the way down", "descent", "descents", "decline", "declines", "downslope", "downslopes",
         "downward slopes", "downward slope", "falling segments", "falling parts", "falling sections",
         "slopes down", "sloping down", "losing height", "loses height", "losing altitude", "going downhill",
         "goes downhill", "descending parts", "descending segments", "downward parts", "downward segments",
         "downward sections", "downward stretches", "dropping", "drops", "as you descend", "as you go down",
         "as you move down", "as you drop", "as it descends", "as it falls", "as the path descends",
         "as the path falls", "as the path goes down", "when you descend", "while you descend"],
        "falling",
    ),
}
#: a zigzag or a sine across the direction of motion.
PATTERNS: dict[str, str] = {
    **dict.fromkeys(
        ["zigzag", "zig zag", "zigzags", "zig zags", "zigzagging", "zig zagging", "zigzagged", "zigzaggy",
         "zigzag pattern", "zig zag pattern", "zigzag motion", "zigzag line", "zigzag path", "slalom",
         *(f"{adj} {noun}" for adj in ("zigzag", "zig zag", "triangular")
           for noun in ("wobble", "sway", "swerve", "back and forth", "to and fro", "swaying")),
         "slaloming", "triangle wave", "triangular wave", "sawtooth", "saw tooth", "zigzag shape"],
        "zigzag",
    ),
    **dict.fromkeys(
        ["sine", "sine wave", "sinus", "sinusoid", "sinusoidal", "sinusoidally", "sine curve", "sinewave",
         "sinusoidal pattern", "sine pattern", "sinusoidal motion", "sinusoidal path", "sinusoidal wave",
         "wave", "waves", "wavy", "waving", "wave pattern", "wavy pattern", "wavy line", "wavy path",
         "wave motion", "wavelike", "weave", "weaving", "snake", "snaking", "serpentine", "undulate",
         "undulating", "undulation", "undulations", "oscillate", "oscillating", "oscillation", "wiggle",
         "wiggling", "wiggly", "wavier", "sine shaped", "snake pattern", "serpentine pattern",
         "weaving motion",
         # an oscillation unsupported by itself ("wobble") is the pattern its adjective names
         *(f"{adj} {noun}" for adj in ("sinusoidal", "sine", "sine wave", "sine shaped", "wavy")
           for noun in ("wobble", "sway", "swerve", "meander", "back and forth", "to and fro", "swaying",
                        "wobbling"))],
        "sine",
    ),
}
#: what a number next to a pattern word measures.
PATTERN_PARAMS: dict[str, str] = {
    **dict.fromkeys(["amplitude", "amplitudes", "an amplitude", "the amplitude", "amplitude of",
                     "an amplitude of", "the amplitude of", "deviation", "offset"], "amplitude"),
    **dict.fromkeys(["periods", "period", "cycles", "cycle", "oscillations", "full waves", "wave cycles",
                     "repetitions", "wiggles", "zigzags over the path",
                     *(f"{whole} {noun}" for whole in ("full", "complete", "whole", "entire")
                       for noun in ("periods", "period", "cycles", "cycle", "waves", "oscillations"))],
                    "periods"),
    **dict.fromkeys(["wide", "in width", "peak to peak", "from peak to peak", "total width",
                     "side to side width", "width", "a width of", "the width", "a total width of",
                     "peak to peak amplitude", "a peak to peak amplitude of",
                     *(f"{start}{a} to {b}" for start in ("", "from ") for a, b in
                       (("crest", "trough"), ("trough", "crest"), ("peak", "trough"), ("trough", "peak"),
                        ("crest", "crest"), ("top", "bottom")))], "width"),
    **dict.fromkeys(["wavelength", "wave length", "a wavelength of", "period length"], "wavelength"),
}
#: verbs that lay a pattern's periods along the path ("*spread over* five periods"): they say nothing more
PATTERN_SPANS = frozenset(
    [f"{verb} {over}" for verb in ("spread", "spread out", "distributed", "distribute it", "spaced",
                                   "stretched", "repeated", "laid out", "evenly spread", "evenly spaced",
                                   "evenly distributed")
     for over in ("over", "across", "along")]
    + ["spanning", "spread evenly over", "spread evenly across"]
)
#: a motion from one side to the other: a pattern ("weave left and right").
LATERAL = frozenset(
    ["left and right", "right and left", "side to side", "from side to side", "left to right and back",
     "to the left and right", "to the left and to the right", "to the right and to the left",
     "from left to right and back", "to either side", "to both sides", "on either side", "either side",
     "either way", "each way", "each side", "on each side", "to each side", "both ways"]
)
#: never over the object's footprint (with an object): "stay out of the space above the X".
NOT_OVER = frozenset(
    ["stay out of the space above", "keep out of the space above", "stay out of the airspace above",
     "keep out of the airspace above", "stay out of the area above", "keep out of the area above",
     "stay out of the region above", "keep out of the region above", "stay out of the zone above",
     "keep out of the zone above", "out of the space above", "out of the airspace above",
     "instead of over", "rather than over", "instead of going over", "rather than going over",
     "instead of passing over", "rather than passing over", "instead of above", "rather than above",
     "not over", "never over", "not above", "never above", "never directly above", "not directly above",
     "never right above", "never right over", "avoid the space above", "avoid the airspace above",
     "avoid the area above", "avoid passing over", "avoid going over", "avoid flying over",
     "avoid crossing over", "avoid crossing", "without passing over", "without going over",
     "without flying over", "without crossing over", "without crossing", "keep clear of the space above",
     "stay clear of the space above", "keep clear of the area above", "stay clear of the area above",
     "keep clear of the airspace above", "stay clear of the airspace above", "stay out from above",
     "keep out from above", "out from above", "away from the space above", "away from the area above",
     "stay off the space above", "stay off the space over", "keep off the space above",
     "keep off the space over",
     "stay out of the space over", "keep out of the space over", "stay off the area above"]
)
#: a limit of the workspace with its side: "maximum height" (the path may not go beyond it upwards);
#: "exceed" compares like "higher than" (negated: "never exceed a height of 1.3 m").
LIMITS: dict[str, str] = {
    **dict.fromkeys(
        ["maximum height", "max height", "max. height", "maximum altitude", "maximum elevation",
         "height limit", "height limit of", "a height limit of", "a ceiling of", "ceiling of",
         "exceed a height of", "exceed the height of", "exceed a height", "exceed", "exceeds",
         "higher than a height of", "a maximum height of", "the maximum height", "the max height",
         "upper limit", "an upper limit of", "the upper limit", "top limit", "height cap",
         "cap the height at",
         "limit the height to", "limit the height at", "limit height to", "restrict the height to",
         "cap the height to", "limit the altitude to", "cap the altitude at", "height ceiling",
         # "the maximum allowed height", "the highest permitted altitude"
         *(f"{the}{most} {allowed} {height}" for the in ("", "the ") for most in ("maximum", "max", "highest")
           for allowed in ("allowed", "permitted", "permissible", "allowable", "acceptable", "possible")
           for height in ("height", "altitude", "elevation"))],
        "up",
    ),
    **dict.fromkeys(
        ["minimum height", "min height", "min. height", "minimum altitude", "minimum elevation",
         "a minimum height of", "the minimum height", "the min height", "lower limit", "a lower limit of",
         "the lower limit", "a floor of",
         *(f"{the}{least} {allowed} {height}" for the in ("", "the ")
           for least in ("minimum", "min", "lowest")
           for allowed in ("allowed", "permitted", "permissible", "allowable", "acceptable", "possible")
           for height in ("height", "altitude", "elevation"))],
        "down",
    ),
}
#: the coordinate a limit is about: a world axis, or the height (along ``up``).
AXES: dict[str, str] = {
    **{f"{the}{axis}{noun}": axis for axis in ("x", "y", "z") for the in ("", "the ")
       for noun in ("", " axis", " coordinate", " coordinates", " value", " values", " position",
       " positions",
                    " component", " direction")},
    **dict.fromkeys(["height", "the height", "altitude", "the altitude", "elevation", "the elevation",
                     "your height", "its height", "the path's height", "the z height", "in height"],
                     "height"),
}
#: the sign of a coordinate: "keep x positive" (x >= 0), "y negative" (y <= 0).
SIGNS: dict[str, str] = {
    **dict.fromkeys(["positive", "non negative", "nonnegative", "greater than zero", "above zero",
                     "over zero", "more than zero", ">", ">=", "greater than", "larger than", "bigger than",
                     "greater than or equal to", "at least", "no less than", "not less than", "above",
                     "over", "higher than", "min", "minimum", "a minimum of", "from"], "min"),
    **dict.fromkeys(["negative", "non positive", "nonpositive", "less than zero", "below zero",
                     "under zero", "<", "<=", "less than", "smaller than", "less than or equal to",
                     "at most", "no more than", "not more than", "below", "under", "lower than", "max",
                     "maximum", "a maximum of", "up to", "beneath"], "max"),
}
#: the quadrants of the x-y plane: (x bound, y bound) with "min" (>= 0) or "max" (<= 0).
QUADRANTS: dict[str, tuple[str, str]] = {
    **dict.fromkeys(["first quadrant", "quadrant one", "quadrant i", "positive quadrant",
                     "upper right quadrant", "top right quadrant"], ("min", "min")),
    **dict.fromkeys(["second quadrant", "quadrant two", "quadrant ii", "upper left quadrant",
                     "top left quadrant"], ("max", "min")),
    **dict.fromkeys(["third quadrant", "quadrant three", "quadrant iii", "lower left quadrant",
                     "bottom left quadrant", "negative quadrant"], ("max", "max")),
    **dict.fromkeys(["fourth quadrant", "quadrant four", "quadrant iv", "lower right quadrant",
                     "bottom right quadrant"], ("min", "max")),
}
#: the speed profiles of issue #21 (category ``profile``, before the words of issue #11).
PROFILE_KINDS: dict[str, str] = {
    **dict.fromkeys(
        ["trapezoidal", "trapezoid", "trapezoidal profile", "trapezoidal velocity profile",
         "trapezoidal speed profile", "trapezoid profile", "trapezoidal velocity", "trapezoidal speed",
         "trapezoidal motion profile", "trapezoidal ramp", "trapezium profile", "trapezoidal shape",
         "ramp up cruise ramp down", "accelerate cruise decelerate", "ramp cruise ramp",
         # both ramps said at once ("ramp up and down", "with ramps at both ends")
         "ramp up and down", "ramp up and back down", "ramp up and ramp down", "ramp up and then down",
         "ramp up and down again", "ramped up and down",
         *(f"{ramps} at {both} {end}" for ramps in ("ramps", "ramp", "ramping", "ramped", "speed ramps")
           for both, end in (("both", "ends"), ("each", "end"), ("either", "end"), ("the two", "ends"))),
         # the speed taking the shape ("the speed should follow a trapezoid"): never an object followed
         *(f"{verb} {det}{shape}"
           for verb in ("follow", "follows", "trace", "traces", "take", "takes", "form", "forms", "describe",
                        "describes")
           for det in ("a ", "the ")
           for shape in ("trapezoid", "trapezium", "trapezoidal profile", "trapezoidal shape",
                         "trapezoid shape", "trapezoidal curve"))],
        "trapezoidal",
    ),
    **dict.fromkeys(
        ["constant acceleration", "uniform acceleration", "steady acceleration", "fixed acceleration",
         "constant rate of acceleration", "uniformly accelerated", "uniformly accelerating",
         "linear acceleration", "even acceleration", "a constant acceleration", "the same acceleration",
         "constant acceleration rate", "linearly increasing speed", "a linearly increasing speed"],
        "constant_acceleration",
    ),
    **dict.fromkeys(
        ["constant deceleration", "uniform deceleration", "steady deceleration", "fixed deceleration",
         "constant rate of deceleration", "uniformly decelerated", "uniformly decelerating",
         "linear deceleration", "even deceleration", "a constant deceleration", "the same deceleration",
         "linearly decreasing speed", "a linearly decreasing speed"],
        "constant_deceleration",
    ),
    **dict.fromkeys(["keep the acceleration constant", "the acceleration constant", "acceleration constant",
                     "keep the acceleration steady", "hold the acceleration constant", "constant accel"],
                    "constant_acceleration"),
    **dict.fromkeys(["keep the deceleration constant", "the deceleration constant", "deceleration constant"],
                    "constant_deceleration"),
    **dict.fromkeys(["cruise", "cruising", "cruise speed", "cruising speed", "a cruise speed",
                     "hold the speed",
                     "hold that speed", "hold this speed", "hold the speed steady", "hold the velocity",
                     "keep that speed", "maintain that speed", "maintain the speed"], "constant"),
    **dict.fromkeys(["ramp it up", "ramp the speed up", "ramp speed up", "ramp the velocity up"],
                     "accelerate"),
    **dict.fromkeys(["ramp it down", "ramp the speed down", "ramp speed down", "ramp the velocity down"],
                    "decelerate"),
}
#: words that make a speed change a constant one ("accelerate uniformly": constant_acceleration).
UNIFORMLY = frozenset(["uniformly", "linearly", "evenly", "constantly", "steadily", "at a constant rate",
                       "at a steady rate", "at an even rate", "at a uniform rate", "at a fixed rate",
                       "at the same rate"])
#: going on (read from the words: most are fillers elsewhere, "keep moving" also means "never stop").
CONTINUE = (
    ("carry", "on"), ("continue",), ("continuing",), ("go", "on"), ("keep", "going"), ("keep", "moving"),
    ("keep", "on"), ("proceed",), ("keep", "travelling"), ("keep", "traveling"), ("move", "on"),
    ("go", "further"), ("go", "farther"), ("move", "further"), ("move", "farther"), ("travel", "further"),
    ("carry", "on", "going"), ("continue", "on"), ("push", "on"), ("press", "on"), ("extend",),
    ("overshoot",), ("overrun",), ("go", "past"), ("go", "beyond"), ("move", "past"), ("move", "beyond"),
    ("run", "past"), ("keep", "moving", "on"), ("keep", "heading"), ("continue", "heading"),
    ("keep", "advancing"), ("go", "on", "moving"), ("go", "straight", "on"), ("carry", "straight", "on"),
    ("keep", "going", "straight"), ("continue", "straight"), ("keep", "straight", "on"), ("run", "on"),
    ("roll", "on"), ("keep", "it", "going"), ("follow", "through"),
)
#: words of passing an object ("after passing the bowl", "until you have gone past the mug").
PASSING = frozenset(
    ["pass", "passing", "passed", "passes", "past", "go past", "gone past", "went past", "going past",
     "go by", "gone by", "going by", "went by", "pass by", "passing by", "clear", "cleared", "clearing",
     "reach", "reaching", "reached", "reaches", "get past", "got past", "getting past", "get to",
     "got to", "getting to", "arrive at", "arrived at", "arriving at", "leave", "leaving", "left behind",
     "behind you", "get beyond", "beyond"]
)
#: a speed after one of these is added to the speed ("add 5 cm/s") or taken from it ("subtract 2 cm/s"):
#: a change by an amount, never a speed to keep.
SPEED_ADDING = frozenset(["add", "adding", "plus", "+", "extra", "additional", "another", "an extra",
                          "an additional", "add an extra", "add another", "gain", "gains", "gaining",
                          "gained", "put on", "putting on", "pick up", "picking up"])
SPEED_SUBTRACTING = frozenset(["subtract", "subtracting", "deduct", "deducting", "lose", "losing", "shed",
                               "shedding", "shave", "shaving", "knock", "knocking", "trim", "trimming",
                               "take", "taking", "drop", "dropping", "remove", "removing"])
# fmt: on
