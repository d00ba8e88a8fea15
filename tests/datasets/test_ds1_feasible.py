"""DS.1 holds no command that no path can meet (checked by the agents' own conflict rules)."""

from __future__ import annotations

from gelato.agents import AgentContext
from gelato.agents.conflicts import find_conflicts
from gelato.constraints import parse_constraints
from gelato.datasets.generate import make_generator
from gelato.sample import sample_from_dict


def test_no_ds1_command_conflicts_with_the_fixed_start() -> None:
    generator = make_generator("ds1")
    checked = 0
    for index in range(400):
        raw = generator.draw(3, index)
        sample = sample_from_dict(raw)
        records = tuple(parse_constraints(raw["expected"]["constraints"], sample.scene.names))
        ctx = AgentContext(sample.trajectory, sample.scene, records)
        assert find_conflicts(ctx) == (), raw["expected"]["constraints"]
        checked += any(r.type == "distance" and r.min_distance is not None for r in records)
    assert checked > 10  # the screen saw min_distance commands
