"""The LaTTe regeneration: sample contents, the two modes, and the copy-the-input statistic."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.constraints import parse_constraints
from gelato.datasets import latte_band as band
from gelato.datasets.latte import LatteConfig, LatteGenerator, _force, expected_constraint
from gelato.datasets.latte_templates import LatteCommand
from gelato.datasets.latte_trajectory import LatteShapeConfig, initial_trajectory
from gelato.scene import scene_from_dict
from gelato.trajectory import trajectory_from_data

SHIFT = np.array([0.0, 0.0, 0.0, 0.3])


def _kept(generator: LatteGenerator, n: int, seed: int) -> list[dict]:
    out, attempt = [], 0
    while len(out) < n:
        sample = generator.draw(seed, attempt)
        attempt += 1
        if sample is not None:
            out.append(sample)
    return out


@pytest.fixture(scope="module")
def faithful() -> list[dict]:
    return _kept(LatteGenerator(), 1500, seed=2024)


@pytest.mark.slow
def test_copy_the_input_mse_in_band(faithful):
    """4-D MSE over waypoints 1..39 of the input against the ground truth.

    Our estimate over 63,000 samples (six seeds) is 0.00425; one sample's error has a standard deviation
    of about 0.009, so at n = 1500 the mean's is about 0.00023 and [0.0033, 0.0052] is the estimate ± 4
    of them. The band holds LaTTe's published 0.00437 and the 0.00463 its own generator gave on 1,500.
    """
    errors = [
        np.mean((np.array(s["trajectory"])[1:] - np.array(s["expected"]["trajectory"])[1:]) ** 2)
        for s in faithful
    ]
    assert 0.0033 <= float(np.mean(errors)) <= 0.0052
    # speed error dominates, as in LaTTe's data
    by_type = {
        t: np.mean([e for e, s in zip(errors, faithful, strict=True) if s["meta"]["change_type"] == t])
        for t in ("dist", "speed", "cartesian")
    }
    assert by_type["speed"] > 3 * max(by_type["dist"], by_type["cartesian"])


def test_samples_are_normalised_shifted_and_filtered():
    for s in _kept(LatteGenerator(), 200, seed=7):
        rows = np.array(s["trajectory"]) - SHIFT
        truth = np.array(s["expected"]["trajectory"]) - SHIFT
        assert rows.shape == truth.shape == (40, 4)
        assert np.all(rows >= -0.3 - 1e-6) and np.all(rows <= 0.3 + 1e-6)
        assert np.isclose(rows[:, :3].min(axis=0), -0.3, atol=1e-6).all()  # every axis starts at −0.3
        assert np.isclose((rows[:, :3].max(axis=0) + 0.3).max(), 0.6, atol=1e-6)
        span = (rows[:, 3].min(), rows[:, 3].max())
        assert np.allclose(span, (-0.3, 0.3), atol=1e-6) or span == (0.0, 0.0)  # flat: a constant walk
        assert np.abs(truth).max() <= 0.78
        np.testing.assert_allclose(truth[0], rows[0], atol=1e-9)
        assert 0.3 <= s["locality_radius"] < 0.9 and s["expected"]["locality_radius"] == s["locality_radius"]
        assert 2 <= len(s["objects"]) <= 6
        names = [o["name"] for o in s["objects"]]
        parse_constraints(s["expected"]["constraints"], target_names=names)
        scene_from_dict(s)  # OVITA point objects are valid scene objects
        trajectory_from_data(s)  # shifted input speeds are non-negative


def test_mean_spacing_matches_the_reference():
    spacings = [
        band.mean_spacing(initial_trajectory(np.random.default_rng([1, i]), LatteShapeConfig()))
        for i in range(400)
    ]
    assert 0.044 < float(np.mean(spacings)) < 0.050  # the reference: L̄ ≈ 0.047


def _command(**kw) -> LatteCommand:
    return LatteCommand(
        **{
            "change_type": "speed",
            "text": "walk faster ",
            "sign": 1.0,
            "weight": 1.0,
            "has_intensity_slot": True,
            **kw,
        }
    )


ROWS = initial_trajectory(np.random.default_rng(0), LatteShapeConfig())
OBJECTS = np.array([[0.0, 0.0, 0.0], [0.1, 0.1, 0.1]])


@pytest.mark.parametrize(
    ("command", "faithful_kind", "faithful_sign", "defect"),
    [
        (_command(), band.FORCE_NONE, 1.0, "global_speed_no_change"),
        (
            _command(text="walk a bit faster ", weight=0.7, intensity_word="a bit"),
            band.FORCE_NONE,
            1.0,
            "global_speed_no_change",
        ),
        (
            _command(text="increase the speed ", has_intensity_slot=False),
            band.FORCE_SPEED_GLOBAL,
            -1.0,
            "global_increase_slows",
        ),
    ],
)
def test_the_defects_of_global_speed_commands_and_their_fix(command, faithful_kind, faithful_sign, defect):
    kind, sign, _, defects = _force(command, ROWS, OBJECTS, "faithful", 0.05)
    assert (kind, sign, defects) == (faithful_kind, faithful_sign, [defect])
    kind, sign, weight, defects = _force(command, ROWS, OBJECTS, "fixed", 0.05)
    assert (kind, sign, weight, defects) == (band.FORCE_SPEED_GLOBAL, command.sign, command.weight, [])


def test_reduce_the_speed_globally_slows_in_both_modes():
    command = _command(text="reduce the speed ", sign=-1.0, has_intensity_slot=False)
    for mode in ("faithful", "fixed"):
        kind, sign, _, defects = _force(command, ROWS, OBJECTS, mode, 0.05)
        assert (kind, sign, defects) == (band.FORCE_SPEED_GLOBAL, -1.0, [])


def test_fixed_mode_pushes_waypoints_near_the_object():
    obj = ROWS[20, :3] + np.array([0.0, 0.0, 0.02])
    kept = band.relax_band(
        ROWS, band.FORCE_DISTANCE, obj=obj, sign=1.0, radius=0.5, constants=band.BandConstants(steps=1)
    )
    fixed = band.relax_band(
        ROWS,
        band.FORCE_DISTANCE,
        obj=obj,
        sign=1.0,
        radius=0.5,
        constants=band.BandConstants(steps=1, r_min=0.0),
    )
    np.testing.assert_array_equal(kept[20], ROWS[20])  # within 0.05: no force after one step
    assert np.linalg.norm(fixed[20, :3] - obj) > np.linalg.norm(ROWS[20, :3] - obj)


def test_fixed_mode_changes_some_global_samples_and_records_its_mode():
    fixed = LatteGenerator(LatteConfig(mode="fixed"))
    assert fixed.manifest_extra() == {"speed_shift": 0.3, "mode": "fixed"}
    samples = _kept(fixed, 400, seed=2024)
    assert all(not s["meta"]["defects"] for s in samples)
    glob = [s for s in samples if s["meta"]["global"]]
    for s in glob:
        delta = np.array(s["expected"]["trajectory"])[1:, 3] - np.array(s["trajectory"])[1:, 3]
        record = s["expected"]["constraints"][0]
        assert np.sign(delta.mean()) == (1.0 if record["direction"] == "faster" else -1.0)


@pytest.mark.parametrize(
    ("command", "record"),
    [
        (
            LatteCommand("dist", "stay very closer to the orang", -1.0, 1.5, 1, "very", True),
            {"type": "distance", "direction": "closer", "target": "orang", "intensity": 1.5},
        ),
        (
            LatteCommand("dist", "keep a bigger distance from the orang", 1.0, 1.0, 1),
            {"type": "distance", "direction": "farther", "target": "orang", "intensity": 1.0},
        ),
        (
            LatteCommand("speed", "walk faster ", 1.0, 1.0, None, "", True),
            {"type": "speed", "direction": "faster", "intensity": 1.0},
        ),
        (
            LatteCommand("cartesian", "go to the upper part", direction="up", push=(0.0, 0.0, 1.0)),
            {"type": "cartesian", "direction": "up", "intensity": 1.0},
        ),
    ],
)
def test_expected_constraint_maps_latte_words(command, record):
    got = expected_constraint(command, ["Eskimo dog", "orang"])
    assert got.pop("text") == command.text.strip()
    assert got == record


def test_same_attempt_same_sample():
    g = LatteGenerator()
    assert g.draw(5, 3) == g.draw(5, 3)
    assert g.draw(5, 3) != g.draw(6, 3)
