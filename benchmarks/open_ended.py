"""Open-ended instructions (issue #11): how often the parser does exactly what was asked.

Scores the sets ``tests/language/data/open_ended.json`` (development) and ``open_ended_heldout.json``
(held out, never tuned on) with ``gelato.parse_instruction(text, scene)``, the scenes taken from
``tests/language/data/open_ended_scenes/``. Both sets were written before the code they measure. Another
set's scenes are found beside it: ``NAME_scenes/`` for ``NAME.json``, else the nearest shorter prefix
(``edits_dev.json`` and ``edits_heldout.json`` read ``edits_scenes/``), or ``--scenes DIR``.

Each item's ``expect`` holds either ``error`` (the name of the :class:`gelato.errors.GelatoError`
subclass that must be raised, e.g. ``UnknownObjectError`` for "closer to the piano") or:

- ``constraints``: partial dicts, only the fields that must match; or ``alternatives``, several such
  lists of which any one is accepted (for wording with two honest readings);
- ``unsupported``: at least that many unsupported parts (0: none at all);
- ``unsupported_words``: each entry ``"a|b"`` needs one of its substrings in the unsupported texts.

Matching is order-insensitive: every expected dict is paired with a different parsed constraint that
agrees on ``type``, ``direction`` and ``target`` and on every other field the dict gives (numbers within
1e-6, so metric fields in metres, m/s or factors); no parsed constraint may be left over. An expected
dict without ``target`` asks for a constraint without one (a global change), one without ``direction``
leaves the direction free. An item is **exact** when the constraints pair up (or the error is raised),
and the unsupported parts agree.

Outcomes counted besides the exact score:

- **crash**: an exception that is not a ``GelatoError`` (always a bug);
- **silent wrong answer**: the item expects unsupported parts or an error, but the parser returned
  normally with nothing in ``unsupported`` (the user is told everything was understood);
- **wrong, reported complete**: the item expects neither, the parser reported nothing unsupported, but
  its constraints are not the expected ones.

Run: ``python benchmarks/open_ended.py [SET.json ...] [--scenes DIR] [--failures N] [--json OUT.json]``
(both sets by default; a few seconds). ``PYTHONPATH=OTHER_CHECKOUT/src`` scores another checkout's code with
these sets.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter, defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gelato
from gelato import errors
from gelato.errors import GelatoError

DATA = Path(__file__).resolve().parents[1] / "tests" / "language" / "data"
SCENES = DATA / "open_ended_scenes"
SETS = (DATA / "open_ended.json", DATA / "open_ended_heldout.json")
#: how far a parsed number may be from the expected one: the sets write numbers to 4 decimals ("by a
#: third" is 1.3333), so half of the fourth decimal (0.05 mm, 0.05 mm/s, a factor's 5e-5)
TOLERANCE = 5e-5
#: fields that pair an expected dict with a parsed constraint (the rest must then agree too).
KEY_FIELDS = ("type", "direction", "target")


@dataclass
class Outcome:
    """One item's result."""

    item: dict[str, Any]
    exact: bool
    crash: bool = False
    silent: bool = False  #: unsupported/error expected, nothing reported
    wrong_complete: bool = False  #: plain request parsed wrong, nothing reported
    reason: str = ""
    parsed: Any = None  #: the parse result, or the exception's class name and message


@dataclass
class Report:
    """A whole set's results."""

    name: str
    outcomes: list[Outcome] = field(default_factory=list)

    @property
    def items(self) -> int:
        return len(self.outcomes)

    @property
    def exact_rate(self) -> float:
        return sum(o.exact for o in self.outcomes) / max(1, self.items)

    @property
    def crashes(self) -> list[Outcome]:
        return [o for o in self.outcomes if o.crash]

    @property
    def silent(self) -> list[Outcome]:
        return [o for o in self.outcomes if o.silent]

    @property
    def wrong_complete(self) -> list[Outcome]:
        return [o for o in self.outcomes if o.wrong_complete]

    @property
    def failures(self) -> list[Outcome]:
        return [o for o in self.outcomes if not o.exact]

    def per_tag(self) -> dict[str, tuple[int, int]]:
        """tag -> (exact, items)."""
        counts: dict[str, list[int]] = defaultdict(lambda: [0, 0])
        for o in self.outcomes:
            for tag in o.item.get("tags", ()):
                counts[tag][0] += o.exact
                counts[tag][1] += 1
        return {tag: (c[0], c[1]) for tag, c in sorted(counts.items())}

    def reasons(self) -> Counter[str]:
        return Counter(o.reason.split(":")[0] for o in self.failures)

    def to_dict(self) -> dict[str, Any]:
        return {
            "set": self.name,
            "items": self.items,
            "exact": sum(o.exact for o in self.outcomes),
            "exact_rate": self.exact_rate,
            "crashes": len(self.crashes),
            "silent_wrong_answers": len(self.silent),
            "wrong_reported_complete": len(self.wrong_complete),
            "per_tag": {t: {"exact": e, "items": n} for t, (e, n) in self.per_tag().items()},
            "failures": [
                {
                    "id": o.item.get("id"),
                    "scene": o.item["scene"],
                    "instruction": o.item["instruction"],
                    "reason": o.reason,
                    "parsed": o.parsed,
                }
                for o in self.failures
            ],
        }


