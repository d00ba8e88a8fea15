"""Trajectories: ``N`` waypoints ``[x, y, z, v]`` (metres, metres per second) in the scene frame."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import ValidationError

__all__ = ["MIN_WAYPOINTS", "Trajectory", "validate_waypoints"]

#: Fewest waypoints a trajectory may have (a start and a goal).
MIN_WAYPOINTS = 2


def validate_waypoints(waypoints: ArrayLike, what: str = "trajectory") -> NDArray[np.float64]:
    """Check an ``(N, 4)`` array of ``[x, y, z, v]`` rows; return it as float64 (a copy, read-only).

    Raises:
        ValidationError: wrong shape, fewer than :data:`MIN_WAYPOINTS` rows, a NaN or infinity, or a
            negative speed (the row is named).
    """
    try:
        array = np.array(waypoints, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{what} must be a list of [x, y, z, v] rows of numbers") from None
    if array.ndim != 2 or array.shape[1] != 4:
        raise ValidationError(f"{what} must have rows [x, y, z, v] (shape (N, 4)), got shape {array.shape}")
    if array.shape[0] < MIN_WAYPOINTS:
        raise ValidationError(f"{what} needs at least {MIN_WAYPOINTS} waypoints, got {array.shape[0]}")
    bad = ~np.isfinite(array).all(axis=1)
    if bad.any():
        raise ValidationError(f"{what}: waypoint {int(np.argmax(bad))} has a NaN or infinite value")
    negative = array[:, 3] < 0
    if negative.any():
        i = int(np.argmax(negative))
        raise ValidationError(f"{what}: waypoint {i} has a negative speed {array[i, 3]:g} m/s")
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Trajectory:
    """A validated path with speeds.

    Attributes:
        waypoints: ``(N, 4)`` rows ``[x, y, z, v]``; metres and metres per second; read-only.
    """

    waypoints: NDArray[np.float64] = field()

    def __post_init__(self) -> None:
        object.__setattr__(self, "waypoints", validate_waypoints(self.waypoints))

    @classmethod
    def from_positions(cls, positions: ArrayLike, speed_mps: float | ArrayLike = 0.1) -> Trajectory:
        """Trajectory from positions ``(N, 3)`` and a constant or per-waypoint speed."""
        p = np.asarray(positions, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValidationError(f"positions must have shape (N, 3), got {p.shape}")
        v = np.broadcast_to(np.asarray(speed_mps, dtype=np.float64), (p.shape[0],))
        return cls(np.column_stack([p, v]))

    # -- array protocol: a Trajectory can be used wherever an (N, 4) array is expected -----------
    def __len__(self) -> int:
        return int(self.waypoints.shape[0])

    def __array__(self, dtype: object = None, copy: bool | None = None) -> NDArray[np.float64]:
        array = self.waypoints if dtype is None else self.waypoints.astype(dtype)  # type: ignore[call-overload]
        return array.copy() if copy else array

    def __getitem__(self, index: object) -> NDArray[np.float64]:
        return self.waypoints[index]  # type: ignore[call-overload]

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.waypoints.shape[0]), 4)

    @property
    def ndim(self) -> int:
        return 2

    @property
    def positions(self) -> NDArray[np.float64]:
        """``(N, 3)`` metres."""
        return self.waypoints[:, :3]

    @property
    def speeds_mps(self) -> NDArray[np.float64]:
        """``(N,)`` metres per second."""
        return self.waypoints[:, 3]

    def segment_lengths(self) -> NDArray[np.float64]:
        """``(N-1,)`` metres between consecutive waypoints."""
        return np.linalg.norm(np.diff(self.positions, axis=0), axis=1)

    def arc_length(self) -> NDArray[np.float64]:
        """``(N,)`` cumulative path length from the start, metres (0 at waypoint 0)."""
        return np.concatenate([[0.0], np.cumsum(self.segment_lengths())])

    @property
    def length_m(self) -> float:
        return float(self.segment_lengths().sum())

    def timestamps(self) -> NDArray[np.float64]:
        """``(N,)`` seconds from the start, each segment taking ``2 L / (v_a + v_b)``.

        That is the exact time of a segment whose speed changes linearly with time from ``v_a`` to
        ``v_b``. A segment of positive length with both speeds zero takes forever (``inf``); a
        zero-length segment takes no time.
        """
        lengths = self.segment_lengths()
        v = self.speeds_mps
        mean_speed = 0.5 * (v[:-1] + v[1:])
        with np.errstate(divide="ignore", invalid="ignore"):
            dt = np.where(lengths > 0.0, lengths / mean_speed, 0.0)
        dt = np.where((lengths > 0.0) & (mean_speed <= 0.0), np.inf, dt)
        return np.concatenate([[0.0], np.cumsum(dt)])

    @property
    def duration_s(self) -> float:
        return float(self.timestamps()[-1])

    def resample(self, n_waypoints: int) -> Trajectory:
        """``n_waypoints`` waypoints evenly spaced by arc length (positions and speeds interpolated linearly).

        A path of zero length is resampled by index instead.
        """
        if n_waypoints < MIN_WAYPOINTS:
            raise ValidationError(f"cannot resample to {n_waypoints} waypoints; at least {MIN_WAYPOINTS}")
        s = self.arc_length()
        if s[-1] <= 0.0:
            s = np.linspace(0.0, 1.0, len(self))
        # repeated waypoints give repeated s values; keep the first of each for a strictly increasing grid
        keep = np.concatenate([[True], np.diff(s) > 0.0])
        s_new = np.linspace(0.0, s[-1], n_waypoints)
        columns = [np.interp(s_new, s[keep], self.waypoints[keep, k]) for k in range(4)]
        return Trajectory(np.column_stack(columns))

    def with_waypoints(self, waypoints: ArrayLike) -> Trajectory:
        return Trajectory(np.asarray(waypoints, dtype=np.float64))

    def to_list(self) -> list[list[float]]:
        return self.waypoints.tolist()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Trajectory):
            return NotImplemented
        return bool(np.array_equal(self.waypoints, other.waypoints))

    def __hash__(self) -> int:
        return hash(self.waypoints.tobytes())
