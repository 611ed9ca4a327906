"""Cut-joint loop closure: a revolute about the x axis of the cut frames F_a (body a), F_b (body b).

Closure rows (5), chosen so that their time derivative on the manifold is the velocity row:

- position level ``phi = [-(R e1)_z, (R e1)_y, p / L]`` with ``(R, p)`` the pose of F_b in F_a
  and ``L`` the cut-fold length (so all rows are dimensionless and of similar size);
- velocity level ``nu = [omega_y, omega_z, v / L] = G v``, with ``[omega; v]`` the spatial
  velocity of F_b relative to F_a in F_a coordinates (``omega_x`` is the cut joint's own rate);
- acceleration level ``G v_dot + G_dot v``, ``G_dot v`` from the velocity-product accelerations.

Reported closure error (world frame, :data:`origami_msgs_py.contract.CLOSURE_COMPONENTS` order):
translation (m) of F_b's origin from F_a's and the rotation vector (rad) of the misalignment
(``R`` with its rotation about the fold axis removed); the velocity-level analogue in m/s, rad/s;
and the scalar gap (m), the largest separation of P2's and P3's copies of the two end points
of the cut fold edge (vertex and far end), and its rate (m/s).

Kernels write into the :class:`~origami_sim.dynamics.workspace.Workspace`; the functions at
the bottom are plain-Python conveniences (model assembly, analysis, tests).
"""

import numpy as np

from origami_sim.dynamics.spatial import (
    crm_mv_into,
    rot_axis_into,
    rotation_vector_into,
    xform_compose_into,
    xform_motion_into,
)
from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import NC, Workspace, make_workspace
from origami_sim.numba_cache import kernel


@kernel
def cut_pose_into(sys: System, ws: Workspace) -> None:
    """World poses of F_a, F_b (``ws.cut_R``, ``ws.cut_p``), ``FaX_a``, ``FaX_b`` (``ws.Xcut``,
    and as ``(E, r)``: ``ws.Xcut_E``, ``ws.Xcut_r``), the pose of F_b in F_a (``ws.R_rel``,
    ``ws.p_rel``) and ``phi`` (``ws.phi``).

    Needs :func:`~origami_sim.dynamics.kinematics.kinematics_into`.
    """
    for k in range(2):
        body = sys.cut_bodies[k]
        Rb = ws.R[body]
        Rc = sys.cut_rot[k]
        pc = sys.cut_pos[k]
        for a in range(3):
            for b in range(3):
                ws.cut_R[k, a, b] = Rb[a, 0] * Rc[0, b] + Rb[a, 1] * Rc[1, b] + Rb[a, 2] * Rc[2, b]
            ws.cut_p[k, a] = ws.p[body, a] + Rb[a, 0] * pc[0] + Rb[a, 1] * pc[1] + Rb[a, 2] * pc[2]
    Ra = ws.cut_R[0]
    for a in range(3):  # R_rel = Ra^T Rb, p_rel = Ra^T (pb - pa)
        for b in range(3):
            ws.R_rel[a, b] = (
                Ra[0, a] * ws.cut_R[1, 0, b]
                + Ra[1, a] * ws.cut_R[1, 1, b]
                + Ra[2, a] * ws.cut_R[1, 2, b]
            )
        ws.p_rel[a] = (
            Ra[0, a] * (ws.cut_p[1, 0] - ws.cut_p[0, 0])
            + Ra[1, a] * (ws.cut_p[1, 1] - ws.cut_p[0, 1])
            + Ra[2, a] * (ws.cut_p[1, 2] - ws.cut_p[0, 2])
        )
    # FaX_body from the body's pose in F_a: axes E = Ra^T R_body, origin r = Ra^T (p_body - pa)
    for k in range(2):
        body = sys.cut_bodies[k]
        X = ws.Xcut[k]
        Rb = ws.R[body]
        E = ws.s33[2]
        r = ws.s3[5]
        for a in range(3):
            for b in range(3):
                E[a, b] = Ra[0, a] * Rb[0, b] + Ra[1, a] * Rb[1, b] + Ra[2, a] * Rb[2, b]
            r[a] = (
                Ra[0, a] * (ws.p[body, 0] - ws.cut_p[0, 0])
                + Ra[1, a] * (ws.p[body, 1] - ws.cut_p[0, 1])
                + Ra[2, a] * (ws.p[body, 2] - ws.cut_p[0, 2])
            )
        # pose (E, r) of the body in F_a -> FaX_body = [[E, 0], [[r×] E, E]]
        for a in range(3):
            for b in range(3):
                X[a, b] = E[a, b]
                X[3 + a, 3 + b] = E[a, b]
                X[a, 3 + b] = 0.0
        for b in range(3):
            X[3, b] = r[1] * E[2, b] - r[2] * E[1, b]
            X[4, b] = r[2] * E[0, b] - r[0] * E[2, b]
            X[5, b] = r[0] * E[1, b] - r[1] * E[0, b]
        # the same as (E, -E^T r): [r×] E = -E [(E^T r)×]; -E^T r is F_a's origin in the body
        for a in range(3):
            for b in range(3):
                ws.Xcut_E[k, a, b] = E[a, b]
            ws.Xcut_r[k, a] = -(E[0, a] * r[0] + E[1, a] * r[1] + E[2, a] * r[2])
    L = sys.cut_length
    ws.phi[0] = -ws.R_rel[2, 0]
    ws.phi[1] = ws.R_rel[1, 0]
    for a in range(3):
        ws.phi[2 + a] = ws.p_rel[a] / L


