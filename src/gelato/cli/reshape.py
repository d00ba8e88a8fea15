"""``gelato reshape``: the whole pipeline on a sample file; writes OUT.json and optionally a figure."""

from __future__ import annotations

import json
import logging
import os
import warnings
from pathlib import Path
from typing import Any

import click

from gelato._jsonio import read_json, write_json
from gelato.cli._common import (
    console,
    guard_outputs,
    language_options,
    llm_options,
    print_result,
)
from gelato.errors import InputError

__all__ = ["reshape", "run_and_report"]

logger = logging.getLogger(__name__)


def run_and_report(
    sample: Any,
    instruction: Any,
    out: Path | None,
    plot: Path | None,
    *,
    agents: list[str] | None,
    rounds: int,
    options: dict[str, Any],
    quiet: bool = False,
    agents_plot: Path | None = None,
) -> tuple[int, Any]:
    """Reshape a sample, print the table, write the JSON and figures; return the exit status."""
    import gelato
    from gelato.constraints import parse_constraints

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = gelato.reshape(
            sample.trajectory, sample.scene, instruction, agents=agents, rounds=rounds, **options
        )
    for warning in caught:
        click.echo(f"gelato: warning: {warning.message}", err=True)
    if out is not None:
        data = result.to_dict()
        # OUT.json carries over its sample's objects, robot entry and tool orientations (shared/contracts.md)
        carried = getattr(sample, "carried_over", None)
        data.update(carried() if callable(carried) else {})
        write_json(out, data)
    if plot is not None or agents_plot is not None:
        from gelato.viz import plot_agents, plot_reshape

        if plot is not None:
            plot_reshape(
                result.original,
                result.trajectory,
                sample.scene,
                list(result.constraints),
                plot,
                title=instruction if isinstance(instruction, str) else None,
                verdict=result.verdict,
            )
        if agents_plot is not None and result.outcome is not None:
            last = result.rounds
            per_agent = {a.agent: a.trajectory for a in result.attempts if a.round == last}
            plot_agents(result.original, per_agent, sample.scene, agents_plot, chosen=result.agent)
    if not quiet:
        describe = [r.describe() for r in parse_constraints(list(result.constraints), sample.scene.names)]
        print_result(result, describe)
        if out is not None:
            console.print(f"wrote {out}" + (f" and {plot}" if plot else ""))
    ok = result.complete
    return (0 if ok else 3), result


@click.command()
@click.argument("sample", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("instruction_text", metavar="[INSTRUCTION]", required=False)
@click.option(
    "-i",
    "--instruction",
    "instructions",
    multiple=True,
    help="The instruction (instead of the file's); repeat for separate instructions.",
)
@click.option(
    "--constraints",
    "constraints_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="A JSON list of constraints to solve instead of parsing any instruction.",
)
@click.option(
    "-o",
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Where to write the result JSON.",
)
@click.option("--plot", type=click.Path(dir_okay=False, path_type=Path), help="Also draw the result (PNG).")
@click.option(
    "--agents",
    default=None,
    help="Comma-separated agents to run (default all: parallel, sequential, sequential-priority, "
    "parallel-importance).",
)
@click.option(
    "--rounds",
    type=click.IntRange(1, 20),
    default=3,
    show_default=True,
    help="Rounds of agents and refinement at most.",
)
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
@click.option(
    "--trajectory",
    "trajectory_file",
    type=click.Path(path_type=Path),
    help="Take the path from this file instead of the sample's (which then needs none): a sample or "
    "JointTrajectory JSON (JOINTS.json), a CSV x,y,z,v or t,x,y,z, or a ROS 2 bag folder (Path, PoseStamped, "
    "JointState, JointTrajectory). Joint positions need a robot: --robot or the sample's robot entry.",
)
@click.option(
    "--topic",
    help="The topic of the --trajectory bag (nav_msgs/Path, PoseStamped, JointState or JointTrajectory).",
)
@click.option(
    "--robot",
    "robot_name",
    help="Judge every candidate on this arm too (panda): reachability, joint limits and joint speeds "
    "join the checks; the base is the sample's robot entry, else the scene origin. It also reads a "
    "--trajectory of joint positions (the TCP by forward kinematics). Needs gelato[robot].",
)
@llm_options
def reshape(
    sample: Path,
    instruction_text: str | None,
    instructions: tuple[str, ...],
    constraints_file: Path | None,
    out: Path,
    plot: Path | None,
    agents: str | None,
    rounds: int,
    quiet: bool,
    trajectory_file: Path | None,
    topic: str | None,
    robot_name: str | None,
    **llm: Any,
) -> int:
    """Reshape the trajectory of SAMPLE from its instruction (or INSTRUCTION, or --instruction) and write
    the result to OUT.

    A path from joint positions keeps them: OUT.json carries them as original_joints, and
    `gelato robot OUT.json` starts its IK from them. Exit status 0 when every constraint is satisfied,
    3 when some is not or part of the instruction is unsupported, 2 for bad input.
    """
    from gelato.sample import load_sample

    inputs: list[str | os.PathLike[str]] = [
        p for p in (sample, constraints_file, trajectory_file) if p is not None
    ]
    guard_outputs(inputs, [out, plot])
    loaded = load_sample(sample, trajectory=trajectory_file, topic=topic, robot=robot_name)
    if instruction_text is not None:
        instructions = (instruction_text, *instructions)
    instruction: Any
    if constraints_file is not None:
        raw = read_json(constraints_file)
        instruction = raw.get("constraints") if isinstance(raw, dict) else raw
        if not isinstance(instruction, list):
            raise InputError(
                f'{constraints_file}: expected a list of constraints or {{"constraints": [...]}}'
            )
    elif instructions:
        instruction = instructions[0] if len(instructions) == 1 else list(instructions)
    else:
        instruction = loaded.instruction
    if instruction is None or (isinstance(instruction, str) and not instruction.strip()):
        raise InputError(f"{sample}: no instruction in the file; give one with --instruction")
    agent_names = [a for a in agents.split(",") if a.strip()] if agents else None
    options = language_options(**llm)
    if robot_name is not None:
        from gelato.api import with_robot

        options["observer"] = with_robot(
            None,
            robot_name,
            loaded.orientations_xyzw,
            loaded.robot,
            scene=loaded.scene,
            original_joints=loaded.original_joints,  # planned from them, as `gelato robot OUT.json` is
        )
    status, _ = run_and_report(
        loaded, instruction, out, plot, agents=agent_names, rounds=rounds, options=options, quiet=quiet
    )
    logger.debug("result written: %s", json.dumps({"out": str(out), "status": status}))
    return status
