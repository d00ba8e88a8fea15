"""Parser accuracy: exact match per field of the embedded parser, against a keyword baseline.

Three test sets:

1. **LaTTe grammar**: every string LaTTe's command grammar produces for scenes of ImageNet-style object
   names (``gelato.language.latte``), goal 100 %;
2. **compound**: 2-3 grammar strings joined by "and", ", then", "; ", ". " or " but " (seeded), each
   part its own constraint in order;
3. **paraphrases**: the hand-written sets in ``tests/language/data/`` (how people talk: paraphrases,
   negation, metric amounts, compound sentences, anaphora, grounding, unsupported parts), goal >= 90 %.

A constraint's fields are ``type``, ``direction``, ``target``, ``intensity`` and ``metrics`` (all
metric fields together); ``importance`` is checked only where a case marks it ("high": above 1).
Expected and parsed constraints are compared in order. An instruction matches exactly when every
field of every constraint matches, the counts agree, the number of unsupported parts agrees (where
given) and an expected error (unknown / ambiguous object, empty) is raised.

The baseline is a keyword spotter (the first direction word, the best fuzzy-matching object name,
one constraint per instruction), measured in the same run.

Run: ``python benchmarks/parser_accuracy.py`` (about a minute on one core).
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from rapidfuzz import fuzz, process

from gelato.errors import AmbiguousObjectError, GelatoError, InputError, UnknownObjectError
from gelato.language import parse_instruction
from gelato.language.latte import latte_commands
from gelato.scene import scene_from_dict

DATA = Path(__file__).resolve().parents[1] / "tests" / "language" / "data"
FIELDS = ("type", "direction", "target", "intensity", "metrics")
METRICS = ("min_distance", "max_distance", "amount", "factor", "within", "clearance")

#: ImageNet-1k class synonyms of the kind LaTTe samples (several contain grammar words).
IMAGENET_NAMES = [
    "Eskimo dog", "orang", "Paralithodes camtschatica", "black and gold garden spider", "jack-o'-lantern",
    "go-kart", "three-toed sloth", "passenger car", "walking stick", "little blue heron", "speedboat",
    "hen-of-the-woods", "potter's wheel", "pickup truck", "crane", "fly", "pick", "stopwatch", "drake",
    "Granny Smith", "hot pot", "upright piano", "bow tie", "tiger shark", "goldfish", "great white shark",
    "cock", "ostrich", "bald eagle", "tree frog", "loggerhead", "African chameleon", "king snake",
    "garden spider", "tarantula", "peacock", "toucan", "flamingo", "king penguin", "grey whale",
    "Chihuahua", "golden retriever", "Siberian husky", "tabby cat", "snow leopard", "ladybug",
    "monarch butterfly", "starfish", "sea urchin", "wood rabbit", "hippopotamus", "water buffalo",
    "bighorn sheep", "giant panda", "lesser panda", "coffee mug", "beer glass", "wine bottle",
    "water jug", "teapot", "frying pan", "soup bowl", "vase", "space shuttle", "airliner",
    "mountain bike", "traffic light", "street sign", "crash helmet", "cowboy hat",
]  # fmt: skip


# -- scoring -----------------------------------------------------------------------------------
@dataclass
class Report:
    """Scores of one test set."""

    instructions: int = 0
    exact: int = 0
    field_hits: dict[str, int] = field(default_factory=dict)
    field_totals: dict[str, int] = field(default_factory=dict)
    failures: list[tuple[str, Any, Any]] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def exact_rate(self) -> float:
        return self.exact / max(self.instructions, 1)

    @property
    def field_rates(self) -> dict[str, float]:
        return {k: self.field_hits.get(k, 0) / n for k, n in self.field_totals.items() if n}

    def count(self, name: str, hit: bool) -> None:
        self.field_totals[name] = self.field_totals.get(name, 0) + 1
        self.field_hits[name] = self.field_hits.get(name, 0) + int(hit)


def _value(c: dict[str, Any] | None, name: str) -> Any:
    if c is None:
        return "<missing>"
    if name == "intensity":
        return round(float(c.get("intensity", 1.0)), 6)
    if name == "direction":
        return None if c.get("type") in ("above", "below") else c.get("direction")
    if name == "metrics":
        return {k: round(float(c[k]), 4) for k in METRICS if c.get(k) is not None}
    return c.get(name)


def _compare(report: Report, expected: Sequence[dict[str, Any]], got: Sequence[dict[str, Any]]) -> bool:
    exact = len(expected) == len(got)
    for i, e in enumerate(expected):
        g = got[i] if i < len(got) else None
        for name in FIELDS:
            hit = g is not None and _value(e, name) == _value(g, name)
            report.count(name, hit)
            exact &= hit
        if "importance" in e:
            importance = 1.0 if g is None else float(g.get("importance", 1.0))
            hit = g is not None and (importance > 1.0 if e["importance"] == "high" else importance == 1.0)
            report.count("importance", hit)
            exact &= hit
    return exact


_ERRORS: dict[type[Exception], str] = {
    UnknownObjectError: "unknown",
    AmbiguousObjectError: "ambiguous",
    InputError: "empty",
}


def _run(
    parser: Callable[[str, Any], dict[str, Any]], text: str, scene: Any
) -> tuple[dict[str, Any] | None, str | None]:
    try:
        return parser(text, scene), None
    except GelatoError as exc:
        return None, next((v for k, v in _ERRORS.items() if isinstance(exc, k)), type(exc).__name__)


def score_cases(
    data: dict[str, Any], parser: Callable[[str, Any], dict[str, Any]] = parse_instruction
) -> Report:
    """Score a paraphrase file's cases (see the module docstring)."""
    scenes = {name: scene_from_dict(raw, source=name) for name, raw in data["scenes"].items()}
    report = Report()
    start = time.perf_counter()
    for case in data["cases"]:
        report.instructions += 1
        out, error = _run(parser, case["text"], scenes[case["scene"]])
        if "error" in case:
            hit = error == case["error"]
            report.count("error", hit)
        else:
            got = out["constraints"] if out else []
            hit = _compare(report, case["expect"], got) and error is None
            wanted = case.get("unsupported", 0)
            if wanted is not None:
                ok = out is not None and len(out["unsupported"]) == wanted
                report.count("unsupported", ok)
                hit &= ok
        report.exact += int(hit)
        if not hit:
            report.failures.append((case["text"], case.get("expect", case.get("error")), out or error))
    report.seconds = time.perf_counter() - start
    return report


