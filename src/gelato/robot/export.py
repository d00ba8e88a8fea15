"""JOINTS.json: a plan in the layout of ROS 2 ``trajectory_msgs/msg/JointTrajectory``, plus its report.

```json
{"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
 "joint_names": ["panda_joint1", ..., "panda_joint7"],
 "points": [{"positions": [7], "velocities": [7], "accelerations": [], "effort": [],
             "time_from_start": {"sec": 0, "nanosec": 0}}, ...],
 "report": {...}}
```

One point per waypoint, the first at time 0; ``accelerations`` and ``effort`` are left empty, as a
controller that interpolates positions and velocities expects (the accelerations are in the report's
ratios). The same dict feeds the ROS 2 bag writer.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from gelato.robot.plan import RobotPlan

__all__ = ["duration_from_seconds", "joint_trajectory_dict", "seconds_from_duration"]


def duration_from_seconds(t_s: float) -> dict[str, int]:
    """``builtin_interfaces/Duration`` ``{"sec", "nanosec"}`` (``0 <= nanosec < 1e9``) of ``t_s`` seconds."""
    total_ns = round(float(t_s) * 1e9)
    sec, nanosec = divmod(total_ns, 1_000_000_000)
    return {"sec": int(sec), "nanosec": int(nanosec)}


def seconds_from_duration(duration: dict[str, Any]) -> float:
    return float(duration["sec"]) + 1e-9 * float(duration["nanosec"])


def _points(q: ArrayLike, qd: ArrayLike, times_s: ArrayLike) -> list[dict[str, Any]]:
    qs, qds, ts = np.asarray(q), np.asarray(qd), np.asarray(times_s)
    return [
        {
            "positions": qs[i].tolist(),
            "velocities": qds[i].tolist(),
            "accelerations": [],
            "effort": [],
            "time_from_start": duration_from_seconds(ts[i]),
        }
        for i in range(len(qs))
    ]


def joint_trajectory_dict(plan: RobotPlan, frame_id: str = "") -> dict[str, Any]:
    """JOINTS.json of a plan (``shared/contracts.md``, ``gelato robot``)."""
    return {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": frame_id},
        "joint_names": list(plan.robot.joint_names),
        "points": _points(plan.ik.q_rad, plan.timing.velocities_radps, plan.timing.times_s),
        "report": plan.report(),
    }
