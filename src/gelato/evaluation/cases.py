"""One sample under evaluation: its parts, its parse, its judge, and the result rows the methods produce.

Every method is judged by the same observer (``docs/observer.md``) against the sample's **expected**
constraints (the dataset's ground truth of what the instruction asks), not against what a method's
own parser understood — so a parser error costs success. A folder without expected constraints
(OVITA files) is judged against the embedded parser's constraints instead (``judged_on`` says which).
When a method's own verdict was made against constraints equal to the expected ones, it is reused.
A DS.2/3 sample says whether its constraints can all hold (``feasible``); on one that cannot, a
method that reports conflicts is asked whether it named them (:mod:`.diagnosis`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.agents import Observer, ObserverConfig, Verdict, bending_energy, safety_report
from gelato.constraints import parse_constraints
from gelato.engine import EngineConfig
from gelato.errors import GelatoError
from gelato.evaluation.diagnosis import conflict_string, diagnosis_columns, expected_groups
from gelato.evaluation.extract import ExtractConfig
from gelato.evaluation.latte_preset import LattePreset
from gelato.evaluation.metrics import deviation, latte_metrics, speed_zone_share
from gelato.evaluation.parser_match import METRIC_FIELDS
from gelato.sample import Sample, sample_from_dict

__all__ = ["EvalSettings", "ParseOutcome", "SampleCase", "same_constraints"]


@dataclass(frozen=True)
class EvalSettings:
    """What an evaluation run does with every sample.

    Attributes:
        methods: method names (keys of :data:`gelato.evaluation.METHODS`), in row order.
        kind: the dataset kind from its manifest (``ds1`` ... ``latte``, ``ovita``).
        speed_shift: added to every speed of the dataset (LaTTe/OVITA: 0.3); metrics compare in the
            dataset's own units, where the shift cancels.
        rounds: rounds of agents + refinement at most (the paper's 3).
        engine, observer, extract, latte: options of the engine, the judge, the ExTraCT-style baseline
            and the LaTTe preset.
    """

    methods: tuple[str, ...]
    kind: str = "unknown"
    speed_shift: float = 0.0
    rounds: int = 3
    engine: EngineConfig = field(default_factory=EngineConfig)
    observer: ObserverConfig = field(default_factory=ObserverConfig)
    extract: ExtractConfig = field(default_factory=ExtractConfig)
    latte: LattePreset = field(default_factory=LattePreset)


@dataclass(frozen=True)
class ParseOutcome:
    """The embedded parser's answer for a sample (``error`` set when it raised)."""

    constraints: tuple[dict[str, Any], ...]
    unsupported: tuple[dict[str, Any], ...]
    error: str | None
    elapsed_s: float


def _core(record: Mapping[str, Any]) -> tuple[Any, ...]:
    direction = record.get("direction") or {"above": "up", "below": "down"}.get(str(record.get("type")))
    metric = tuple(None if record.get(k) is None else round(float(record[k]), 9) for k in METRIC_FIELDS)
    return (
        record.get("type"),
        direction,
        record.get("target") or None,
        float(record.get("intensity", 1.0)),
        metric,
    )


def same_constraints(a: Sequence[Mapping[str, Any]], b: Sequence[Mapping[str, Any]]) -> bool:
    """Whether two constraint lists ask for the same things (text, order and importance aside)."""
    return sorted(map(repr, map(_core, a))) == sorted(map(repr, map(_core, b)))


def _category(raw: Mapping[str, Any], expected: Sequence[Mapping[str, Any]]) -> tuple[str, str]:
    meta = raw.get("meta") or {}
    if "change_type" in meta:
        return str(meta["change_type"]), "global" if meta.get("global") else ""
    categories = meta.get("categories") or [str(c.get("type")) for c in expected]
    # the set of command types (a DS.2 sample of "distance, cartesian, distance" is "cartesian+distance")
    return "+".join(sorted({str(c) for c in categories})), "+".join(str(v) for v in meta.get("variants", []))


def _judgeable(trajectory: ArrayLike) -> NDArray[np.float64]:
    """The path the judge sees: a speed below zero (LaTTe's shifted speeds can dip there) is a standstill.

    Only the judge sees the clipped speeds; every metric is computed on the method's own output.
    """
    w = np.asarray(trajectory, dtype=np.float64)
    if (w[:, 3] >= 0.0).all():
        return w
    out = w.copy()
    out[:, 3] = np.maximum(out[:, 3], 0.0)
    return out


class SampleCase:
    """A sample dict (a ``samples.jsonl`` line or an OVITA file) prepared for every method."""

    def __init__(self, raw: Mapping[str, Any], settings: EvalSettings) -> None:
        self.raw = raw
        self.settings = settings
        self.id = str(raw.get("id", "?"))
        self.sample: Sample = sample_from_dict(raw, source=self.id)
        self.original: NDArray[np.float64] = np.asarray(self.sample.trajectory.waypoints, dtype=np.float64)
        expected = raw.get("expected") or {}
        self.expected: list[dict[str, Any]] = [dict(c) for c in expected.get("constraints", [])]
        parse_constraints(self.expected, self.sample.scene.names)  # a bad ground truth is a bad sample
        truth = expected.get("trajectory")
        self.truth: NDArray[np.float64] | None = None if truth is None else np.asarray(truth, dtype=float)
        radius = raw.get("locality_radius", expected.get("locality_radius"))
        self.radius: float | None = None if radius is None else float(radius)
        self.category, self.variant = _category(raw, self.expected)
        meta = raw.get("meta") or {}
        in_range = [v for v in meta.get("targets_in_range", []) if v is not None]
        self.in_range = "" if not in_range else "yes" if all(in_range) else "no"
        interactions = meta.get("interactions")
        self.interaction = (
            "" if interactions is None else str(interactions[0]["kind"]) if interactions else "none"
        )
        self.defects = "+".join(str(d) for d in meta.get("defects", []))  # LaTTe's faithful-mode defects
        feasible = expected.get("feasible")
        self.feasible: bool | None = None if feasible is None else bool(feasible)
        self.conflict_groups = expected_groups(expected)  #: the proved groups (expected indices)
        self.cache: dict[str, Any] = {}

    @property
    def instruction_text(self) -> str:
        """The instruction as one string (separate DS.2 instructions joined by ``" and "``)."""
        instr = self.sample.instruction
        return instr if isinstance(instr, str) else " and ".join(instr or [])

    @cached_property
    def parsed(self) -> ParseOutcome:
        """The embedded parser's constraints (a GelatoError becomes ``error``, not an exception)."""
        from gelato.language import parse_instructions

        t0 = time.perf_counter()
        instr = self.sample.instruction
        texts = [instr] if isinstance(instr, str) else list(instr or [])
        try:
            out = parse_instructions(texts, self.sample.scene) if texts else {"constraints": []}
        except GelatoError as exc:
            return ParseOutcome((), (), f"{type(exc).__name__}: {exc}", time.perf_counter() - t0)
        return ParseOutcome(
            tuple(dict(c) for c in out["constraints"]),
            tuple(dict(u) for u in out.get("unsupported", [])),
            None,
            time.perf_counter() - t0,
        )

    @property
    def judged_on(self) -> str:
        return "expected" if self.expected else "parsed"

    @cached_property
    def judged_constraints(self) -> list[dict[str, Any]]:
        return self.expected if self.expected else [dict(c) for c in self.parsed.constraints]

    @cached_property
    def judge(self) -> Observer | None:
        """The observer of the judged constraints against the original (None when there are none)."""
        if not self.judged_constraints:
            return None
        return Observer(self.original, self.sample.scene, self.judged_constraints, self.settings.observer)

    def verdict(
        self, trajectory: ArrayLike, own: Verdict | None = None, own_constraints: Any = None
    ) -> Verdict | None:
        """The judge's verdict, reusing ``own`` when it was made against the judged constraints."""
        if (
            own is not None
            and own_constraints is not None
            and same_constraints(own_constraints, self.judged_constraints)
        ):
            return own
        return None if self.judge is None else self.judge.observe(_judgeable(trajectory))

    def base_row(self, method: str, agent: str = "") -> dict[str, Any]:
        return {
            "id": self.id,
            "split": self.raw.get("split", ""),
            "kind": self.settings.kind,
            "category": self.category,
            "variant": self.variant,
            "in_range": self.in_range,
            "interaction": self.interaction,
            "defects": self.defects,
            "n_constraints": len(self.judged_constraints),
            "feasible": "" if self.feasible is None else self.feasible,
            "expected_conflicts": conflict_string(self.conflict_groups),
            "method": method,
            "agent": agent,
        }

    def diagnosis(self, success: bool, reported: Any = (), constraints: Any = ()) -> dict[str, Any]:
        """``conflicts``, ``n_conflicts``, ``diagnosed`` of a method that reports conflicts.

        Args:
            success: the method's own verdict.
            reported: its conflicts, ``{"constraints": [indices into constraints], "reason"}`` each.
            constraints: the constraints those indices refer to (its parser's output).
        """
        return diagnosis_columns(
            self.feasible, self.conflict_groups, success, list(reported), list(constraints), self.expected
        )

    def row(
        self,
        method: str,
        trajectory: ArrayLike,
        elapsed_s: float,
        *,
        agent: str = "",
        verdict: Verdict | None = None,
        error: str | None = None,
        **extra: object,
    ) -> dict[str, Any]:
        """One result row: judged success, safety, smoothness, deviation, and LaTTe's metrics with a truth."""
        w = np.asarray(trajectory, dtype=np.float64)
        scene = self.sample.scene
        row = self.base_row(method, agent)
        row.update(ok=error is None, error=error or "", judged_on=self.judged_on)
        if verdict is None and self.judge is not None:
            verdict = self.judge.observe(_judgeable(w))
        safety = (
            verdict.safety
            if verdict is not None
            else safety_report(w, scene, self.settings.observer.margin_m)
        )
        row["success"] = bool(verdict.success) if verdict is not None and error is None else False
        row["safety_passed"] = bool(safety.passed)
        row["min_clearance"] = float(safety.min_clearance) if np.isfinite(safety.min_clearance) else ""
        row["penetrating_waypoints"] = int(safety.penetrating_waypoints)
        row["penetrates"] = bool(safety.penetrating_waypoints > 0 or safety.penetrating_segments > 0)
        row["has_closer"] = any(
            c.get("type") == "distance" and c.get("direction") == "closer" for c in self.judged_constraints
        )
        row["smoothness_before"] = bending_energy(self.original[:, :3])
        row["smoothness"] = bending_energy(w[:, :3])
        row.update(deviation(self.original, w))
        shares = [
            s
            for c in self.judged_constraints
            for s in [
                speed_zone_share(self.original, w, scene, c, zone_m=self.settings.observer.speed_influence_m)
            ]
            if s is not None
        ]
        row["speed_zone_share"] = float(np.mean(shares)) if shares else ""
        if self.truth is not None and self.truth.shape == w.shape:
            row.update(latte_metrics(w, self.truth))
        row["elapsed_s"] = float(elapsed_s)
        row.update(extra)
        return row
