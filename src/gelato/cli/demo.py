"""``gelato demo``: the built-in dinner-table example, offline, in a few seconds."""

from __future__ import annotations

from pathlib import Path

import click

from gelato._jsonio import write_json
from gelato.cli._common import console
from gelato.cli.reshape import run_and_report


@click.command()
@click.option(
    "-o",
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("gelato-demo"),
    show_default=True,
    help="Folder for the sample, report and figures.",
)
@click.option("-i", "--instruction", default=None, help="Another instruction for the same scene.")
@click.option("--no-plot", is_flag=True, help="Skip the figures.")
@click.option(
    "--robot",
    "with_robot",
    is_flag=True,
    help="The arm's scene instead: a Panda at a table's edge, its hand passing a bottle; reshaped with the "
    "whole arm as geometry (needs the robot extra).",
)
def demo(out_dir: Path, instruction: str | None, no_plot: bool, with_robot: bool) -> int:
    """Reshape a path across a dinner table: "move closer to the red bowl but stay above the table, and
    slow down near the vase". Writes sample.json, result.json, reshape.png and agents.png into OUT.

    With --robot, the arm's scene (a Panda at a table's edge; its path keeps the TCP 3.5 cm from a bottle
    while the hand and the wrist go through it): "move a bit to the right", reshaped with the whole arm,
    ready for ``gelato robot``, ``gelato simulate`` and ``gelato view --robot panda``.
    """
    from gelato.demo import bottle_sample, demo_sample
    from gelato.sample import sample_from_dict
    from gelato.scene import scene_to_dict

    options: dict[str, object] = {}
    if with_robot:
        from gelato.robot._deps import require

        require("pinocchio", "gelato demo --robot")
        data = bottle_sample(0.08, instruction="move a bit to the right")
        sample = sample_from_dict(data, source="the built-in arm scene")
        options["robot"] = data["robot"]
        sample_json = dict(data)
        where = "a Panda at a table's edge beside a bottle"
    else:
        sample = demo_sample()
        sample_json = {**scene_to_dict(sample.scene), "trajectory": sample.trajectory.to_list()}
        where = "on a dinner table"
    text = instruction or sample.instruction
    out_dir.mkdir(parents=True, exist_ok=True)
    write_json(out_dir / "sample.json", {**sample_json, "instruction": text})
    console.print(
        f"[bold]gelato demo[/]: {len(sample.scene)} objects {where}, "
        f"{len(sample.trajectory)} waypoints\ninstruction: [italic]{text}[/]\n"
    )
    status, _ = run_and_report(
        sample,
        text,
        out_dir / "result.json",
        None if no_plot else out_dir / "reshape.png",
        agents=None,
        rounds=3,
        options=options,
        agents_plot=None if no_plot else out_dir / "agents.png",
    )
    console.print(
        f"files in {out_dir}/: sample.json, result.json" + ("" if no_plot else ", reshape.png, agents.png")
    )
    return status
