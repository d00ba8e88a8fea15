"""``gelato simulate``: a joint trajectory run on a simulated arm among the scene's objects."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from gelato._jsonio import read_json, write_json
from gelato.cli._common import console, err_console, guard_outputs
from gelato.errors import InputError

__all__ = ["simulate"]


def _folder_exists(path: Path | None, option: str) -> None:
    if path is not None and not path.resolve().parent.is_dir():
        raise InputError(f"the folder of {option} {path} does not exist; create it or choose another path")


def _no_objects(path: Path) -> InputError:
    return InputError(f"{path}: the file has no objects; the simulation needs the scene the arm moves among")


def _planned(path: Path, robot_name: str | None) -> tuple[Any, Any, Any, Any]:
    """The arm, the scene and the command of ``path``, planned exactly as ``gelato robot`` plans it
    (the same reader, the input's orientations when it has them, its demonstrated joints as seeds)."""
    from gelato.cli.robot import read_input
    from gelato.robot import plan_path
    from gelato.robot.simulate import JointCommand

    given = read_input(path, None, robot_name)
    if given.scene is None or not len(given.scene.objects):
        raise _no_objects(path)
    orientations = given.orientations if given.given else None
    plan = plan_path(given.arm, given.waypoints, orientations, scene=given.scene, q_seeds=given.seeds)
    return given.arm, given.scene, JointCommand.from_plan(plan), plan


def _given(path: Path, joints: Path, robot_name: str | None) -> tuple[Any, Any, Any]:
    """The arm and the scene of ``path`` (its robot entry and objects) and the command of JOINTS.json."""
    from gelato.cli.robot import arm_for
    from gelato.robot.simulate import command_from_dict
    from gelato.scene.io import robot_entry_from_dict, scene_from_dict

    data = read_json(path)
    if not isinstance(data, dict) or not data.get("objects"):
        raise _no_objects(path)
    arm = arm_for(robot_name, robot_entry_from_dict(data, str(path)), path)
    scene = scene_from_dict(data, str(path))
    return arm, scene, command_from_dict(read_json(joints), arm, str(joints))


@click.command()
@click.argument("path", metavar="SAMPLE_OR_OUT", type=click.Path(path_type=Path))
@click.option("--robot", "robot_name", default=None, help="The arm: panda (default: the file's robot entry).")
@click.option(
    "--joints",
    type=click.Path(dir_okay=False, path_type=Path),
    help="A JOINTS.json to run (default: plan SAMPLE_OR_OUT's path as `gelato robot` does).",
)
@click.option(
    "-o",
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Where to write SIM.json.",
)
@click.option("--video", type=click.Path(dir_okay=False, path_type=Path), help="Also render an MP4 here.")
@click.option(
    "--fps", type=click.FloatRange(1.0, 120.0), default=30.0, show_default=True, help="Video frame rate."
)
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
def simulate(
    path: Path,
    robot_name: str | None,
    joints: Path | None,
    out: Path,
    video: Path | None,
    fps: float,
    quiet: bool,
) -> int:
    """Run the joint trajectory of SAMPLE_OR_OUT (planned as `gelato robot` plans it, or --joints) on a
    simulated arm (MuJoCo: the same URDF, the file's objects as static bodies, position-controlled
    joints with inverse-dynamics feed-forward) and write SIM.json: whether it completed, how closely
    the TCP tracked the commanded one, and which links touched which objects when.

    Exit status 0 when the TCP stays within 5 mm of the commanded one and nothing touches; 3 otherwise
    (SIM.json is still written); 2 for bad input. --video renders off-screen (EGL): where that fails,
    SIM.json is written first and the exit status is 2.
    """
    from gelato.robot.sim_model import build_sim_model
    from gelato.robot.simulate import SimConfig
    from gelato.robot.simulate import simulate as run

    inputs: list[Any] = [path] if joints is None else [path, joints]
    guard_outputs(inputs, [out, video])
    if video is not None:
        if video.resolve() == out.resolve():
            raise InputError(f"--out and --video are the same file {out}; choose two paths")
        if video.suffix.lower() != ".mp4":
            raise InputError(
                f"the video is written as MP4 (H.264): name it {video.stem}.mp4, not {video.name}"
            )
    _folder_exists(out, "--out")
    _folder_exists(video, "--video")
    plan = None
    if joints is None:
        arm, scene, command, plan = _planned(path, robot_name)
    else:
        arm, scene, command = _given(path, joints, robot_name)
    config = SimConfig()
    sim_model = build_sim_model(arm, scene, config.kp_nm_per_rad, config.kv_nms_per_rad, config.timestep_s)
    result = run(arm, scene, command, config, sim_model=sim_model)
    report = result.to_dict() | {
        "robot": arm.name,
        "base_position": arm.base.position.tolist(),
        "base_quaternion_xyzw": arm.base.quaternion_xyzw.tolist(),
        "joints": str(joints) if joints is not None else "planned as gelato robot plans it",
    }
    if plan is not None:
        report["plan"] = {"success": plan.success, "sentence": plan.sentence()}
    write_json(out, report)
    if not quiet:
        colour = "green" if result.success else "red"
        console.print(f"[{colour}]{'ok' if result.success else 'not clear'}[/]: {result.sentence()}")
        if plan is not None and not plan.success:
            err_console.print(f"[yellow]the plan itself is not feasible[/]: {plan.sentence()}")
        console.print(
            f"simulated {result.duration_s:.3g} s at {result.realtime_factor:.0f}x real time; wrote {out}"
        )
    if video is not None:
        from gelato.robot.sim_video import write_video

        info = write_video(video, sim_model, result, fps=fps)  # a RenderError is exit 2, after SIM.json
        write_json(out, report | {"video": info.to_dict()})
        if not quiet:
            console.print(f"wrote {video} ({info.frames} frames at {info.fps:g} fps)")
    return 0 if result.success else 3
