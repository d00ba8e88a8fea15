"""Report sections on the LaTTe metrics: MSE and friends per method, the ablations, the defects.

They appear for datasets whose rows carry ``mse`` (LaTTe-style samples with a ground-truth path), next
to the published numbers of :data:`LATTE_PUBLISHED_ROWS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from gelato.evaluation import figures
from gelato.evaluation.aggregate import Summary, group_by, method_rows
from gelato.evaluation.tables import Row, _method_keys, fmt_num, table

__all__ = ["LATTE_PUBLISHED_ROWS"]

#: LaTTe's published numbers on its 100k test split (19,344 samples), ``shared/reference/latte-dataset.md``.
LATTE_PUBLISHED_ROWS: list[list[str]] = [
    ["LaTTe 100k test split (published)", "copy the input", "0.00437", "0.0271", "0.139", "3.57"],
    [
        "LaTTe 100k test split (published)",
        "best LaTTe model",
        "0.00224–0.00234",
        "≈0.022",
        "≈0.11",
        "2.33–2.47",
    ],
]


#: what each ablation of the LaTTe preset takes away (``docs/evaluation.md``)
_ABLATIONS = {
    "latte-no-radius": "R replaced by its mean 0.6",
    "latte-no-intensity": "every intensity set to 1 (0.7 / 1.5 ignored)",
    "latte-no-spacing": "the speed change no longer scales with the waypoint spacing L̄",
    "latte-ovita-speed": "the engine's multiplicative speed factor on OVITA-shifted speeds (no lift)",
}


def _ablation(rows: Sequence[Row]) -> list[str]:
    full = Summary(method_rows(rows, "latte"))
    if not full.n or full["mse"] is None:
        return []
    body = [
        ["full preset", "–", fmt_num(full["mse"]), "–", fmt_num(full["mse_xyz"]), fmt_num(full["mse_speed"])]
    ]
    for name, what in _ABLATIONS.items():
        s = Summary(method_rows(rows, name))
        if s.n and s["mse"] is not None and full["mse"]:
            delta = f"{s['mse'] / full['mse']:.2f}×"
            body.append(
                [name, what, fmt_num(s["mse"]), delta, fmt_num(s["mse_xyz"]), fmt_num(s["mse_speed"])]
            )
    if len(body) == 1:
        return []
    header = ["preset", "what is removed", "MSE", "MSE / full", "MSE xyz", "MSE speed"]
    return [
        "#### What R, the intensity weights and the speed mapping contribute (ablation)",
        "",
        *table(header, body),
    ]


def _defects(rows: Sequence[Row], keys: Sequence[tuple[str, str | None]]) -> list[str]:
    """MSE on the samples the reference generator handles as its text says, and on those it does not."""
    first = method_rows(rows, keys[0][0], keys[0][1])
    hit = {r["id"] for r in first if r.get("defects")}
    if not hit:
        return []
    kinds = sorted({str(r["defects"]) for r in first if r.get("defects")})
    body = []
    for m, a in keys:
        mine = method_rows(rows, m, a)
        clean = Summary([r for r in mine if r["id"] not in hit])["mse"]
        by_kind = [fmt_num(Summary([r for r in mine if r.get("defects") == k])["mse"]) for k in kinds]
        body.append([m if a is None else f"{m} {a}", fmt_num(Summary(mine)["mse"]), fmt_num(clean), *by_kind])
    counts = {k: sum(1 for r in first if r.get("defects") == k) for k in kinds}
    header = ["method", "MSE (all)", f"MSE without defect (n={len(first) - len(hit)})",
              *[f"{k} (n={counts[k]})" for k in kinds]]  # fmt: skip
    return [
        "#### The reference generator's defects",
        "",
        "In `faithful` mode the ground truth keeps the reference generator's defects "
        "(`shared/reference/latte-dataset.md`): e.g. a global speed command with an intensity word "
        "leaves the trajectory unchanged, while every method here changes the speed as the text asks.",
        "",
        *table(header, body),
    ]


def _latte(name: str, rows: Sequence[Row], out: Path, draw: bool) -> tuple[list[str], dict[str, Path]]:
    keys = [(m, a) for m, a in _method_keys(rows) if any("mse" in r for r in method_rows(rows, m, a))]
    if not keys:
        return [], {}
    cols = [("mse", "MSE"), ("mae", "MAE"), ("dfd", "DFD"), ("dtw", "DTW")]
    lines = [
        "### LaTTe metrics (waypoints 1..39 against the ground truth; dataset units, speed shift cancels)",
        "",
    ]
    body = [
        [
            m if a is None else f"{m} {a}",
            str(Summary(method_rows(rows, m, a)).n),
            *[fmt_num(Summary(method_rows(rows, m, a))[k]) for k, _ in cols],
        ]
        for m, a in keys
    ]
    body += [[f"{r[1]} ({r[0]})", "19344", *r[2:]] for r in LATTE_PUBLISHED_ROWS]
    lines += table(["method", "n", *[c for _, c in cols]], body)
    lines += ["#### xyz vs speed", ""]
    split_cols = [f"{k}_{p}" for p in ("xyz", "speed") for k in ("mse", "mae", "dfd", "dtw")]
    body = [
        [m, *[fmt_num(Summary(method_rows(rows, m, a))[k]) for k in split_cols]] for m, a in keys if a is None
    ]
    lines += table(["method", *split_cols], body)
    lines += _ablation(rows)
    lines += _defects(rows, keys)
    types = sorted(group_by(method_rows(rows, keys[0][0]), "category"))
    lines += ["#### MSE by change type", ""]
    body = []
    for m, a in keys:
        mine = group_by(method_rows(rows, m, a), "category")
        body.append(
            [m if a is None else f"{m} {a}", *[fmt_num(Summary(mine.get(t, []))["mse"]) for t in types]]
        )
    lines += table(
        [
            "method",
            *[f"{t} (n={len(group_by(method_rows(rows, keys[0][0]), 'category')[t])})" for t in types],
        ],
        body,
    )
    paths = {}
    if draw:
        shown = [
            m
            for m, a in keys
            if a is None and m in ("latte", "latte-no-radius", "latte-no-intensity", "extract", "copy")
        ]
        series = {
            m: [Summary(group_by(method_rows(rows, m), "category").get(t, []))["mse"] for t in types]
            for m in shown
        }
        paths[f"{name}-latte"] = figures.bar_groups(
            out / f"{name}-latte.png",
            types,
            series,
            title=f"{name}: MSE by change type",
            ylabel="MSE",
            ylim=None,
            hline=(0.00224, "LaTTe published (all types)"),
        )
        lines += [f"![latte]({name}-latte.png)", ""]
    return lines, paths
