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
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.linalg import cross, dot, mm, mv, mv_to, tmm, tmm_to, tmv, tmv_to
from origami_sim.dynamics.spatial import crm_to, rot_axis, rotation_vector, xform_to_pose_to
from origami_sim.dynamics.system import System


@njit(cache=True)
def cut_frames(
    sys: System, R: np.ndarray, p: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """World poses ``(Ra, pa, Rb, pb)`` of the cut frames F_a and F_b."""
    a = sys.cut_bodies[0]
    b = sys.cut_bodies[1]
    Ra = mm(R[a], sys.cut_rot[0])
    pa = p[a] + mv(R[a], sys.cut_pos[0])
    Rb = mm(R[b], sys.cut_rot[1])
    pb = p[b] + mv(R[b], sys.cut_pos[1])
    return Ra, pa, Rb, pb


@njit(cache=True)
def cut_transforms(sys: System, R: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Motion transforms ``FaX_a`` and ``FaX_b`` (body coordinates -> F_a coordinates)."""
    Ra, pa, _, _ = cut_frames(sys, R, p)
    X = np.empty((2, 6, 6))
    E = np.empty((3, 3))
    d = np.empty(3)
    r = np.empty(3)
    for k in range(2):
        body = sys.cut_bodies[k]
        tmm_to(Ra, R[body], E)
        np.subtract(p[body], pa, d)
        tmv_to(Ra, d, r)
        xform_to_pose_to(E, r, X[k])
    return X[0], X[1]


@njit(cache=True)
def relative_pose(sys: System, R: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pose ``(R_rel, p_rel)`` of F_b in F_a."""
    Ra, pa, Rb, pb = cut_frames(sys, R, p)
    return tmm(Ra, Rb), tmv(Ra, pb - pa)


@njit(cache=True)
def closure_residual(sys: System, R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Position-level closure rows ``phi`` (5, dimensionless)."""
    Rr, pr = relative_pose(sys, R, p)
    phi = np.zeros(5)
    phi[0] = -Rr[2, 0]
    phi[1] = Rr[1, 0]
    phi[2:] = pr / sys.cut_length
    return phi


@njit(cache=True)
def relative_velocity(sys: System, Xa: np.ndarray, Xb: np.ndarray, vb: np.ndarray) -> np.ndarray:
    """Spatial velocity (6) of F_b relative to F_a, F_a coordinates (rad/s, m/s)."""
    return mv(Xb, vb[sys.cut_bodies[1]]) - mv(Xa, vb[sys.cut_bodies[0]])


@njit(cache=True)
def closure_jacobian(sys: System, Xa: np.ndarray, Xb: np.ndarray, J: np.ndarray) -> np.ndarray:
    """Velocity-level closure Jacobian ``G`` (5 x nv): relative-velocity rows 1..5, scaled by 1/L."""
    Gfull = mm(Xb, J[sys.cut_bodies[1]]) - mm(Xa, J[sys.cut_bodies[0]])
    G = np.zeros((5, J.shape[2]))
    for r in range(5):
        G[r] = Gfull[r + 1]
    G[2:] /= sys.cut_length
    return G


@njit(cache=True)
def closure_bias(
    sys: System, Xa: np.ndarray, Xb: np.ndarray, vb: np.ndarray, a0: np.ndarray
) -> np.ndarray:
    """``G_dot v`` (5, scaled): closure-row acceleration when ``v_dot = 0``.

    ``a0`` are the body spatial accelerations with zero joint and root acceleration. The
    derivative of the relative velocity in the moving F_a coordinates is
    ``FaX_b a_b - FaX_a a_a - v_Fa × v_rel``.
    """
    a = sys.cut_bodies[0]
    b = sys.cut_bodies[1]
    vFa = np.empty(6)
    vrel = np.empty(6)
    t = np.empty(6)
    full = np.empty(6)
    X = np.empty((6, 6))
    mv_to(Xa, vb[a], vFa)
    mv_to(Xb, vb[b], vrel)
    np.subtract(vrel, vFa, vrel)
    mv_to(Xb, a0[b], full)
    mv_to(Xa, a0[a], t)
    np.subtract(full, t, full)
    crm_to(vFa, X)
    mv_to(X, vrel, t)
    np.subtract(full, t, full)
    out = full[1:]
    out[2:] /= sys.cut_length
    return out


@njit(cache=True)
def cut_angle(sys: System, R: np.ndarray, p: np.ndarray) -> float:
    """Rotation (rad, in (-pi, pi]) of F_b about F_a's x axis: the cut fold's angle."""
    Rr, _ = relative_pose(sys, R, p)
    return np.arctan2(Rr[2, 1], Rr[1, 1])


@njit(cache=True)
def closure_error(
    sys: System, R: np.ndarray, p: np.ndarray, vb: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float, float]:
    """World-frame closure errors: ``(pos[6] m|rad, vel[6] m/s|rad/s, gap m, gap rate m/s)``."""
    Ra, pa, Rb, pb = cut_frames(sys, R, p)
    Rr = tmm(Ra, Rb)
    theta = np.arctan2(Rr[2, 1], Rr[1, 1])
    pos = np.zeros(6)
    pos[:3] = pb - pa
    pos[3:] = mv(Ra, rotation_vector(mm(Rr, rot_axis(0, -theta))))
    Xa, Xb = cut_transforms(sys, R, p)
    vrel = relative_velocity(sys, Xa, Xb, vb)
    vrel[0] = 0.0  # the joint's own rotation rate is free
    vel = np.zeros(6)
    vel[:3] = mv(Ra, vrel[3:])
    vel[3:] = mv(Ra, vrel[:3])
    # end points of the cut fold edge: the frame origins and the points L along their x axes
    far = sys.cut_length * (Rb[:, 0] - Ra[:, 0])
    gap = max(np.sqrt(dot(pos[:3], pos[:3])), np.sqrt(dot(pos[:3] + far, pos[:3] + far)))
    far_rate = vrel[3:] + cross(vrel[:3], np.array([sys.cut_length, 0.0, 0.0]))
    gap_rate = max(np.sqrt(dot(vrel[3:], vrel[3:])), np.sqrt(dot(far_rate, far_rate)))
    return pos, vel, gap, gap_rate
