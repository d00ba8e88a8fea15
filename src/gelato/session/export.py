"""The path a session shows, as ``OUT.json``: what ``Session.to_out_dict`` and the viewer's Export write.

The file is the one ``gelato reshape`` writes for the shown turn — its constraints, checks, safety and
sanity, measured against the path the turn started from (``original``) — plus a ``session`` entry: the
turn, its lineage, their instructions, and the session's own original path. With no turn shown it is
the original judged against itself, solved by nobody (``agent`` null, ``success`` false).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.scene import Scene
from gelato.session.turn import Turn

__all__ = ["out_dict"]


def out_dict(
    turn: Turn | None,
    result: Any,
    start: NDArray[np.float64],
    original: NDArray[np.float64],
    scene: Scene,
    observer: Any,
    session: Mapping[str, Any],
) -> dict[str, Any]:
    """``OUT.json`` of ``turn`` (None: the original shown).

    Args:
        turn: the shown turn.
        result: its solver's :class:`~gelato.agents.ReshapeResult`, or None (a turn loaded from
            ``SESSION.json``, whose solver record is gone: ``agent`` as recorded, ``rounds`` null).
        start: the path the turn started from (the original when no turn is shown).
        original: the session's original path.
        scene: the objects.
        observer: the session's :class:`~gelato.agents.ObserverConfig`.
        session: ``{"turn", "lineage", "instructions"}`` of the shown turn; ``original`` is added.
    """
    if turn is None:
        from gelato.agents import observe

        verdict = observe(original, original, scene, (), observer).to_dict()
        out: dict[str, Any] = {
            "trajectory": original.tolist(),
            "original": original.tolist(),
            "constraints": [],
            **{k: verdict[k] for k in ("checks", "safety", "sanity")},
            "unsupported": [],
            "success": False,
            "complete": False,
            "agent": None,  # nothing was solved
            "rounds": 0,
            "agents": [],
            "conflicts": [],
        }
    else:
        out = result.to_dict() if result is not None else {}
        out.update(
            trajectory=turn.trajectory.tolist(),
            original=start.tolist(),
            constraints=[dict(c) for c in turn.constraints],
            checks=[dict(c) for c in turn.checks],
            safety=dict(turn.safety),
            sanity=[dict(c) for c in turn.sanity],
            unsupported=[dict(u) for u in turn.unsupported],
            success=turn.success,
            complete=turn.complete,
        )
        if not turn.success or turn.conflicts:
            out["conflicts"] = [dict(c) for c in turn.conflicts]
        if result is None:
            out.update(agent=turn.agent, rounds=None, agents=[])
    out["session"] = {**session, "original": original.tolist()}
    return out
