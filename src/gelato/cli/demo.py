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
def demo(out_dir: Path, instruction: str | None, no_plot: bool) -> int:
    """Reshape a path across a dinner table: "move closer to the red bowl but stay above the table, and
    slow down near the vase". Writes sample.json, result.json, reshape.png and agents.png into OUT.
    """
    from gelato.demo import demo_sample
    from gelato.scene import scene_to_dict

    sample = demo_sample()
    text = instruction or sample.instruction
    out_dir.mkdir(parents=True, exist_ok=True)
    write_json(
        out_dir / "sample.json",
        {**scene_to_dict(sample.scene), "trajectory": sample.trajectory.to_list(), "instruction": text},
    )
    console.print(
        f"[bold]gelato demo[/]: {len(sample.scene)} objects on a dinner table, "
        f"{len(sample.trajectory)} waypoints\ninstruction: [italic]{text}[/]\n"
    )
    status, _ = run_and_report(
        sample,
        text,
        out_dir / "result.json",
        None if no_plot else out_dir / "reshape.png",
        agents=None,
        rounds=3,
        options={},
        agents_plot=None if no_plot else out_dir / "agents.png",
    )
    console.print(
        f"files in {out_dir}/: sample.json, result.json" + ("" if no_plot else ", reshape.png, agents.png")
    )
    return status
