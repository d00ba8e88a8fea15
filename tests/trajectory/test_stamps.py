"""gelato.trajectory.stamps: which time stamps are accepted, and the speeds they give."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import InputError
from gelato.trajectory import Trajectory
from gelato.trajectory.stamps import GAP_FACTOR, check_stamps, speeds_from_stamps


def line(n: int, speed: float, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(n) / rate_hz
    return np.column_stack([0.3 + speed * t, 0.1 * np.ones(n), 0.4 * np.ones(n)]), t


@pytest.mark.parametrize(
    ("times", "message"),
    [
        ([0.0, 0.1, 0.05, 0.2], r"the time stamps go backwards at row 2 \(0.05 s after 0.1 s\)"),
        ([0.0, 0.1, np.nan, 0.3], "row 2 has a NaN or infinite time stamp"),
        ([1.0, 1.0, 1.0], "every row has the same time stamp"),
        ([0.0, 0.01, 0.02, 0.03, 0.53, 0.54], r"a gap in the recording: 0.5 s between rows 3 and 4"),
    ],
)
def test_bad_stamps_are_one_sentence(times: list[float], message: str) -> None:
    with pytest.raises(InputError, match=message) as info:
        check_stamps(times, "rec.csv", "row")
    assert str(info.value).startswith("rec.csv: ") and "\n" not in str(info.value)


def test_a_gap_is_more_than_ten_median_steps() -> None:
    steps = np.full(20, 0.01)
    steps[7] = 0.0999  # under 10 x the median: a late sample, not a gap
    check_stamps(np.concatenate([[0.0], np.cumsum(steps)]), "x")
    steps[7] = 0.01 * GAP_FACTOR * 1.01
    with pytest.raises(InputError, match=r"more than 10 times the median step of 0\.01 s"):
        check_stamps(np.concatenate([[0.0], np.cumsum(steps)]), "x")


def test_sparse_stamps_give_the_plain_segment_speeds() -> None:
    # a planner's path: samples 0.5 s apart, farther than the window: L_k / Δt_k, a vertex the mean of two
    p = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.3, 0, 0], [0.3, 0.1, 0]])
    t = np.array([0.0, 0.5, 1.0, 2.0])
    np.testing.assert_allclose(speeds_from_stamps(p, t), [0.2, 0.3, 0.25, 0.1])


def test_repeated_stamps_and_duplicates_keep_the_speed() -> None:
    p, t = line(1001, 0.2, 1000.0)
    quantised = np.floor(t * 500.0) / 500.0  # a 500 Hz clock stamping 1 kHz samples: pairs of equal stamps
    check_stamps(quantised, "x")
    v = speeds_from_stamps(p, quantised)
    np.testing.assert_allclose(v[50:-50], 0.2, rtol=2e-2)
    doubled = np.repeat(np.arange(501) / 500.0, 2)  # every message twice
    v = speeds_from_stamps(np.repeat(p[::2], 2, axis=0), doubled)
    np.testing.assert_allclose(v, 0.2, rtol=1e-9)


def test_millimetre_jitter_stays_out_of_the_speeds() -> None:
    p, t = line(2001, 0.15, 1000.0)
    noisy = p + np.random.default_rng(3).normal(0.0, 0.001, p.shape)
    v = speeds_from_stamps(noisy, t)
    naive = np.linalg.norm(np.diff(noisy, axis=0), axis=1) / np.diff(t)
    assert np.median(naive) > 1.0  # per sample, the jitter is all one sees: about 1.6 m/s
    assert abs(np.median(v) - 0.15) < 0.01 and np.percentile(np.abs(v - 0.15), 95) < 0.05


def test_a_moving_segment_never_gets_zero_speed_at_both_ends() -> None:
    p = np.array([[0.0, 0, 0], [0.0, 0, 0], [0.001, 0, 0], [0.0, 0, 0], [0.0, 0, 0]])
    t = np.array([0.0, 0.01, 0.02, 0.03, 0.2])
    v = speeds_from_stamps(p, t)
    assert np.isfinite(Trajectory(np.column_stack([p, v])).duration_s)
