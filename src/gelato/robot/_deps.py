"""The optional packages of the ``robot`` extra, imported only when a robot function runs."""

from __future__ import annotations

import importlib
from types import ModuleType

from gelato.errors import GelatoError

__all__ = ["RobotExtraMissingError", "require"]

#: import name -> the PyPI distribution that provides it (all in ``pip install gelato[robot]``).
_DISTRIBUTIONS = {
    "pinocchio": "pin",
    "toppra": "toppra",
    "rosbags": "rosbags",
    "mujoco": "mujoco",
    "imageio_ffmpeg": "imageio-ffmpeg",
}


class RobotExtraMissingError(GelatoError):
    """A package of the ``robot`` extra is not installed."""


def require(module: str, purpose: str) -> ModuleType:
    """Import ``module`` or raise one sentence that names the extra to install.

    Args:
        module: the import name (``pinocchio``, ``toppra``, ``rosbags``, ``mujoco``, ``imageio_ffmpeg`` or a
            sub-module of one).
        purpose: what needs it, for the message ("inverse kinematics").
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        dist = _DISTRIBUTIONS.get(module.split(".")[0], module.split(".")[0])
        raise RobotExtraMissingError(
            f"{purpose} needs the package {dist!r}, which is not installed: install gelato[robot]"
        ) from None
