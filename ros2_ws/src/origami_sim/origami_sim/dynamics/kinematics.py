"""Tree kinematics: joint states, body poses, spatial velocities, velocity-product terms.

All spatial quantities of body i are in body-i coordinates (origin = body frame origin). The
body frames of the prototype are the flat-pattern frame (see :mod:`origami_sim.model`), so in
the deployed state every panel frame coincides with the root's.
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.joints import hinge_bias_to, hinge_rotations, motion_subspace_to
from origami_sim.dynamics.linalg import mm, mm_to, mv, mv_to
from origami_sim.dynamics.spatial import crm_to, mrp_rate_matrix, mrp_to_rot, xform_from_pose_to
from origami_sim.dynamics.system import System


@njit(cache=True)
def joint_state_to(sys: System, q: np.ndarray, i: int, q6: np.ndarray) -> None:
    """``q6[:] =`` the full hinge state (rad, m) of body i's joint from the configuration ``q``."""
    q6[:] = sys.q_frozen[i]
    s = sys.dof_start[i]
    for k in range(sys.dof_count[i]):
        q6[sys.dof_comp[i, k]] = q[s + k]


@njit(cache=True)
def joint_state(sys: System, q: np.ndarray, i: int) -> np.ndarray:
    """Full hinge state ``q6`` (rad, m) of body i's joint from the configuration ``q``."""
    q6 = np.empty(6)
    joint_state_to(sys, q, i, q6)
    return q6


@njit(cache=True)
def joint_rates_to(sys: System, v: np.ndarray, i: int, qd6: np.ndarray) -> None:
    """``qd6[:] =`` the hinge-state rates (rad/s, m/s) of body i's joint (frozen components: 0)."""
    qd6[:] = 0.0
    s = sys.dof_start[i]
    for k in range(sys.dof_count[i]):
        qd6[sys.dof_comp[i, k]] = v[s + k]


@njit(cache=True)
def joint_rates(sys: System, v: np.ndarray, i: int) -> np.ndarray:
    """Hinge-state rates ``qd6`` (rad/s, m/s) of body i's joint (frozen components: 0)."""
    qd6 = np.empty(6)
    joint_rates_to(sys, v, i, qd6)
    return qd6


@njit(cache=True)
def forward_kinematics(
    sys: System, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Body poses in world and the joint transforms.

    Returns:
        ``(R, p, Xup, S)``: R[nb,3,3] body axes in world, p[nb,3] body origins in world (m),
        Xup[nb,6,6] motion transform body i <- parent (root: world), S[nb,6,6] joint motion
        subspace in body coordinates (first ``dof_count[i]`` columns used; root: identity).
    """
    nb = sys.parent.shape[0]
    R = np.zeros((nb, 3, 3))
    p = np.zeros((nb, 3))
    Xup = np.zeros((nb, 6, 6))
    S = np.zeros((nb, 6, 6))
    R[0] = mrp_to_rot(q[0:3])
    p[0] = q[3:6]
    xform_from_pose_to(R[0], p[0], Xup[0])
    S[0] = np.eye(6)
    # per-body work buffers, reused down the tree
    q6 = np.empty(6)
    M = np.empty((3, 3))
    Rpc = np.empty((3, 3))
    t = np.empty(3)
    u = np.empty(3)
    ppc = np.empty(3)
    SJ = np.empty((6, 6))
    Sj = np.empty((6, 6))
    for i in range(1, nb):
        joint_state_to(sys, q, i, q6)
        R2, R3, RJ = hinge_rotations(q6)
        Rp = sys.pred_rot[i]
        RsT = sys.succ_rot[i].T
        # child pose in parent: T_pred * T_joint * T_succ^-1
        mm_to(Rp, RJ, M)
        mm_to(M, RsT, Rpc)
        mv_to(RsT, sys.succ_pos[i], t)
        mv_to(RJ, t, u)
        np.subtract(q6[3:], u, u)
        mv_to(Rp, u, t)
        np.add(sys.pred_pos[i], t, ppc)
        j = sys.parent[i]
        mm_to(R[j], Rpc, R[i])
        mv_to(R[j], ppc, t)
        np.add(p[j], t, p[i])
        xform_from_pose_to(Rpc, ppc, Xup[i])
        motion_subspace_to(R2, R3, RJ, SJ)
        mm_to(sys.X_succ[i], SJ, Sj)
        for k in range(sys.dof_count[i]):
            S[i, :, k] = Sj[:, sys.dof_comp[i, k]]
    return R, p, Xup, S


@njit(cache=True)
def velocity_pass(
    sys: System, q: np.ndarray, v: np.ndarray, Xup: np.ndarray, S: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Body spatial velocities ``vb[nb,6]`` and velocity-product accelerations ``c[nb,6]``.

    ``c_i = X_succ c_J + v_i × v_J`` so that ``a_i = Xup_i a_parent + S_i qdd_i + c_i``.
    """
    nb = sys.parent.shape[0]
    vb = np.zeros((nb, 6))
    c = np.zeros((nb, 6))
    vb[0] = v[0:6]
    # per-body work buffers, reused down the tree
    q6 = np.empty(6)
    qd6 = np.empty(6)
    vJ = np.empty(6)
    cJ = np.empty(6)
    w = np.empty(6)
    X = np.empty((6, 6))
    for i in range(1, nb):
        s = sys.dof_start[i]
        n = sys.dof_count[i]
        mv_to(S[i, :, :n], v[s : s + n], vJ)
        mv_to(Xup[i], vb[sys.parent[i]], w)
        np.add(w, vJ, vb[i])
        joint_state_to(sys, q, i, q6)
        joint_rates_to(sys, v, i, qd6)
        R2, R3, RJ = hinge_rotations(q6)
        hinge_bias_to(R2, R3, RJ, qd6, cJ)
        mv_to(sys.X_succ[i], cJ, c[i])
        crm_to(vb[i], X)
        mv_to(X, vJ, w)
        np.add(c[i], w, c[i])
    return vb, c


@njit(cache=True)
def body_jacobians(sys: System, Xup: np.ndarray, S: np.ndarray) -> np.ndarray:
    """Body Jacobians ``J[nb, 6, nv]``: ``v_i = J_i v`` in body-i coordinates."""
    nb = sys.parent.shape[0]
    nv = sys.dof_start[nb - 1] + sys.dof_count[nb - 1]
    J = np.zeros((nb, 6, nv))
    J[0, :, 0:6] = np.eye(6)
    for i in range(1, nb):
        J[i] = mm(Xup[i], J[sys.parent[i]])
        s = sys.dof_start[i]
        n = sys.dof_count[i]
        J[i, :, s : s + n] += S[i, :, :n]
    return J


@njit(cache=True)
def configuration_rate(sys: System, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``q_dot`` from ``v``: MRP kinematics and world velocity of the root origin; joints: v."""
    qd = v.copy()
    R0 = mrp_to_rot(q[0:3])
    qd[0:3] = mv(mrp_rate_matrix(q[0:3]), v[0:3])
    qd[3:6] = mv(R0, v[3:6])
    return qd
