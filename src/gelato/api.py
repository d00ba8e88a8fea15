"""The top-level pipeline: ``gelato.reshape`` and ``gelato.parse_instruction``.

``reshape`` = language (unless constraints are given) -> agents x observer x refinement -> result.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from gelato.errors import ValidationError
from gelato.scene import Scene, load_scene
from gelato.trajectory import Trajectory

__all__ = ["parse_any", "parse_instruction", "reshape", "with_robot"]


def parse_instruction(text: str, scene: Scene, **options: Any) -> dict[str, Any]:
    """Instruction text -> ``{"constraints": [...], "unsupported": [...]}`` (the ``gelato parse`` output).

    Options are those of :func:`gelato.language.parse_instruction` (``backend``, ``llm_config``,
    ``fallback``).
    """
    from gelato.language import parse_instruction as _parse

    return _parse(text, scene, **options)


def parse_any(instruction: Any, scene: Scene, options: Mapping[str, Any]) -> dict[str, Any]:
    """What ``reshape`` takes as an instruction -> ``{"constraints", "unsupported"}``.

    A string is parsed, a list of strings parsed as separate instructions, a list of constraint dicts
    passed through unparsed (they are validated when solved).
    """
    from gelato.language import parse_instruction as parse_one
    from gelato.language import parse_instructions as parse_many

    if isinstance(instruction, str):
        return parse_one(instruction, scene, **options)
    if not isinstance(instruction, Sequence):
        raise ValidationError(
            "the instruction must be a string, a list of strings, or a list of constraint dicts; "
            f"got {type(instruction).__name__}"
        )
    items = list(instruction)
    if all(isinstance(i, str) for i in items) and items:
        return parse_many(items, scene, **options)
    if any(isinstance(i, str) for i in items):
        raise ValidationError("give either instruction strings or constraint dicts, not a mix of both")
    return {"constraints": items, "unsupported": []}


def reshape(
    trajectory: Trajectory | ArrayLike,
    scene: Scene | str | os.PathLike[str],
    instruction: str | Sequence[str] | Sequence[Mapping[str, Any]],
    *,
    agents: Sequence[str] | None = None,
    rounds: int = 3,
    engine: Any = None,
    observer: Any = None,
    concurrent: bool | None = None,
    certified: Any = None,
    robot: Any = None,
    orientations_xyzw: ArrayLike | None = None,
    original_joints: Any = None,
    **language_options: Any,
) -> Any:
    """Reshape ``trajectory`` in ``scene`` from text, a list of texts, or a list of constraint dicts.

    Args:
        trajectory: ``(N, 4)`` waypoints ``[x, y, z, v]`` in the scene frame (metres, m/s).
        scene: a :class:`~gelato.scene.Scene` or the path of a scene/sample file.
        instruction: one instruction (may hold several clauses), a list of separate instructions, or
            constraint dicts (no parsing).
        agents: agent names (default: all of :data:`gelato.agents.AGENTS`).
        rounds: rounds of agents + refinement at most (the paper's 3).
        engine: :class:`gelato.engine.EngineConfig` (defaults when None).
        observer: :class:`gelato.agents.ObserverConfig` (defaults when None).
        concurrent: the agents of a round in threads (True), one after another (False), or in threads
            only where the interpreter has no global lock (None, the default: on CPython's usual build
            the threads only take turns and were measured 1.0-1.8x slower). The result is the same.
        certified: :class:`gelato.agents.CertifyConfig` of the certified final stage (defaults when
            None; ``CertifyConfig(enabled=False)`` turns it off).
        robot: the arm that has to run the result (``"panda"``, a sample's ``robot`` entry, a
            :class:`gelato.robot.Robot`): its reachability, joint-limit, joint-speed and whole-arm
            clearance checks join the observer's sanity checks, and the certified stage steers the
            path where the arm would hit (needs ``gelato[robot]``; see :func:`with_robot`).
        orientations_xyzw: ``(N, 4)`` the tool orientations for ``robot`` (default: pointing down).
        original_joints: the demonstrated joints of a path recorded in joint space (a sample's
            :attr:`~gelato.sample.Sample.original_joints`) for ``robot``: the arm is planned from them,
            as ``gelato robot`` plans the OUT.json that carries them (see :func:`with_robot`).
        **language_options: passed to the parser (``backend="llm"``, ``llm_config=...``, ``fallback``).

    Returns:
        A :class:`gelato.agents.ReshapeResult`: ``.trajectory``, ``.success``, ``.to_dict()``.
    """
    from gelato.agents import (
        AgentContext,
        ObserverConfig,
        RefinementConfig,
        ReshapeResult,
        observe,
        orchestrate,
    )
    from gelato.constraints import constraints_to_dicts, parse_constraints
    from gelato.engine import EngineConfig

    t0 = time.perf_counter()
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    original = (
        trajectory if isinstance(trajectory, Trajectory) else Trajectory(np.asarray(trajectory, dtype=float))
    )
    parsed = parse_any(instruction, scene, language_options)
    records = tuple(parse_constraints(parsed["constraints"], scene.names))
    unsupported = tuple(dict(u) for u in parsed.get("unsupported", []))
    judge = observer or ObserverConfig()
    if robot is not None:
        judge = with_robot(judge, robot, orientations_xyzw, scene=scene, original_joints=original_joints)
    ctx = AgentContext(original, scene, records, engine or EngineConfig(), judge)
    if records:
        outcome = orchestrate(
            ctx, agents, RefinementConfig(max_rounds=rounds), concurrent=concurrent, certified=certified
        )
        chosen, verdict = outcome.chosen.trajectory, outcome.chosen.verdict
    else:
        outcome, chosen = None, original
        verdict = observe(original, original, scene, (), ctx.observer)
    return ReshapeResult(
        trajectory=chosen.waypoints,
        original=original.waypoints,
        constraints=tuple(constraints_to_dicts(records)),
        unsupported=unsupported,
        verdict=verdict,
        outcome=outcome,
        elapsed_s=time.perf_counter() - t0,
        conflicts=outcome.conflicts if outcome is not None else (),
    )


def with_robot(
    observer: Any,
    robot: Any,
    orientations_xyzw: ArrayLike | None = None,
    entry: Any = None,
    scene: Any = None,
    *,
    original_joints: Any = None,
) -> Any:
    """``observer`` (an :class:`gelato.agents.ObserverConfig`, or None for the defaults) with the
    reachability, joint-limit and joint-speed checks of ``robot`` among its ``extra_checks``.

    ``robot`` is as :func:`gelato.robot.robot_checks` takes it (``"panda"``, a ``robot`` entry, a
    :class:`gelato.robot.Robot`); ``entry`` is the sample's ``robot`` entry that places a named model;
    with ``scene`` the whole arm's clearance to its objects is checked too (``arm_clearance``).

    ``original_joints`` are the demonstrated joints of a path recorded in joint space (the sample's
    :attr:`~gelato.sample.Sample.original_joints`: a :class:`~gelato.trajectory.JointPath`, or an
    ``(N, dof)`` array in the robot's joint order). The arm's plan of every path of their N waypoints
    (the original, every candidate, the certified stage's rows) then starts from them, as ``gelato robot
    OUT.json`` does with the ``original_joints`` OUT.json carries — the seeded IK, falling back to the
    unseeded one where that reaches more or collides less — so that the verdict judges the posture the
    arm will take.
    """
    from dataclasses import replace

    from gelato.agents import ObserverConfig
    from gelato.robot.checks import robot_checks

    base = observer or ObserverConfig()
    checks = robot_checks(robot, orientations_xyzw, entry, scene, original_joints=original_joints)
    return replace(base, extra_checks=(*base.extra_checks, checks))
