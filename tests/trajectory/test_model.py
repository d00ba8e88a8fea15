"""Trajectories: validation, arc length, resampling, timestamps, files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gelato.errors import InputError, ValidationError
from gelato.trajectory import Trajectory, load_trajectory, save_trajectory_csv


def test_arc_length_and_timestamps() -> None:
    t = Trajectory([[0, 0, 0, 1.0], [3, 4, 0, 1.0], [3, 4, 1, 3.0]])
    np.testing.assert_allclose(t.arc_length(), [0, 5, 6])
    # the second segment: 1 m at a speed rising linearly from 1 to 3 m/s takes 1 / 2 s
    np.testing.assert_allclose(t.timestamps(), [0, 5, 5.5])
    assert t.length_m == 6 and t.duration_s == 5.5


def test_zero_speed_segment_takes_forever_and_repeated_point_takes_no_time() -> None:
    t = Trajectory([[0, 0, 0, 0.0], [0, 0, 0, 0.0], [1, 0, 0, 0.0]])
    ts = t.timestamps()
    assert ts[1] == 0.0 and np.isinf(ts[2])


def test_resample_by_arc_length() -> None:
    rng = np.random.default_rng(0)
    pts = np.cumsum(rng.normal(size=(30, 3)), axis=0)
    t = Trajectory.from_positions(pts, speed_mps=0.2)
    r = t.resample(200)
    assert len(r) == 200
    np.testing.assert_allclose(r.waypoints[0], t.waypoints[0])
    np.testing.assert_allclose(r.waypoints[-1], t.waypoints[-1])
    step = t.length_m / 199
    seg = r.segment_lengths()
    # evenly spaced along the original path: a chord is the step, or shorter where it cuts a corner
    assert np.all(seg <= step * (1 + 1e-9))
    assert np.median(seg) == pytest.approx(step, rel=1e-9)
    assert r.length_m <= t.length_m + 1e-9


@pytest.mark.parametrize(
    ("rows", "expected"),
    [
        ([[0, 0, 0, 1]], "at least 2 waypoints"),
        ([[0, 0, 0], [1, 1, 1]], r"shape \(N, 4\)"),
        ([[0, 0, 0, 1], [np.nan, 0, 0, 1]], "waypoint 1 has a NaN"),
        ([[0, 0, 0, 1], [0, 0, 0, -0.5]], "waypoint 1 has a negative speed"),
    ],
)
def test_validation(rows, expected) -> None:
    with pytest.raises(ValidationError, match=expected):
        Trajectory(np.asarray(rows, dtype=float))


def test_read_only_and_array_like() -> None:
    t = Trajectory([[0, 0, 0, 1.0], [1, 0, 0, 1.0]])
    with pytest.raises(ValueError):
        t.waypoints[0, 0] = 5
    assert np.asarray(t).shape == (2, 4) and t[:, 3].tolist() == [1.0, 1.0]


def test_files(tmp_path: Path) -> None:
    t = Trajectory([[0, 0, 0, 1.0], [1, 0.5, 0, 0.5], [2, 0, 0, 0.25]])
    save_trajectory_csv(t, tmp_path / "t.csv")
    assert load_trajectory(tmp_path / "t.csv") == t
    (tmp_path / "s.json").write_text(json.dumps({"trajectory": t.to_list()}))
    assert load_trajectory(tmp_path / "s.json") == t
    (tmp_path / "bad.csv").write_text("a,b,c,d\n1,2,3,4\n")
    with pytest.raises(InputError, match="header must start with x,y,z,v"):
        load_trajectory(tmp_path / "bad.csv")
    (tmp_path / "one.json").write_text(json.dumps({"trajectory": [[0, 0, 0, 1]]}))
    with pytest.raises(InputError, match="at least 2 waypoints"):
        load_trajectory(tmp_path / "one.json")
    (tmp_path / "text.json").write_text(json.dumps({"trajectory": [[0, 0, "a", 1]]}))
    with pytest.raises(InputError, match="rows of numbers"):
        load_trajectory(tmp_path / "text.json")
