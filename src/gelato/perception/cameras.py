"""Pinhole cameras in the OpenCV convention, and the pixel <-> point maps of ``shared/contracts.md``.

Camera frame: x right, y down, z forward (the optical axis). A pixel ``(u, v)`` (column, row) is
centred at the integer coordinates ``(u, v)`` of the intrinsic matrix ``K``, so the ray through the
centre of pixel ``(u, v)`` has the direction ``((u - cx) / fx, (v - cy) / fy, 1)`` and a depth reading
``z`` (metres along the optical axis) back-projects to

    x = (u - cx) z / fx,    y = (v - cy) z / fy,    p_base = R_base_camera p_camera + t_base_camera.

``T_base_camera`` maps camera coordinates to base coordinates (pytransform3d naming).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError

__all__ = ["DEFAULT_DEPTH_SCALE", "Camera", "rigid_correction", "transform_points"]

#: Depth units per metre when ``cameras.json`` does not say (RealSense: 1 unit = 1 mm).
DEFAULT_DEPTH_SCALE = 1000.0


def transform_points(T: NDArray[np.float64], points: NDArray[np.float64]) -> NDArray[np.float64]:
    """``R p + t`` for points ``(N, 3)`` and a rigid ``T`` ``(4, 4)``.

    Written with ``einsum``: a large ``(N, 3) @ (3, 3)`` product goes to multi-threaded BLAS, whose
    threads spin for a long time on a busy machine.
    """
    return np.einsum("ij,nj->ni", T[:3, :3], points) + T[:3, 3]


def _rigid(T: ArrayLike, what: str) -> NDArray[np.float64]:
    try:
        M = np.asarray(T, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a 4x4 list of numbers") from None
    if M.shape != (4, 4) or not np.all(np.isfinite(M)):
        raise InputError(f"{what} must be a finite 4x4 row-major matrix, got shape {M.shape}")
    R = M[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or np.linalg.det(R) < 0:
        raise InputError(f"{what} must be a rigid transform: its 3x3 block is not a proper rotation")
    if not np.allclose(M[3], [0.0, 0.0, 0.0, 1.0], atol=1e-9):
        raise InputError(f"{what} must end with the row [0, 0, 0, 1], got {M[3].tolist()}")
    return M


@dataclass(frozen=True)
class Camera:
    """One calibrated RGB-D camera (depth registered to colour, as a RealSense ``align`` gives).

    Attributes:
        name: the sub-folder of the views folder holding its images.
        width, height: image size in pixels.
        fx, fy: focal lengths in pixels; cx, cy: principal point in pixels (integer-centred pixels).
        T_base_camera: ``(4, 4)`` rigid transform, camera -> base frame.
        depth_scale: depth-image units per metre (1000: millimetres).
    """

    name: str
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    T_base_camera: NDArray[np.float64] = field(default_factory=lambda: np.eye(4))
    depth_scale: float = DEFAULT_DEPTH_SCALE

    def __post_init__(self) -> None:
        where = f"camera {self.name!r}"
        if not isinstance(self.name, str) or not self.name.strip() or "/" in self.name or "\\" in self.name:
            raise InputError(f"a camera needs a non-empty 'name' without slashes, got {self.name!r}")
        for key in ("width", "height"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value <= 0:
                raise InputError(f"{where}: '{key}' must be a positive whole number of pixels, got {value!r}")
            object.__setattr__(self, key, int(value))
        for key in ("fx", "fy", "cx", "cy", "depth_scale"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
                raise InputError(f"{where}: '{key}' must be a number, got {value!r}")
            value = float(value)
            if not np.isfinite(value) or (key in ("fx", "fy", "depth_scale") and value <= 0):
                raise InputError(f"{where}: '{key}' must be a positive finite number, got {value!r}")
            object.__setattr__(self, key, value)
        T = _rigid(self.T_base_camera, f"{where}: 'T_base_camera'")
        T.setflags(write=False)
        object.__setattr__(self, "T_base_camera", T)

    # -- construction -----------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, raw: Any, index: int = 0) -> Camera:
        """One entry of ``cameras.json`` (``depth_scale`` defaults to :data:`DEFAULT_DEPTH_SCALE`)."""
        if not isinstance(raw, Mapping):
            raise InputError(f"camera {index} must be a JSON object, got {type(raw).__name__}")
        missing = [
            k for k in ("name", "width", "height", "fx", "fy", "cx", "cy", "T_base_camera") if k not in raw
        ]
        if missing:
            raise InputError(f"camera {index} ({raw.get('name', '?')!r}) lacks {', '.join(missing)}")
        return cls(
            name=raw["name"],
            width=raw["width"],
            height=raw["height"],
            fx=raw["fx"],
            fy=raw["fy"],
            cx=raw["cx"],
            cy=raw["cy"],
            T_base_camera=raw["T_base_camera"],
            depth_scale=raw.get("depth_scale", DEFAULT_DEPTH_SCALE),
        )

    @classmethod
    def looking_at(
        cls,
        name: str,
        eye_base: ArrayLike,
        target_base: ArrayLike,
        *,
        up_base: ArrayLike = (0.0, 0.0, 1.0),
        width: int = 640,
        height: int = 480,
        fx: float = 615.0,
        fy: float | None = None,
        depth_scale: float = DEFAULT_DEPTH_SCALE,
    ) -> Camera:
        """A camera at ``eye_base`` whose optical axis passes through ``target_base`` (both base frame, m).

        The principal point is the image centre ``((width - 1) / 2, (height - 1) / 2)`` (integer-centred
        pixels); image rows run along ``-up_base`` as seen by the camera.
        """
        eye = np.asarray(eye_base, dtype=np.float64)
        forward = np.asarray(target_base, dtype=np.float64) - eye
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, np.asarray(up_base, dtype=np.float64))
        if np.linalg.norm(right) < 1e-9:
            raise InputError("a camera cannot look exactly along its up direction")
        right /= np.linalg.norm(right)
        down = np.cross(forward, right)
        T = np.eye(4)
        T[:3, :3] = np.column_stack([right, down, forward])
        T[:3, 3] = eye
        return cls(
            name=name,
            width=width,
            height=height,
            fx=fx,
            fy=fx if fy is None else fy,
            cx=(width - 1) / 2.0,
            cy=(height - 1) / 2.0,
            T_base_camera=T,
            depth_scale=depth_scale,
        )

    def to_dict(self) -> dict[str, Any]:
        """The ``cameras.json`` entry."""
        return {
            "name": self.name,
            "width": self.width,
            "height": self.height,
            "fx": self.fx,
            "fy": self.fy,
            "cx": self.cx,
            "cy": self.cy,
            "T_base_camera": self.T_base_camera.tolist(),
            "depth_scale": self.depth_scale,
        }

    def with_T_base_camera(self, T_base_camera: ArrayLike) -> Camera:
        return replace(self, T_base_camera=np.asarray(T_base_camera, dtype=np.float64))

    # -- geometry ---------------------------------------------------------------------------------
    @property
    def K(self) -> NDArray[np.float64]:
        """``(3, 3)`` intrinsic matrix."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)``: the shape of its images."""
        return self.height, self.width

    @property
    def position_base(self) -> NDArray[np.float64]:
        """``(3,)`` optical centre in the base frame, metres."""
        return self.T_base_camera[:3, 3].copy()

    def ray_directions_camera(self) -> NDArray[np.float64]:
        """``(H, W, 3)`` ray through each pixel centre in the camera frame, scaled to ``z = 1``."""
        u = np.arange(self.width, dtype=np.float64)
        v = np.arange(self.height, dtype=np.float64)
        uu, vv = np.meshgrid(u, v)
        return np.stack([(uu - self.cx) / self.fx, (vv - self.cy) / self.fy, np.ones_like(uu)], axis=-1)

    def points_camera_from_depth(
        self, depth_m: NDArray[np.floating[Any]], mask: NDArray[np.bool_] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """Back-project the valid pixels of a depth image.

        Args:
            depth_m: ``(H, W)`` depth along the optical axis, metres; 0 (or non-finite) = no reading.
            mask: optional ``(H, W)`` boolean selection of pixels.

        Returns:
            ``points_camera (N, 3)`` metres in the camera frame and ``pixels (N,)``, the flat index
            ``v * W + u`` of each point's pixel.
        """
        z = np.asarray(depth_m, dtype=np.float64)
        valid = np.isfinite(z) & (z > 0.0)
        if mask is not None:
            valid &= mask
        v, u = np.nonzero(valid)
        zv = z[v, u]
        points = np.column_stack([(u - self.cx) * zv / self.fx, (v - self.cy) * zv / self.fy, zv])
        return points, (v * self.width + u).astype(np.int64)

    def points_base_from_depth(
        self, depth_m: NDArray[np.floating[Any]], mask: NDArray[np.bool_] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """Like :meth:`points_camera_from_depth`, with the points mapped to the base frame."""
        points_camera, pixels = self.points_camera_from_depth(depth_m, mask)
        return transform_points(self.T_base_camera, points_camera), pixels

    def project(self, points_base: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Pixel coordinates ``(N, 2)`` ``(u, v)`` and depths ``(N,)`` (m) of base-frame points ``(N, 3)``."""
        p = np.asarray(points_base, dtype=np.float64).reshape(-1, 3)
        T = self.T_base_camera
        p_cam = np.einsum("ji,nj->ni", T[:3, :3], p - T[:3, 3])
        z = p_cam[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = np.column_stack([self.fx * p_cam[:, 0] / z + self.cx, self.fy * p_cam[:, 1] / z + self.cy])
        return uv, z


def rigid_correction(T: NDArray[np.float64]) -> tuple[float, float]:
    """Size of a rigid transform ``(4, 4)``: translation (m) and rotation angle (degrees)."""
    cos = np.clip((np.trace(T[:3, :3]) - 1.0) / 2.0, -1.0, 1.0)
    return float(np.linalg.norm(T[:3, 3])), float(np.degrees(np.arccos(cos)))
