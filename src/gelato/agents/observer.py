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
from numpy.typing import ArrayLike, NDArray

from gelato.agents.checks import CHECKS, Observation
from gelato.agents.position_edit_checks import edit_view, sanity_reference
from gelato.agents.safety import (
    bending_energy,
    compute_safety,
    measured_course,
    object_clearances,
    sanity_checks,
)
from gelato.agents.verdict import Check, ObserverConfig, Verdict
from gelato.agents.whole_path import moves_start
from gelato.constraints import ConstraintRecord, parse_constraints
from gelato.engine.position_edits import check_bound_extents
from gelato.errors import ConstraintError, ValidationError
from gelato.scene import Scene
from gelato.trajectory import validate_waypoints

__all__ = ["Observer", "constraint_checks", "observe"]

logger = logging.getLogger(__name__)


def _records(constraints: Iterable[Mapping[str, Any] | ConstraintRecord], scene: Scene) -> tuple[Any, ...]:
    records: tuple[Any, ...] = tuple(parse_constraints(constraints, scene.names))
    for i, rec in enumerate(records):
        if rec.type not in CHECKS:
            raise ConstraintError(
                f"constraint {i}: the observer has no check for type {rec.type!r}; types: {', '.join(CHECKS)}"
            )
    check_bound_extents(records, scene)  # "never higher than 30 m" is a typo, not a bound (issue #21)
    return records


def _matching(w0: NDArray[np.float64], modified: ArrayLike) -> NDArray[np.float64]:
    w1 = validate_waypoints(modified, "modified trajectory")
    if w0.shape != w1.shape:
        raise ValidationError(
            f"the modified trajectory has {len(w1)} waypoints but the original has {len(w0)}; "
            "the observer compares them waypoint by waypoint, so they must match"
        )
    return w1


class Observer:
    """Checks any number of modified trajectories against one original, scene and constraint list.

    Everything that depends only on the original (its distances to every object, its clearance, its
    bending energy, the parsed constraints) is computed once here, so the agents and refinement rounds
    can call :meth:`observe` on each candidate cheaply. :func:`observe` is the one-shot form.

    With shape edits in the command (stop, extend, smooth_corners, pattern; issue #21) the checks compare
    with the *reference*: :attr:`original` is the original after those edits, :attr:`source` the path
    as given, :attr:`edits` the stages (:class:`~gelato.agents.position_edit_checks.EditView`).

    Args:
        original: ``(N, 4)`` waypoints ``[x, y, z, v]`` before reshaping (a
            :class:`~gelato.trajectory.Trajectory` or an array), scene frame, metres and m/s.
        scene: the objects and the meaning of the direction words.
        constraints: records of :func:`gelato.constraints.parse_constraints` or their dicts; check i
            refers to ``constraints[i]``.
        config: thresholds and tolerances (defaults of :class:`ObserverConfig`).

    Raises:
        ValidationError: the original trajectory is malformed.
        ConstraintError: a constraint is malformed or names an object the scene does not have.
    """

    def __init__(
        self,
        original: ArrayLike,
        scene: Scene,
        constraints: Iterable[Mapping[str, Any] | ConstraintRecord],
        config: ObserverConfig | None = None,
    ) -> None:
        self.config = config or ObserverConfig()
        self.scene = scene
        self.constraints = _records(constraints, scene)
        # the shape edits (stop, extend, smooth_corners, pattern) are part of what is asked: every other
        # check and the sanity checks compare with the reference, the original after them; ``source`` is
        # the original as given (agents/position_edit_checks.py)
        self.source = validate_waypoints(original, "original trajectory")
        self.edits = edit_view(self.source, self.constraints, scene, self.config)
        self.original = self.edits.reference
        self.changes = {CHECKS[rec.type].changes for rec in self.constraints}
        positions = self.original[:, :3]
        self._sd_original = scene.signed_distances(positions) if len(scene) else np.zeros((len(positions), 0))
        self._clearance = (
            object_clearances(positions, scene, self.config.segment_spacing_m) if len(scene) else None
        )
        # the kinks check measures the change from the reference as a bound clips it (the clip is asked)
        self._kink_reference = sanity_reference(self.original, self.constraints, scene, self.config)
        patterns = [i for i, r, _ in self.edits.stages if r.type == "pattern"]
        self._turn_reference = self.edits.before(patterns[0]) if patterns else None
        self._energy = bending_energy(measured_course(positions))

    def observation(self, modified: ArrayLike) -> Observation:
        """What every check reads for one modified trajectory (``(N, 4)``, the same N as the original)."""
        w0 = self.original
        w1 = _matching(w0, modified)
        scene = self.scene
        sd1 = scene.signed_distances(w1[:, :3]) if len(scene) else np.zeros((len(w1), 0))
        return Observation(w0, w1, scene, self.config, self.constraints, self._sd_original, sd1, self.edits)

    @property
    def original_clearance(self) -> NDArray[np.float64] | None:
        """``(M,)`` smallest clearance of the original path (waypoints and segments) to each object."""
        return self._clearance

    def observe(self, modified: ArrayLike) -> Verdict:
        """The :class:`Verdict` of one modified trajectory (``(N, 4)``, the same N as the original)."""
        cfg, w0 = self.config, self.original
        obs = self.observation(modified)
        w1, scene = obs.modified, self.scene
        checks: list[Check] = []
        for i, rec in enumerate(self.constraints):
            checks.extend(CHECKS[rec.type].check(rec, i, obs))
        safety = compute_safety(w1[:, :3], scene, cfg.margin_m, cfg, self._clearance)
        sanity = sanity_checks(
            w0, w1, self.changes, cfg, self._energy, hold_start=not moves_start(self.constraints),
            kink_reference=self._kink_reference, turn_reference=self._turn_reference,
        )  # fmt: skip
        sanity += tuple(Check.from_mapping(r) for extra in cfg.extra_checks for r in extra(w0, w1))
        verdict = Verdict.from_checks(tuple(checks), safety, sanity)
        if not verdict.success:
            logger.debug("observer rejects the trajectory: %s", "; ".join(verdict.failures()))
        return verdict

    __call__ = observe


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
    return Observer(original, scene, constraints, config).observe(modified)


def constraint_checks(
    original: ArrayLike,
    modified: ArrayLike,
    scene: Scene,
    constraints: Iterable[Mapping[str, Any] | ConstraintRecord],
    config: ObserverConfig | None = None,
) -> tuple[Check, ...]:
    """Only the constraint checks of :func:`observe` (no safety, no sanity): what a session re-judges
    of an earlier turn, without the clearance sampling and the bending energy the full verdict needs."""
    cfg = config or ObserverConfig()
    records = _records(constraints, scene)
    edits = edit_view(validate_waypoints(original, "original trajectory"), records, scene, cfg)
    w0 = edits.reference
    w1 = _matching(w0, modified)
    empty = np.zeros((len(w0), 0))
    sd0 = scene.signed_distances(w0[:, :3]) if len(scene) else empty
    sd1 = scene.signed_distances(w1[:, :3]) if len(scene) else empty
    obs = Observation(w0, w1, scene, cfg, records, sd0, sd1, edits)
    return tuple(check for i, rec in enumerate(records) for check in CHECKS[rec.type].check(rec, i, obs))