def score_grammar(groups: Sequence[Sequence[str]], parser: Callable[[str, Any], dict[str, Any]], *,
                  compound: int = 0, seed: int = 0) -> Report:  # fmt: skip
    """Every grammar string per group of names (or, with ``compound`` > 0, that many joined commands)."""
    report = Report()
    rng = np.random.default_rng(seed)
    joiners = [" and ", ", then ", "; ", ". ", " but "]
    start = time.perf_counter()
    for names in groups:
        commands = list(latte_commands(names))
        if compound:
            picks = [[commands[int(j)] for j in rng.choice(len(commands), size=int(rng.integers(2, 4)))]
                     for _ in range(compound)]  # fmt: skip
        else:
            picks = [[c] for c in commands]
        for parts in picks:
            text = parts[0].text
            for part in parts[1:]:
                text = text.rstrip() + str(rng.choice(joiners)) + part.text
            report.instructions += 1
            out, error = _run(parser, text, list(names))
            got = out["constraints"] if out else []
            hit = _compare(report, [p.expected for p in parts], got) and error is None
            hit &= out is not None and not out["unsupported"]
            report.exact += int(hit)
            if not hit:
                report.failures.append((text, [p.expected for p in parts], out or error))
    report.seconds = time.perf_counter() - start
    return report


