"""Articulated-body forward dynamics (Featherstone's ABA, spatial_v2 ``FDfb.m``), floating base.

Split in two so that the articulated inertias, which depend on the configuration only, are
computed once per evaluation and serve every right-hand side:

- :func:`articulated_inertias_into` (pass 2, inertia part): ``IA_i, U_i, Dinv_i, Ia_i``;
- :func:`aba_sweep_into` (passes 2 and 3, force part) for columns of
  ``ws.rhs``: column 0 is the forward dynamics of the tree (bias forces ``pA_i`` and velocity
  products ``c_i``), columns 1.. are ``M^-1 G^T`` (zero bias, zero velocity), so the closure
  solve's extra right-hand sides ride along in the same sweep.

Equation solved: ``M(q) v_dot + C(q, v) = tau + J^T f_ext``, with the root's generalized force
the spatial force on the root (root coordinates). Names follow FDfb.m; ``lambda(i)`` = parent.
"""

from origami_sim.dynamics.linalg import (
    cholesky_solve_to,
    cholesky_to,
    mm_cols_add_to,
    spd_inverse_to,
    tmm_cols_sub_to,
)
from origami_sim.dynamics.spatial import (
    crf_mv_into,
    xform_force_transpose_cols_into,
    xform_inertia_into,
    xform_motion_cols_into,
)
from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import Workspace
from origami_sim.numba_cache import kernel


@kernel
def bias_forces_into(sys: System, ws: Workspace) -> None:
    """Column 0 of ``ws.pA``: ``pA_i = v_i ×* I_i v_i - f_ext_i`` (N·m, N; body coordinates)."""
    nb = sys.parent.shape[0]
    h = ws.s6[0]
    f = ws.s6[1]
    for i in range(nb):
        Ib = sys.inertia[i]
        v = ws.vb[i]
        for a in range(6):  # h = I_i v_i, the body's spatial momentum
            acc = 0.0
            for b in range(6):
                acc += Ib[a, b] * v[b]
            h[a] = acc
        crf_mv_into(v, h, f)  # v_i ×* h
        for a in range(6):
            ws.pA[i, a, 0] = f[a] - ws.f_ext[i, a]


@kernel
def articulated_inertias_into(sys: System, ws: Workspace) -> None:
    """Pass 2, inertia part, tips to root: ``IA``, ``U``, ``Dinv``, ``Ia``; ``L0 = chol(IA_0)``.

    ``IA_i = I_i + sum_children``; ``U_i = IA_i S_i``; ``D_i = S_i^T U_i``;
    ``Ia_i = IA_i - U_i D_i^-1 U_i^T``; ``IA_lambda(i) += Xup_i^T Ia_i Xup_i``, the last with
    ``Xup_i`` as ``(E, r)`` (:func:`~origami_sim.dynamics.spatial.xform_inertia_into`).
    """
    nb = sys.parent.shape[0]
    for i in range(nb):
        for a in range(6):
            for b in range(6):
                ws.IA[i, a, b] = sys.inertia[i, a, b]
    D = ws.s66[0]
    L = ws.s66[1]
    UD = ws.s66[2]
    T = ws.s66[3]
    for i in range(nb - 1, 0, -1):
        n = sys.dof_count[i]
        IA = ws.IA[i]
        S = ws.S[i]
        U = ws.U[i]
        for a in range(6):  # U_i = IA_i S_i
            for k in range(n):
                acc = 0.0
                for b in range(6):
                    acc += IA[a, b] * S[b, k]
                U[a, k] = acc
        for k in range(n):  # D_i = S_i^T U_i
            for m in range(n):
                acc = 0.0
                for b in range(6):
                    acc += S[b, k] * U[b, m]
                D[k, m] = acc
        Dinv = ws.Dinv[i]
        spd_inverse_to(D, n, L, Dinv)  # D_i^-1
        for a in range(6):  # UD = U_i D_i^-1
            for k in range(n):
                acc = 0.0
                for m in range(n):
                    acc += U[a, m] * Dinv[m, k]
                UD[a, k] = acc
        Ia = ws.Ia[i]
        for a in range(6):  # Ia_i = IA_i - U_i D_i^-1 U_i^T
            for b in range(6):
                acc = IA[a, b]
                for k in range(n):
                    acc -= UD[a, k] * U[b, k]
                Ia[a, b] = acc
        xform_inertia_into(ws.Xup_E[i], ws.Xup_r[i], Ia, D, T)  # T = Xup_i^T Ia_i Xup_i (D: scratch)
        IAp = ws.IA[sys.parent[i]]
        for a in range(6):  # IA_lambda(i) += T
            for b in range(6):
                IAp[a, b] += T[a, b]
    cholesky_to(ws.IA[0], 6, ws.L0)


