"""ROS 2 bags of a plan, written with ``rosbags`` (no ROS needed; ``ros2 bag`` and Foxglove read them).

A bag folder holds ``metadata.yaml`` (rosbag2 metadata version 8) and one storage file (SQLite3
``.db3`` by default, the storage every ROS 2 distribution reads; MCAP on request). Its topics:

- ``/joint_trajectory`` (``trajectory_msgs/msg/JointTrajectory``): one message, the whole plan
  (JOINTS.json without its report);
- ``/joint_states`` (``sensor_msgs/msg/JointState``): one per waypoint, stamped at its time, for joint
  plots over time;
- ``/tcp_path`` (``nav_msgs/msg/Path``): one message, the TCP poses the plan reaches (forward
  kinematics) in frame ``world`` (= the scene frame), each pose stamped at its time.

``/tcp_path`` reads back as a path (:func:`gelato.trajectory.bags.read_path_from_bag`), so a bag written
here can be fed to ``gelato reshape`` or ``gelato robot`` again; with a robot, ``/joint_states`` and
``/joint_trajectory`` read back as the same path from its joints, which then seed the IK.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from gelato.errors import InputError
from gelato.geometry.transforms import quaternion_xyzw_from_matrix
from gelato.robot._deps import require
from gelato.robot.export import duration_from_seconds
from gelato.robot.plan import RobotPlan

__all__ = ["BAG_TOPICS", "STORAGES", "write_bag"]

#: topic -> message type of a bag that :func:`write_bag` writes.
BAG_TOPICS: dict[str, str] = {
    "/joint_trajectory": "trajectory_msgs/msg/JointTrajectory",
    "/joint_states": "sensor_msgs/msg/JointState",
    "/tcp_path": "nav_msgs/msg/Path",
}

#: storage name -> rosbags' plugin name.
STORAGES = ("sqlite3", "mcap")

#: the frame of the scene in the messages (``world``, as a ROS TF tree names its root).
SCENE_FRAME = "world"


def _time(types: dict[str, Any], t_ns: int) -> Any:
    sec, nanosec = divmod(int(t_ns), 1_000_000_000)
    return types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)


def write_bag(
    directory: str | Path,
    plan: RobotPlan,
    *,
    storage: str = "sqlite3",
    start_ns: int | None = None,
) -> dict[str, str]:
    """Write the plan to a new ROS 2 bag folder.

    Args:
        directory: the bag folder; it must not exist yet.
        plan: what to write.
        storage: ``sqlite3`` (default) or ``mcap``.
        start_ns: the time of the first waypoint, nanoseconds since the epoch (default: now).

    Returns:
        :data:`BAG_TOPICS`, the topics written.

    Raises:
        InputError: the folder exists or the storage is unknown.
    """
    rosbag2 = require("rosbags.rosbag2", "writing a ROS 2 bag")
    typesys = require("rosbags.typesys", "writing a ROS 2 bag")
    out = Path(directory)
    if out.exists():
        raise InputError(f"{out} already exists; a bag is written to a new folder")
    if storage not in STORAGES:
        raise InputError(f"unknown bag storage {storage!r}; storages: {', '.join(STORAGES)}")
    plugin = rosbag2.StoragePlugin.MCAP if storage == "mcap" else rosbag2.StoragePlugin.SQLITE3
    store = typesys.get_typestore(typesys.Stores.ROS2_HUMBLE)
    types = store.types
    t0 = time.time_ns() if start_ns is None else int(start_ns)
    names = list(plan.robot.joint_names)
    q, qd, times = plan.ik.q_rad, plan.timing.velocities_radps, plan.timing.times_s
    stamps = [t0 + round(t * 1e9) for t in times]
    empty = np.zeros(0, dtype=np.float64)

    def header(t_ns: int, frame: str) -> Any:
        return types["std_msgs/msg/Header"](stamp=_time(types, t_ns), frame_id=frame)

    points = [
        types["trajectory_msgs/msg/JointTrajectoryPoint"](
            positions=np.asarray(q[i], dtype=np.float64),
            velocities=np.asarray(qd[i], dtype=np.float64),
            accelerations=empty,
            effort=empty,
            time_from_start=types["builtin_interfaces/msg/Duration"](**duration_from_seconds(times[i])),
        )
        for i in range(len(q))
    ]
    trajectory = types["trajectory_msgs/msg/JointTrajectory"](
        header=header(t0, ""), joint_names=names, points=points
    )
    p_tcp, R_tcp = plan.robot.fk(q)
    poses = [
        types["geometry_msgs/msg/PoseStamped"](
            header=header(stamps[i], SCENE_FRAME),
            pose=types["geometry_msgs/msg/Pose"](
                position=types["geometry_msgs/msg/Point"](x=p[0], y=p[1], z=p[2]),
                orientation=types["geometry_msgs/msg/Quaternion"](x=o[0], y=o[1], z=o[2], w=o[3]),
            ),
        )
        for i, (p, o) in enumerate(
            zip(p_tcp.tolist(), (quaternion_xyzw_from_matrix(R).tolist() for R in R_tcp), strict=True)
        )
    ]
    tcp_path = types["nav_msgs/msg/Path"](header=header(t0, SCENE_FRAME), poses=poses)
    with rosbag2.Writer(out, version=8, storage_plugin=plugin) as writer:
        conns = {
            topic: writer.add_connection(topic, msgtype, typestore=store)
            for topic, msgtype in BAG_TOPICS.items()
        }
        writer.write(
            conns["/joint_trajectory"],
            t0,
            store.serialize_cdr(trajectory, BAG_TOPICS["/joint_trajectory"]),
        )
        writer.write(conns["/tcp_path"], t0, store.serialize_cdr(tcp_path, BAG_TOPICS["/tcp_path"]))
        for i, t_ns in enumerate(stamps):
            state = types["sensor_msgs/msg/JointState"](
                header=header(t_ns, ""),
                name=names,
                position=np.asarray(q[i], dtype=np.float64),
                velocity=np.asarray(qd[i], dtype=np.float64),
                effort=empty,
            )
            writer.write(
                conns["/joint_states"], t_ns, store.serialize_cdr(state, BAG_TOPICS["/joint_states"])
            )
    return dict(BAG_TOPICS)
