"""DS.1 (single commands), DS.2 (separate commands) and DS.3 (one compound sentence) over household scenes.

Sample ``i`` of a seed draws its scene, path and constraints from ``default_rng([seed, stream, i])``
(stream 1 for DS.1, 2 for DS.2 *and* DS.3), and its wording from separate streams, so DS.2 and DS.3 of
one seed hold the same scenes, paths and constraints: DS.3's instruction joins DS.2's clauses with
varied connectives ("and", "but", ", then", "; ", ...).

A sample: ``objects`` (contract scene objects), ``trajectory`` (``[x, y, z, v]``, metres and m/s),
``instruction`` (DS.1, DS.3) or ``instructions`` (DS.2), ``expected.constraints`` (each with the
``text`` it came from; ``order`` in DS.2/3) — for DS.2/3 also ``expected.feasible`` and, for a set
built so that its constraints cannot all hold, ``expected.conflicts`` (each with its proof as a
sentence) — and ``meta``: the path's clearance to each object, the command categories and, for
DS.2/3, the deliberate interactions.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from gelato.constraints import parse_constraints
from gelato.datasets import household_proofs as proofs
from gelato.datasets.commands import CommandConfig, SceneContext, draw_record, refer
from gelato.datasets.household import HouseholdConfig, household_scene
from gelato.datasets.household_sets import draw_command_set
from gelato.datasets.paths import PathConfig, initial_path, object_clearances
from gelato.datasets.phrasing import dress, render, variant_of

__all__ = ["CONNECTIVES", "HouseholdDatasetConfig", "HouseholdGenerator", "join_clauses"]

#: connectives between the clauses of a DS.3 sentence, with their weights
CONNECTIVES: tuple[tuple[str, float], ...] = (
    (" and ", 0.3),
    (", then ", 0.15),
    (", and also ", 0.1),
    ("; ", 0.1),
    (" and then ", 0.1),
    (" but ", 0.1),
    (", and ", 0.1),
    (" and also ", 0.05),
)
_CONTENT_STREAM = {"ds1": 1, "ds2": 2, "ds3": 2}
_REDRAWS = 20  #: DS.1: draws of a command at most until one is not provably impossible
_WORDING_STREAM = {"ds1": 11, "ds2": 12, "ds3": 13}


@dataclass(frozen=True)
class HouseholdDatasetConfig:
    scene: HouseholdConfig = field(default_factory=HouseholdConfig)
    path: PathConfig = field(default_factory=PathConfig)
    commands: CommandConfig = field(default_factory=CommandConfig)
    clearance_decimals: int = 4


def join_clauses(rng: np.random.Generator, clauses: list[str], tense: set[tuple[int, int]]) -> str:
    """One sentence of the clauses; a pair that pulls apart (``(i, i+1)`` in ``tense``) is more often
    joined by "but"."""
    words, weights = zip(*CONNECTIVES, strict=True)
    p = np.asarray(weights) / sum(weights)
    text = clauses[0]
    for i in range(1, len(clauses)):
        if (i - 1, i) in tense and rng.random() < 0.6:
            connective = " but "
        else:
            connective = words[int(rng.choice(len(words), p=p))]
        text += connective + clauses[i]
    return text


class HouseholdGenerator:
    """The DS.1 / DS.2 / DS.3 generator (``kind`` one of ``ds1``, ``ds2``, ``ds3``)."""

    may_drop = False  #: every index gives a sample

    def __init__(self, kind: str, config: HouseholdDatasetConfig | None = None) -> None:
        self.kind = kind
        self.config = config or HouseholdDatasetConfig()

    def options(self) -> dict[str, Any]:
        return asdict(self.config)

    def manifest_extra(self) -> dict[str, Any]:
        return {"speed_shift": 0.0}

    def draw(self, seed: int, index: int) -> dict[str, Any]:
        """Sample ``index`` of a seed (without ``id`` and ``split``)."""
        cfg = self.config
        rng = np.random.default_rng([seed, _CONTENT_STREAM[self.kind], index])
        wording = np.random.default_rng([seed, _WORDING_STREAM[self.kind], index])
        hs = household_scene(rng, cfg.scene)
        waypoints = initial_path(rng, hs, cfg.path)
        clearance = {
            k: round(v, cfg.clearance_decimals) for k, v in object_clearances(hs, waypoints[:, :3]).items()
        }
        ctx = SceneContext(hs, clearance, waypoints)
        interactions: list[dict[str, Any]] = []
        conflicts: list[dict[str, Any]] = []
        if self.kind == "ds1":
            # single commands are all feasible: one that no path can meet (at least 30 cm from an object
            # the fixed start stands 20 cm from) is drawn again
            records = [draw_record(rng, ctx, cfg.commands)]
            for _ in range(_REDRAWS):
                if not proofs.start_conflict(records[0], ctx, cfg.commands.observer):
                    break
                records = [draw_record(rng, ctx, cfg.commands)]
        else:
            records, interactions, conflicts = draw_command_set(rng, ctx, cfg.commands)
        clauses = [
            render(rng, r, refer(rng, ctx, r["target"], cfg.commands) if r.get("target") else None)
            for r in records
        ]
        sample: dict[str, Any] = {"objects": hs.objects, "trajectory": waypoints.tolist()}
        if self.kind == "ds2":
            texts = [dress(wording, c) for c in clauses]
            sample["instructions"] = texts
        else:
            tense = {
                (c[0], c[1])
                for item in interactions
                if item["tension"]
                for c in [item["constraints"]]
                if len(c) == 2
            }
            sentence = join_clauses(wording, clauses, tense) if len(clauses) > 1 else clauses[0]
            sample["instruction"] = dress(wording, sentence)
            texts = [sample["instruction"]] if self.kind == "ds1" else clauses
        for record, text in zip(records, texts, strict=True):
            record["text"] = text
        parse_constraints(records, target_names=hs.scene.names)
        meta: dict[str, Any] = {
            "categories": [
                r["type"] if r["type"] not in ("above", "below") else "above_below" for r in records
            ],
            "variants": [variant_of(r) for r in records],
            "clearance_m": clearance,
            "targets_in_range": [
                clearance[r["target"]] < cfg.commands.influence_range_m if r.get("target") else None
                for r in records
            ],
        }
        if self.kind != "ds1":
            meta["interactions"] = interactions
        sample["expected"] = {"constraints": records}
        if self.kind != "ds1":
            sample["expected"]["feasible"] = not conflicts
            if conflicts:
                sample["expected"]["conflicts"] = conflicts
        sample["meta"] = meta
        return sample
