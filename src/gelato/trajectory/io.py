"""Trajectory files: a sample JSON's ``trajectory`` rows, a bare JSON list of rows, or a CSV ``x,y,z,v``."""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from gelato._jsonio import read_json, write_json
from gelato.errors import GelatoError, InputError
from gelato.trajectory.model import Trajectory

__all__ = ["CSV_HEADER", "load_trajectory", "save_trajectory_csv", "trajectory_from_data"]

CSV_HEADER = ("x", "y", "z", "v")


def trajectory_from_data(data: Any, source: str = "trajectory") -> Trajectory:
    """A trajectory from parsed JSON: a sample with a ``trajectory`` key or a list of rows."""
    rows = data.get("trajectory") if isinstance(data, Mapping) else data
    if rows is None:
        raise InputError(f"{source}: no 'trajectory' list of [x, y, z, v] rows")
    if not isinstance(rows, list) or not all(
        isinstance(r, list) and all(isinstance(v, int | float) and not isinstance(v, bool) for v in r)
        for r in rows
    ):
        raise InputError(f"{source}: 'trajectory' must be a list of [x, y, z, v] rows of numbers")
    try:
        return Trajectory(np.asarray(rows, dtype=np.float64) if rows else np.zeros((0, 4)))
    except GelatoError as exc:
        raise InputError(f"{source}: {exc}") from None
    except ValueError:
        raise InputError(f"{source}: every trajectory row must have 4 numbers [x, y, z, v]") from None


def _read_csv(path: Path) -> Trajectory:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot be read ({exc})") from None
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip().lower() for h in next(reader)]
    except StopIteration:
        raise InputError(f"{path}: empty CSV; expected a header x,y,z,v") from None
    if tuple(header[:4]) != CSV_HEADER:
        raise InputError(f"{path}: the CSV header must start with x,y,z,v, got {','.join(header)}")
    rows = []
    for line_no, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        try:
            rows.append([float(c) for c in row[:4]])
        except ValueError:
            raise InputError(f"{path}: line {line_no} is not four numbers: {','.join(row)}") from None
        if len(row) < 4:
            raise InputError(f"{path}: line {line_no} has {len(row)} values; expected x,y,z,v")
    try:
        return Trajectory(np.asarray(rows, dtype=np.float64) if rows else np.zeros((0, 4)))
    except GelatoError as exc:
        raise InputError(f"{path}: {exc}") from None


def load_trajectory(path: str | os.PathLike[str]) -> Trajectory:
    """Read a trajectory from a sample/trajectory JSON file or a CSV file with header ``x,y,z,v``."""
    p = Path(path)
    if p.suffix.lower() == ".csv":
        return _read_csv(p)
    return trajectory_from_data(read_json(p), source=str(p))


def save_trajectory_csv(trajectory: Trajectory, path: str | os.PathLike[str]) -> None:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    with p.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(CSV_HEADER)
        writer.writerows(trajectory.waypoints.tolist())


def save_trajectory_json(trajectory: Trajectory, path: str | os.PathLike[str]) -> None:
    write_json(path, {"trajectory": trajectory.to_list()})
