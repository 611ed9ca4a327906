"""Equations of motion of the closed-loop system and the drift-free projection.

State ``y = [q, v, W]`` (see :mod:`origami_sim.dynamics.system`). :func:`derivative_into`
writes ``y_dot = [q_dot(q, v), v_dot, hinge power]`` where ``v_dot`` is the tree's ABA
acceleration corrected by the closure constraint force:

    v_dot = v_dot_tree + M^-1 G^T lambda,   (G M^-1 G^T) lambda = gamma - G v_dot_tree,
    gamma = -G_dot v - 2 alpha nu - beta^2 phi     (Baumgarte; alpha = beta = 0: exact rows)

``M^-1 G^T`` comes from the same ABA force sweep as ``v_dot_tree`` (extra columns, zero bias).
The closure rows may be redundant (the 1-DOF spherical vertex has 2 independent rows out of
5), so ``K = G M^-1 G^T`` is factored by Cholesky with symmetric pivoting, stopping at pivots
below ``RANK_TOL`` times the largest: the redundant rows get zero multipliers (for a consistent
right-hand side the constraint force ``M^-1 G^T lambda`` is the same as with ``K``'s
pseudo-inverse, since ``K``'s null space is ``G^T``'s).

:func:`project_into` is the drift-free method: after each step the configuration is moved onto
``phi = 0`` by mass-weighted Gauss-Newton steps (``dv = -M^-1 G^T K^+ phi``, applied as a small
root twist and joint increments) and the velocity onto ``G v = 0`` by the mass-weighted
(momentum-conserving) projection ``v -= M^-1 G^T K^+ G v``.

Both kernels work in a :class:`~origami_sim.dynamics.workspace.Workspace` and allocate
nothing; :func:`state_derivative` and :func:`project` are plain-Python conveniences.
"""

import numpy as np

from origami_sim.dynamics.aba import aba_sweep_into, articulated_inertias_into, bias_forces_into
from origami_sim.dynamics.closure import (
    closure_bias_into,
    closure_jacobian_into,
    cut_pose_into,
    cut_velocity_into,
)
from origami_sim.dynamics.forces import loads_into
from origami_sim.dynamics.kinematics import (
    configuration_rate_into,
    kinematics_into,
    velocities_into,
)
from origami_sim.dynamics.spatial import mrp_to_rot_into, rot_about_into, rot_to_mrp_into
from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import NC, NCOL, Workspace, make_workspace
from origami_sim.numba_cache import inline_kernel, kernel

RANK_TOL = 1e-10
"""Relative pivot threshold of ``G M^-1 G^T`` below which a closure direction is redundant."""
STALLED_TOL_FACTOR = 1e3
"""A projection still above ``tol`` after its last iteration is accepted within this factor of
it. Near the flat state the loop loses rank (the vertex's bifurcation, MODEL.md): the residual
left is second order in the dropped directions, which a Gauss-Newton step cannot reduce, so the
iteration stalls at 1-5 x ``tol`` within about 1e-4 deg of flat (a few tenths of a microsecond
of a deployment crossing it at 1000 deg/s). Far from it Gauss-Newton converges quadratically
and never reaches this."""


@inline_kernel
def _constraint_operators_into(sys: System, ws: Workspace) -> None:
    """``ws.K = G M^-1 G^T`` factored (pivoted Cholesky, ``ws.piv``), from the sweep's columns."""
    nv = ws.G.shape[1]
    K = ws.K
    for r in range(NC):  # K = G (M^-1 G^T)
        for s in range(NC):
            acc = 0.0
            for k in range(nv):
                acc += ws.G[r, k] * ws.vd[k, 1 + s]
            K[r, s] = acc
    for r in range(NC):  # symmetrise (round-off)
        for s in range(r):
            m = 0.5 * (K[r, s] + K[s, r])
            K[r, s] = m
            K[s, r] = m
    piv = ws.piv
    for r in range(NC):
        piv[r] = r
    dmax = 0.0
    rank = NC
    for j in range(NC):
        p = j  # pivot: the largest remaining diagonal of the Schur complement
        for i in range(j + 1, NC):
            if K[i, i] > K[p, p]:
                p = i
        if j == 0:
            dmax = K[p, p]
        if not K[p, p] > RANK_TOL * dmax:
            rank = j
            break
        if p != j:  # symmetric swap of rows and columns j, p
            for k in range(NC):
                t = K[j, k]
                K[j, k] = K[p, k]
                K[p, k] = t
            for k in range(NC):
                t = K[k, j]
                K[k, j] = K[k, p]
                K[k, p] = t
            t2 = piv[j]
            piv[j] = piv[p]
            piv[p] = t2
        d = np.sqrt(K[j, j])
        K[j, j] = d
        for i in range(j + 1, NC):
            K[i, j] /= d
        for k in range(j + 1, NC):  # Schur complement update of the trailing block
            for i in range(k, NC):
                K[i, k] -= K[i, j] * K[k, j]
                K[k, i] = K[i, k]
    piv[NC] = rank


