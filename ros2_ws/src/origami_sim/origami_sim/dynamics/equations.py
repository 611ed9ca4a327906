"""Equations of motion of the closed-loop system and the drift-free projection.

State ``y = [q, v, W]`` (see :mod:`origami_sim.dynamics.system`). :func:`state_derivative`
returns ``y_dot = [q_dot(q, v), v_dot, hinge power]`` where ``v_dot`` is the tree's ABA
acceleration corrected by the closure impulse-free constraint force:

    v_dot = v_dot_tree + M^-1 G^T lambda,   (G M^-1 G^T) lambda = gamma - G v_dot_tree,
    gamma = -G_dot v - 2 alpha nu - beta^2 phi     (Baumgarte; alpha = beta = 0: exact rows)

``M^-1 G^T`` comes from extra ABA force passes on the same articulated inertias. The closure
rows may be redundant (the 1-DOF spherical vertex has 2 independent rows out of 5), so
``G M^-1 G^T`` is inverted on its range (eigenvalues above ``RANK_TOL`` times the largest).

:func:`project` is the drift-free method: after each step the configuration is moved onto
``phi = 0`` by mass-weighted Gauss-Newton steps (``dv = -M^-1 G^T (G M^-1 G^T)^+ phi``, applied
as a small root twist and joint increments) and the velocity onto ``G v = 0`` by the
mass-weighted (momentum-conserving) projection ``v -= M^-1 G^T (G M^-1 G^T)^+ G v``.
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.aba import aba_solve, articulated_inertias, bias_forces
from origami_sim.dynamics.closure import (
    closure_bias,
    closure_jacobian,
    closure_residual,
    cut_transforms,
)
from origami_sim.dynamics.forces import field_forces, hinge_loads
from origami_sim.dynamics.kinematics import (
    body_jacobians,
    configuration_rate,
    forward_kinematics,
    velocity_pass,
)
from origami_sim.dynamics.linalg import dot, mm, mv, mv_to
from origami_sim.dynamics.spatial import mrp_to_rot, rot_about, rot_to_mrp
from origami_sim.dynamics.system import System

RANK_TOL = 1e-10
"""Relative eigenvalue threshold of ``G M^-1 G^T`` below which a closure direction is redundant."""


@njit(cache=True)
def pinv_psd(K: np.ndarray) -> np.ndarray:
    """Pseudo-inverse of a symmetric positive semi-definite matrix (range-space inverse)."""
    w, V = np.linalg.eigh(K)
    cutoff = RANK_TOL * max(w.max(), 1e-300)
    winv = np.zeros_like(w)
    for k in range(w.shape[0]):
        if w[k] > cutoff:
            winv[k] = 1.0 / w[k]
    return mm(V * winv, V.T)


@njit(cache=True)
def inverse_mass_times(
    sys: System,
    Xup: np.ndarray,
    S: np.ndarray,
    IA: np.ndarray,
    Ia: np.ndarray,
    U: np.ndarray,
    Dinv: np.ndarray,
    G: np.ndarray,
) -> np.ndarray:
    """``M^-1 G^T`` (nv x rows) by one ABA force sweep with zero velocity."""
    zero = np.zeros((sys.parent.shape[0], 6))
    return aba_solve(sys, Xup, S, IA, Ia, U, Dinv, zero, zero, G.T.copy())[0]


@njit(cache=True)
def state_derivative(sys: System, y: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """``y_dot`` for the state ``y``; Baumgarte gains ``alpha``, ``beta`` in 1/s (0, 0: none)."""
    nv = (y.shape[0] - 1) // 2
    q = y[:nv]
    v = y[nv : 2 * nv]
    R, p, Xup, S = forward_kinematics(sys, q)
    vb, c = velocity_pass(sys, q, v, Xup, S)
    tau, f_cut, _, _, _, power, _ = hinge_loads(sys, q, v, R, p, vb)
    f_field, _ = field_forces(sys, R, p)
    pA = bias_forces(sys, vb, f_cut + f_field)
    IA, Ia, U, Dinv = articulated_inertias(sys, Xup, S)
    vd = aba_solve(sys, Xup, S, IA, Ia, U, Dinv, pA, c, tau.reshape(tau.shape[0], 1))[0][:, 0]
    if sys.cut_bodies[0] >= 0:
        nb = sys.parent.shape[0]
        Xa, Xb = cut_transforms(sys, R, p)
        J = body_jacobians(sys, Xup, S)
        G = closure_jacobian(sys, Xa, Xb, J)
        # body accelerations with v_dot = 0: velocity products only
        a0 = np.zeros((nb, 6))
        for i in range(1, nb):
            mv_to(Xup[i], a0[sys.parent[i]], a0[i])
            np.add(a0[i], c[i], a0[i])
        gamma = -closure_bias(sys, Xa, Xb, vb, a0)
        if alpha != 0.0 or beta != 0.0:
            gamma -= 2.0 * alpha * mv(G, v) + beta * beta * closure_residual(sys, R, p)
        MiG = inverse_mass_times(sys, Xup, S, IA, Ia, U, Dinv, G)
        lam = mv(pinv_psd(mm(G, MiG)), gamma - mv(G, vd))
        vd = vd + mv(MiG, lam)
    dy = np.zeros_like(y)
    dy[:nv] = configuration_rate(sys, q, v)
    dy[nv : 2 * nv] = vd
    dy[2 * nv] = power
    return dy


@njit(cache=True)
def apply_increment(q: np.ndarray, dv: np.ndarray) -> np.ndarray:
    """``q`` moved by a small velocity-space increment ``dv`` (root twist in body coords, joints)."""
    qn = q.copy()
    R0 = mrp_to_rot(q[0:3])
    w = dv[0:3]
    n = np.sqrt(dot(w, w))
    if n > 0.0:
        qn[0:3] = rot_to_mrp(mm(R0, rot_about(w / n, n)))
    qn[3:6] = q[3:6] + mv(R0, dv[3:6])
    qn[6:] = q[6:] + dv[6:]
    return qn


@njit(cache=True)
def _closure_operators(
    sys: System, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(phi, G, M^-1 G^T, (G M^-1 G^T)^+)`` at configuration ``q``."""
    R, p, Xup, S = forward_kinematics(sys, q)
    IA, Ia, U, Dinv = articulated_inertias(sys, Xup, S)
    Xa, Xb = cut_transforms(sys, R, p)
    G = closure_jacobian(sys, Xa, Xb, body_jacobians(sys, Xup, S))
    MiG = inverse_mass_times(sys, Xup, S, IA, Ia, U, Dinv, G)
    return closure_residual(sys, R, p), G, MiG, pinv_psd(mm(G, MiG))


@njit(cache=True)
def project(sys: System, y: np.ndarray, tol: float, max_iter: int) -> tuple[np.ndarray, bool]:
    """Project ``y`` onto the position and velocity closure manifolds (no-op for a tree).

    ``tol`` bounds the dimensionless residual ``max|phi|`` (rad, or m per m of fold length).
    Returns the projected state and whether the position iteration converged.
    """
    if sys.cut_bodies[0] < 0:
        return y.copy(), True
    nv = (y.shape[0] - 1) // 2
    q = y[:nv].copy()
    ok = False
    for _ in range(max_iter + 1):
        phi, G, MiG, Kp = _closure_operators(sys, q)
        if np.max(np.abs(phi)) <= tol:
            ok = True
            break
        q = apply_increment(q, -mv(MiG, mv(Kp, phi)))
    out = y.copy()
    out[:nv] = q
    v = y[nv : 2 * nv]
    out[nv : 2 * nv] = v - mv(MiG, mv(Kp, mv(G, v)))
    return out, ok
