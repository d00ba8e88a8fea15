"""Metric fields of a constraint from the amounts of its clause.

- A length fills the type's field: ``distance`` -> ``min_distance`` after a lower bound ("at least",
  "no closer than") and ``max_distance`` after an upper one ("within", "no more than"); without a bound,
  ``min_distance`` for farther and ``max_distance`` for closer ("keep 20 cm from the drill"). Negation
  swaps the bound ("never come within 5 cm" -> at least 5 cm). ``cartesian`` -> ``amount``,
  ``above``/``below`` -> ``clearance``, ``speed`` (with a target) -> ``within``. A bare number is metres.
- A comparative with an amount ("10 cm closer") is a change of distance that no field expresses; the
  constraint keeps its direction and the amount is reported.
- Speed factors: a percentage after "by" (or before "faster/slower") is relative — slower by 30 % ->
  0.7, faster by 25 % -> 1.25; after "to"/"at" or before "speed" it is absolute — "to 50 %" -> 0.5.
  "N times" -> N (1/N when slower), "by half" -> 0.5 slower / 1.5 faster. The factor decides the
  direction (below 1 slower, above 1 faster).
- A speed in m/s near an object ("slow down to 0.1 m/s near the vase") has no field: the change is kept
  and the speed reported (over the whole path it is a constant profile, :mod:`~gelato.language.path_edits`).
"""

from __future__ import annotations

from gelato.language.amounts import RELATIVE_AFTER
from gelato.language.clauses import Clause, is_comparative

__all__ = ["fill_metrics"]

_FLIP_BOUND = {"min": "max", "max": "min"}


def _length(ctype: str, direction: str | None, target: str | None, fields: dict[str, float], phrase: str,
            bound: str | None, value: float) -> list[str]:  # fmt: skip
    if value <= 0:
        return []
    if ctype == "distance":
        if bound is None and is_comparative(phrase):
            return [f"a change of distance by {value:g} m has no metric field; kept as plain '{direction}'"]
        key = {"min": "min_distance", "max": "max_distance"}.get(bound or "")
        if key is None:
            key = "min_distance" if direction == "farther" else "max_distance"
        fields[key] = value
    elif ctype == "cartesian":
        fields["amount"] = value
    elif ctype in ("above", "below"):
        fields["clearance"] = value
    elif ctype == "speed":
        if target is None:
            return [f"a speed change within {value:g} m needs an object"]
        fields["within"] = value
    return []


def fill_metrics(
    ctype: str,
    direction: str | None,
    target: str | None,
    fields: dict[str, float],
    clause: Clause,
    phrase: str,
    phrase_factor: float | None,
) -> list[str]:
    """Write the metric fields of one constraint into ``fields``; return what could not be used.

    Args:
        ctype, direction, target: the constraint being built (after negation).
        fields: its metric fields, updated in place (metres, or a dimensionless factor).
        clause: the clause it comes from (its amounts, bounds and negation).
        phrase: the action phrase ("closer", "away from") — comparatives make an amount a change.
        phrase_factor: a factor the phrase states itself ("half speed" -> 0.5).

    Returns:
        Reasons for the ``unsupported`` list (an angle, a factor on a non-speed change, ...).
    """
    notes: list[str] = []
    factor = None if clause.inverted else phrase_factor
    for amount, bound, before, after in clause.amounts:
        if clause.inverted and bound:
            bound = _FLIP_BOUND[bound]
        kind, value = amount.kind, amount.value
        if kind == "angle":
            notes.append("no constraint type rotates the path (an angle was given)")
        elif kind == "speed":  # over the whole path a profile takes it; near an object nothing does
            notes.append(
                f"a speed of {value:g} m/s near an object has no metric field; kept as plain '{direction}'"
            )
        elif kind in ("length", "bare"):
            notes += _length(ctype, direction, target, fields, phrase, bound, value)
        elif ctype == "speed" and not clause.inverted:
            if kind == "percent":
                absolute = after not in RELATIVE_AFTER and (
                    before in ("to", "at") or after in ("speed", "pace", "of")
                )
                factor = value if absolute else (1 - value if direction == "slower" else 1 + value)
            elif kind == "factor":
                factor = 1.0 / value if direction == "slower" and value > 1 else value
            elif kind == "half":
                factor = 0.5 if direction == "slower" else 1.5
        elif kind in ("percent", "factor", "half") and ctype != "speed":
            notes.append(f"a {kind} ({value:g}) only applies to speed")
    if factor is not None and ctype == "distance":  # "halve the distance to the monitor"
        notes.append(
            f"a factor ({factor:g}) of the distance has no metric field; kept as plain '{direction}'"
        )
    if factor is not None and ctype == "speed":
        if factor <= 0:
            notes.append("a speed factor must be above zero (cannot stop the motion)")
        elif factor != 1.0:
            fields["factor"] = round(factor, 6)
    return notes
