"""Pieces the commands share: protecting inputs, printing results as rich tables."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click
from rich.console import Console
from rich.table import Table

from gelato.errors import InputError

__all__ = [
    "console",
    "err_console",
    "fmt",
    "guard_outputs",
    "language_options",
    "llm_options",
    "open_session",
    "print_result",
]

console = Console(highlight=False, soft_wrap=False)

#: the sanity checks a robot in the loop adds (gelato.robot.checks)
ROBOT_CHECKS = ("reachable", "joint_limits", "joint_velocity")
err_console = Console(stderr=True, highlight=False)


F = TypeVar("F", bound=Callable[..., Any])

_LLM_OPTIONS = (
    click.option(
        "--llm", "use_llm", is_flag=True, help="Use the LLM backend instead of the embedded parser."
    ),
    click.option("--llm-base-url", help="OpenAI-compatible endpoint [env GELATO_LLM_BASE_URL]."),
    click.option("--llm-model", help="Model name [env GELATO_LLM_MODEL]."),
    click.option("--llm-api-key", help="API key [env GELATO_LLM_API_KEY or OPENAI_API_KEY]."),
    click.option("--llm-timeout", type=float, help="Seconds per request [env GELATO_LLM_TIMEOUT; 60]."),
    click.option(
        "--llm-retries", type=int, help="Extra attempts after a failure [env GELATO_LLM_RETRIES; 2]."
    ),
    click.option(
        "--llm-cache-dir",
        type=click.Path(file_okay=False),
        help="Answer cache folder [env GELATO_LLM_CACHE_DIR].",
    ),
    click.option("--no-cache", is_flag=True, help="Neither read nor write the LLM answer cache."),
    click.option("--fallback", is_flag=True, help="If the LLM fails, warn and use the embedded parser."),
)


def llm_options(func: F) -> F:
    """The options that select and configure the LLM backend, shared by every command that parses text."""
    for option in reversed(_LLM_OPTIONS):
        func = option(func)
    return func


def executor_options(what: str) -> Callable[[F], F]:
    """``--executor`` and ``--address`` of the commands that spread samples over workers (``what``: the
    work, as the help says it: "run", "are drawn")."""

    def decorate(func: F) -> F:
        from gelato._pool import EXECUTORS

        address = click.option(
            "--address",
            default=None,
            metavar="ADDR",
            help="With --executor ray: a running Ray cluster (HOST:PORT of its head, or auto) [default: a "
            "local Ray on 127.0.0.1, shut down afterwards].",
        )
        executor = click.option(
            "--executor",
            type=click.Choice(tuple(EXECUTORS)),
            default="process",
            show_default=True,
            help=f"Where samples {what}: worker processes, or Ray (needs gelato[ray]; see "
            "docs/evaluation.md); the same results.",
        )
        return executor(address(func))

    return decorate


def language_options(
    use_llm: bool,
    llm_base_url: str | None = None,
    llm_model: str | None = None,
    llm_api_key: str | None = None,
    llm_timeout: float | None = None,
    llm_retries: int | None = None,
    llm_cache_dir: str | None = None,
    no_cache: bool = False,
    fallback: bool = False,
) -> dict[str, Any]:
    """Parser options (``backend``, ``llm_config``, ``fallback``) from the values of :func:`llm_options`."""
    if not use_llm:
        return {"backend": "embedded"}
    from gelato.language import LLMConfig

    config = LLMConfig.from_env(
        base_url=llm_base_url,
        model=llm_model,
        api_key=llm_api_key,
        timeout_s=llm_timeout,
        retries=llm_retries,
        cache_dir=llm_cache_dir,
        use_cache=False if no_cache else None,
    )
    return {"backend": "llm", "llm_config": config, "fallback": fallback}


def guard_outputs(inputs: list[str | os.PathLike[str]], outputs: list[str | os.PathLike[str] | None]) -> None:
    """Refuse an output path that is one of the inputs: nothing the user gave is overwritten."""
    given = {Path(p).resolve() for p in inputs}
    for out in outputs:
        if out is not None and Path(out).resolve() in given:
            raise InputError(f"refusing to write over the input file {out}; choose another output path")


def fmt(value: Any) -> str:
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
            fmt(i),
            describe[i] if i is not None and i < len(describe) else "",
            check["measure"],
            fmt(check["before"]),
            fmt(check["after"]),
            fmt(check["threshold"]),
            "[green]pass[/]" if check["passed"] else "[red]FAIL[/]",
        )
    console.print(table)
    s = data["safety"]
    console.print(
        f"safety: min clearance {fmt(s['min_clearance'])} m (margin {s['margin']:g} m), "
        f"{s['penetrating_waypoints']} penetrating waypoints — "
        + ("[green]pass[/]" if s["passed"] else "[red]FAIL[/]")
    )
    robot = [c for c in data["sanity"] if c["kind"] in ROBOT_CHECKS]
    if robot:
        console.print(
            "robot: "
            + "; ".join(
                f"{c['kind']} {fmt(c['after'])} ({c['rule'].replace('threshold', fmt(c['threshold']))}) "
                + ("[green]pass[/]" if c["passed"] else "[red]FAIL[/]")
                for c in robot
            )
        )
    for check in data["sanity"]:
        if not check["passed"]:
            console.print(
                f"[red]sanity FAIL[/] {check['kind']}: {check['measure']} "
                f"{fmt(check['before'])} -> {fmt(check['after'])} (threshold {fmt(check['threshold'])})"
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
    for conflict in data.get("conflicts", []):
        names = ", ".join(str(i) for i in conflict["constraints"])
        fixed = f" (with {', '.join(conflict['with'])})" if conflict.get("with") else ""
        console.print(f"[red]conflict[/] between constraints {names}{fixed}: {conflict['reason']}")
    if not data["success"] and data.get("agents") and not data.get("conflicts"):
        console.print("no conflict was proved: the solver fell short of a path that may exist")
    verdict = "[green]success[/]" if data["success"] else "[red]not satisfied[/]"
    console.print(f"result: {verdict} in {data['elapsed_s'] * 1000:.0f} ms")


def open_session(
    sample: Path, agents: str | None, rounds: int, robot: str | None, llm: dict[str, Any]
) -> Any:
    """The :class:`gelato.session.Session` of ``gelato session`` / ``gelato view``: SAMPLE is a sample or a
    saved SESSION.json to go on with; the options are the commands' own."""
    from gelato._jsonio import read_json
    from gelato.sample import sample_from_dict
    from gelato.session import Session

    options: dict[str, Any] = {
        "agents": [a.strip() for a in agents.split(",")] if agents else None,
        "rounds": rounds,
        "robot": robot,
        **language_options(**llm),
    }
    data = read_json(sample)
    if isinstance(data, dict) and "turns" in data and "sample" in data:
        return Session.from_dict(data, source=str(sample), **options)
    loaded = sample_from_dict(data, str(sample), robot=robot, base_dir=Path(sample).parent)
    return Session.from_sample(loaded, **options)
