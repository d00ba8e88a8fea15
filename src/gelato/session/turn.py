"""One turn of a session: what was asked, what was solved for, the verdict and the path it left.

A :class:`Turn` is frozen and self-contained: it round-trips through the ``turns`` entries of
``SESSION.json`` (``shared/contracts.md``) without the solver that made it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.errors import InputError, ValidationError
from gelato.session.adjust import CARRIED_KEY
from gelato.trajectory import validate_waypoints

__all__ = ["TURN_KINDS", "Turn"]

#: how a turn came about: a new instruction, "more" of the last one, or "less" of the last change
TURN_KINDS = ("instruction", "more", "less")


@dataclass(frozen=True)
class Turn:
    """One step of a :class:`~gelato.session.Session`.

    Attributes:
        index: position in :attr:`Session.turns`.
        instruction: the words as typed ("closer to the bowl", "a bit more"), or a description of
            the constraint dicts given instead.
        kind: one of :data:`TURN_KINDS`.
        parent: the turn shown when this one was asked (-1 = the original); undo returns there.
        base: the turn whose path was reshaped: ``parent``, except for "less", which solves the last
            change again from where it started.
        source: the instruction turn a "more"/"less" adjusts (None for an instruction).
        replaces: for "less", the turn whose change it backs off (that turn's holds are not carried).
        constraints: the records solved for: this turn's own, then the ones carried from earlier turns
            (those carry ``carried_from``). Check ``constraint`` indices refer to this list.
        unsupported: parts of the instruction no constraint type expresses.
        success: every check of this turn passed — its constraints against the path before it, the
            sanity checks, and safety on the scene (against the session's original for what the
            original path already broke).
        checks: the constraint checks, as in ``OUT.json``.
        safety: the safety record, as in ``OUT.json``.
        sanity: the sanity checks, as in ``OUT.json``.
        kept: per earlier turn of the lineage, whether its own constraints still hold against the path
            it was applied to: ``{"turn", "instruction", "passed", "checks"}``.
        undoes: the earlier turns whose constraints held before and fail now.
        conflicts: the constraints proved not to hold together (``OUT.json``'s ``conflicts``).
        trajectory: ``(N, 4)`` the path after this turn (read-only).
        agent: the agent whose attempt was chosen (None when nothing was solved).
        dropped: indices of earlier turns whose carried constraints were left out of the solve because
            they could not hold together with this instruction (the newer words win).
        elapsed_s: wall time of the turn, seconds (its parsing included).
    """

    index: int
    instruction: str
    kind: str
    parent: int
    base: int
    trajectory: NDArray[np.float64] = field(repr=False)
    constraints: tuple[dict[str, Any], ...] = ()
    unsupported: tuple[dict[str, Any], ...] = ()
    success: bool = False
    checks: tuple[dict[str, Any], ...] = ()
    safety: dict[str, Any] = field(default_factory=dict)
    sanity: tuple[dict[str, Any], ...] = ()
    kept: tuple[dict[str, Any], ...] = ()
    undoes: tuple[int, ...] = ()
    conflicts: tuple[dict[str, Any], ...] = ()
    source: int | None = None
    replaces: int | None = None
    agent: str | None = None
    dropped: tuple[int, ...] = ()
    elapsed_s: float = 0.0

    def __post_init__(self) -> None:
        self.trajectory.flags.writeable = False

    @property
    def complete(self) -> bool:
        """A success with nothing unsupported (what ``gelato reshape`` exits 0 for)."""
        return self.success and not self.unsupported

    @property
    def own_constraints(self) -> tuple[dict[str, Any], ...]:
        """This turn's own constraints, without the ones carried from earlier turns."""
        return tuple(c for c in self.constraints if CARRIED_KEY not in c)

    @property
    def carried(self) -> tuple[dict[str, Any], ...]:
        """The constraints carried from earlier turns to keep what they did."""
        return tuple(c for c in self.constraints if CARRIED_KEY in c)

    def failures(self) -> list[str]:
        """One phrase per failing check (constraint, safety, sanity)."""
        out = [
            f"{c['kind']}: {c['measure']} {_num(c.get('before'))} -> {_num(c.get('after'))}, "
            f"needs {c['rule']} with threshold {_num(c.get('threshold'))}"
            for c in (*self.checks, *self.sanity)
            if not c["passed"]
        ]
        if self.safety and not self.safety.get("passed", True):
            out.append(
                f"safety: minimum clearance {_num(self.safety.get('min_clearance'))} m to "
                f"{self.safety.get('nearest_object')!r} (margin {self.safety.get('margin')} m)"
            )
        return out

    @property
    def summary(self) -> str:
        """One line: the turn, its words, its verdict and what it did to earlier turns."""
        own = {i for i, c in enumerate(self.constraints) if CARRIED_KEY not in c}
        mine = [c for c in self.checks if c.get("constraint") in own]
        passed = sum(1 for c in mine if c["passed"])
        verdict = "done" if self.complete else ("done in part" if self.success else "not done")
        s = f"turn {self.index} ({self.kind}) {self.instruction!r}: {verdict}, {passed}/{len(mine)} checks"
        if self.unsupported:
            s += f", {len(self.unsupported)} part(s) unsupported"
        if self.conflicts:
            s += f", {len(self.conflicts)} conflict(s) proved"
        if self.undoes:
            s += ", undoes turn " + ", ".join(str(t) for t in self.undoes)
        elif self.kept:
            s += ", keeps turn " + ", ".join(str(k["turn"]) for k in self.kept)
        return s

    def to_dict(self) -> dict[str, Any]:
        """The turn's ``SESSION.json`` entry (``instruction``, ``constraints``, ``success``, ``checks``,
        ``trajectory`` of the contract, and this class's other fields)."""
        return {
            "instruction": self.instruction,
            "kind": self.kind,
            "parent": self.parent,
            "base": self.base,
            "source": self.source,
            "replaces": self.replaces,
            "constraints": [dict(c) for c in self.constraints],
            "unsupported": [dict(u) for u in self.unsupported],
            "success": bool(self.success),
            "complete": bool(self.complete),
            "checks": [dict(c) for c in self.checks],
            "safety": dict(self.safety),
            "sanity": [dict(c) for c in self.sanity],
            "kept": [dict(k) for k in self.kept],
            "undoes": list(self.undoes),
            "dropped": list(self.dropped),
            "conflicts": [dict(c) for c in self.conflicts],
            "agent": self.agent,
            "elapsed_s": round(self.elapsed_s, 6),
            "trajectory": self.trajectory.tolist(),
        }

    @classmethod
    def from_dict(cls, raw: Any, index: int, n_waypoints: int, source: str) -> Turn:
        """A turn from its ``SESSION.json`` entry; ``InputError`` (one sentence) when malformed."""
        where = f"{source}: turn {index}"
        if not isinstance(raw, Mapping):
            raise InputError(f"{where} must be a JSON object")
        if "trajectory" not in raw:
            raise InputError(f"{where} has no 'trajectory'")
        try:
            trajectory = validate_waypoints(raw["trajectory"], f"{where}'s trajectory")
        except ValidationError as exc:  # its message names the turn already
            raise InputError(str(exc)) from None
        if len(trajectory) != n_waypoints:
            raise InputError(f"{where} has {len(trajectory)} waypoints but the sample has {n_waypoints}")
        kind = raw.get("kind", "instruction")
        if kind not in TURN_KINDS:
            raise InputError(f"{where}: unknown kind {kind!r}; kinds: {', '.join(TURN_KINDS)}")
        parent = _index(raw.get("parent", index - 1), index, f"{where}'s parent")
        base = _index(raw.get("base", parent), index, f"{where}'s base")
        instruction = raw.get("instruction", "")
        if not isinstance(instruction, str):
            raise InputError(f"{where}: 'instruction' must be a string")
        lists = {}
        for key in ("constraints", "unsupported", "checks", "sanity", "kept", "conflicts"):
            value = raw.get(key, [])
            if not isinstance(value, list) or not all(isinstance(v, Mapping) for v in value):
                raise InputError(f"{where}: '{key}' must be a list of objects")
            lists[key] = tuple(dict(v) for v in value)
        return cls(
            index=index,
            instruction=instruction,
            kind=kind,
            parent=parent,
            base=base,
            trajectory=trajectory,
            success=_typed(raw.get("success", False), bool, f"{where}: 'success'", "true or false"),
            safety=dict(_typed(raw.get("safety") or {}, Mapping, f"{where}: 'safety'", "an object")),
            undoes=_turns(raw.get("undoes", []), index, f"{where}: 'undoes'"),
            dropped=_turns(raw.get("dropped", []), index, f"{where}: 'dropped'"),
            source=_optional_index(raw.get("source"), index, f"{where}'s source"),
            replaces=_optional_index(raw.get("replaces"), index, f"{where}'s replaces"),
            agent=_typed(raw.get("agent"), (str, type(None)), f"{where}: 'agent'", "a name or null"),
            elapsed_s=_seconds(raw.get("elapsed_s", 0.0), f"{where}: 'elapsed_s'"),
            **lists,
        )


def _index(value: Any, below: int, what: str) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or not -1 <= value < below:
        raise InputError(f"{what} must be a turn before it or -1 (the original), got {value!r}")
    return value


def _optional_index(value: Any, below: int, what: str) -> int | None:
    """None, or a turn before ``below`` (never -1: a source or a replaced turn is a turn)."""
    if value is None:
        return None
    if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value < below:
        raise InputError(f"{what} must be a turn before it, got {value!r}")
    return value


def _typed(value: Any, kind: type | tuple[type, ...], what: str, valid: str) -> Any:
    if not isinstance(value, kind):
        raise InputError(f"{what} must be {valid}, got {value!r}")
    return value


def _turns(value: Any, below: int, what: str) -> tuple[int, ...]:
    if not isinstance(value, list) or not all(
        isinstance(i, int) and not isinstance(i, bool) and 0 <= i < below for i in value
    ):
        raise InputError(f"{what} must be a list of earlier turns' indices, got {value!r}")
    return tuple(value)


def _seconds(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(f"{what} must be a number of seconds, got {value!r}")
    return float(value)


def _num(x: Any) -> str:
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{float(x):.4g}"