# -- the keyword baseline ----------------------------------------------------------------------
_KEYWORDS = [
    ("closer", ("distance", "closer")), ("approach", ("distance", "closer")),
    ("near", ("distance", "closer")), ("further", ("distance", "farther")),
    ("away", ("distance", "farther")), ("avoid", ("distance", "farther")),
    ("faster", ("speed", "faster")), ("speed up", ("speed", "faster")),
    ("increase the speed", ("speed", "faster")), ("slower", ("speed", "slower")),
    ("slow", ("speed", "slower")), ("reduce the speed", ("speed", "slower")),
    ("left", ("cartesian", "left")), ("right", ("cartesian", "right")), ("front", ("cartesian", "front")),
    ("back", ("cartesian", "back")), ("top", ("cartesian", "up")), ("upper", ("cartesian", "up")),
    ("up", ("cartesian", "up")), ("higher", ("cartesian", "up")), ("bottom", ("cartesian", "down")),
    ("down", ("cartesian", "down")), ("lower", ("cartesian", "down")), ("above", ("above", None)),
    ("over", ("above", None)), ("below", ("below", None)), ("under", ("below", None)),
]  # fmt: skip


def keyword_baseline(text: str, scene: Any) -> dict[str, Any]:
    """One constraint: the first keyword found, the best fuzzy object name, intensity by keyword."""
    low = text.lower()
    hits = [(low.find(k), k, v) for k, v in _KEYWORDS if k in low]
    if not hits:
        return {"constraints": [], "unsupported": [{"text": text, "reason": "no keyword"}]}
    _, _, (ctype, direction) = min(hits)
    names = list(getattr(scene, "names", scene))
    c: dict[str, Any] = {"type": ctype, "direction": direction, "intensity": 1.0}
    if any(w in low for w in ("a bit", "a little", "slightly")):
        c["intensity"] = 0.7
    elif any(w in low for w in ("much", "a lot", "very")):
        c["intensity"] = 1.5
    best = process.extractOne(low, names, scorer=fuzz.partial_ratio) if names else None
    if best and best[1] >= 80 and (ctype in ("distance", "above", "below") or " the " in low):
        c["target"] = best[0]
    return {"constraints": [c], "unsupported": []}


# -- report ------------------------------------------------------------------------------------
def _line(name: str, r: Report, base: Report) -> str:
    rates = r.field_rates
    fields = "  ".join(f"{k} {100 * v:5.1f}%" for k, v in rates.items())
    per_ms = 1e3 * r.seconds / max(r.instructions, 1)
    base_ms = 1e3 * base.seconds / max(base.instructions, 1)
    return (f"{name:<22} n={r.instructions:<6} exact {100 * r.exact_rate:5.1f}% "
            f"(keyword baseline {100 * base.exact_rate:5.1f}%, "
            f"{100 * (r.exact_rate - base.exact_rate):+.1f} pts)  "
            f"{per_ms:.2f} ms/instr (baseline {base_ms:.3f}, x{per_ms / max(base_ms, 1e-9):.0f})\n"
            f"{'':<22} {fields}")  # fmt: skip


def main(argv: Sequence[str] = ()) -> int:
    quick = "--quick" in argv
    groups = [IMAGENET_NAMES[i : i + 6] for i in range(0, len(IMAGENET_NAMES), 6)]
    if quick:
        groups = groups[:2]
    sets: list[tuple[str, Callable[[Callable[[str, Any], dict[str, Any]]], Report]]] = [
        ("LaTTe grammar", lambda p: score_grammar(groups, p)),
        ("LaTTe compound", lambda p: score_grammar(groups, p, compound=100, seed=42)),
    ]
    for path in sorted(DATA.glob("paraphrases*.json")):
        data = json.loads(path.read_text(encoding="utf-8"))
        sets.append((path.stem, lambda p, d=data: score_cases(d, p)))
    print(f"parser accuracy (exact match per field); scenes of {len(IMAGENET_NAMES)} ImageNet-style names")
    failures: list[tuple[str, Any, Any]] = []
    for name, run in sets:
        ours, base = run(parse_instruction), run(keyword_baseline)
        print(_line(name, ours, base))
        failures += [(name, *f) for f in ours.failures]
    if "--failures" in argv:
        for f in failures:
            print("FAIL", f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