@kernel
def cut_velocity_into(sys: System, ws: Workspace) -> None:
    """``ws.v_rel = FaX_b v_b - FaX_a v_a``: F_b's velocity relative to F_a, F_a coordinates.

    Needs :func:`cut_pose_into` and :func:`~origami_sim.dynamics.kinematics.velocities_into`.
    """
    va = ws.vb[sys.cut_bodies[0]]
    vb = ws.vb[sys.cut_bodies[1]]
    for r in range(6):
        acc = 0.0
        for k in range(6):
            acc += ws.Xcut[1, r, k] * vb[k] - ws.Xcut[0, r, k] * va[k]
        ws.v_rel[r] = acc


@kernel
def closure_jacobian_into(sys: System, ws: Workspace) -> None:
    """``ws.G`` (NC x nv): ``G v = [omega_y, omega_z, v / L]`` of ``FaX_b v_b - FaX_a v_a``.

    Walks from each cut body to the root: with ``T = FaX_body`` and ``T <- T Xup_k`` at each
    step up, body k's columns get ``± T S_k`` (``v_body = sum_k bodyX_k S_k qd_k``). Cost is the
    depth of the two cut bodies, not the size of the tree. ``T`` is kept as its ``(E, r)`` pair
    (composed by :func:`~origami_sim.dynamics.spatial.xform_compose_into`), never as a 6x6.
    """
    nv = ws.G.shape[1]
    Gf = ws.Gfull
    for r in range(6):
        for k in range(nv):
            Gf[r, k] = 0.0
    col_S = ws.s6[0]
    col_G = ws.s6[1]
    for side in range(2):
        sign = 1.0 if side == 1 else -1.0
        TE = ws.s33[0]  # T = FaX_body as (E, r); TE2, Tr2 receive each product
        Tr = ws.s3[0]
        TE2 = ws.s33[1]
        Tr2 = ws.s3[1]
        for a in range(3):
            for b in range(3):
                TE[a, b] = ws.Xcut_E[side, a, b]
            Tr[a] = ws.Xcut_r[side, a]
        k = sys.cut_bodies[side]
        while k >= 0:
            S = ws.S[k]
            s = sys.dof_start[k]
            for col in range(sys.dof_count[k]):  # G_full[:, s + col] ±= T S_k[:, col]
                for a in range(6):
                    col_S[a] = S[a, col]
                xform_motion_into(TE, Tr, col_S, col_G)
                for a in range(6):
                    Gf[a, s + col] += sign * col_G[a]
            j = sys.parent[k]
            if j >= 0:  # T <- T Xup_k
                xform_compose_into(TE, Tr, ws.Xup_E[k], ws.Xup_r[k], TE2, Tr2)
                TE, TE2 = TE2, TE
                Tr, Tr2 = Tr2, Tr
            k = j
    inv_L = 1.0 / sys.cut_length
    for r in range(NC):
        f = 1.0 if r < 2 else inv_L
        for k in range(nv):
            ws.G[r, k] = Gf[r + 1, k] * f


@kernel
def closure_bias_into(sys: System, ws: Workspace, out: np.ndarray) -> None:
    """``out[:] = G_dot v`` (NC, scaled): the closure-row acceleration when ``v_dot = 0``.

    The derivative of the relative velocity in the moving F_a coordinates is
    ``FaX_b a0_b - FaX_a a0_a - v_Fa × v_rel`` with ``v_Fa = FaX_a v_a`` (needs ``ws.a0``,
    :func:`cut_velocity_into`).
    """
    a = sys.cut_bodies[0]
    b = sys.cut_bodies[1]
    vFa = ws.s6[3]
    full = ws.s6[4]
    t = ws.s6[5]
    for r in range(6):
        acc = 0.0
        acc2 = 0.0
        for k in range(6):
            acc += ws.Xcut[0, r, k] * ws.vb[a, k]
            acc2 += ws.Xcut[1, r, k] * ws.a0[b, k] - ws.Xcut[0, r, k] * ws.a0[a, k]
        vFa[r] = acc
        full[r] = acc2
    crm_mv_into(vFa, ws.v_rel, t)
    inv_L = 1.0 / sys.cut_length
    for r in range(NC):
        out[r] = (full[r + 1] - t[r + 1]) * (1.0 if r < 2 else inv_L)


