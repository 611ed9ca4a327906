"""Reference dynamics: composite-rigid-body mass matrix, RNEA bias, and a dense KKT solve.

An independent formulation of the same equations of motion as the articulated-body path
(:mod:`origami_sim.dynamics.aba`): ``M(q)`` by the composite-rigid-body algorithm,
``C(q, v) - J^T f_ext`` by recursive Newton-Euler with zero acceleration, and for a closed loop
the KKT system ``[[M, G^T], [G, 0]] [v_dot, -lambda] = [tau - C, gamma]`` solved densely (least
squares, so redundant closure rows are allowed). Used by the tests, never in the step loop.
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.linalg import congruence, mm, mv, tmm, tmv
from origami_sim.dynamics.spatial import crf
from origami_sim.dynamics.system import System


@njit(cache=True)
def mass_matrix(sys: System, Xup: np.ndarray, S: np.ndarray) -> np.ndarray:
    """Joint-space mass matrix ``M`` (nv x nv) by the composite-rigid-body algorithm."""
    nb = sys.parent.shape[0]
    nv = sys.dof_start[nb - 1] + sys.dof_count[nb - 1]
    Ic = sys.inertia.copy()
    for i in range(nb - 1, 0, -1):
        Ic[sys.parent[i]] += congruence(Xup[i], Ic[i])
    M = np.zeros((nv, nv))
    for i in range(nb):
        ni = sys.dof_count[i]
        si = sys.dof_start[i]
        F = mm(Ic[i], S[i, :, :ni])
        M[si : si + ni, si : si + ni] = tmm(S[i, :, :ni], F)
        j = i
        while sys.parent[j] >= 0:
            F = tmm(Xup[j], F)
            j = sys.parent[j]
            nj = sys.dof_count[j]
            sj = sys.dof_start[j]
            blk = tmm(F, S[j, :, :nj])
            M[si : si + ni, sj : sj + nj] = blk
            M[sj : sj + nj, si : si + ni] = blk.T
    return M


@njit(cache=True)
def rnea_bias(
    sys: System, Xup: np.ndarray, S: np.ndarray, vb: np.ndarray, c: np.ndarray, f_ext: np.ndarray
) -> np.ndarray:
    """Generalized bias ``C(q, v) - J^T f_ext`` (N·m, N) by Newton-Euler with ``v_dot = 0``."""
    nb = sys.parent.shape[0]
    nv = sys.dof_start[nb - 1] + sys.dof_count[nb - 1]
    a = np.zeros((nb, 6))
    f = np.zeros((nb, 6))
    for i in range(nb):
        if i > 0:
            a[i] = mv(Xup[i], a[sys.parent[i]]) + c[i]
        Iv = mv(sys.inertia[i], vb[i])
        f[i] = mv(sys.inertia[i], a[i]) + mv(crf(vb[i]), Iv) - f_ext[i]
    C = np.zeros(nv)
    for i in range(nb - 1, -1, -1):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        C[s : s + n] = tmv(S[i, :, :n], f[i])
        if i > 0:
            f[sys.parent[i]] += tmv(Xup[i], f[i])
    return C


def kkt_accelerations(
    M: np.ndarray, C: np.ndarray, tau: np.ndarray, G: np.ndarray | None, gamma: np.ndarray | None
) -> np.ndarray:
    """``v_dot`` from ``M v_dot = tau - C + G^T lambda`` with ``G v_dot = gamma`` (dense, lstsq)."""
    if G is None or G.shape[0] == 0:
        return np.linalg.solve(M, tau - C)
    nv, m = M.shape[0], G.shape[0]
    K = np.zeros((nv + m, nv + m))
    K[:nv, :nv] = M
    K[:nv, nv:] = G.T
    K[nv:, :nv] = G
    rhs = np.concatenate([tau - C, gamma])
    sol = np.linalg.lstsq(K, rhs, rcond=1e-13)[0]
    return sol[:nv]
