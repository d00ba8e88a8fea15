"""Importance rules: the fragile attribute wins over the lexicon; factors multiply."""

from __future__ import annotations

import itertools

from gelato.language.priority import PriorityConfig, compute_importance, is_fragile


def test_attribute_first_then_lexicon():
    assert is_fragile("wine glass", None) and is_fragile("box", {"fragile": True})
    assert not is_fragile("wine glass", {"fragile": False}) and not is_fragile("toolbox", {})
    assert is_fragile("figure", {"category": "porcelain"}) and is_fragile("thing", {"fragile": "yes"})


def test_factors_multiply_and_stay_in_range():
    config = PriorityConfig()
    for fragile, emphasis, hedge in itertools.product([False, True], repeat=3):
        value = compute_importance(fragile=fragile, emphasis=emphasis, hedge=hedge, config=config)
        expected = (config.fragile if fragile else 1) * (config.emphasis if emphasis else 1)
        expected *= config.hedge if hedge else 1
        assert value == expected and 0 <= value <= config.maximum
    assert compute_importance(fragile=True, emphasis=True, hedge=False,
                              config=PriorityConfig(fragile=5, emphasis=5)) == 10.0  # fmt: skip
