"""``gelato robot``: a path as a joint trajectory for a robot arm (JOINTS.json, optionally a ROS 2 bag)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click

from gelato._jsonio import read_json, write_json
from gelato.cli._common import console, guard_outputs
from gelato.errors import InputError

__all__ = ["robot"]

ORIENTATION_MODES = ("auto", "down", "given")

#: a waypoint keeps the demonstrated posture when no joint is farther than this from it, radians.
POSTURE_TOLERANCE_RAD = 0.05


@dataclass(frozen=True)
class RobotInput:
    """What ``gelato robot`` plans: the path, its orientations (``given``: real ones to follow), the
    arm, the scene (a JSON file with ``objects``) and the demonstrated joints to seed the IK from."""

    waypoints: Any
    orientations: Any
    given: bool
    arm: Any
    scene: Any = None
    seeds: Any = None


def arm_for(robot_name: str | None, entry: dict[str, Any] | None, path: Path) -> Any:
    """The robot ``--robot`` names or the file's ``robot`` entry places (one sentence, exit 2, if
    neither; shared by `gelato robot` and `gelato simulate`)."""
    from gelato.sample import robot_for

    arm = robot_for(robot_name, entry, str(path))
    if arm is None:
        raise InputError(f"{path}: no robot entry in the file; name the arm with --robot panda")
    return arm


def read_input(path: Path, topic: str | None, robot_name: str | None) -> RobotInput:
    """The path of a sample or an OUT.json (its ``trajectory`` is the result; its ``original_joints``,
    the seeds; its ``objects``, the scene), a JointTrajectory JSON (JOINTS.json), a CSV
    (``x,y,z,v`` or ``t,x,y,z``) or a ROS 2 bag folder (TCP poses or joints). Joint input is the TCP
    path by forward kinematics, with the demonstrated orientations, seeded from its own joints. A
    bag's orientations count as given unless every one is the identity (what a planner that sets none
    writes)."""
    from gelato.sample import orientations_from_data, original_joints_from_data
    from gelato.scene.io import robot_entry_from_dict, scene_from_dict
    from gelato.trajectory import trajectory_from_data
    from gelato.trajectory.io import is_bag, read_recording
    from gelato.trajectory.joints import is_joint_trajectory

    data = None
    if not is_bag(path) and not path.is_dir() and path.suffix.lower() != ".csv":
        if topic is not None:
            raise InputError(f"{path}: --topic is for a ROS 2 bag (a folder with metadata.yaml)")
        data = read_json(path)
    own = data.get("trajectory") if isinstance(data, dict) else None
    if data is None or is_joint_trajectory(data) or isinstance(own, str) or is_joint_trajectory(own):
        # a recording: a bag, a CSV, a JOINTS.json, or a sample whose path is one (inline or a file by it)
        entry = robot_entry_from_dict(data, str(path)) if isinstance(data, dict) else None
        robot = arm_for(robot_name, entry, path)
        source = path.parent / own if isinstance(own, str) else path
        recording = read_recording(source, topic, robot=robot)
        seeds = recording.joints.positions_rad if recording.joints is not None else None
        scene = scene_from_dict(data, str(path)) if isinstance(data, dict) and data.get("objects") else None
        return RobotInput(
            recording.trajectory.waypoints, recording.orientations_xyzw, recording.orientations_given, robot,
            scene, seeds,
        )  # fmt: skip
    trajectory = trajectory_from_data(data, str(path))
    orientations = orientations_from_data(data, len(trajectory), str(path))
    robot = arm_for(robot_name, robot_entry_from_dict(data, str(path)), path)
    joints = original_joints_from_data(data, len(trajectory), str(path))
    seeds = None
    if joints is not None:
        seeds = joints.for_robot(robot.joint_names, f"{path}: original_joints").positions_rad
    scene = scene_from_dict(data, str(path)) if isinstance(data, dict) and data.get("objects") else None
    return RobotInput(trajectory.waypoints, orientations, orientations is not None, robot, scene, seeds)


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
@click.option(
    "--topic",
    help="When the input is a ROS 2 bag: its nav_msgs/Path, PoseStamped, JointState or JointTrajectory "
    "topic.",
)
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
    """Turn the path of SAMPLE_OR_OUT (a sample, an OUT.json, a JOINTS.json, a CSV or a ROS 2 bag) into
    joint positions and velocities for the robot, inside its joint limits, and write JOINTS.json.

    A path from joints (an OUT.json's original_joints, a JOINTS.json, a bag of joint states) seeds the
    IK at every waypoint with the demonstrated joints, so where the path did not move the arm keeps
    the demonstrated posture.

    The base is the file's robot entry (default: the scene origin). Exit status 0 when every waypoint is
    reached within 1 mm inside the joint position and velocity limits (time stretched where the asked
    speeds would break them) and, when the file has objects, the whole arm (links, hand, open fingers)
    keeps 1 cm from every one of them over the motion; 3 when not (JOINTS.json is still written, with
    the closest configurations and the contacts), 2 for bad input.
    """
    from gelato.robot import plan_path
    from gelato.robot.export import joint_trajectory_dict

    guard_outputs([path] if scene_file is None else [path, scene_file], [out, bag])
    if bag is not None and bag.exists():
        raise InputError(f"{bag} already exists; a bag is written to a new folder")
    given = read_input(path, topic, robot_name)
    scene = given.scene
    if scene_file is not None:
        from gelato.scene import load_scene

        scene = load_scene(scene_file)
    if orientation == "given" and given.orientations is None:
        raise InputError(f"{path}: --orientation given, but the input holds no orientations")
    follow = orientation == "given" or (orientation == "auto" and given.given)
    plan = plan_path(
        given.arm,
        given.waypoints,
        given.orientations if follow else None,
        scene=scene,
        q_seeds=given.seeds,
    )
    write_json(out, joint_trajectory_dict(plan))
    if bag is not None:
        from gelato.robot.bag import write_bag

        write_bag(bag, plan, storage=bag_storage)
    if not quiet:
        colour = "green" if plan.success else "red"
        console.print(f"[{colour}]{'ok' if plan.success else 'not feasible'}[/]: {plan.sentence()}")
        deviation = plan.ik.seed_deviation_rad
        if deviation is not None:
            kept = int((deviation <= POSTURE_TOLERANCE_RAD).sum())
            console.print(
                f"started from the demonstrated joints: {kept} of {len(deviation)} waypoints within "
                f"{POSTURE_TOLERANCE_RAD:g} rad of them (largest deviation {deviation.max():.3g} rad)"
            )
        console.print(f"wrote {out}" + (f" and the bag {bag}" if bag is not None else ""))
    return 0 if plan.success else 3
