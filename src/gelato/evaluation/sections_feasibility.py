"""Report sections on feasibility: success on feasible samples, diagnosis of infeasible ones.

An infeasible sample is built so that its constraints cannot all hold; a method diagnoses it when it
reports failure with a conflict that names a proved group (:mod:`gelato.evaluation.diagnosis`).
"""

from __future__ import annotations

from collections.abc import Sequence

from gelato.evaluation.aggregate import (
    as_number,
    false_alarm_rate,
    feasible_rows,
    group_by,
    infeasible_rows,
    method_rows,
    rate,
)
from gelato.evaluation.tables import (
    _BASELINES,
    NOT_APPLICABLE,
    Row,
    _method_keys,
    fmt_diagnosis,
    fmt_pct,
    table,
)


def _diagnosing(rows: Sequence[Row]) -> list[str]:
    """The methods of ``rows`` that report conflicts (their rows carry ``n_conflicts``)."""
    return [
        m
        for m in _BASELINES
        if any(as_number(r.get("n_conflicts")) is not None for r in method_rows(rows, m))
    ]


def _feasibility(rows: Sequence[Row]) -> list[str]:
    """Success on the feasible samples and diagnosis of the infeasible ones, per method."""
    keys = _method_keys(rows)
    first = method_rows(rows, *keys[0]) if keys else []
    n_ok, n_bad = len(feasible_rows(first)), len(infeasible_rows(first))
    if not n_bad:
        return []
    body = []
    for method, agent in keys:
        mine = method_rows(rows, method, agent)
        ok, bad = feasible_rows(mine), infeasible_rows(mine)
        alarm = false_alarm_rate(ok)
        body.append(
            [
                f"agent {agent} (alone)" if agent is not None else method,
                fmt_pct(rate(ok)),
                fmt_diagnosis(bad),
                NOT_APPLICABLE if alarm is None else fmt_pct(alarm),
                fmt_pct(rate(mine)),
            ]
        )
    header = [
        "method",
        f"success, feasible (n={n_ok})",
        f"diagnosed, infeasible (n={n_bad})",
        "conflict reported on a feasible sample",
        f"success, all (n={n_ok + n_bad})",
    ]
    return [
        "### Feasible and infeasible samples",
        "",
        f"{n_ok} samples are feasible by construction and {n_bad} "
        f"({fmt_pct(n_bad / max(n_ok + n_bad, 1))}) were built so that their constraints cannot all hold "
        "(`expected.feasible = false`, the proof in `expected.conflicts`). A method *diagnoses* such a "
        "sample when it reports failure and one of its conflicts names exactly one proved group "
        f"(its parser's constraints mapped onto the expected ones); {NOT_APPLICABLE}: the method cannot "
        "report conflicts.",
        "",
        *table(header, body),
    ]


def _feasibility_groups(rows: Sequence[Row], key: str, title: str) -> list[str]:
    """Success on feasible samples and diagnosis of infeasible ones, per group of ``key``."""
    present = [m for m in _BASELINES if method_rows(rows, m)]
    if not present or not infeasible_rows(method_rows(rows, present[0])):
        return []
    groups = group_by(method_rows(rows, present[0]), key)
    groups.pop("", None)
    diagnosing = _diagnosing(rows)
    body = []
    for g in sorted(groups):
        ids = {r["id"] for r in groups[g]}
        ok = {m: feasible_rows(r for r in method_rows(rows, m) if r["id"] in ids) for m in present}
        bad = {m: infeasible_rows(r for r in method_rows(rows, m) if r["id"] in ids) for m in present}
        first = present[0]
        body.append(
            [
                g,
                str(len(ok[first])),
                *[fmt_pct(rate(ok[m])) for m in present],
                str(len(bad[first])),
                *[fmt_diagnosis(bad[m]) if bad[m] else "–" for m in diagnosing],
            ]
        )
    header = [title, "feasible n", *present, "infeasible n", *[f"{m} diagnosed" for m in diagnosing]]
    return [
        f"### Success on feasible samples and diagnosis of infeasible ones, by {title}",
        "",
        *table(header, body),
    ]


def _diagnosis_by_family(rows: Sequence[Row]) -> list[str]:
    """The diagnosis rate per infeasible family (the sample's deliberate interaction)."""
    diagnosing = _diagnosing(rows)
    present = [m for m in _BASELINES if method_rows(rows, m)]
    bad = infeasible_rows(method_rows(rows, present[0])) if present else []
    if not diagnosing or not bad:
        return []
    families = group_by(bad, "interaction")
    body = []
    for family in sorted(families):
        ids = {r["id"] for r in families[family]}
        body.append(
            [
                family,
                str(len(ids)),
                *[
                    fmt_diagnosis([r for r in infeasible_rows(method_rows(rows, m)) if r["id"] in ids])
                    for m in diagnosing
                ],
            ]
        )
    return [
        "### Diagnosis of infeasible samples, by family",
        "",
        *table(["family", "n", *[f"{m} diagnosed" for m in diagnosing]], body),
    ]