@inline_kernel
def _constraint_solve_into(ws: Workspace, r: np.ndarray, lam: np.ndarray) -> None:
    """``lam = K^+ r`` on the factored rank (redundant rows get 0)."""
    K = ws.K
    piv = ws.piv
    rank = piv[NC]
    b = ws.s6[7]
    for i in range(rank):
        b[i] = r[piv[i]]
    for i in range(rank):  # L y = b
        acc = b[i]
        for k in range(i):
            acc -= K[i, k] * b[k]
        b[i] = acc / K[i, i]
    for i in range(rank - 1, -1, -1):  # L^T x = y
        acc = b[i]
        for k in range(i + 1, rank):
            acc -= K[k, i] * b[k]
        b[i] = acc / K[i, i]
    for i in range(NC):
        lam[i] = 0.0
    for i in range(rank):
        lam[piv[i]] = b[i]


@kernel
def derivative_into(
    sys: System, ws: Workspace, y: np.ndarray, alpha: float, beta: float, dy: np.ndarray
) -> None:
    """``dy[:] = y_dot`` at state ``y``; Baumgarte gains ``alpha``, ``beta`` in 1/s (0, 0: none)."""
    nv = (y.shape[0] - 1) // 2
    q = y[:nv]
    v = y[nv : 2 * nv]
    closed = sys.cut_bodies[0] >= 0
    kinematics_into(sys, ws, q)  # R_i, p_i, Xup_i, S_i
    velocities_into(sys, ws, v)  # v_i, c_i, a0_i
    if closed:
        cut_pose_into(sys, ws)  # FaX_a, FaX_b, phi
        cut_velocity_into(sys, ws)  # nu (unscaled)
    loads_into(sys, ws)  # tau, f_ext, power
    bias_forces_into(sys, ws)  # pA_i = v_i ×* I_i v_i - f_ext_i
    articulated_inertias_into(sys, ws)  # IA_i, U_i, D_i^-1
    for k in range(nv):
        ws.rhs[k, 0] = ws.tau[k]
    if not closed:
        aba_sweep_into(sys, ws, 0, 1)  # v_dot_tree
        for k in range(nv):
            dy[nv + k] = ws.vd[k, 0]
    else:
        closure_jacobian_into(sys, ws)  # G
        for k in range(nv):
            for r in range(NC):
                ws.rhs[k, 1 + r] = ws.G[r, k]
        aba_sweep_into(sys, ws, 0, NCOL)  # v_dot_tree and M^-1 G^T in one sweep
        _constraint_operators_into(sys, ws)  # K = G M^-1 G^T, factored
        closure_bias_into(sys, ws, ws.gamma)  # G_dot v
        g = ws.gamma
        for r in range(NC):  # r = gamma - G v_dot_tree, gamma = -G_dot v - 2 alpha nu - beta^2 phi
            acc = -g[r]
            nu = 0.0
            for k in range(nv):
                acc -= ws.G[r, k] * ws.vd[k, 0]
                nu += ws.G[r, k] * v[k]
            g[r] = acc - 2.0 * alpha * nu - beta * beta * ws.phi[r]
        _constraint_solve_into(ws, g, ws.lam)  # K lambda = r
        for k in range(nv):  # v_dot = v_dot_tree + M^-1 G^T lambda
            acc = ws.vd[k, 0]
            for r in range(NC):
                acc += ws.vd[k, 1 + r] * ws.lam[r]
            dy[nv + k] = acc
    configuration_rate_into(ws, q, v, dy[:nv])
    dy[2 * nv] = ws.energy[0]


@inline_kernel
def closure_operators_into(sys: System, ws: Workspace, q: np.ndarray) -> None:
    """At configuration ``q``: kinematics, ``phi``, ``G``, ``M^-1 G^T`` (``ws.vd[:, 1:]``), ``K``."""
    nv = q.shape[0]
    kinematics_into(sys, ws, q)
    cut_pose_into(sys, ws)
    articulated_inertias_into(sys, ws)
    closure_jacobian_into(sys, ws)
    for k in range(nv):
        for r in range(NC):
            ws.rhs[k, 1 + r] = ws.G[r, k]
    aba_sweep_into(sys, ws, 1, NCOL)
    _constraint_operators_into(sys, ws)