@kernel
def closure_error_into(sys: System, ws: Workspace, pos: np.ndarray, vel: np.ndarray) -> tuple[float, float]:
    """World-frame closure errors into ``pos[6]`` (m | rad), ``vel[6]`` (m/s | rad/s); returns
    ``(gap m, gap rate m/s)``. Needs :func:`cut_pose_into` and :func:`cut_velocity_into`."""
    Ra = ws.cut_R[0]
    Rb = ws.cut_R[1]
    Rr = ws.R_rel
    theta = np.arctan2(Rr[2, 1], Rr[1, 1])
    Rx = ws.s33[2]
    Rm = ws.s33[3]
    rot_axis_into(0, -theta, Rx)
    for a in range(3):
        for b in range(3):
            Rm[a, b] = Rr[a, 0] * Rx[0, b] + Rr[a, 1] * Rx[1, b] + Rr[a, 2] * Rx[2, b]
    rv = ws.s3[6]
    quat = ws.s6[6]
    rotation_vector_into(Rm, quat, rv)
    for a in range(3):
        pos[a] = ws.cut_p[1, a] - ws.cut_p[0, a]
        pos[3 + a] = Ra[a, 0] * rv[0] + Ra[a, 1] * rv[1] + Ra[a, 2] * rv[2]
    vr = ws.v_rel
    for a in range(3):  # the joint's own rotation rate (vr[0]) is free, left out
        vel[a] = Ra[a, 0] * vr[3] + Ra[a, 1] * vr[4] + Ra[a, 2] * vr[5]
        vel[3 + a] = Ra[a, 1] * vr[1] + Ra[a, 2] * vr[2]
    # end points of the cut fold edge: the frame origins and the points L along their x axes
    L = sys.cut_length
    g0 = g1 = 0.0
    for a in range(3):
        far = pos[a] + L * (Rb[a, 0] - Ra[a, 0])
        g0 += pos[a] * pos[a]
        g1 += far * far
    gap = max(np.sqrt(g0), np.sqrt(g1))
    # far-end rate in F_a: v + omega × (L e1), omega without its x component
    f0 = vr[3]
    f1 = vr[4] + vr[2] * L
    f2 = vr[5] - vr[1] * L
    gap_rate = max(
        np.sqrt(vr[3] ** 2 + vr[4] ** 2 + vr[5] ** 2), np.sqrt(f0 * f0 + f1 * f1 + f2 * f2)
    )
    return gap, gap_rate


# ------------------------------------------------------------- conveniences (plain Python)
def _posed(sys: System, R: np.ndarray, p: np.ndarray) -> Workspace:
    ws = make_workspace(sys)
    ws.R[:] = R
    ws.p[:] = p
    cut_pose_into(sys, ws)
    return ws


def closure_residual(sys: System, R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Position-level closure rows ``phi`` (5, dimensionless) of the body poses ``(R, p)``."""
    return _posed(sys, R, p).phi.copy()


def cut_transforms(sys: System, R: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Motion transforms ``FaX_a`` and ``FaX_b`` (body coordinates -> F_a coordinates)."""
    ws = _posed(sys, R, p)
    return ws.Xcut[0].copy(), ws.Xcut[1].copy()


def closure_jacobian(sys: System, Xa: np.ndarray, Xb: np.ndarray, J: np.ndarray) -> np.ndarray:
    """``G`` (5 x nv) from the cut transforms and the body Jacobians ``J`` (analysis path)."""
    Gfull = Xb @ J[sys.cut_bodies[1]] - Xa @ J[sys.cut_bodies[0]]
    G = Gfull[1:].copy()
    G[2:] /= sys.cut_length
    return G


def closure_bias(
    sys: System, Xa: np.ndarray, Xb: np.ndarray, vb: np.ndarray, a0: np.ndarray
) -> np.ndarray:
    """``G_dot v`` (5, scaled) from the cut transforms, body velocities and ``a0`` (analysis)."""
    a, b = sys.cut_bodies
    vFa = Xa @ vb[a]
    vrel = Xb @ vb[b] - vFa
    w, lin = vFa[:3], vFa[3:]
    cross = np.concatenate([np.cross(w, vrel[:3]), np.cross(w, vrel[3:]) + np.cross(lin, vrel[:3])])
    full = Xb @ a0[b] - Xa @ a0[a] - cross
    out = full[1:].copy()
    out[2:] /= sys.cut_length
    return out
