"""Metric amounts in instructions: lengths with units, percentages and speed factors.

"by 10 cm" -> 0.10 m, "5 centimetres" -> 0.05 m, "half a meter" -> 0.5 m, "one point two metres" -> 1.2 m,
"2 inches" -> 0.0508 m, "30%" -> 0.30, "twice" / "3 times" -> factor 2 / 3, "by half" -> a relative 0.5,
"0.2 m/s" / "15 cm per second" -> a speed of 0.2 / 0.15 m/s, "0.3 m/s²" / "0.2 metres per second
squared" -> an acceleration,
"45 degrees" / "90°" -> an angle, "3 seconds" / "2 min" -> a duration of 3 / 120 s; "-3 cm" and "minus 3
cm" are negative (the parser refuses a negative length where none makes sense). A bare number
("within 0.3 of the bowl") is kept as such; the clause grammar reads it in metres where a length is
meant and in metres per second where a speed is.

A bound written after a length belongs to it: "30 cm or more" and "30 cm minimum" are lower bounds,
"10 cm or less" and "10 cm at most" upper ones, and "10 cm or so" is just 10 cm. The amount's span
covers those words, so the "or" in them never splits the clause.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = [
    "DURATION_UNITS_S",
    "LENGTH_UNITS_M",
    "NUMBER_WORDS",
    "RELATIVE_AFTER",
    "TRAILING_BOUNDS",
    "Amount",
    "find_amounts",
]

#: unit word -> metres per unit.
LENGTH_UNITS_M: dict[str, float] = {
    **dict.fromkeys(["m", "meter", "meters", "metre", "metres", "mtr", "mtrs"], 1.0),
    **dict.fromkeys(["cm", "centimeter", "centimeters", "centimetre", "centimetres", "cms"], 0.01),
    **dict.fromkeys(["mm", "millimeter", "millimeters", "millimetre", "millimetres"], 0.001),
    **dict.fromkeys(["dm", "decimeter", "decimeters", "decimetre", "decimetres"], 0.1),
    **dict.fromkeys(["inch", "inches"], 0.0254),
    **dict.fromkeys(["ft", "foot", "feet"], 0.3048),
}
#: unit word -> seconds per unit ("s" only right after a number: "5 s").
DURATION_UNITS_S: dict[str, float] = {
    **dict.fromkeys(["s", "sec", "secs", "second", "seconds"], 1.0),
    **dict.fromkeys(["ms", "millisecond", "milliseconds"], 0.001),
    **dict.fromkeys(["min", "mins", "minute", "minutes"], 60.0),
    **dict.fromkeys(["hour", "hours", "hr", "hrs"], 3600.0),
}
#: what turns a length unit into a speed unit: "m/s" (the slash is dropped), "cm per second"
_PER_SECOND = [("per", "second"), ("per", "sec"), ("per", "s"), ("a", "second"), ("each", "second"),
               ("every", "second"), ("s",), ("sec",)]  # fmt: skip
_SPEED_UNITS_MPS = {"mps": 1.0, "cmps": 0.01, "mmps": 0.001}
#: what turns a speed unit into an acceleration unit ("m/s²" is "m s 2" once the signs are dropped)
_SQUARED = [("2",), ("squared",), ("per", "second"), ("per", "sec"), ("per", "s"), ("s",)]
_PERCENT = {("%",), ("percent",), ("per", "cent"), ("pct",)}
_TIMES = {"times", "x", "fold"}
_ANGLE = {"degrees", "degree", "deg", "°"}
_RADIANS = {"rad", "rads", "radian", "radians"}
_FACTOR_WORDS = {"twice": 2.0, "double": 2.0, "triple": 3.0, "thrice": 3.0, "quadruple": 4.0}

#: words after a length that bound it: "30 cm or more" -> "min", "10 cm at most" -> "max"; "" (an
#: approximation, "10 cm or so") is no bound.
TRAILING_BOUNDS: dict[tuple[str, ...], str] = {
    **{
        tuple(p.split()): "min"
        for p in ("or more", "or greater", "or further", "or farther", "or above", "or over", "or longer",
                  "or bigger", "or larger", "or higher", "or wider", "minimum", "min", "at least",
                  "at minimum", "at a minimum", "at the least", "or more than that")
    },
    **{
        tuple(p.split()): "max"
        for p in ("or less", "or fewer", "or closer", "or nearer", "or under", "or below", "or shorter",
                  "or smaller", "or lower", "maximum", "max", "at most", "at the most", "at maximum",
                  "at a maximum", "tops", "or less than that")
    },
    **{tuple(p.split()): "" for p in ("or so", "or thereabouts", "or thereabout", "give or take")},
}  # fmt: skip
_MAX_TRAILING = max(len(k) for k in TRAILING_BOUNDS)

#: words after a percentage that make it a change of the speed, never a share of it ("at 30 % *less* speed":
#: 0.7 of it, not 0.3)
RELATIVE_AFTER = frozenset(["less", "more", "slower", "faster", "lower", "higher", "quicker", "extra"])

#: number words -> value (tens combine with units: "twenty five" -> 25).
NUMBER_WORDS: dict[str, float] = {
    "zero": 0,
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
    "thirteen": 13,
    "fourteen": 14,
    "fifteen": 15,
    "sixteen": 16,
    "seventeen": 17,
    "eighteen": 18,
    "nineteen": 19,
    "twenty": 20,
    "thirty": 30,
    "forty": 40,
    "fifty": 50,
    "sixty": 60,
    "seventy": 70,
    "eighty": 80,
    "ninety": 90,
    "hundred": 100,
}
_TENS = {"twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"}


@dataclass(frozen=True)
class Amount:
    """A quantity found in words ``[start, end)``.

    Attributes:
        kind: ``length`` (value in metres), ``speed`` (m/s), ``acceleration`` (m/s²), ``duration``
            (seconds), ``percent`` (value as a fraction, 30 % -> 0.3), ``factor`` (a multiplier),
            ``half`` ("by half": 0.5 of the change), ``angle`` (degrees), or ``bare`` (a number without
            unit).
        value: the quantity in the unit the kind says.
        bound: ``min`` / ``max`` when words after a length bound it ("30 cm or more"), else None.
    """

    start: int
    end: int
    kind: str
    value: float
    bound: str | None = None


def _with_trailing_bound(words: Sequence[str], amount: Amount) -> Amount:
    """``amount`` extended over a bound written after it ("30 cm or more", "10 cm at most", "90 degrees or
    more")."""
    if amount.kind not in ("length", "bare", "angle"):
        return amount
    for length in range(min(_MAX_TRAILING, len(words) - amount.end), 0, -1):
        bound = TRAILING_BOUNDS.get(tuple(words[amount.end : amount.end + length]))
        if bound is not None:
            return Amount(amount.start, amount.end + length, amount.kind, amount.value, bound or None)
    return amount


def _number(words: Sequence[str], i: int) -> tuple[float, int] | None:
    """A number at ``words[i]`` -> (value, words used), or None ("minus 2" is -2)."""
    w = words[i]
    if w in ("minus", "negative") and i + 1 < len(words):
        rest = _number(words, i + 1)
        return (-rest[0], rest[1] + 1) if rest is not None else None
    try:
        return float(w), 1
    except ValueError:
        pass
    if w in NUMBER_WORDS:
        value = float(NUMBER_WORDS[w])
        used = 1
        if w in _TENS and i + 1 < len(words) and words[i + 1] in NUMBER_WORDS:
            unit = NUMBER_WORDS[words[i + 1]]
            if 0 < unit < 10:
                value, used = value + unit, 2
        if w == "hundred":
            return None
        if used == 1 and 0 < value < 10 and list(words[i + 1 : i + 2]) == ["hundred"]:
            return _hundreds(words, i, value * 100)  # "one hundred and ninety"
        return _spelled_fraction(words, i + used, value, used)
    if w == "point" and i + 1 < len(words) and words[i + 1] in _DIGIT_WORDS:
        return _spelled_fraction(words, i, 0.0, 0)  # "point five metres"
    return None


def _hundreds(words: Sequence[str], i: int, value: float) -> tuple[float, int]:
    """ "two hundred", "one hundred and ninety", "three hundred twenty five" at ``words[i]``."""
    j = i + 2
    if (
        list(words[j : j + 1]) == ["and"]
        and j + 1 < len(words)
        and 0 < NUMBER_WORDS.get(words[j + 1], 0) < 100
    ):
        j += 1
    if j < len(words) and 0 < NUMBER_WORDS.get(words[j], 0) < 100:
        rest = _number(words, j)
        if rest is not None:
            return value + rest[0], j - i + rest[1]
    return value, 2


#: digits as words, read one by one after "point" ("one point two five": 1.25)
_DIGIT_WORDS = {w: v for w, v in NUMBER_WORDS.items() if v < 10} | {"oh": 0, "nought": 0, "o": 0}


def _spelled_fraction(words: Sequence[str], j: int, value: float, used: int) -> tuple[float, int]:
    """A spelled number's fraction after its whole part ``value`` (``used`` words so far): "one point
    two" (1.2), "two and a half" (2.5), "one and a quarter" (1.25)."""
    if j + 1 < len(words) and words[j] == "point" and words[j + 1] in _DIGIT_WORDS:
        digits = ""
        k = j + 1
        while k < len(words) and words[k] in _DIGIT_WORDS:
            digits += str(int(_DIGIT_WORDS[words[k]]))
            k += 1
        return value + float("0." + digits), used + (k - j)
    if tuple(words[j : j + 3]) in (("and", "a", "half"), ("and", "a", "quarter")):
        return value + (0.5 if words[j + 2] == "half" else 0.25), used + 3
    return value, used


def _unit_at(words: Sequence[str], j: int) -> tuple[str, float, int] | None:
    """(kind, scale, words used) of a unit at ``words[j]``."""
    if j >= len(words):
        return None
    w = words[j]
    if w in LENGTH_UNITS_M:
        for per in _PER_SECOND:
            if tuple(words[j + 1 : j + 1 + len(per)]) == per:
                k = j + 1 + len(per)
                for squared in _SQUARED:  # "m/s²", "m/s^2", "metres per second squared", "m/s/s"
                    if tuple(words[k : k + len(squared)]) == squared:
                        return "acceleration", LENGTH_UNITS_M[w], 1 + len(per) + len(squared)
                return "speed", LENGTH_UNITS_M[w], 1 + len(per)
        return "length", LENGTH_UNITS_M[w], 1
    if w in _SPEED_UNITS_MPS:
        return "speed", _SPEED_UNITS_MPS[w], 1
    if w in DURATION_UNITS_S:
        return "duration", DURATION_UNITS_S[w], 1
    for pattern in _PERCENT:
        if tuple(words[j : j + len(pattern)]) == pattern:
            return "percent", 0.01, len(pattern)
    if w in _TIMES:
        return "factor", 1.0, 1
    if w in _ANGLE:
        return "angle", 1.0, 1
    if w in _RADIANS:  # angles are in degrees
        return "angle", 180.0 / math.pi, 1
    return None


def _amount_at(words: Sequence[str], i: int) -> Amount | None:
    w = words[i]
    fraction = _fraction_by(words, i)
    if fraction is not None:
        return fraction
    # "half a meter", "a meter", "a quarter of a meter"
    if w in ("half", "a", "an") or (w == "quarter" and i > 0 and words[i - 1] == "a"):
        value = {"half": 0.5, "quarter": 0.25}.get(w, 1.0)
        j = i + 1
        if w in ("half", "quarter") and j < len(words) and words[j] in ("a", "an"):
            j += 1
        elif w in ("half", "quarter") and tuple(words[j : j + 2]) in (("of", "a"), ("of", "an")):
            j += 2
        unit = _unit_at(words, j)
        if unit and unit[0] in ("length", "speed", "duration"):
            amount = Amount(i, j + unit[2], unit[0], value * unit[1])
            metres = unit[0] == "length" and unit[1] == 1.0 and w in ("a", "an")
            return _metres_and_centimetres(words, amount) if metres else amount  # "a metre fifty"
        if w == "half" and i > 0 and words[i - 1] in ("by", "in"):  # "by half", "cut it in half"
            return Amount(i, i + 1, "half", 0.5)
        return None
    if w in _FACTOR_WORDS:
        return Amount(i, i + 1, "factor", _FACTOR_WORDS[w])

    number = _number(words, i)
    if number is None:
        return None
    value, used = number
    unit = _unit_at(words, i + used)
    if unit is None:
        if (words[i] in NUMBER_WORDS and used == 1) or words[i] == "point":
            return None  # "one", "two" alone are not amounts ("the two bowls", "the red one")
        return Amount(i, i + used, "bare", value)
    kind, scale, unit_words = unit
    amount = Amount(i, i + used + unit_words, kind, value * scale)
    return _metres_and_centimetres(words, amount) if kind == "length" and scale == 1.0 else amount


def _metres_and_centimetres(words: Sequence[str], amount: Amount) -> Amount:
    """ "one metre twenty", "1 m 20 cm", "a metre fifty", "a metre and a quarter": whole metres and then
    centimetres (a number below 100 right after the metres, with no unit or in centimetres) or a fraction."""
    j = amount.end
    if j >= len(words) or amount.value != int(amount.value):
        return amount
    half = tuple(words[j : j + 3])
    if half in (("and", "a", "half"), ("and", "a", "quarter")):  # "a metre and a half"
        return Amount(amount.start, j + 3, "length", amount.value + (0.5 if half[2] == "half" else 0.25))
    number = _number(words, j)
    if number is None or not 0 < number[0] < 100 or number[0] != int(number[0]):
        return amount
    unit = _unit_at(words, j + number[1])
    if unit is None:
        return Amount(amount.start, j + number[1], "length", amount.value + number[0] / 100)
    if unit[0] == "length" and unit[1] == 0.01:
        return Amount(amount.start, j + number[1] + unit[2], "length", amount.value + number[0] / 100)
    return amount


#: fractions a change is made by ("by a quarter": 25 %), with no unit after them
_FRACTIONS = {("a", "quarter"): 0.25, ("one", "quarter"): 0.25, ("a", "third"): 1 / 3,
              ("one", "third"): 1 / 3,
              ("a", "fifth"): 0.2, ("one", "fifth"): 0.2, ("a", "tenth"): 0.1, ("one", "tenth"): 0.1,
              ("two", "thirds"): 2 / 3, ("three", "quarters"): 0.75, ("a", "fourth"): 0.25}  # fmt: skip


#: words of approximation between "by" and a fraction ("by about a third"): the fraction is the same
_ROUGHLY = frozenset(["about", "roughly", "around", "approximately", "some", "nearly", "almost", "maybe"])


def _fraction_by(words: Sequence[str], i: int) -> Amount | None:
    """ "by a quarter", "by two thirds", "by about a third": a fraction after "by" (and a word of
    approximation) with no unit after it is a percentage (a relative change, as "by 25 %"); "by a
    quarter of a metre" is a length (read before this)."""
    after_by = i > 0 and words[i - 1] == "by"
    if not after_by and not (i > 1 and words[i - 1] in _ROUGHLY and words[i - 2] == "by"):
        return None
    value = _FRACTIONS.get((words[i], words[i + 1])) if i + 1 < len(words) else None
    if value is None or _unit_at(words, i + 2) is not None or (i + 2 < len(words) and words[i + 2] == "of"):
        return None
    return Amount(i, i + 2, "percent", value)


def find_amounts(words: Sequence[str]) -> list[Amount]:
    """Every non-overlapping amount in ``words``, left to right."""
    found = []
    i = 0
    while i < len(words):
        amount = _amount_at(words, i)
        if amount is None:
            i += 1
            continue
        amount = _with_trailing_bound(words, amount)
        found.append(amount)
        i = amount.end
    return found