@kernel
def apply_increment_into(ws: Workspace, q: np.ndarray, dv: np.ndarray) -> None:
    """Move ``q`` in place by a small velocity-space increment ``dv`` (root twist in body
    coordinates, then joints): ``R_0 <- R_0 exp([w×])``, ``r <- r + R_0 dv_lin``, ``q_J += dv_J``."""
    R0 = ws.s33[0]
    Rw = ws.s33[1]
    Rn = ws.s33[2]
    axis = ws.s3[0]
    mrp_to_rot_into(q[0:3], R0)
    for a in range(3):
        q[3 + a] += R0[a, 0] * dv[3] + R0[a, 1] * dv[4] + R0[a, 2] * dv[5]
    n = np.sqrt(dv[0] ** 2 + dv[1] ** 2 + dv[2] ** 2)
    if n > 0.0:
        for a in range(3):
            axis[a] = dv[a] / n
        rot_about_into(axis, n, Rw)
        for a in range(3):
            for b in range(3):
                Rn[a, b] = R0[a, 0] * Rw[0, b] + R0[a, 1] * Rw[1, b] + R0[a, 2] * Rw[2, b]
        rot_to_mrp_into(Rn, ws.s6[0], q[0:3])
    for k in range(6, q.shape[0]):
        q[k] += dv[k]


@kernel
def project_into(sys: System, ws: Workspace, y: np.ndarray, tol: float, max_iter: int,
                 operators_current: bool) -> bool:
    """Project ``y`` in place onto the position and velocity closure manifolds (tree: no-op).

    ``tol`` bounds the dimensionless residual ``max|phi|`` (rad, or m per m of fold length).
    Returns whether the position iteration converged within ``max_iter`` Gauss-Newton steps
    (or stalled within :data:`STALLED_TOL_FACTOR` of ``tol``). The velocity is projected with
    the operators of the final configuration. ``operators_current``: ``ws`` already holds the
    closure operators at ``y``'s configuration, because the last :func:`derivative_into` was
    evaluated at this very ``q`` (it computes the same kernels on it: the first iteration
    then skips them with the same result to the bit; Dormand-Prince's last stage is at the
    step's candidate).
    """
    if sys.cut_bodies[0] < 0:
        return True
    nv = (y.shape[0] - 1) // 2
    q = y[:nv]
    v = y[nv : 2 * nv]
    dv = ws.sv[0]
    ok = False
    for iteration in range(max_iter + 1):
        if iteration > 0 or not operators_current:
            closure_operators_into(sys, ws, q)
        worst = 0.0
        for r in range(NC):
            worst = max(worst, abs(ws.phi[r]))
        if worst <= tol:
            ok = True
            break
        if not np.isfinite(worst):
            break
        if iteration == max_iter:  # stalled: accepted only just above tol (a rank drop)
            ok = worst <= STALLED_TOL_FACTOR * tol
            break
        _constraint_solve_into(ws, ws.phi, ws.lam)  # lambda = K^+ phi
        for k in range(nv):  # dv = -M^-1 G^T lambda
            acc = 0.0
            for r in range(NC):
                acc -= ws.vd[k, 1 + r] * ws.lam[r]
            dv[k] = acc
        apply_increment_into(ws, q, dv)
    g = ws.gamma
    for r in range(NC):  # nu = G v
        acc = 0.0
        for k in range(nv):
            acc += ws.G[r, k] * v[k]
        g[r] = acc
    _constraint_solve_into(ws, g, ws.lam)
    for k in range(nv):  # v -= M^-1 G^T K^+ G v
        acc = 0.0
        for r in range(NC):
            acc += ws.vd[k, 1 + r] * ws.lam[r]
        v[k] -= acc
    return ok


# ------------------------------------------------------------- conveniences (plain Python)
def state_derivative(sys: System, y: np.ndarray, alpha: float = 0.0, beta: float = 0.0) -> np.ndarray:
    """``y_dot`` at state ``y`` (allocates a workspace: for analysis and tests)."""
    y = np.ascontiguousarray(y, float)
    dy = np.empty_like(y)
    derivative_into(sys, make_workspace(sys), y, float(alpha), float(beta), dy)
    return dy


def project(sys: System, y: np.ndarray, tol: float, max_iter: int) -> tuple[np.ndarray, bool]:
    """``(projected copy of y, converged)`` (allocates a workspace: for assembly and tests)."""
    out = np.array(y, float)
    ok = project_into(sys, make_workspace(sys), out, float(tol), int(max_iter), False)
    return out, bool(ok)
