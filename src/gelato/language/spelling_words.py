"""Common English words that are no misspelling of a word of the parser's vocabulary (:mod:`.spelling`).

A word listed here is known, never corrected: "since" is not "sine", "white" not "while", "loose" not
"lose", "track" not "trace". The list holds the everyday words a single edit away from a word of the
tables (their inflected forms are known through their stems).
"""

from __future__ import annotations

__all__ = ["ENGLISH_WORDS"]

# fmt: off
ENGLISH_WORDS: frozenset[str] = frozenset([
    "absolute", "since", "size", "continuity", "acceptance", "additive", "allowance", "alone", "among",
    "approximate", "bands", "binds", "black", "blind", "bounding", "brackets", "breaking", "breeds",
    "broke", "caller", "case", "cast", "chance", "channel", "chose", "cold", "combine", "confirm",
    "consistency", "const", "cone", "core", "deadline", "declare", "degenerate", "density", "derive",
    "directory", "distinct", "distinction", "dragging", "dying", "eighth", "ellipsis", "encoding", "event",
    "extent", "fail", "farthest", "fifth", "file", "fill", "filler", "film", "filter", "fix", "flour",
    "flow", "fork", "generate", "given", "gong", "graded", "headline", "importance", "import", "include",
    "indent", "jerk", "kinda", "large", "lead", "learn", "list", "literal", "locative", "logger", "look",
    "main", "mean", "meant", "minus", "model", "mount", "negation", "newer", "optional", "outlive",
    "overlay", "overfly", "parameter", "parse", "paint", "pint", "plane", "plan", "plate", "play", "port",
    "print", "process", "prose", "quiet", "quite", "radial", "read", "record", "recover", "refuse",
    "reject", "relation", "remote", "repair", "replace", "replay", "report", "reset", "resolve", "restate",
    "reversal", "root", "save", "scope", "seed", "seen", "segment", "segmenter", "serve", "session",
    "seventh", "shade", "share", "shot", "should", "shouldn", "show", "sign", "simple", "simplest", "sixth",
    "slide", "slot", "small", "smallest", "sorta", "sparse", "spoon", "stale", "startle", "state", "stat",
    "steep", "strong", "subtraction", "swung", "taken", "terminal", "thin", "think", "throughput", "thrown",
    "tie", "torch", "track", "tracking", "trade", "traverse", "tree", "tune", "wall", "wfile", "white",
    "whose", "wibble", "widen", "win", "world", "ever", "even", "every", "hole", "feel", "nice", "hard",
    "stem", "wish", "math", "lamp", "loose", "lost", "lone", "love", "lover", "cover", "clover", "river",
    "fever", "never", "sever", "liver", "giver", "diver", "hover", "mover", "rover", "sure", "pure", "cure",
    "lure", "quicker", "sooner", "later", "latter", "litter", "letter", "better", "bitter", "butter",
    "batter", "matter", "meter", "metre", "plaice", "slice", "price", "prize", "pride", "bride", "broad",
    "board", "boat", "coat", "goat", "moat", "gain", "again", "grain", "drain", "brain", "train", "trail",
    "trial", "tail", "tale", "tall", "tell", "till", "toll", "wall", "well", "will", "wild", "mild", "mind",
    "find", "kind", "bind", "wind", "wine", "mine", "line", "lime", "time", "tame", "same", "came", "come",
    "home", "dome", "some", "sole", "hole", "pole", "role", "rule", "mule", "cart", "card", "care", "core",
    "bore", "more", "mare", "mere", "here", "hire", "wire", "fire", "tire", "tore", "wore", "spot", "spit",
    "spat", "slat", "slit", "slot", "shut", "shout", "short", "sport", "sort", "soft", "sift", "gift",
    "lift", "left", "loft", "lofty"
])
# fmt: on
