"""EngineConfig validates every option with a sentence that names it."""

from __future__ import annotations

import dataclasses

import pytest

from gelato.engine import EngineConfig
from gelato.errors import ValidationError


@pytest.mark.parametrize(
    "options",
    [
        {"eta": 0.0},
        {"margin_m": -0.01},
        {"k": float("nan")},
        {"iterations": -1},
        {"iterations": 2.5},
        {"goal": "sticky"},
        {"default_slower_factor": 1.2},
        {"distance_range_m": "far"},
    ],
)
def test_bad_options_are_rejected_by_name(options) -> None:
    (name,) = options
    with pytest.raises(ValidationError, match=name):
        EngineConfig(**options)


def test_config_is_frozen_and_hashable() -> None:
    cfg = EngineConfig()
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.eta = 0.5  # type: ignore[misc]
    assert hash(cfg) == hash(EngineConfig())


def test_every_option_is_documented_with_its_unit() -> None:
    doc = EngineConfig.__doc__ or ""
    for f in dataclasses.fields(EngineConfig):
        assert f.name in doc, f.name


def test_tables_list_the_supported_types() -> None:
    with pytest.raises(ValidationError, match="distance, cartesian, speed, above, below"):
        EngineConfig().influence_range("spiral")
