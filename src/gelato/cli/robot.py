"""``gelato robot``: a path as a joint trajectory for a robot arm (JOINTS.json, optionally a ROS 2 bag)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
import numpy as np

from gelato._jsonio import read_json, write_json
from gelato.cli._common import console, guard_outputs
from gelato.errors import InputError

__all__ = ["robot"]

ORIENTATION_MODES = ("auto", "down", "given")


def _read_input(path: Path, topic: str | None) -> tuple[Any, Any, dict[str, Any] | None, bool, Any]:
    """``(waypoints (N, 4), orientations (N, 4) or None, robot entry or None, orientations are real,
    the scene or None)``: a JSON file with ``objects`` (a sample, an OUT.json) brings its scene.

    A JSON file is a sample or an OUT.json (its ``trajectory`` is the result); a CSV holds ``x,y,z,v``;
    a folder with ``metadata.yaml`` is a ROS 2 bag. A bag's orientations count as given unless every
    one is the identity (what a planner that sets none writes).
    """
    from gelato.trajectory.io import is_bag, load_trajectory, read_path_from_bag

    if is_bag(path):
        bag = read_path_from_bag(path, topic)
        identity = np.allclose(np.abs(bag.orientations_xyzw), [0.0, 0.0, 0.0, 1.0])
        return bag.trajectory.waypoints, bag.orientations_xyzw, None, not identity, None
    if topic is not None:
        raise InputError(f"{path}: --topic is for a ROS 2 bag (a folder with metadata.yaml)")
    if path.is_dir():
        raise InputError(f"{path}: a folder without metadata.yaml is no ROS 2 bag")
    if path.suffix.lower() == ".csv":
        return load_trajectory(path).waypoints, None, None, False, None
    from gelato.sample import orientations_from_data
    from gelato.scene.io import robot_entry_from_dict, scene_from_dict
    from gelato.trajectory import trajectory_from_data

    data = read_json(path)
    trajectory = trajectory_from_data(data, str(path))
    orientations = orientations_from_data(data, len(trajectory), str(path))
    return (
        trajectory.waypoints,
        orientations,
        robot_entry_from_dict(data, str(path)),
        orientations is not None,
        scene_from_dict(data, str(path)) if isinstance(data, dict) and data.get("objects") else None,
    )


@click.command()
@click.argument("path", metavar="SAMPLE_OR_OUT", type=click.Path(path_type=Path))
@click.option("--robot", "robot_name", default=None, help="The arm: panda (default: the file's robot entry).")
@click.option(
    "-o",
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Where to write JOINTS.json (ROS 2 JointTrajectory layout with a report).",
)
@click.option("--bag", type=click.Path(path_type=Path), help="Also write a ROS 2 bag to this new folder.")
@click.option(
    "--bag-storage",
    type=click.Choice(["sqlite3", "mcap"]),
    default="sqlite3",
    show_default=True,
    help="The bag's storage format.",
)
@click.option("--topic", help="When the input is a ROS 2 bag: its nav_msgs/Path or PoseStamped topic.")
@click.option(
    "--orientation",
    type=click.Choice(ORIENTATION_MODES),
    default="auto",
    show_default=True,
    help="down: gripper pointing down, yaw free; given: follow the input's orientations; "
    "auto: given where the input has them.",
)
@click.option(
    "--scene",
    "scene_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="A scene or sample JSON whose objects the whole arm must keep clear of (default: the input's "
    "own objects; a CSV or a bag has none).",
)
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
def robot(
    path: Path,
    robot_name: str | None,
    out: Path,
    bag: Path | None,
    bag_storage: str,
    topic: str | None,
    orientation: str,
    scene_file: Path | None,
    quiet: bool,
) -> int:
    """Turn the path of SAMPLE_OR_OUT (a sample, an OUT.json, a CSV or a ROS 2 bag) into joint positions
    and velocities for the robot, inside its joint limits, and write JOINTS.json.

    The base is the file's robot entry (default: the scene origin). Exit status 0 when every waypoint is
    reached within 1 mm inside the joint position and velocity limits (time stretched where the asked
    speeds would break them) and, when the file has objects, the whole arm (links, hand, open fingers)
    keeps 1 cm from every one of them over the motion; 3 when not (JOINTS.json is still written, with
    the closest configurations and the contacts), 2 for bad input.
    """
    from gelato.robot import load_robot, plan_path, robot_from_entry
    from gelato.robot.export import joint_trajectory_dict

    guard_outputs([path] if scene_file is None else [path, scene_file], [out, bag])
    if bag is not None and bag.exists():
        raise InputError(f"{bag} already exists; a bag is written to a new folder")
    waypoints, orientations, entry, given, scene = _read_input(path, topic)
    if scene_file is not None:
        from gelato.scene import load_scene

        scene = load_scene(scene_file)
    if orientation == "given" and orientations is None:
        raise InputError(f"{path}: --orientation given, but the input holds no orientations")
    follow = orientation == "given" or (orientation == "auto" and given)
    if entry is not None:
        if robot_name is not None and robot_name.strip().lower() != entry["model"].lower():
            raise InputError(
                f"{path}: its robot entry is a {entry['model']!r} but --robot asks for {robot_name!r}"
            )
        arm = robot_from_entry(entry)
    elif robot_name is not None:
        arm = load_robot(robot_name)
    else:
        raise InputError(f"{path}: no robot entry in the file; name the arm with --robot panda")
    plan = plan_path(arm, waypoints, orientations if follow else None, scene=scene)
    write_json(out, joint_trajectory_dict(plan))
    if bag is not None:
        from gelato.robot.bag import write_bag

        write_bag(bag, plan, storage=bag_storage)
    if not quiet:
        colour = "green" if plan.success else "red"
        console.print(f"[{colour}]{'ok' if plan.success else 'not feasible'}[/]: {plan.sentence()}")
        console.print(f"wrote {out}" + (f" and the bag {bag}" if bag is not None else ""))
    return 0 if plan.success else 3
