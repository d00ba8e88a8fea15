"""``gelato session``: corrections turn by turn in a terminal (or from a pipe), one line per turn."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, TextIO

import click
from rich.table import Table

from gelato.cli._common import (
    console,
    err_console,
    fmt,
    guard_outputs,
    llm_options,
    open_session,
)

__all__ = ["print_turn", "run_lines", "session"]


def _describe(constraints: Any, names: list[str]) -> list[str]:
    from gelato.constraints import parse_constraints
    from gelato.session.adjust import CARRIED_KEY, hold_words

    return [
        f"[dim]{hold_words(c)}[/]" if CARRIED_KEY in c else parse_constraints([c], names)[0].describe()
        for c in constraints
    ]


def print_turn(turn: Any, names: list[str]) -> None:
    """The turn's checks as a table (its own constraints, then the ones carried), then its verdict."""
    describe = _describe(turn.constraints, names)
    table = Table(title=f"turn {turn.index}: {turn.instruction}", title_justify="left")
    for col in ("#", "constraint", "measure", "before", "after", "threshold", "verdict"):
        table.add_column(col, overflow="fold")
    for check in turn.checks:
        i = check.get("constraint")
        table.add_row(
            fmt(i),
            describe[i] if i is not None and i < len(describe) else "",
            check["measure"],
            fmt(check.get("before")),
            fmt(check.get("after")),
            fmt(check.get("threshold")),
            "[green]pass[/]" if check["passed"] else "[red]FAIL[/]",
        )
    console.print(table)
    s = turn.safety
    console.print(
        f"safety: min clearance {fmt(s.get('min_clearance'))} m (margin {s.get('margin', 0):g} m) — "
        + ("[green]pass[/]" if s.get("passed") else "[red]FAIL[/]")
    )
    for check in turn.sanity:
        if not check["passed"]:
            console.print(
                f"[red]sanity FAIL[/] {check['kind']}: {check['measure']} "
                f"{fmt(check.get('before'))} -> {fmt(check.get('after'))}"
            )
    for k in turn.kept:
        mark = "[green]kept[/]" if k["passed"] else "[yellow]undone[/]"
        console.print(f"  turn {k['turn']} ({k['instruction']!r}): {mark}")
    if turn.dropped:
        console.print(
            "  the new words win over turn(s) " + ", ".join(str(t) for t in turn.dropped) + ": not kept"
        )
    for u in turn.unsupported:
        console.print(f"[yellow]unsupported[/]: {u.get('text', '')!r} — {u.get('reason', '')}")
    for conflict in turn.conflicts:
        console.print(f"[red]conflict[/]: {conflict.get('reason', '')}")
    verdict = "[green]done[/]" if turn.complete else "[red]not done[/]"
    console.print(f"{verdict} — {turn.summary} ({turn.elapsed_s * 1000:.0f} ms)")


def run_lines(session: Any, lines: TextIO, *, save: Path | None, echo: bool, interactive: bool) -> int:
    """Feed ``lines`` to ``session.say`` until ``quit`` or the end; return the exit status."""
    names = session.scene.names
    while True:
        if interactive:
            console.print("[bold]gelato>[/] ", end="")
        line = lines.readline()
        if not line:
            break
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        if echo:
            console.print(f"[bold]>[/] {text}")
        reply = session.say(text)
        if reply.kind == "quit":
            break
        if reply.error:
            err_console.print(f"[red]![/] {reply.message}")
            continue
        if reply.kind == "turn":
            print_turn(reply.turn, names)
        else:
            console.print(reply.message)
        if save is not None and reply.kind in ("turn", "undo", "redo", "reset"):
            session.save(save)
    shown = session.current_turn
    if save is not None:
        session.save(save)
        console.print(f"wrote {save}")
    return 0 if shown is None or shown.complete else 3


@click.command()
@click.argument("sample", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--save",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Rewrite this SESSION.json after every turn.",
)
@click.option("--agents", default=None, help="Comma-separated agents to run (default all).")
@click.option("--rounds", type=click.IntRange(1, 20), default=3, show_default=True)
@click.option("--robot", "robot_name", help="Judge every turn on this arm too (panda); needs gelato[robot].")
@llm_options
def session(
    sample: Path, save: Path | None, agents: str | None, rounds: int, robot_name: str | None, **llm: Any
) -> int:
    """Correct SAMPLE's path turn by turn: one instruction per line on standard input.

    \b
    Words: an instruction ("closer to the red bowl"), "more", "a bit more", "less", "too much",
    "undo", "redo", "reset", "help", "quit". SAMPLE may also be a saved SESSION.json to go on with.
    Exit status: 0 when the path shown at the end is done (or the original), 3 when its last turn
    is not done, 2 for bad input. A bad line is a message and the session goes on.
    """
    from gelato.session import HELP

    guard_outputs([sample], [save])
    current = open_session(sample, agents, rounds, robot_name, llm)
    interactive = sys.stdin.isatty()
    if interactive:
        console.print(f"{len(current.scene)} objects: {', '.join(current.scene.names)}")
        console.print(HELP)
    return run_lines(current, sys.stdin, save=save, echo=not interactive, interactive=interactive)
