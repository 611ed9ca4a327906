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

from origami_sim.dynamics.linalg import congruence, inv, mm, mv, solve, tmm
from origami_sim.dynamics.spatial import crf
from origami_sim.dynamics.system import System


@njit(cache=True)
def bias_forces(sys: System, vb: np.ndarray, f_ext: np.ndarray) -> np.ndarray:
    """Initial articulated bias forces ``pA_i = v_i ×* I_i v_i - f_ext_i`` (N·m, N; body coords)."""
    nb = sys.parent.shape[0]
    pA = np.zeros((nb, 6))
    for i in range(nb):
        pA[i] = mv(crf(vb[i]), mv(sys.inertia[i], vb[i])) - f_ext[i]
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
    for i in range(nb - 1, 0, -1):
        n = sys.dof_count[i]
        Si = S[i, :, :n]
        Ui = mm(IA[i], Si)
        Di = inv(tmm(Si, Ui))
        U[i, :, :n] = Ui
        Dinv[i, :n, :n] = Di
        Ia[i] = IA[i] - mm(mm(Ui, Di), Ui.T)
        IA[sys.parent[i]] += congruence(Xup[i], Ia[i])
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
    pA = np.zeros((nb, 6, m))
    for i in range(nb):
        for j in range(m):
            pA[i, :, j] = pA_in[i]
    u = np.zeros((nb, 6, m))
    for i in range(nb - 1, 0, -1):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        ui = tau[s : s + n] - tmm(S[i, :, :n], pA[i])
        u[i, :n] = ui
        pa = pA[i] + mm(U[i, :, :n], mm(Dinv[i, :n, :n], ui))
        Iac = mv(Ia[i], c[i])
        for j in range(m):
            pa[:, j] += Iac
        pA[sys.parent[i]] += tmm(Xup[i], pa)
    vd = np.zeros((nv, m))
    a = np.zeros((nb, 6, m))
    a[0] = solve(IA[0], tau[0:6] - pA[0])
    vd[0:6] = a[0]
    for i in range(1, nb):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        ap = mm(Xup[i], a[sys.parent[i]])
        for j in range(m):
            ap[:, j] += c[i]
        qdd = mm(Dinv[i, :n, :n], u[i, :n] - tmm(U[i, :, :n], ap))
        vd[s : s + n] = qdd
        a[i] = ap + mm(S[i, :, :n], qdd)
    return vd, a
