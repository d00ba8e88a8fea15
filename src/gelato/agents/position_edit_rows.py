"""The certified stage's rows for the position edits (issue #21; :mod:`gelato.agents.linear`).

A step ``delta`` moves waypoint ``i`` by ``delta_i`` (metres). The rows, per type:

==============  =====================================================================================
bound           ``n . (p_i + delta_i) <= c`` at every waypoint near the plane (**exact**: the check,
                segments included, as a half-space is convex; with the fixed start's rows they prove a
                bound the start breaks); ``bound_change`` when judged: every waypoint within a box of
                ``0.9 bound_change_m / sqrt 3`` of the reference projected onto the bounds
not_over        over (or near) the widened footprint, ``d . delta_i >= margin + buffer - gap_i`` along the
                footprint's support direction ``d`` nearest the side the stretch clears to (the gap is a
                maximum of such linear terms, so the row is sufficient); a segment sample over it splits
                its row between the segment's ends (weights ``1 - t``, ``t``)
extend / stop   the goal within a box of ``0.9 tol / sqrt 3`` of the asked goal (the extension's tip,
                the cut); the rest is kept by the objective, which measures change from the reference
                (already extended / cut)
smooth_corners  where the result still turns by more than 90 % of the angle in the judged zone, the
                chord bend ``b = p_{i-k} - 2 p_i + p_{i+k}`` (``|b| = 2 l sin(theta / 2)``) is capped
                along ``b / |b|`` at the bend of 90 % of the angle
pattern         none: the reference carries the pattern and the objective keeps to it
==============  =====================================================================================

Only the bound's half-space rows are exact; the others are local (never a proof).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from gelato.agents.linear_system import LinearSystem, RowGroup, pos_cols
from gelato.engine import position_edits as pe
from gelato.engine import where

if TYPE_CHECKING:
    from gelato.agents.linearizers import Linearization

__all__ = ["POSITION_LINEARIZERS"]

_INF = np.inf


def _group(index: int, lin: Linearization, text: str, exact: bool) -> RowGroup:
    rec = lin.obs.constraints[index]
    words = getattr(rec, "text", None) or rec.type
    return RowGroup(f"constraint {index}", index, f"constraint {index} ({words}): {text}", exact)


def _judged(lin: Linearization, index: int, kind: str) -> bool:
    check = lin.check(index, kind)
    return check is not None and not check.detail.startswith("not judged")


def linearize_bound(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    p = obs.modified[:, :3]
    reach = 2.0 * lin.step_m + cfg.activation_m
    # a little inside the plane, so that the solver's tolerance does not leave a waypoint outside; well
    # inside the least change's box (bound_change_m), which the exact row must not contradict
    buffer = min(cfg.buffer_m, 0.1 * obs.config.bound_change_m)
    for h in pe.bound_halfspaces(c, obs.scene.axes):
        excess = h.excess(p)
        idx = np.flatnonzero(excess > -reach)
        system.add_rows(
            pos_cols(idx),
            np.tile(h.normal, (len(idx), 1)),
            -_INF,
            -excess[idx] - buffer,
            _group(index, lin, f"every waypoint where {h.words}", True),
        )
    if not _judged(lin, index, "bound_change"):
        return
    spaces = [h for o in obs.constraints if o.type == "bound" for h in pe.bound_halfspaces(o, obs.scene.axes)]
    target = pe.project_halfspaces(obs.original[:, :3], spaces, np.ones(len(p), dtype=bool))
    keep = 0.9 * obs.config.bound_change_m / np.sqrt(3.0)
    idx = np.flatnonzero(lin.movable)
    back = (target[idx] - p[idx]).ravel()
    system.add_rows(
        pos_cols(idx).reshape(-1, 1),
        1.0,
        back - keep,
        back + keep,
        _group(index, lin, "the least change: the rest of the path stays", False),
    )


def linearize_not_over(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    fp = pe.footprint(obs.scene.object(c.target).primitive, obs.scene.axes.up)
    if fp.everywhere:
        return
    p = obs.modified[:, :3]
    want = obs.config.margin_m + cfg.buffer_m
    reach = want + 2.0 * lin.step_m + cfg.activation_m
    near = pe.over_footprint(p, fp, reach, obs.config.segment_spacing_m)
    group = _group(index, lin, f"nothing over the footprint of {c.target!r}", False)
    spacing = obs.config.segment_spacing_m
    for run in pe._index_runs(near):
        e, plus, minus = pe.lateral_need(p, run, fp, want, spacing)
        side = lin.memory.setdefault((index, "side", int(run[0])), 1.0 if plus.max() <= minus.max() else -1.0)
        toward = int(np.argmax(fp.dirs @ (side * e)))  # the footprint's edge on the side it clears to
        lo_i, hi_i = max(int(run[0]) - 1, 0), min(int(run[-1]) + 1, len(p) - 1)
        idx = np.arange(lo_i, hi_i + 1)
        idx = idx[lin.movable[idx]]
        samples, segment, frac = pe._segment_samples(p[lo_i : hi_i + 1], spacing)
        points = np.vstack([p[idx], samples])
        rel = points @ fp.dirs.T - fp.support  # (K, D): the gap is the largest
        # over the footprint: off it towards the chosen side; beside it: not back in, along the edge it
        # is nearest (both sufficient: the gap is at least any one of these linear terms)
        k = np.where(rel.max(axis=1) < want, toward, rel.argmax(axis=1))
        d = fp.dirs[k]
        need = want - rel[np.arange(len(points)), k]
        close = rel.max(axis=1) < reach
        m = len(idx)
        keep = np.flatnonzero(close[:m])
        system.add_rows(pos_cols(idx[keep]), d[keep], need[keep], _INF, group)
        if not len(samples):
            continue
        s_keep = np.flatnonzero(close[m:])
        a, b = lo_i + segment[s_keep], lo_i + segment[s_keep] + 1
        t = frac[s_keep]
        w_a = ((1.0 - t) * lin.movable[a])[:, None]
        w_b = (t * lin.movable[b])[:, None]
        ok = (w_a[:, 0] > 0.0) | (w_b[:, 0] > 0.0)
        ds = d[m:][s_keep]
        cols = np.concatenate([pos_cols(a), pos_cols(b)], axis=1)[ok]
        vals = np.concatenate([w_a * ds, w_b * ds], axis=1)[ok]
        system.add_rows(cols, vals, need[m:][s_keep][ok], _INF, group)
    _not_over_change_rows(c, index, lin, system)


def _not_over_change_rows(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    """When the least change is judged: the waypoints far from every footprint stay (a box of 0.9 the
    tolerance), and none moves farther than allowed (a box inside that ball)."""
    from gelato.agents.position_edit_checks import not_over_scope

    obs = lin.obs
    if not _judged(lin, index, "not_over_change"):
        return
    _, allowed, far, _ = not_over_scope(c, obs)
    p, p0 = obs.modified[:, :3], obs.original[:, :3]
    back = p0 - p
    stay = np.flatnonzero(far & lin.movable)
    keep = 0.9 * obs.config.position_tolerance_m / np.sqrt(3.0)
    system.add_rows(
        pos_cols(stay).reshape(-1, 1), 1.0, (back[stay] - keep).ravel(), (back[stay] + keep).ravel(),
        _group(index, lin, "far from the footprint the path stays", False),
    )  # fmt: skip
    box = 0.9 * allowed / np.sqrt(3.0)
    rest = np.flatnonzero(~far & lin.movable)
    system.add_rows(
        pos_cols(rest).reshape(-1, 1), 1.0, (back[rest] - box).ravel(), (back[rest] + box).ravel(),
        _group(index, lin, "no waypoint moves more than the least shift needs", False),
    )  # fmt: skip


def _goal_rows(
    index: int, lin: Linearization, system: LinearSystem, asked: Any, tol: float, words: str
) -> None:
    n = len(lin.obs.modified)
    if not lin.movable[n - 1]:
        return
    keep = 0.9 * tol / np.sqrt(3.0)
    back = np.asarray(asked, dtype=np.float64) - lin.obs.modified[n - 1, :3]
    system.add_rows(
        pos_cols(n - 1).reshape(-1, 1), 1.0, back - keep, back + keep, _group(index, lin, words, False)
    )


def linearize_extend(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    from gelato.agents.position_edit_checks import _view

    obs = lin.obs
    if float(c.intensity) <= 0.0:
        return
    view = _view(obs)
    before = view.before(index)
    if view.isolated(index, obs.modified) is not obs.modified:
        return  # a later shape edit moved the goal's neighbourhood: the objective keeps the reference
    amount = pe.extend_amount(c, pe.EditDefaults.of(obs.config))
    u = pe.extend_direction(c, before[:, :3], obs.scene.axes)
    if u is None:
        return
    tol = obs.config.amount_tolerance(amount)
    _goal_rows(
        index, lin, system, before[-1, :3] + amount * u, tol, f"the goal {amount:g} m past the original's"
    )


def linearize_stop(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    from gelato.agents.position_edit_checks import _view

    obs = lin.obs
    if float(c.intensity) <= 0.0:
        return
    view = _view(obs)
    if view.isolated(index, obs.modified) is not obs.modified:
        return
    before = view.before(index)
    cut = pe.stop_cut(
        before, obs.scene, c.target, pe.stop_within(c, pe.EditDefaults.of(obs.config), before, obs.scene)
    )
    if cut is None:
        return
    _goal_rows(
        index, lin, system, cut[2], obs.config.stop_tolerance_m, f"the goal where it comes near {c.target!r}"
    )


def linearize_smooth_corners(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    from gelato.agents.position_edit_checks import _view

    obs = lin.obs
    if float(c.intensity) <= 0.0:
        return
    view = _view(obs)
    p0 = view.before(index)[:, :3]
    angle = np.radians(pe.smooth_angle(c))
    zone = where.turning(p0, pe.smooth_angle(c))
    if not zone.any():
        return
    p = obs.modified[:, :3]
    n = len(p)
    k = pe._window_count(p)
    turns = where.course_turns(p)
    group = _group(index, lin, f"no turn over {np.degrees(angle):g} deg at the corners", False)
    for i in (int(j) for j in np.flatnonzero(zone & (turns > 0.9 * angle))):
        a, b = max(i - k, 0), min(i + k, n - 1)
        if a == i or b == i:
            continue
        bend = p[a] - 2.0 * p[i] + p[b]
        size = float(np.linalg.norm(bend))
        if size < 1e-9:
            continue
        u = bend / size
        mean = 0.5 * (np.linalg.norm(p[i] - p[a]) + np.linalg.norm(p[b] - p[i]))
        cap = 2.0 * mean * np.sin(0.45 * angle)
        cols = np.concatenate([pos_cols(a), pos_cols(i), pos_cols(b)])
        vals = np.concatenate([u * lin.movable[a], -2.0 * u * lin.movable[i], u * lin.movable[b]])
        system.add(cols, vals, -_INF, cap - size, group)


def linearize_pattern(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    """No rows: the reference carries the pattern, the objective keeps the path near it."""


#: constraint type -> its rows (registered in :data:`gelato.agents.linearizers.LINEARIZERS`).
POSITION_LINEARIZERS = {
    "extend": linearize_extend,
    "stop": linearize_stop,
    "smooth_corners": linearize_smooth_corners,
    "pattern": linearize_pattern,
    "bound": linearize_bound,
    "not_over": linearize_not_over,
}