# -- matching ------------------------------------------------------------------------------------


def _same(expected: Any, got: Any) -> bool:
    if isinstance(expected, bool) or isinstance(got, bool):
        return expected == got
    if isinstance(expected, (int, float)):
        return isinstance(got, (int, float)) and abs(float(got) - float(expected)) <= TOLERANCE
    return expected == got


def fits(expected: Mapping[str, Any], parsed: Mapping[str, Any]) -> bool:
    """Whether one parsed constraint satisfies one expected partial dict."""
    if "target" not in expected and parsed.get("target") not in (None, ""):
        return False  # no target expected: a global change, not one near an object
    return all(_same(value, parsed.get(key)) for key, value in expected.items())


def pair_up(expected: Sequence[Mapping[str, Any]], parsed: Sequence[Mapping[str, Any]]) -> bool:
    """Order-insensitive one-to-one match of every expected dict with a parsed constraint, none left."""
    if len(expected) != len(parsed):
        return False
    used = [False] * len(parsed)

    def place(i: int) -> bool:
        if i == len(expected):
            return True
        for j, p in enumerate(parsed):
            if not used[j] and fits(expected[i], p):
                used[j] = True
                if place(i + 1):
                    return True
                used[j] = False
        return False

    return place(0)


def _short(c: Mapping[str, Any]) -> str:
    bits = [str(c.get("type"))]
    for key in ("end", "kind", "direction", "target", "relation"):
        if c.get(key) not in (None, ""):
            bits.append(str(c[key]))
    for key, value in c.items():
        if key in ("type", "end", "kind", "direction", "target", "relation", "text", "order", "importance"):
            continue
        if key == "intensity" and value == 1.0:
            continue
        if value is not None:
            bits.append(f"{key}={value:g}" if isinstance(value, float) else f"{key}={value}")
    return " ".join(bits)


def describe_parsed(parsed: Any) -> str:
    if isinstance(parsed, str):
        return parsed
    cons = "; ".join(_short(c) for c in parsed["constraints"]) or "-"
    uns = "; ".join(repr(u.get("text")) for u in parsed["unsupported"]) or "-"
    return f"[{cons}] unsupported [{uns}]"


# -- scoring -------------------------------------------------------------------------------------


def _error_class(name: str) -> type[BaseException]:
    cls = getattr(errors, name, None)
    if not (isinstance(cls, type) and issubclass(cls, GelatoError)):
        raise ValueError(f"expected error {name!r} is not a gelato.errors class")
    return cls


def _words_ok(words: Sequence[str], unsupported: Sequence[Mapping[str, Any]]) -> bool:
    text = " ".join(str(u.get("text", "")) for u in unsupported).lower()
    return all(any(alt.strip().lower() in text for alt in entry.split("|")) for entry in words)


