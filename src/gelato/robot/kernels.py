"""The compiled inner step of the path inverse kinematics (numba): task errors and one clamped LM step.

Pinocchio computes the TCP placement and Jacobian; everything after it in one iteration — the error
vector, the damped least-squares step with its null-space limit avoidance, the clamping to the joint
box and the trust region — runs here, so one iteration costs a few microseconds. The formulas are
those of :mod:`gelato.robot.ik`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["lm_iteration", "rotation_log"]


@njit(cache=True)
def rotation_log(R: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """Rotation vector ``(3,)`` of a rotation matrix ``(3, 3)`` (``R = exp([r]×)``), radians."""
    cos_angle = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    cos_angle = min(1.0, max(-1.0, cos_angle))
    angle = np.arccos(cos_angle)
    vee = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-8:
        return 0.5 * vee
    if angle < np.pi - 1e-4:
        return vee * (angle / (2.0 * np.sin(angle)))
    # near a half turn: the axis from the symmetric part, its sign from the antisymmetric one
    B = 0.5 * (R + np.eye(3))
    k = 0
    for i in range(1, 3):
        if B[i, i] > B[k, k]:
            k = i
    axis = B[:, k] / np.sqrt(max(B[k, k], 1e-12))
    axis /= np.linalg.norm(axis)
    if axis[0] * vee[0] + axis[1] * vee[1] + axis[2] * vee[2] < 0.0:
        axis = -axis
    return axis * angle


@njit(cache=True)
def _cholesky_solve(H: np.ndarray, b: np.ndarray) -> None:  # pragma: no cover - compiled
    """Solve ``H x = b`` in place (``x`` into ``b``) for a symmetric positive-definite ``H`` (overwritten)."""
    n = H.shape[0]
    for j in range(n):
        d = H[j, j]
        for k in range(j):
            d -= H[j, k] * H[j, k]
        d = np.sqrt(max(d, 1e-300))
        H[j, j] = d
        for i in range(j + 1, n):
            acc = H[i, j]
            for k in range(j):
                acc -= H[i, k] * H[j, k]
            H[i, j] = acc / d
    for i in range(n):
        acc = b[i]
        for k in range(i):
            acc -= H[i, k] * b[k]
        b[i] = acc / H[i, i]
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for k in range(i + 1, n):
            acc -= H[k, i] * b[k]
        b[i] = acc / H[i, i]


@njit(cache=True)
def lm_iteration(
    J: np.ndarray,
    p: np.ndarray,
    R: np.ndarray,
    p_goal: np.ndarray,
    R_goal: np.ndarray,
    use_R_goal: bool,
    q: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    mid: np.ndarray,
    inv_half_sq: np.ndarray,
    w_rot: float,
    damping: float,
    gain: float,
    max_step: float,
    extra_null: np.ndarray,
    q_out: np.ndarray,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Errors at ``q`` and the next configuration (written to ``q_out``).

    Args:
        J: ``(6, dof)`` TCP Jacobian in the base frame (linear rows, then angular rows).
        p, R: the TCP's position ``(3,)`` and rotation ``(3, 3)`` at ``q``, base frame.
        p_goal, R_goal: the goal; ``R_goal`` is used only when ``use_R_goal`` (else the TCP z axis is
            brought onto the base's −z and the yaw is free).
        q, lower, upper: ``(dof,)`` the configuration and the box it must stay in, radians.
        mid, inv_half_sq: ``(dof,)`` middle of each range and ``1 / half-width²``.
        w_rot, damping, gain, max_step: ``w_R``, ``λ_min``, ``k`` and the trust region (radians).
        extra_null: ``(dof,)`` a further joint motion wanted in the task's null space (the arm's
            collision avoidance; zeros for none), radians.

    Returns:
        ``(position error m, orientation error rad, cost ‖e‖²)`` at ``q``.
    """
    dof = q.shape[0]
    e_p = p_goal - p
    if use_R_goal:
        D = np.empty((3, 3))  # R_goal Rᵀ, the rotation still to go (base frame)
        for a in range(3):
            for b in range(3):
                D[a, b] = R_goal[a, 0] * R[b, 0] + R_goal[a, 1] * R[b, 1] + R_goal[a, 2] * R[b, 2]
        r = rotation_log(D)
        angle = np.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
        m = 6
        A = np.empty((m, dof))
        e = np.empty(m)
        A[3:, :] = w_rot * J[3:, :]
        e[3:] = w_rot * r
    else:
        c = np.array([-R[1, 2], R[0, 2], 0.0])  # z × (0, 0, −1), z = the TCP's third axis
        s = np.sqrt(c[0] * c[0] + c[1] * c[1])
        angle = np.arctan2(s, -R[2, 2])
        r = c * (angle / s) if s > 1e-12 else np.array([R[0, 0], R[1, 0], R[2, 0]]) * angle
        m = 5
        A = np.empty((m, dof))
        e = np.empty(m)
        for k in range(2):
            e[3 + k] = w_rot * (R[0, k] * r[0] + R[1, k] * r[1] + R[2, k] * r[2])
            for j in range(dof):
                A[3 + k, j] = w_rot * (R[0, k] * J[3, j] + R[1, k] * J[4, j] + R[2, k] * J[5, j])
    A[:3, :] = J[:3, :]
    e[:3] = e_p
    cost = 0.0
    for i in range(m):
        cost += e[i] * e[i]
    err_p = np.sqrt(e_p[0] * e_p[0] + e_p[1] * e_p[1] + e_p[2] * e_p[2])

    lam = cost + damping
    null = np.empty(dof)
    for j in range(dof):
        null[j] = -gain * (q[j] - mid[j]) * inv_half_sq[j] + extra_null[j]
    free = np.ones(dof, dtype=np.bool_)
    fixed = np.zeros(dof)
    dq = np.zeros(dof)
    H = np.empty((dof, dof))
    rhs = np.empty(dof)
    e_eff = np.empty(m)
    for _ in range(dof):
        # e' = e − A·fixed (the error left for the free joints)
        for i in range(m):
            acc = e[i]
            for j in range(dof):
                acc -= A[i, j] * fixed[j]
            e_eff[i] = acc
        # H = AᵀA + λI and rhs = Aᵀe' − AᵀA·n over the free joints (fixed rows/columns are identity)
        for a in range(dof):
            for b in range(a, dof):
                if free[a] and free[b]:
                    acc = 0.0
                    for i in range(m):
                        acc += A[i, a] * A[i, b]
                    H[a, b] = acc
                    H[b, a] = acc
                else:
                    H[a, b] = 0.0
                    H[b, a] = 0.0
        for a in range(dof):
            if free[a]:
                acc = 0.0
                for i in range(m):
                    acc += A[i, a] * e_eff[i]
                for b in range(dof):
                    if free[b]:
                        acc -= H[a, b] * null[b]
                rhs[a] = acc
                H[a, a] += lam
            else:
                rhs[a] = 0.0
                H[a, a] = 1.0
        # dq_free = H⁻¹ (Aᵀe' − AᵀA n) + n, i.e. H⁻¹Aᵀe' + (I − H⁻¹AᵀA) n; H is SPD: Cholesky
        _cholesky_solve(H, rhs)
        violated = False
        for j in range(dof):
            if free[j]:
                dq[j] = rhs[j] + null[j]
                qj = q[j] + dq[j]
                if qj < lower[j] or qj > upper[j]:
                    fixed[j] = min(upper[j], max(lower[j], qj)) - q[j]
                    free[j] = False
                    violated = True
            else:
                dq[j] = fixed[j]
        if not violated:
            break
        for j in range(dof):
            if not free[j]:
                dq[j] = fixed[j]
    step = np.abs(dq).max()
    if step > max_step:
        dq *= max_step / step
    for j in range(dof):
        q_out[j] = min(upper[j], max(lower[j], q[j] + dq[j]))
    return err_p, angle, cost
