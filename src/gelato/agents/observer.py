"""The Observer: does a modified trajectory do what the constraints asked, safely and sanely?

For every constraint ``c_k`` it computes ``S(xi_mod, c_k)`` from numbers it reports (the checks of
:mod:`gelato.agents.checks`), then the checks every trajectory must pass whatever was asked (clearance,
smoothness, the fixed start, no unasked change; :mod:`gelato.agents.safety`). The trajectory succeeds
only if all of them pass — for all ``c_k``, ``S = True``. ``docs/observer.md`` explains each measure and
its defaults.

Example::

    verdict = observe(original, modified, scene, [{"type": "distance", "direction": "closer",
                                                   "target": "red bowl", "intensity": 1.0}])
    verdict.success, verdict.failed_constraints, verdict.to_dict()["checks"]
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from gelato.agents.checks import CHECKS, Observation
from gelato.agents.safety import safety_report, sanity_checks
from gelato.agents.verdict import Check, ObserverConfig, Verdict
from gelato.constraints import ConstraintRecord, parse_constraints
from gelato.errors import ConstraintError, ValidationError
from gelato.scene import Scene
from gelato.trajectory import validate_waypoints

__all__ = ["observe"]

logger = logging.getLogger(__name__)


def _records(constraints: Iterable[Mapping[str, Any] | ConstraintRecord], scene: Scene) -> tuple[Any, ...]:
    records: tuple[Any, ...] = tuple(parse_constraints(constraints, scene.names))
    for i, rec in enumerate(records):
        if rec.type not in CHECKS:
            raise ConstraintError(
                f"constraint {i}: the observer has no check for type {rec.type!r}; types: {', '.join(CHECKS)}"
            )
    return records


def observe(
    original: ArrayLike,
    modified: ArrayLike,
    scene: Scene,
    constraints: Iterable[Mapping[str, Any] | ConstraintRecord],
    config: ObserverConfig | None = None,
) -> Verdict:
    """Check a modified trajectory against the original, the scene and the constraints.

    Args:
        original: ``(N, 4)`` waypoints ``[x, y, z, v]`` before reshaping (a
            :class:`~gelato.trajectory.Trajectory` or an array), scene frame, metres and m/s.
        modified: ``(N, 4)`` the reshaped waypoints; the same N, waypoint i of one matching i of the other.
        scene: the objects and the meaning of the direction words.
        constraints: records of :func:`gelato.constraints.parse_constraints` or their dicts; check i
            refers to ``constraints[i]``.
        config: thresholds and tolerances (defaults of :class:`ObserverConfig`).

    Returns:
        The :class:`Verdict`: a check per constraint direction and metric field, the safety record of
        the modified trajectory and the sanity checks; ``success`` when every one of them passed.

    Raises:
        ValidationError: a trajectory is malformed, or the two differ in length.
        ConstraintError: a constraint is malformed or names an object the scene does not have.
    """
    cfg = config or ObserverConfig()
    w0 = validate_waypoints(original, "original trajectory")
    w1 = validate_waypoints(modified, "modified trajectory")
    if w0.shape != w1.shape:
        raise ValidationError(
            f"the modified trajectory has {len(w1)} waypoints but the original has {len(w0)}; "
            "the observer compares them waypoint by waypoint, so they must match"
        )
    records = _records(constraints, scene)
    m = len(scene)
    sd0 = scene.signed_distances(w0[:, :3]) if m else np.zeros((len(w0), 0))
    sd1 = scene.signed_distances(w1[:, :3]) if m else np.zeros((len(w1), 0))
    obs = Observation(w0, w1, scene, cfg, records, sd0, sd1)

    checks: list[Check] = []
    for i, rec in enumerate(records):
        checks.extend(CHECKS[rec.type].check(rec, i, obs))
    changes = {CHECKS[rec.type].changes for rec in records}
    safety = safety_report(w1, scene, cfg.margin_m, original=w0, config=cfg)
    sanity = sanity_checks(w0, w1, changes, cfg)
    verdict = Verdict.from_checks(tuple(checks), safety, sanity)
    if not verdict.success:
        logger.debug("observer rejects the trajectory: %s", "; ".join(verdict.failures()))
    return verdict