def score_item(item: Mapping[str, Any], scene: Any) -> Outcome:
    """Parse one item and compare it with its ``expect``."""
    expect = item["expect"]
    wants_error = expect.get("error")
    wants_unsupported = int(expect.get("unsupported", 0))
    try:
        parsed = gelato.parse_instruction(item["instruction"], scene)
    except GelatoError as exc:
        got = f"{type(exc).__name__}: {exc}"
        if wants_error and isinstance(exc, _error_class(wants_error)):
            return Outcome(dict(item), True, parsed=got)
        reason = f"wrong error: {type(exc).__name__}" if wants_error else f"raised {type(exc).__name__}"
        return Outcome(dict(item), False, reason=reason, parsed=got)
    except Exception as exc:  # anything else is a crash, counted and shown, never fatal here
        return Outcome(dict(item), False, crash=True, reason=f"crash: {type(exc).__name__}: {exc}",
                       parsed=f"{type(exc).__name__}: {exc}")  # fmt: skip
    unsupported = parsed.get("unsupported", [])
    constraints = parsed.get("constraints", [])
    silent = bool(wants_error or wants_unsupported) and not unsupported
    if wants_error:
        return Outcome(dict(item), False, silent=silent, reason=f"no error: expected {wants_error}",
                       parsed=parsed)  # fmt: skip
    options = expect.get("alternatives") or [expect.get("constraints", [])]
    cons_ok = any(pair_up(option, constraints) for option in options)
    if wants_unsupported == 0:
        uns_ok, uns_reason = not unsupported, "spurious unsupported"
    elif len(unsupported) < wants_unsupported:
        uns_ok, uns_reason = False, "missing unsupported"
    else:
        uns_ok = _words_ok(expect.get("unsupported_words", ()), unsupported)
        uns_reason = "unsupported without its clause"
    exact = cons_ok and uns_ok
    reason = ""
    if not exact:
        reason = uns_reason if not uns_ok else "constraints differ"
        if not uns_ok and not cons_ok:
            reason += " + constraints differ"
    wrong_complete = not exact and not silent and not unsupported and not wants_unsupported
    return Outcome(dict(item), exact, silent=silent, wrong_complete=wrong_complete, reason=reason,
                   parsed=parsed)  # fmt: skip


def load_set(path: Path) -> list[dict[str, Any]]:
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    return list(data["items"])


def load_scenes(items: Sequence[Mapping[str, Any]], root: Path = SCENES) -> dict[str, Any]:
    return {name: gelato.load_scene(root / name) for name in sorted({i["scene"] for i in items})}


def scenes_beside(path: Path) -> Path:
    """The scene folder of a set: ``NAME_scenes`` beside ``NAME.json``, else its nearest shorter prefix."""
    parts = Path(path).stem.split("_")
    for k in range(len(parts), 0, -1):
        folder = Path(path).parent / ("_".join(parts[:k]) + "_scenes")
        if folder.is_dir():
            return folder
    return SCENES


def score_set(path: Path, scenes_dir: Path | None = None) -> Report:
    items = load_set(path)
    scenes = load_scenes(items, scenes_dir or scenes_beside(path))
    report = Report(Path(path).name)
    for item in items:
        report.outcomes.append(score_item(item, scenes[item["scene"]]))
    return report


def _pct(a: int, b: int) -> str:
    return f"{100.0 * a / max(1, b):5.1f} %"


def print_report(report: Report, failures: int) -> None:
    exact = sum(o.exact for o in report.outcomes)
    print(f"\n== {report.name}: {report.items} instructions")
    print(f"exact: {exact}/{report.items} = {_pct(exact, report.items)}")
    print(f"crashes (not a GelatoError): {len(report.crashes)}")
    print(f"silent wrong answers (unsupported or error expected, nothing reported): {len(report.silent)}")
    print(f"wrong but reported complete (plain request parsed wrong): {len(report.wrong_complete)}")
    print("per category (an item counts in each of its tags):")
    for tag, (e, n) in report.per_tag().items():
        print(f"  {tag:<12} {e:>4}/{n:<4} {_pct(e, n)}")
    print("failure kinds:", dict(report.reasons().most_common()))
    for o in (report.crashes + [f for f in report.failures if not f.crash])[:failures]:
        flag = " CRASH" if o.crash else " SILENT" if o.silent else ""
        print(f"  #{o.item.get('id')} [{o.item['scene']}] {o.item['instruction']!r}{flag}")
        print(f"      {o.reason}; expected {json.dumps(o.item['expect'])}")
        print(f"      got {describe_parsed(o.parsed)}")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sets", nargs="*", type=Path, default=list(SETS), help="set files (default: both)")
    parser.add_argument("--scenes", type=Path, metavar="DIR", help="scene folder (default: beside the set)")
    parser.add_argument("--failures", type=int, default=0, metavar="N", help="list the first N misses")
    parser.add_argument("--json", type=Path, metavar="OUT", help="write every report as JSON")
    args = parser.parse_args(argv)
    print(f"gelato {getattr(gelato, '__version__', '?')} from {Path(gelato.__file__).parent}")
    reports = []
    for path in args.sets:
        start = time.perf_counter()
        report = score_set(path, args.scenes)
        print_report(report, args.failures)
        print(f"({time.perf_counter() - start:.1f} s)")
        reports.append(report)
    if args.json:
        args.json.write_text(json.dumps([r.to_dict() for r in reports], indent=1, default=str) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
