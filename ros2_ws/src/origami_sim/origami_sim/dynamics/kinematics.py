"""Tree kinematics: joint states, body poses, spatial velocities, velocity-product terms.

All spatial quantities of body i are in body-i coordinates (origin = body frame origin). The
body frames of the prototype are the flat-pattern frame (see :mod:`origami_sim.model`), so in
the deployed state every panel frame coincides with the root's.

Kernels (compiled, write into the :class:`~origami_sim.dynamics.workspace.Workspace`):
:func:`kinematics_into` (poses, ``Xup``, ``S``), :func:`velocities_into` (``v_i``, ``c_i``,
``a0_i``), :func:`configuration_rate_into`. The value-returning functions at the bottom are
plain-Python conveniences for model assembly, analysis and tests.
"""

import numpy as np

from origami_sim.dynamics.joints import joint_bias_into, joint_rotations_into, motion_subspace_into
from origami_sim.dynamics.spatial import (
    crm_mv_into,
    mrp_rate_into,
    mrp_to_rot_into,
    xform_motion_into,
    xform_pose_into,
)
from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import Workspace, make_workspace
from origami_sim.numba_cache import kernel


@kernel
def kinematics_into(sys: System, ws: Workspace, q: np.ndarray) -> None:
    """Poses ``ws.R, ws.p`` (world), joint transforms ``ws.Xup`` (and as ``(E, r)``:
    ``ws.Xup_E``, ``ws.Xup_r``), subspaces ``ws.S``; ``ws.q6``.

    Root: ``R_0 = R(sigma)``, ``p_0 = r``, ``Xup_0 = 0X_world``, ``S_0 = 1``. Body i with parent
    j = lambda(i): the child pose in the parent is ``T_pred T_joint(q6) T_succ^-1``, i.e.
    ``R_pc = R_p R_J R_s^T``, ``p_pc = p_p + R_p (delta - R_J R_s^T p_s)``; then
    ``R_i = R_j R_pc``, ``p_i = p_j + R_j p_pc``, ``Xup_i = iX_j`` of that pose, and
    ``S_i = X_succ S_J`` restricted to the free components.
    """
    nb = sys.parent.shape[0]
    mrp_to_rot_into(q[0:3], ws.R[0])
    for k in range(3):
        ws.p[0, k] = q[3 + k]
    xform_pose_into(ws.R[0], ws.p[0], ws.Xup[0])
    _store_pose_pair(ws.R[0], ws.p[0], ws.Xup_E[0], ws.Xup_r[0])
    S0 = ws.S[0]
    for a in range(6):
        for b in range(6):
            S0[a, b] = 1.0 if a == b else 0.0
    Rpc = ws.s33[0]
    M = ws.s33[1]
    SJ = ws.s66[0]
    t = ws.s3[0]
    ppc = ws.s3[1]
    for i in range(1, nb):
        q6 = ws.q6[i]
        for k in range(6):
            q6[k] = sys.q_frozen[i, k]
        s = sys.dof_start[i]
        for k in range(sys.dof_count[i]):
            q6[sys.dof_comp[i, k]] = q[s + k]
        RJ = ws.RJ[i]
        joint_rotations_into(q6, ws.R2[i], ws.R3[i], RJ)
        Rp = sys.pred_rot[i]
        Rs = sys.succ_rot[i]
        ps = sys.succ_pos[i]
        # M = R_J R_s^T;  R_pc = R_p M
        for a in range(3):
            for b in range(3):
                M[a, b] = RJ[a, 0] * Rs[b, 0] + RJ[a, 1] * Rs[b, 1] + RJ[a, 2] * Rs[b, 2]
        for a in range(3):
            for b in range(3):
                Rpc[a, b] = Rp[a, 0] * M[0, b] + Rp[a, 1] * M[1, b] + Rp[a, 2] * M[2, b]
        # t = delta - M p_s;  p_pc = p_p + R_p t
        for a in range(3):
            t[a] = q6[3 + a] - (M[a, 0] * ps[0] + M[a, 1] * ps[1] + M[a, 2] * ps[2])
        for a in range(3):
            ppc[a] = sys.pred_pos[i, a] + Rp[a, 0] * t[0] + Rp[a, 1] * t[1] + Rp[a, 2] * t[2]
        j = sys.parent[i]
        Rj = ws.R[j]
        for a in range(3):
            for b in range(3):
                ws.R[i, a, b] = Rj[a, 0] * Rpc[0, b] + Rj[a, 1] * Rpc[1, b] + Rj[a, 2] * Rpc[2, b]
            ws.p[i, a] = ws.p[j, a] + Rj[a, 0] * ppc[0] + Rj[a, 1] * ppc[1] + Rj[a, 2] * ppc[2]
        xform_pose_into(Rpc, ppc, ws.Xup[i])
        _store_pose_pair(Rpc, ppc, ws.Xup_E[i], ws.Xup_r[i])
        # S_i = X_succ S_J: X_succ = [[R_s, 0], [[p_s×] R_s, R_s]] applied to the free columns
        motion_subspace_into(ws.R2[i], ws.R3[i], RJ, SJ)
        Si = ws.S[i]
        for k in range(6):
            for a in range(6):
                Si[a, k] = 0.0
        for k in range(sys.dof_count[i]):
            col = sys.dof_comp[i, k]
            for a in range(3):
                Si[a, k] = Rs[a, 0] * SJ[0, col] + Rs[a, 1] * SJ[1, col] + Rs[a, 2] * SJ[2, col]
            w0, w1, w2 = Si[0, k], Si[1, k], Si[2, k]
            for a in range(3):
                Si[3 + a, k] = (
                    Rs[a, 0] * SJ[3, col] + Rs[a, 1] * SJ[4, col] + Rs[a, 2] * SJ[5, col]
                )
            Si[3, k] += ps[1] * w2 - ps[2] * w1
            Si[4, k] += ps[2] * w0 - ps[0] * w2
            Si[5, k] += ps[0] * w1 - ps[1] * w0