@kernel
def aba_sweep_into(sys: System, ws: Workspace, first_col: int, last_col: int) -> None:
    """Passes 2 (force part) and 3 for columns ``first_col <= col < last_col`` of ``ws.rhs``.

    Column 0 carries the bias (``ws.pA[:, :, 0]`` from :func:`bias_forces_into`) and the
    velocity products ``ws.c``; the other columns start from ``pA = 0`` without ``c``.
    Writes ``ws.u``, ``ws.acc`` (body accelerations) and ``ws.vd`` (joint-space accelerations).

    Tips to root: ``u_i = tau_i - S_i^T pA_i``;
    ``pa = pA_i + Ia_i c_i + U_i D_i^-1 u_i``; ``pA_lambda(i) += Xup_i^T pa``.
    Root: ``a_0 = IA_0^-1 (tau_0 - pA_0)``. Root to tips: ``a' = Xup_i a_lambda(i) + c_i``;
    ``qdd_i = D_i^-1 (u_i - U_i^T a')``; ``a_i = a' + S_i qdd_i``. ``Xup_i`` is applied as
    ``(E, r)`` (``ws.Xup_E``, ``ws.Xup_r``), never as a dense 6x6. The column loop is the
    innermost everywhere (``W``, ``P``, ``G``: ``ws.sweep`` blocks of one 6-vector per column),
    so the compiler vectorises across the right-hand sides; each column's arithmetic is the same
    sequence as one column alone (bit for bit).
    """
    nb = sys.parent.shape[0]
    c0, c1 = first_col, last_col
    for i in range(nb):
        for a in range(6):
            for col in range(max(c0, 1), c1):
                ws.pA[i, a, col] = 0.0
    W = ws.sweep[0]
    P = ws.sweep[1]
    G = ws.sweep[2]
    w = ws.s6[3]
    for i in range(nb - 1, 0, -1):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        S = ws.S[i]
        U = ws.U[i]
        Dinv = ws.Dinv[i]
        E = ws.Xup_E[i]
        r = ws.Xup_r[i]
        pA = ws.pA[i]
        u = ws.u[i]
        pAp = ws.pA[sys.parent[i]]
        for k in range(n):  # u_i = tau_i - S_i^T pA_i
            for col in range(c0, c1):
                u[k, col] = ws.rhs[s + k, col]
        tmm_cols_sub_to(S, 6, n, pA, c0, c1, u)
        for k in range(n):  # W = D_i^-1 u_i
            for col in range(c0, c1):
                W[k, col] = 0.0
        mm_cols_add_to(Dinv, n, n, u, c0, c1, W)
        for a in range(6):  # P = pA_i (+ Ia_i c_i in column 0) + U_i W
            for col in range(c0, c1):
                P[a, col] = pA[a, col]
        if c0 == 0:
            Ia = ws.Ia[i]
            c = ws.c[i]
            for a in range(6):
                acc = 0.0
                for b in range(6):
                    acc += Ia[a, b] * c[b]
                P[a, 0] += acc
        mm_cols_add_to(U, 6, n, W, c0, c1, P)
        xform_force_transpose_cols_into(E, r, P, c0, c1, G)  # G = Xup_i^T P
        for a in range(6):  # pA_lambda(i) += G
            for col in range(c0, c1):
                pAp[a, col] += G[a, col]
    for col in range(c0, c1):  # a_0 = IA_0^-1 (tau_0 - pA_0)
        for a in range(6):
            w[a] = ws.rhs[a, col] - ws.pA[0, a, col]
        cholesky_solve_to(ws.L0, 6, w)
        for a in range(6):
            ws.acc[0, a, col] = w[a]
            ws.vd[a, col] = w[a]
    for i in range(1, nb):
        n = sys.dof_count[i]
        s = sys.dof_start[i]
        S = ws.S[i]
        U = ws.U[i]
        Dinv = ws.Dinv[i]
        E = ws.Xup_E[i]
        r = ws.Xup_r[i]
        ap = ws.acc[sys.parent[i]]
        u = ws.u[i]
        acc_i = ws.acc[i]
        xform_motion_cols_into(E, r, ap, c0, c1, P)  # P = a' = Xup_i a_lambda(i)
        if c0 == 0:  # + c_i (column 0 only)
            for a in range(6):
                P[a, 0] += ws.c[i, a]
        for k in range(n):  # W = u_i - U_i^T a'
            for col in range(c0, c1):
                W[k, col] = u[k, col]
        tmm_cols_sub_to(U, 6, n, P, c0, c1, W)
        qdd = ws.vd[s : s + n]
        for k in range(n):  # qdd_i = D_i^-1 W
            for col in range(c0, c1):
                qdd[k, col] = 0.0
        mm_cols_add_to(Dinv, n, n, W, c0, c1, qdd)
        for a in range(6):  # a_i = a' + S_i qdd_i
            for col in range(c0, c1):
                acc_i[a, col] = P[a, col]
        mm_cols_add_to(S, 6, n, qdd, c0, c1, acc_i)
