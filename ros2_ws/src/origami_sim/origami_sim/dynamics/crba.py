"""Reference dynamics: composite-rigid-body mass matrix, RNEA bias, and a dense KKT solve.

An independent formulation of the same equations of motion as the articulated-body path
(:mod:`origami_sim.dynamics.aba`): ``M(q)`` by the composite-rigid-body algorithm,
``C(q, v) - J^T f_ext`` by recursive Newton-Euler with zero acceleration, and for a closed loop
the KKT system ``[[M, G^T], [G, 0]] [v_dot, -lambda] = [tau - C, gamma]`` solved densely (least
squares, so redundant closure rows are allowed). Used by the tests, never in the step loop:
plain numpy, so it shares no compiled kernel with the path it checks.
"""

import numpy as np

from origami_sim.dynamics.system import System


def _crf(v: np.ndarray) -> np.ndarray:
    """Spatial force cross-product matrix ``[v×*]`` (6x6)."""
    w, lin = v[:3], v[3:]

    def sk(x: np.ndarray) -> np.ndarray:
        return np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])

    m = np.zeros((6, 6))
    m[:3, :3] = sk(w)
    m[:3, 3:] = sk(lin)
    m[3:, 3:] = sk(w)
    return m


def mass_matrix(sys: System, Xup: np.ndarray, S: np.ndarray) -> np.ndarray:
    """Joint-space mass matrix ``M`` (nv x nv) by the composite-rigid-body algorithm."""
    nb = sys.parent.shape[0]
    nv = sys.dof_start[nb - 1] + sys.dof_count[nb - 1]
    Ic = sys.inertia.copy()
    for i in range(nb - 1, 0, -1):
        Ic[sys.parent[i]] += Xup[i].T @ Ic[i] @ Xup[i]
    M = np.zeros((nv, nv))
    for i in range(nb):
        ni = sys.dof_count[i]
        si = sys.dof_start[i]
        F = Ic[i] @ S[i, :, :ni]
        M[si : si + ni, si : si + ni] = S[i, :, :ni].T @ F
        j = i
        while sys.parent[j] >= 0:
            F = Xup[j].T @ F
            j = sys.parent[j]
            nj = sys.dof_count[j]
            sj = sys.dof_start[j]
            blk = F.T @ S[j, :, :nj]
            M[si : si + ni, sj : sj + nj] = blk
            M[sj : sj + nj, si : si + ni] = blk.T
    return M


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
            a[i] = Xup[i] @ a[sys.parent[i]] + c[i]
        Iv = sys.inertia[i] @ vb[i]
        f[i] = sys.inertia[i] @ a[i] + _crf(vb[i]) @ Iv - f_ext[i]
    C = np.zeros(nv)
    for i in range(nb - 1, -1, -1):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        C[s : s + n] = S[i, :, :n].T @ f[i]
        if i > 0:
            f[sys.parent[i]] += Xup[i].T @ f[i]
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
