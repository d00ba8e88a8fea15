"""Instruction wording and the constraint sets behind DS.1–DS.3."""

from __future__ import annotations

import re

import numpy as np
import pytest

from gelato.constraints import parse_constraints
from gelato.datasets.commands import CommandConfig, SceneContext, draw_record
from gelato.datasets.household import HouseholdConfig, household_scene
from gelato.datasets.household_sets import INFEASIBLE, INTERACTIONS, _clash, draw_command_set
from gelato.datasets.paths import PathConfig, initial_path, object_clearances
from gelato.datasets.phrasing import TEMPLATES, dress, format_length, render, variant_of

_INTENSITY_WORDS = re.compile(r"\b(a bit|a little|slightly|much|a lot)\b")


@pytest.fixture(scope="module")
def contexts():
    out = []
    for i in range(40):
        rng = np.random.default_rng([4, i])
        hs = household_scene(rng, HouseholdConfig())
        wp = initial_path(rng, hs, PathConfig())
        out.append(SceneContext(hs, object_clearances(hs, wp[:, :3]), wp))
    return out


def _records(contexts, per_scene=30):
    rng = np.random.default_rng(0)
    return [(ctx, draw_record(rng, ctx, CommandConfig())) for ctx in contexts for _ in range(per_scene)]


def test_records_are_valid_constraints_on_scene_objects(contexts):
    for ctx, record in _records(contexts):
        parse_constraints([record], target_names=ctx.household.scene.names)
        if record["type"] == "below":
            assert record["target"] in ctx.household.overhead
        if record["type"] == "above":
            assert record["target"] in ctx.household.tabletop


def test_every_template_family_is_drawn(contexts):
    seen = {(r["type"], r["direction"], variant_of(r)) for _, r in _records(contexts)}
    assert seen == set(TEMPLATES)


def test_rendered_clauses_say_what_the_record_says(contexts):
    rng = np.random.default_rng(1)
    for _, record in _records(contexts):
        clause = render(rng, record, record.get("target"))
        assert "{" not in clause and "  " not in clause and clause == clause.strip()
        if record.get("target"):
            assert f"the {record['target']}" in clause
        words = _INTENSITY_WORDS.findall(clause)
        assert bool(words) == (record["intensity"] != 1.0), clause
        if record["intensity"] == 0.7:
            assert set(words) <= {"a bit", "a little", "slightly"}
        if record["intensity"] == 1.5:
            assert set(words) <= {"much", "a lot"}
        for key in ("max_distance", "min_distance", "amount", "within", "clearance"):
            if key in record:
                cm = f"{round(record[key] * 100, 1):g}"
                assert cm in clause or f"{record[key]:g} m" in clause


def test_lengths_and_dressing():
    rng = np.random.default_rng(2)
    assert {format_length(rng, 0.05) for _ in range(200)} == {"5 cm", "5cm", "5 centimeters", "0.05 m"}
    for _ in range(200):
        text = dress(rng, "slow down near the vase")
        assert text.lower().rstrip(".?").endswith("slow down near the vase")
        assert text.endswith("?") == text.lower().startswith("could you")


def test_clash_rules():
    closer = {"type": "distance", "direction": "closer", "target": "a"}
    assert _clash(closer, {"type": "distance", "direction": "farther", "target": "a"})
    assert not _clash(closer, {"type": "distance", "direction": "farther", "target": "b"})
    assert _clash(
        {"type": "speed", "direction": "slower"}, {"type": "speed", "direction": "faster", "target": "a"}
    )
    assert not _clash(
        {"type": "speed", "direction": "slower", "target": "a"},
        {"type": "speed", "direction": "faster", "target": "b"},
    )
    assert _clash({"type": "cartesian", "direction": "left"}, {"type": "cartesian", "direction": "right"})
    assert _clash(
        {"type": "above", "direction": "up", "target": "a"}, {"type": "cartesian", "direction": "down"}
    )
    assert not _clash(
        {"type": "above", "direction": "up", "target": "a"},
        {"type": "cartesian", "direction": "down", "target": "b"},
    )


def test_command_sets(contexts):
    rng = np.random.default_rng(3)
    kinds = set()
    for ctx in contexts:
        for _ in range(10):
            records, interactions, conflicts = draw_command_set(rng, ctx, CommandConfig())
            assert 2 <= len(records) <= 4
            assert [r["order"] for r in records] == list(range(len(records)))
            parse_constraints(records, target_names=ctx.household.scene.names)
            planned = {tuple(i["constraints"]) for i in interactions}
            for a in range(len(records)):
                for b in range(a + 1, len(records)):
                    if (a, b) not in planned:
                        assert not _clash(records[a], records[b]), (records[a], records[b])
            assert len(interactions) <= 1
            for item in interactions:
                kinds.add(item["kind"])
                table = INTERACTIONS if item["feasible"] else INFEASIBLE
                assert item["tension"] == table[item["kind"]].tension
                if item["kind"] in ("closer_farther_neighbours", "within_and_beyond_neighbours"):
                    a, b = (records[i]["target"] for i in item["constraints"])
                    gap = ctx.household.scene.object(a).position - ctx.household.scene.object(b).position
                    assert np.linalg.norm(gap) < 0.35
            feasible = all(item["feasible"] for item in interactions)
            assert feasible == (not conflicts)
            for item in interactions:  # a family's own records are one of the proved groups
                assert item["feasible"] or item["constraints"] in [c["constraints"] for c in conflicts]
    assert kinds == set(INTERACTIONS) | set(INFEASIBLE)
