"""Articulated-body forward dynamics (Featherstone's ABA) for a free-floating tree.

Split in two so that the articulated inertias, which depend on the configuration only, are
computed once per evaluation and reused for every extra right-hand side ``M^-1 tau`` (the
constraint solve needs one per closure row):

- :func:`articulated_inertias` (pass 2, inertia part) -> ``IA, Ia, U, Dinv``;
- :func:`aba_solve` (passes 2 and 3, force part) -> joint-space accelerations and body
  spatial accelerations for given bias forces ``pA``, velocity products ``c`` and a matrix of
  generalized-force columns ``tau`` (root part: spatial force on the root, root coordinates),
  so all the ``M^-1 G^T`` columns of the closure solve come from one sweep.

Equation solved: ``M(q) v_dot + C(q, v) = tau + J^T f_ext`` (bias forces
``pA_i = v_i ×* I_i v_i - f_ext_i``).
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.linalg import inv, mm_to, mv_to, solve, tmm_to
from origami_sim.dynamics.spatial import crf_to
from origami_sim.dynamics.system import System


@njit(cache=True)
def bias_forces(sys: System, vb: np.ndarray, f_ext: np.ndarray) -> np.ndarray:
    """Initial articulated bias forces ``pA_i = v_i ×* I_i v_i - f_ext_i`` (N·m, N; body coords)."""
    nb = sys.parent.shape[0]
    pA = np.empty((nb, 6))
    X = np.empty((6, 6))
    h = np.empty(6)
    for i in range(nb):
        crf_to(vb[i], X)
        mv_to(sys.inertia[i], vb[i], h)
        mv_to(X, h, pA[i])
        np.subtract(pA[i], f_ext[i], pA[i])
    return pA


@njit(cache=True)
def articulated_inertias(
    sys: System, Xup: np.ndarray, S: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Articulated inertias ``IA``, joint-reduced ``Ia``, ``U = IA S`` and ``Dinv = (S^T U)^-1``."""
    nb = sys.parent.shape[0]
    IA = sys.inertia.copy()
    Ia = np.zeros((nb, 6, 6))
    U = np.zeros((nb, 6, 6))
    Dinv = np.zeros((nb, 6, 6))
    D = np.empty((6, 6))
    UD = np.empty((6, 6))
    T = np.empty((6, 6))
    XT = np.empty((6, 6))
    for i in range(nb - 1, 0, -1):
        n = sys.dof_count[i]
        Si = S[i, :, :n]
        Ui = U[i, :, :n]
        Di = Dinv[i, :n, :n]
        mm_to(IA[i], Si, Ui)
        tmm_to(Si, Ui, D[:n, :n])
        Di[:] = inv(D[:n, :n])
        mm_to(Ui, Di, UD[:, :n])
        mm_to(UD[:, :n], Ui.T, T)
        np.subtract(IA[i], T, Ia[i])
        # IA_parent += Xup^T Ia Xup
        mm_to(Ia[i], Xup[i], T)
        tmm_to(Xup[i], T, XT)
        j = sys.parent[i]
        np.add(IA[j], XT, IA[j])
    return IA, Ia, U, Dinv


@njit(cache=True)
def aba_solve(
    sys: System,
    Xup: np.ndarray,
    S: np.ndarray,
    IA: np.ndarray,
    Ia: np.ndarray,
    U: np.ndarray,
    Dinv: np.ndarray,
    pA_in: np.ndarray,
    c: np.ndarray,
    tau: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Accelerations ``(v_dot[nv, m], a[nb, 6, m])`` for each column of ``tau[nv, m]``.

    Every column sees the same bias forces ``pA_in[nb, 6]`` and velocity products ``c[nb, 6]``
    (one column with the true bias: forward dynamics; zero bias: columns of ``M^-1 tau``).
    """
    nb = sys.parent.shape[0]
    nv, m = tau.shape
    pA = np.empty((nb, 6, m))
    for i in range(nb):
        for j in range(m):
            pA[i, :, j] = pA_in[i]
    u = np.zeros((nb, 6, m))
    w = np.empty((6, m))  # per-body 6 x m work blocks, reused down the tree
    pa = np.empty((6, m))
    Iac = np.empty(6)
    for i in range(nb - 1, 0, -1):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        ui = u[i, :n]
        tmm_to(S[i, :, :n], pA[i], ui)
        np.subtract(tau[s : s + n], ui, ui)
        mm_to(Dinv[i, :n, :n], ui, w[:n])
        mm_to(U[i, :, :n], w[:n], pa)
        np.add(pA[i], pa, pa)
        mv_to(Ia[i], c[i], Iac)
        for j in range(m):
            pa[:, j] += Iac
        tmm_to(Xup[i], pa, w)
        j = sys.parent[i]
        np.add(pA[j], w, pA[j])
    vd = np.zeros((nv, m))
    a = np.zeros((nb, 6, m))
    a[0] = solve(IA[0], tau[0:6] - pA[0])
    vd[0:6] = a[0]
    ap = pa
    for i in range(1, nb):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        mm_to(Xup[i], a[sys.parent[i]], ap)
        for j in range(m):
            ap[:, j] += c[i]
        tmm_to(U[i, :, :n], ap, w[:n])
        np.subtract(u[i, :n], w[:n], w[:n])
        qdd = vd[s : s + n]
        mm_to(Dinv[i, :n, :n], w[:n], qdd)
        mm_to(S[i, :, :n], qdd, a[i])
        np.add(ap, a[i], a[i])
    return vd, a
