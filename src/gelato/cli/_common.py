"""Pieces the commands share: protecting inputs, printing results as rich tables."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from gelato.errors import InputError

__all__ = ["console", "guard_outputs", "print_result"]

console = Console(highlight=False, soft_wrap=False)
err_console = Console(stderr=True, highlight=False)


def guard_outputs(inputs: list[str | os.PathLike[str]], outputs: list[str | os.PathLike[str] | None]) -> None:
    """Refuse an output path that is one of the inputs: nothing the user gave is overwritten."""
    given = {Path(p).resolve() for p in inputs}
    for out in outputs:
        if out is not None and Path(out).resolve() in given:
            raise InputError(f"refusing to write over the input file {out}; choose another output path")


def _fmt(value: Any) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def print_result(result: Any, describe: list[str]) -> None:
    """A table of every constraint check (measure, before -> after, threshold, verdict), then the rest."""
    data = result.to_dict()
    table = Table(title="constraints", title_justify="left", expand=False)
    for col in ("#", "constraint", "measure", "before", "after", "threshold", "verdict"):
        table.add_column(col, overflow="fold")
    for check in data["checks"]:
        i = check.get("constraint")
        table.add_row(
            _fmt(i),
            describe[i] if i is not None and i < len(describe) else "",
            check["measure"],
            _fmt(check["before"]),
            _fmt(check["after"]),
            _fmt(check["threshold"]),
            "[green]pass[/]" if check["passed"] else "[red]FAIL[/]",
        )
    console.print(table)
    s = data["safety"]
    console.print(
        f"safety: min clearance {_fmt(s['min_clearance'])} m (margin {s['margin']:g} m), "
        f"{s['penetrating_waypoints']} penetrating waypoints — "
        + ("[green]pass[/]" if s["passed"] else "[red]FAIL[/]")
    )
    for check in data["sanity"]:
        if not check["passed"]:
            console.print(
                f"[red]sanity FAIL[/] {check['kind']}: {check['measure']} "
                f"{_fmt(check['before'])} -> {_fmt(check['after'])} (threshold {_fmt(check['threshold'])})"
            )
    for u in data["unsupported"]:
        console.print(f"[yellow]unsupported[/]: {u.get('text', '')!r} — {u.get('reason', '')}")
    if data["agent"]:
        agents = ", ".join(f"{a['name']} {'✓' if a['success'] else '✗'}" for a in data["agents"])
        console.print(f"chosen agent: [bold]{data['agent']}[/] after {data['rounds']} round(s)  ({agents})")
    for step in data.get("refinements", []):
        console.print(
            f"  refinement after round {step['round']}: constraint {step['constraint']}: {step['reason']}"
        )
    verdict = "[green]success[/]" if data["success"] else "[red]not satisfied[/]"
    console.print(f"result: {verdict} in {data['elapsed_s'] * 1000:.0f} ms")
