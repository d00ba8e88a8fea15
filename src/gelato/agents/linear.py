"""The observer's checks as linear conditions on a step of the path (for :mod:`gelato.agents.certified`).

A step ``delta`` changes every waypoint ``i`` of the current path ``P`` by ``delta[4i : 4i + 3]``
(metres) and its speed by ``delta[4i + 3]`` (m/s). Each check becomes rows ``l <= c . delta <= u``:

==================  =====================================================================================
check               rows (``d`` signed distance, ``n`` outward normal at the closest point, both at ``P``)
==================  =====================================================================================
closer              ``mean_S (d_i + n_i . delta_i) <= before - threshold`` over the nearest waypoints S
farther             ``d_i + n_i . delta_i >= before + threshold`` at every movable waypoint near enough
                    (where a bound blocks ``n_i``: the supporting plane at the point reachable across)
min_distance        ``d_i + n_i . delta_i >= min_distance`` at every movable waypoint near enough
max_distance        ``d_i + n_i . delta_i <= max_distance`` over S
cartesian           ``mean_idx (P_i + delta_i - O_i) . u >= threshold`` (exact), and ``>= threshold`` at
                    each waypoint of a chosen set standing for the share (+ a margin) of the part
amount              ``(P_i + delta_i - O_i) . u <= amount + tol`` everywhere (exact), and within
                    ``amount +- tol`` on a chosen set standing for the share (+ a margin) of the part
local               far waypoints that stray near the allowance: ``n . delta <= 0.9 allowance - gap``
                    towards the closest point of the original path
speed               ``sum_idx v_i <= (1 - t) sum_idx v0_i`` (``>= (1 + t)`` faster)
factor / within     ``v0_i (f - tol) <= v_i <= v0_i (f + tol)``; ``|v_i - v0_i| <= allowed`` outside
above / below       ``gap_i + u . delta_i >= clearance`` over the footprint; with no waypoint over it,
                    the waypoint nearest it is brought over its centre (a square inside the footprint),
                    past the face first when it is not; waypoints not clear of it stay off the footprint
safety              ``d + n . delta >= margin`` at waypoints and segment samples near an object
outside checks      ``g . delta_i >= lower`` as the check gives them (the arm's clearance), soft
fixed start         ``delta_0 = 0``; unchanged positions / speeds pinned to the original
==================  =====================================================================================

A row is *exact* when it states its check exactly (not a local linearisation): only exact rows may
prove a conflict. The table :data:`LINEARIZERS` maps constraint type to its function.

This module assembles the system (:func:`build_system`) and adds the rows every path must keep (safety,
the fixed ends, unchanged channels). The rows container lives in :mod:`gelato.agents.linear_system`,
the per-constraint functions and their table in :mod:`gelato.agents.linearizers`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from gelato.agents.checks import CHECKS, Observation
from gelato.agents.linear_system import LinearSystem, RowGroup, pos_cols, subset
from gelato.agents.linearizers import _INF, LINEARIZERS, Linearization
from gelato.agents.position_edit_checks import moves_goal
from gelato.agents.safety import course_points, sample_segments, turning_angles
from gelato.agents.verdict import Verdict
from gelato.agents.whole_path import moves_start
from gelato.trajectory.spacing import course_runs, measured_course

if TYPE_CHECKING:
    from gelato.agents.certified import CertifyConfig
    from gelato.agents.strategies import AgentContext

__all__ = ["LINEARIZERS", "LinearSystem", "RowGroup", "build_system", "subset"]


# -- what every path must keep ------------------------------------------------------------------------
def _turn_rows(lin: Linearization, system: LinearSystem) -> None:
    """Turns near the sharp-turn bound (``sharp_turns``) are opened up: with ``b_j = c_{j-1} - 2 c_j +
    c_{j+1}`` (``|b| = 2 l sin(theta / 2)`` for two segments of length ``l``), ``n . (b_j + Δb_j) <= cap``
    along ``n = b_j / |b_j|``, ``cap`` the bend of 90 % of the allowed angle at the mean length beside it.

    ``c`` is the course the check turns on (:func:`gelato.trajectory.spacing.measured_course`): the
    waypoints themselves on a path no denser than it, else the means of runs of waypoints — linear in
    them, so a row on a course point spreads over its runs' waypoints (``Δc_j`` the mean of their
    changes). Rows on the raw turns of a dense recording would fight its jitter (issue #20); rows on its
    course do not, and without them nothing at full resolution or on a copy finer than 2 cm steered away
    from a hairpin the reshaping sharpened (a LaTTe sample at 500–5,000 waypoints, 105 -> 131 degrees)."""
    obs = lin.obs
    ocfg = obs.config
    if not lin.moves_positions:
        return
    original = obs.original[:, :3]
    k = course_points(original)
    runs = course_runs(len(original), k)
    c = measured_course(obs.modified[:, :3], k)
    now = turning_angles(c)
    allowed = np.maximum(
        ocfg.sharp_turn_rad, turning_angles(measured_course(original, k)) + ocfg.sharp_turn_slack_rad
    )
    group = RowGroup("sharp_turns", None, "no turn sharper than the allowed angle", False)
    for j in (int(i) for i in np.flatnonzero(now > allowed - 0.35)):
        if j == 0 or j == len(c) - 1:
            continue
        bend = c[j - 1] - 2.0 * c[j] + c[j + 1]
        size = float(np.linalg.norm(bend))
        if size < 1e-9:
            continue
        n = bend / size
        mean = 0.5 * (np.linalg.norm(c[j] - c[j - 1]) + np.linalg.norm(c[j + 1] - c[j]))
        cap = 2.0 * mean * np.sin(0.45 * allowed[j])
        idx = np.concatenate([runs[j - 1], runs[j], runs[j + 1]]).astype(np.int64)
        weight = np.concatenate(
            [np.full(len(runs[j - 1]), 1.0 / len(runs[j - 1])), np.full(len(runs[j]), -2.0 / len(runs[j])),
             np.full(len(runs[j + 1]), 1.0 / len(runs[j + 1]))]
        )  # fmt: skip
        system.add(pos_cols(idx).reshape(-1), (weight[:, None] * n).reshape(-1), -_INF, cap - size, group)


def _safety_rows(lin: Linearization, system: LinearSystem) -> None:
    ctx, obs, cfg = lin.ctx, lin.obs, lin.cfg
    scene = obs.scene
    if not len(scene):
        return
    margin = obs.config.margin_m
    required = np.full(len(scene), margin)
    original = ctx.judge.original_clearance
    if original is not None and obs.config.inherit_original_violations:
        required = np.minimum(required, original - 1e-9)
    reach = required + cfg.activation_m + lin.step_m
    group = RowGroup("safety", None, f"every point at least {margin:g} m from every object", False)
    sd = obs.sd_modified
    wi, wm = np.nonzero((sd < reach[None, :]) & lin.movable[:, None])
    system.add_rows(pos_cols(wi), lin.normals[wi, wm], required[wm] + cfg.buffer_m - sd[wi, wm], _INF, group)
    pts = obs.modified[:, :3]
    samples, segment = sample_segments(pts, obs.config.segment_spacing_m)
    if not len(samples):
        return
    lower = scene.signed_distances(samples)
    si, sm = np.nonzero(lower < reach[None, :])
    if not len(si):
        return
    q = scene.query(samples[np.unique(si)])
    where = {int(s_): k for k, s_ in enumerate(np.unique(si))}
    rows_at = np.array([where[int(s_)] for s_ in si], dtype=np.int64)
    normal = q.normals[rows_at, sm]
    seg = pts[segment + 1] - pts[segment]
    frac = np.einsum("ij,ij->i", samples - pts[segment], seg) / np.maximum(
        np.einsum("ij,ij->i", seg, seg), 1e-18
    )
    a, b = segment[si], segment[si] + 1
    w_a = ((1.0 - frac[si]) * lin.movable[a])[:, None]
    w_b = (frac[si] * lin.movable[b])[:, None]
    keep = (w_a[:, 0] > 0.0) | (w_b[:, 0] > 0.0)
    cols = np.concatenate([pos_cols(a), pos_cols(b)], axis=1)[keep]
    vals = np.concatenate([w_a * normal, w_b * normal], axis=1)[keep]
    system.add_rows(cols, vals, (required[sm] + cfg.buffer_m - lower[si, sm])[keep], _INF, group)


def _outside_rows(lin: Linearization, system: LinearSystem) -> None:
    """Rows from the outside checks that linearise themselves (``linear_rows(path) -> [(i, g, lower)]``:
    ``g . delta_i >= lower`` on waypoint i's position — a robot's whole-arm clearance), soft."""
    cfg = lin.cfg
    for extra in lin.obs.config.extra_checks:
        linear_rows = getattr(extra, "linear_rows", None)
        if linear_rows is None:
            continue
        rows = [(i, g, lo) for i, g, lo in linear_rows(lin.obs.modified) if lin.movable[i]]
        if not rows:
            continue
        group = RowGroup("outside", None, "the outside checks' linearised conditions", False, soft=True)
        idx = np.array([i for i, _, _ in rows], dtype=np.int64)
        vals = np.array([g for _, g, _ in rows], dtype=np.float64)
        lower = np.array([lo for _, _, lo in rows], dtype=np.float64) + cfg.buffer_m
        system.add_rows(pos_cols(idx), vals, lower, _INF, group)


def _fixed_rows(lin: Linearization, system: LinearSystem, slack_m: float = 0.0) -> None:
    """The fixed ends (each coordinate within ``slack_m`` of where it was) and the unchanged channels."""
    obs = lin.obs
    n = len(obs.original)
    changes = {CHECKS[rec.type].changes for rec in obs.constraints}
    for i in np.flatnonzero(~lin.movable):
        key = "fixed_start" if i == 0 else "fixed_goal"
        group = RowGroup(key, None, f"waypoint {i} stays where it is ({key.replace('_', ' ')})", True)
        target = obs.original[i, :3] - obs.modified[i, :3] if i == 0 else np.zeros(3)
        for a in range(3):
            system.add([4 * i + a], [1.0], target[a] - slack_m, target[a] + slack_m, group)
    if "positions" not in changes:
        group = RowGroup("positions_unchanged", None, "positions stay (no geometric constraint)", True)
        idx = np.flatnonzero(lin.movable)
        back = (obs.original[idx, :3] - obs.modified[idx, :3]).ravel()
        system.add_rows(pos_cols(idx).reshape(-1, 1), 1.0, back, back, group)
    if "speeds" not in changes:
        v0, v1 = obs.original[:, 3], obs.modified[:, 3]
        allowed = 0.9 * np.maximum(obs.config.speed_tolerance_mps, obs.config.speed_tolerance_fraction * v0)
        group = RowGroup("speeds_unchanged", None, "speeds stay (no speed constraint)", True)
        system.add_rows((4 * np.arange(n) + 3)[:, None], 1.0, v0 - allowed - v1, v0 + allowed - v1, group)


def build_system(
    ctx: AgentContext,
    obs: Observation,
    verdict: Verdict,
    cfg: CertifyConfig,
    *,
    exact_only: bool = False,
    memory: dict[Any, Any] | None = None,
    radius_m: float | None = None,
) -> LinearSystem:
    """Every check of ``verdict`` at the path ``obs.modified`` as rows on the step (see the module).

    With ``exact_only`` only the rows that state their check exactly are kept (for proving conflicts).
    ``memory`` carries the waypoints chosen for a condition from one step to the next; ``radius_m`` is
    the step's trust region (``cfg.trust_m`` when None).
    """
    n = len(obs.modified)
    movable = np.ones(n, dtype=bool)
    if obs.config.fixed_start and not moves_start(obs.constraints):
        movable[0] = False
    if ctx.engine.goal == "fixed" and not moves_goal(obs.constraints):  # a stop / extend places it
        movable[-1] = False
    changes = {CHECKS[rec.type].changes for rec in obs.constraints}
    normals = obs.scene.query(obs.modified[:, :3]).normals if len(obs.scene) else np.zeros((n, 0, 3))
    lin = Linearization(
        ctx,
        obs,
        verdict,
        cfg,
        normals,
        movable,
        "positions" in changes,
        {} if memory is None else memory,
        cfg.trust_m if radius_m is None else radius_m,
    )
    system = LinearSystem(n)
    for i, rec in enumerate(obs.constraints):
        LINEARIZERS[rec.type](rec, i, lin, system)
    if not exact_only:
        _safety_rows(lin, system)
        _turn_rows(lin, system)
        _outside_rows(lin, system)
    # a proof may not lean on pinning the start harder than the observer does: it allows a move of
    # position_tolerance_m, and the box of that half-width holds every such move
    _fixed_rows(lin, system, obs.config.position_tolerance_m if exact_only else 0.0)
    if exact_only:
        keep = [r for r, g in enumerate(system.groups) if g.exact]
        return subset(system, keep)
    return system
