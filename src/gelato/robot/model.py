"""Robot models: the kinematic chain from a URDF that a PyPI wheel ships, its tool frame and its base.

The Franka Emika Panda comes from ``example-robot-data`` (the Gepetto team's robot models, installed
as a wheel that holds ``panda_description/urdf/panda.urdf``; nothing is downloaded at run time) and
is read by pinocchio. The tool centre point is the Franka Hand's: the flange (``panda_link8``) plus
0.1034 m along the flange's z axis, the hand turned −45° about it — the URDF's ``panda_hand_tcp``
frame, which gelato builds itself from the flange, so the contract's TCP does not depend on the
URDF's version (a test checks the two agree). The fingers are locked open; the arm has 7 joints.

Frames: ``T_scene_base`` (the robot entry's base pose) maps base coordinates to scene coordinates;
every position and orientation this module takes or returns is in the scene frame.
"""

from __future__ import annotations

import functools
import importlib.metadata
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError, ValidationError
from gelato.geometry import Pose
from gelato.robot._deps import RobotExtraMissingError, require
from gelato.robot.limits import PANDA_LIMITS, JointLimits

__all__ = ["ROBOTS", "TCP_FRAME", "Robot", "RobotSpec", "load_robot", "robot_from_entry", "urdf_path"]

#: the name of the tool-centre-point frame gelato adds to the model.
TCP_FRAME = "gelato_tcp"


@dataclass(frozen=True)
class RobotSpec:
    """Where a robot's model comes from and how its chain is cut.

    Attributes:
        distribution: the PyPI package whose wheel holds the URDF.
        urdf: the URDF's path inside that package's files (a suffix match).
        flange_frame: the URDF frame the tool is mounted on.
        T_flange_tcp: ``(4, 4)`` the tool centre point in the flange frame.
        locked_joints: joints held fixed (the gripper's fingers), with their values.
        limits: the datasheet limits of the remaining joints, in chain order.
        home_rad: a comfortable configuration (the first IK seed).
    """

    distribution: str
    urdf: str
    flange_frame: str
    T_flange_tcp: tuple[tuple[float, ...], ...]
    locked_joints: tuple[tuple[str, float], ...]
    limits: JointLimits
    home_rad: tuple[float, ...]


#: robot name -> where its model comes from: the one table of that dispatch.
ROBOTS: dict[str, RobotSpec] = {
    "panda": RobotSpec(
        distribution="example-robot-data",
        urdf="panda_description/urdf/panda.urdf",
        flange_frame="panda_link8",
        # the Franka Hand: turned −45° about the flange's z axis, its TCP 0.1034 m along that axis
        T_flange_tcp=(
            (np.cos(-np.pi / 4), -np.sin(-np.pi / 4), 0.0, 0.0),
            (np.sin(-np.pi / 4), np.cos(-np.pi / 4), 0.0, 0.0),
            (0.0, 0.0, 1.0, 0.1034),
            (0.0, 0.0, 0.0, 1.0),
        ),
        locked_joints=(("panda_finger_joint1", 0.04), ("panda_finger_joint2", 0.04)),
        limits=PANDA_LIMITS,
        # Franka's "ready" pose: the hand above the table, pointing down.
        home_rad=(0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4),
    ),
}


def urdf_path(spec: RobotSpec) -> Path:
    """The robot's URDF file inside its installed distribution (``RobotExtraMissingError`` without it)."""
    try:
        files = importlib.metadata.files(spec.distribution) or []
    except importlib.metadata.PackageNotFoundError:
        raise RobotExtraMissingError(
            f"the robot model needs the package {spec.distribution!r}, which is not installed: "
            "install gelato[robot]"
        ) from None
    for f in files:
        if str(f).endswith(spec.urdf):
            return Path(str(f.locate()))
    raise RobotExtraMissingError(
        f"the package {spec.distribution!r} holds no {spec.urdf}; reinstall gelato[robot]"
    )


def _locked(pin: Any, full: Any, spec: RobotSpec) -> tuple[Any, list[int]]:
    """The reference configuration with the locked joints (the fingers) at their values, and their ids."""
    q_ref = pin.neutral(full)
    lock = []
    for joint, value in spec.locked_joints:
        jid = full.getJointId(joint)
        q_ref[full.joints[jid].idx_q] = value
        lock.append(jid)
    return q_ref, lock


