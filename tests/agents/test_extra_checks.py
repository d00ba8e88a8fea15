"""ObserverConfig.extra_checks: outside checks (a robot's reach, say) count like the sanity checks."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import gelato
from gelato.agents import ObserverConfig, observe
from gelato.demo import demo_sample
from gelato.errors import ValidationError


def ceiling(height_m: float):
    """An extra check: no waypoint above ``height_m``."""

    def check(original: np.ndarray, modified: np.ndarray) -> list[dict[str, Any]]:
        top = float(modified[:, 2].max())
        return [
            {
                "kind": "ceiling",
                "passed": top <= height_m,
                "measure": "highest waypoint (m)",
                "before": float(original[:, 2].max()),
                "after": top,
                "threshold": height_m,
                "rule": "after <= threshold",
            }
        ]

    return check


def test_an_extra_check_is_a_sanity_check_of_the_verdict() -> None:
    sample = demo_sample()
    w = sample.trajectory.waypoints
    raised = w.copy()
    raised[1:, 2] += 0.05
    cfg = ObserverConfig(extra_checks=(ceiling(float(w[:, 2].max()) + 0.01),))
    verdict = observe(w, raised, sample.scene, [], cfg)
    (check,) = [c for c in verdict.sanity if c.kind == "ceiling"]
    assert not check.passed and not verdict.success
    assert check.after == pytest.approx(float(raised[:, 2].max()))
    assert check.violation == pytest.approx(check.after - check.threshold)
    assert observe(w, w, sample.scene, [], cfg).success


def test_reshape_reacts_to_an_extra_check() -> None:
    sample = demo_sample()
    w = sample.trajectory.waypoints
    free = gelato.reshape(w, sample.scene, "go higher")
    assert free.success
    top = float(w[:, 2].max())
    tight = gelato.reshape(
        w, sample.scene, "go higher", observer=ObserverConfig(extra_checks=(ceiling(top + 0.005),))
    )
    assert not tight.success
    assert any(c["kind"] == "ceiling" and not c["passed"] for c in tight.to_dict()["sanity"])
    roomy = gelato.reshape(
        w, sample.scene, "go higher", observer=ObserverConfig(extra_checks=(ceiling(top + 0.5),))
    )
    assert roomy.success and any(c["kind"] == "ceiling" for c in roomy.to_dict()["sanity"])


def test_extra_checks_must_be_callables() -> None:
    with pytest.raises(ValidationError, match="extra_checks"):
        ObserverConfig(extra_checks=("not a check",))  # type: ignore[arg-type]
