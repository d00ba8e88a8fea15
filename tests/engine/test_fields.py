"""Constraints -> fields: weights, ranges, goals, the dispatch table and its errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gelato.constraints import CONSTRAINT_TYPES
from gelato.engine import FIELD_BUILDERS, EngineConfig, build_fields, constraint_weight
from gelato.engine import kernels as K
from gelato.errors import ConstraintError, UnknownObjectError, ValidationError

from .conftest import dinner_scene

CFG = EngineConfig()


def test_every_constraint_type_has_a_builder() -> None:
    assert set(FIELD_BUILDERS) == set(CONSTRAINT_TYPES)


@pytest.mark.parametrize("intensity", [0.7, 1.0, 1.5])
@pytest.mark.parametrize("importance", [0.5, 1.0, 2.0])
def test_weight_is_base_gain_times_intensity_importance_and_scale(intensity, importance) -> None:
    c = {
        "type": "distance",
        "direction": "closer",
        "target": "bowl",
        "intensity": intensity,
        "importance": importance,
    }
    (field,) = build_fields(dinner_scene(), [c], CFG, gain_scale=[1.5]).fields
    assert field.gain == pytest.approx(CFG.distance_gain * intensity * importance * 1.5)
    flat = EngineConfig(weigh_by_importance=False)
    (field,) = build_fields(dinner_scene(), [c], flat).fields
    assert field.gain == pytest.approx(CFG.distance_gain * intensity)


def test_weights_are_capped_for_stability() -> None:
    c = {"type": "above", "target": "table", "clearance": 0.1, "intensity": 10, "importance": 10}
    (field,) = build_fields(dinner_scene(), [c], CFG).fields
    assert field.gain == CFG.max_gain


def test_zero_intensity_makes_no_field() -> None:
    cs = [
        {"type": "distance", "direction": "closer", "target": "bowl", "intensity": 0.0},
        {"type": "speed", "direction": "slower", "intensity": 1.0},
    ]
    fields = build_fields(dinner_scene(), cs, CFG)
    assert [f.index for f in fields.fields] == [1]


def test_range_scale_widens_the_region_of_influence() -> None:
    cs = [
        {"type": "speed", "direction": "slower", "target": "vase"},
        {"type": "cartesian", "direction": "up"},
    ]
    a = build_fields(dinner_scene(), cs, CFG)
    b = build_fields(dinner_scene(), cs, CFG, range_scale=[2.0, 1.0])
    assert b.fields[0].range_m == pytest.approx(2.0 * a.fields[0].range_m)
    assert b.fields[0].blend_m == pytest.approx(2.0 * a.fields[0].blend_m)
    assert b.fields[1].range_m == a.fields[1].range_m


@pytest.mark.parametrize("bad", [[1.0], [1.0, 0.0], [1.0, float("nan")]])
def test_scale_lists_must_match_and_be_positive(bad) -> None:
    cs = [{"type": "speed", "direction": "slower"}, {"type": "cartesian", "direction": "up"}]
    with pytest.raises(ValidationError):
        build_fields(dinner_scene(), cs, CFG, range_scale=bad)


def test_unknown_target_lists_the_objects() -> None:
    with pytest.raises(UnknownObjectError, match="bowl, vase"):
        build_fields(dinner_scene(), [{"type": "distance", "direction": "closer", "target": "piano"}], CFG)


def test_malformed_constraint_names_the_field() -> None:
    with pytest.raises(ConstraintError, match="direction"):
        build_fields(dinner_scene(), [{"type": "distance", "direction": "sideways", "target": "bowl"}], CFG)


def test_distance_goals_follow_the_metric_fields() -> None:
    def goal(**metric: float) -> float:
        for direction in ("closer", "farther"):
            if direction in metric:
                metric.pop(direction)
                c = {"type": "distance", "direction": direction, "target": "bowl", **metric}
                return build_fields(dinner_scene(), [c], CFG).fields[0].goal_m
        raise AssertionError

    assert goal(closer=1) == CFG.closer_standoff_m
    assert goal(closer=1, min_distance=0.1) == pytest.approx(0.1)
    assert goal(closer=1, max_distance=0.09) == pytest.approx(0.5 * (CFG.margin_m + 0.09))
    assert goal(farther=1) == CFG.distance_range_m
    assert goal(farther=1, min_distance=0.2) > 0.2
    assert goal(farther=1, min_distance=0.2, max_distance=0.3) <= 0.3


def test_cartesian_direction_follows_the_scene_axes() -> None:
    from dataclasses import replace

    from gelato.scene import Axes

    scene = replace(dinner_scene(), axes=Axes(right=[0, -1, 0], front=[1, 0, 0], up=[0, 0, 1]))
    (field,) = build_fields(scene, [{"type": "cartesian", "direction": "left", "amount": 0.05}], CFG).fields
    assert field.direction == (0.0, 1.0, 0.0)
    assert field.amount_m == 0.05


def test_speed_factor_and_default_factor() -> None:
    cs = [
        {"type": "speed", "direction": "slower", "factor": 0.25, "intensity": 0.7},
        {"type": "speed", "direction": "faster", "intensity": 1.5},
    ]
    a, b = build_fields(dinner_scene(), cs, CFG).fields
    assert (a.speed_factor, a.speed_exponent) == (0.25, 1.0)  # a given factor is honoured exactly
    assert b.speed_factor == CFG.default_faster_factor and b.speed_exponent == pytest.approx(1.5)


def test_closer_goal_inside_the_repulsion_range_lowers_it_for_that_target_only() -> None:
    c = {"type": "distance", "direction": "closer", "target": "bowl", "min_distance": 0.015}
    fields = build_fields(dinner_scene(), [c], CFG)
    np.testing.assert_allclose(
        fields.repulsion_range_m, [CFG.repulsion_range_m, 0.015, CFG.repulsion_range_m]
    )


def test_point_based_geometry_collapses_objects_to_their_centres() -> None:
    scene = dinner_scene()
    fields = build_fields(scene, [], EngineConfig(point_based=True))
    geo = fields.geometry
    assert np.all(geo[:, K.G_CODE] == 0) and np.all(geo[:, K.G_PARAMS : K.G_PARAMS + 3] == 0)
    np.testing.assert_array_equal(geo[:, K.G_POS : K.G_POS + 3], [o.position for o in scene.objects])
    assert fields.safety_geometry[0, K.G_CODE] == 1  # the safety check still sees the real table


def test_describe_is_json_ready() -> None:
    cs = [
        {"type": "distance", "direction": "closer", "target": "bowl"},
        {"type": "speed", "direction": "slower"},
    ]
    rows = build_fields(dinner_scene(), cs, CFG).describe()
    assert [r["kind"] for r in rows] == ["closer", "speed"] and rows[0]["target"] == "bowl"
    json.dumps(rows)


def test_constraint_weight_uses_the_record() -> None:
    from gelato.constraints import parse_constraints

    (rec,) = parse_constraints([{"type": "cartesian", "direction": "up", "intensity": 0.7, "importance": 2}])
    assert constraint_weight(rec, CFG, 2.0) == pytest.approx(CFG.cartesian_gain * 0.7 * 2 * 2)