@functools.cache
def _pinocchio_model(name: str) -> tuple[Any, int]:
    """The reduced pinocchio model of ``name`` and its TCP frame id (parsed once per process)."""
    pin = require("pinocchio", "the robot model")
    spec = ROBOTS[name]
    full = pin.buildModelFromUrdf(str(urdf_path(spec)))
    q_ref, lock = _locked(pin, full, spec)
    model = pin.buildReducedModel(full, lock, q_ref)
    names = tuple(model.names[i] for i in range(1, model.njoints))
    if names != spec.limits.names:
        raise ValidationError(f"the URDF's joints {names} are not those of the limits table")
    flange = model.frames[model.getFrameId(spec.flange_frame)]
    T = np.array(spec.T_flange_tcp)
    placement = flange.placement * pin.SE3(T[:3, :3], T[:3, 3])
    tcp = pin.Frame(
        TCP_FRAME, flange.parentJoint, model.getFrameId(spec.flange_frame), placement, pin.OP_FRAME
    )
    return model, int(model.addFrame(tcp))


@dataclass(frozen=True)
class Robot:
    """An arm with its base placed in the scene.

    Attributes:
        name: the key of :data:`ROBOTS`.
        limits: the datasheet joint limits.
        base: ``T_scene_base``, the base's pose in the scene frame.
        home_rad: ``(dof,)`` the first IK seed, radians.
    """

    name: str
    limits: JointLimits
    base: Pose
    home_rad: NDArray[np.float64]
    _model: Any = field(repr=False, compare=False)
    _tcp_frame: int = field(repr=False, compare=False)

    @property
    def dof(self) -> int:
        return self.limits.dof

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.limits.names

    def new_data(self) -> Any:
        """A fresh pinocchio ``Data`` (one per thread: the model is shared, the data is not)."""
        return self._model.createData()

    def fk_base(self, q: ArrayLike, data: Any = None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """TCP poses in the base frame.

        Args:
            q: ``(N, dof)`` or ``(dof,)`` joint positions, radians.
            data: a pinocchio ``Data`` to reuse (optional).

        Returns:
            ``positions (N, 3)`` metres and ``rotations (N, 3, 3)`` (``R_base_tcp``), batch shape of ``q``.
        """
        pin = require("pinocchio", "forward kinematics")
        qs = np.asarray(q, dtype=np.float64)
        flat = qs.reshape(-1, self.dof)
        data = self.new_data() if data is None else data
        positions = np.empty((len(flat), 3))
        rotations = np.empty((len(flat), 3, 3))
        for i, qi in enumerate(flat):
            pin.forwardKinematics(self._model, data, qi)
            placement = pin.updateFramePlacement(self._model, data, self._tcp_frame)
            positions[i] = placement.translation
            rotations[i] = placement.rotation
        batch = qs.shape[:-1]
        return positions.reshape(*batch, 3), rotations.reshape(*batch, 3, 3)

    def fk(self, q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Scene-frame TCP poses: ``positions (N, 3)`` metres, ``rotations (N, 3, 3)`` (``R_scene_tcp``)."""
        p, R = self.fk_base(q)
        return self.base_to_scene(p), self.base.R_world_local @ R

    def scene_to_base(self, points_scene: ArrayLike) -> NDArray[np.float64]:
        """Points ``(..., 3)`` from the scene frame into the base frame."""
        return self.base.local_from_world(points_scene)

    def base_to_scene(self, points_base: ArrayLike) -> NDArray[np.float64]:
        """Points ``(..., 3)`` from the base frame into the scene frame."""
        return self.base.world_from_local(points_base)


def load_robot(name: str, base: Pose | None = None) -> Robot:
    """The robot called ``name`` (see :data:`ROBOTS`) with its base at ``base`` (default: the scene origin).

    Raises:
        InputError: an unknown robot name (the message lists the known ones).
        RobotExtraMissingError: pinocchio or the model package is not installed.
    """
    key = name.strip().lower() if isinstance(name, str) else name
    if key not in ROBOTS:
        raise InputError(f"unknown robot {name!r}; robots: {', '.join(ROBOTS)}")
    spec = ROBOTS[key]
    model, frame = _pinocchio_model(key)
    home = np.array(spec.home_rad, dtype=np.float64)
    home.setflags(write=False)
    return Robot(key, spec.limits, base or Pose(), home, model, frame)


def robot_from_entry(entry: Mapping[str, Any], default_model: str | None = None) -> Robot:
    """The robot of a sample's ``robot`` entry ``{"model", "base_position", "base_quaternion_xyzw"}``.

    Args:
        entry: the entry as :func:`gelato.scene.robot_entry_from_dict` returns it (validated); a missing
            base pose is the scene origin.
        default_model: the model to use when the entry names none.
    """
    model = entry.get("model", default_model)
    if not isinstance(model, str):
        raise InputError(f"the robot entry names no model; robots: {', '.join(ROBOTS)}")
    try:
        base = Pose(
            position=entry.get("base_position", [0.0, 0.0, 0.0]),
            quaternion_xyzw=entry.get("base_quaternion_xyzw", [0.0, 0.0, 0.0, 1.0]),
        )
    except ValidationError as exc:
        raise InputError(f"the robot's base: {exc}") from None
    return load_robot(model, base)