@kernel
def _store_pose_pair(R: np.ndarray, p: np.ndarray, E: np.ndarray, r: np.ndarray) -> None:
    """``(E, r) = (R^T, p)``: the ``(E, r)`` pair of ``BX_A`` for the pose ``(R, p)`` of B in A."""
    for a in range(3):
        for b in range(3):
            E[a, b] = R[b, a]
        r[a] = p[a]


@kernel
def velocities_into(sys: System, ws: Workspace, v: np.ndarray) -> None:
    """Body velocities ``ws.vb``, velocity products ``ws.c`` and ``ws.a0``; joint rates ``ws.qd6``.

    Needs :func:`kinematics_into`. ``v_J = S_i qd_i``; ``v_i = Xup_i v_lambda(i) + v_J``;
    ``c_i = X_succ c_J + v_i × v_J`` (so ``a_i = Xup_i a_lambda(i) + S_i qdd_i + c_i``);
    ``a0_i = Xup_i a0_lambda(i) + c_i`` (accelerations with ``v_dot = 0``, ``a0_0 = 0``).
    """
    nb = sys.parent.shape[0]
    for k in range(6):
        ws.vb[0, k] = v[k]
        ws.c[0, k] = 0.0
        ws.a0[0, k] = 0.0
    vJ = ws.s6[0]
    cJ = ws.s6[1]
    w = ws.s6[2]
    for i in range(1, nb):
        s = sys.dof_start[i]
        n = sys.dof_count[i]
        qd6 = ws.qd6[i]
        for k in range(6):
            qd6[k] = 0.0
        for k in range(n):
            qd6[sys.dof_comp[i, k]] = v[s + k]
        Si = ws.S[i]
        for a in range(6):
            acc = 0.0
            for k in range(n):
                acc += Si[a, k] * v[s + k]
            vJ[a] = acc
        E = ws.Xup_E[i]
        r = ws.Xup_r[i]
        j = sys.parent[i]
        vbi = ws.vb[i]
        xform_motion_into(E, r, ws.vb[j], vbi)  # v_i = Xup_i v_lambda(i) + v_J
        for a in range(6):
            vbi[a] += vJ[a]
        xform_motion_into(E, r, ws.a0[j], ws.a0[i])  # a0_i = Xup_i a0_lambda(i) (+ c_i below)
        joint_bias_into(ws.R2[i], ws.R3[i], ws.RJ[i], qd6, cJ)
        Rs = sys.succ_rot[i]
        ps = sys.succ_pos[i]
        ci = ws.c[i]
        for a in range(3):  # X_succ c_J
            ci[a] = Rs[a, 0] * cJ[0] + Rs[a, 1] * cJ[1] + Rs[a, 2] * cJ[2]
        for a in range(3):
            ci[3 + a] = Rs[a, 0] * cJ[3] + Rs[a, 1] * cJ[4] + Rs[a, 2] * cJ[5]
        ci[3] += ps[1] * ci[2] - ps[2] * ci[1]
        ci[4] += ps[2] * ci[0] - ps[0] * ci[2]
        ci[5] += ps[0] * ci[1] - ps[1] * ci[0]
        crm_mv_into(vbi, vJ, w)  # + v_i × v_J
        for a in range(6):
            ci[a] += w[a]
            ws.a0[i, a] += ci[a]


@kernel
def configuration_rate_into(ws: Workspace, q: np.ndarray, v: np.ndarray, qd: np.ndarray) -> None:
    """``qd[:] = q_dot``: ``sigma_dot = B(sigma) omega``, ``r_dot = R_0 v_0``; joints ``v``.

    Needs ``ws.R[0]`` from :func:`kinematics_into`.
    """
    mrp_rate_into(q[0:3], v[0:3], qd[0:3])
    R0 = ws.R[0]
    for a in range(3):
        qd[3 + a] = R0[a, 0] * v[3] + R0[a, 1] * v[4] + R0[a, 2] * v[5]
    for k in range(6, v.shape[0]):
        qd[k] = v[k]


# ------------------------------------------------------------- conveniences (plain Python)
def forward_kinematics(
    sys: System, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(R[nb,3,3], p[nb,3] m, Xup[nb,6,6], S[nb,6,6])`` of configuration ``q`` (copies)."""
    ws = make_workspace(sys)
    kinematics_into(sys, ws, np.ascontiguousarray(q, float))
    return ws.R.copy(), ws.p.copy(), ws.Xup.copy(), ws.S.copy()


def velocity_pass(
    sys: System, q: np.ndarray, v: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``(vb[nb, 6], c[nb, 6])``: body spatial velocities and velocity-product accelerations."""
    ws = make_workspace(sys)
    kinematics_into(sys, ws, np.ascontiguousarray(q, float))
    velocities_into(sys, ws, np.ascontiguousarray(v, float))
    return ws.vb.copy(), ws.c.copy()


def body_jacobians(sys: System, Xup: np.ndarray, S: np.ndarray) -> np.ndarray:
    """Body Jacobians ``J[nb, 6, nv]`` (``v_i = J_i v``, body-i coordinates), for analysis."""
    nb, nv = sys.n_bodies, sys.nv
    J = np.zeros((nb, 6, nv))
    J[0, :, 0:6] = np.eye(6)
    for i in range(1, nb):
        J[i] = Xup[i] @ J[sys.parent[i]]
        s, n = sys.dof_start[i], sys.dof_count[i]
        J[i, :, s : s + n] += S[i, :, :n]
    return J
