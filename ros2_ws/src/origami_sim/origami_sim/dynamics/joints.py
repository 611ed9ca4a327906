"""The hinge joint: 1-2-3 Euler angles plus translation of frame A1 relative to frame A0.

One joint model covers every joint of the vertex. Its full state is the hinge state of
MODEL.md Eq. 1, ``q6 = [theta1, theta2, theta3 (rad), delta1, delta2, delta3 (m)]``:

- orientation of A1 in A0: ``R = R1(theta1) R2(theta2) R3(theta3)`` (active rotations about the
  current axes 1, 2, 3 in turn, i.e. intrinsic 1-2-3 Euler angles; axis 1 = a01, the fold axis);
- origin of A1 in A0: ``delta`` (m), in A0 coordinates (A1 coincides with A0 when deployed).

A joint frees a subset of the six components; the others are frozen at fixed values:
revolute fold = ``[theta1]``; 4-DOF tape hinge = ``[theta1, theta2, delta2, delta3]``;
general 6-DOF joint = all six. The joint rates are the hinge-state rates ``q6_dot``, so the
generalized force of the joint is exactly the hinge load conjugate to ``q6`` (power = load · q6_dot).

Motion subspace ``S`` (6x6, columns per component) and bias ``c_J = (d/dt S) q_dot`` are
expressed in A1 coordinates with A1's origin as reference point (Featherstone's convention:
``v_J = S q_dot``; the derivative is taken of A1-coordinates).
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.linalg import cross_to, mm, tmv_to
from origami_sim.dynamics.spatial import rot_axis

_E2 = np.array([0.0, 1.0, 0.0])
_E3 = np.array([0.0, 0.0, 1.0])
"""Unit axes 2 and 3 (compile-time constants of the joint-bias kernel)."""


@njit(cache=True)
def euler123(theta: np.ndarray) -> np.ndarray:
    """``R1(theta1) R2(theta2) R3(theta3)``: orientation of A1 in A0 (rad in)."""
    return mm(mm(rot_axis(0, theta[0]), rot_axis(1, theta[1])), rot_axis(2, theta[2]))


@njit(cache=True)
def euler123_from_rot(R: np.ndarray) -> np.ndarray:
    """1-2-3 Euler angles (rad) of ``R``; theta1, theta3 in (-pi, pi], theta2 in [-pi/2, pi/2]."""
    th = np.zeros(3)
    th[0] = np.arctan2(-R[1, 2], R[2, 2])
    th[1] = np.arctan2(R[0, 2], np.sqrt(R[1, 2] ** 2 + R[2, 2] ** 2))
    th[2] = np.arctan2(-R[0, 1], R[0, 0])
    return th


@njit(cache=True)
def hinge_rotations(q6: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(R2(theta2), R3(theta3), R)`` with ``R = R1 R2 R3`` the orientation of A1 in A0."""
    R2 = rot_axis(1, q6[1])
    R3 = rot_axis(2, q6[2])
    return R2, R3, mm(mm(rot_axis(0, q6[0]), R2), R3)


@njit(cache=True)
def motion_subspace_to(R2: np.ndarray, R3: np.ndarray, R: np.ndarray, S: np.ndarray) -> None:
    """``S[:] =`` the motion subspace (6x6) from the :func:`hinge_rotations` of ``q6``, in place."""
    S[:] = 0.0
    tmv_to(R3, R2[0], S[:3, 0])
    S[:3, 1] = R3.T[:, 1]
    S[2, 2] = 1.0
    for k in range(3):
        S[3:, 3 + k] = R[k, :]  # (R^T e_k): delta_dot expressed in A1


@njit(cache=True)
def hinge_motion_subspace(q6: np.ndarray) -> np.ndarray:
    """Motion subspace ``S`` (6x6): column k is the A1 spatial velocity per unit rate of ``q6[k]``."""
    R2, R3, R = hinge_rotations(q6)
    S = np.empty((6, 6))
    motion_subspace_to(R2, R3, R, S)
    return S


@njit(cache=True)
def hinge_bias_to(
    R2: np.ndarray, R3: np.ndarray, R: np.ndarray, qd6: np.ndarray, c: np.ndarray
) -> None:
    """``c[:] = c_J`` (6, A1 coordinates) from the :func:`hinge_rotations` and the rates, in place."""
    W = np.empty((5, 3))  # one work block instead of a temporary per vector operation
    s0 = W[0]
    t = W[1]
    ds0 = W[2]
    ds1 = W[3]
    omega = W[4]
    s1 = R3.T[:, 1]
    tmv_to(R3, R2[0], s0)
    # d/dt(R3^T R2^T e1) and d/dt(R3^T e2), using d(R_k^T)/dt = -[e_k×] R_k^T theta_k_dot
    cross_to(_E3, s0, t)
    for k in range(3):
        ds0[k] = -qd6[2] * t[k]
    cross_to(_E2, R2[0], t)
    tmv_to(R3, t, omega)
    for k in range(3):
        ds0[k] = ds0[k] - qd6[1] * omega[k]
    cross_to(_E3, s1, t)
    for k in range(3):
        ds1[k] = -qd6[2] * t[k]
    for k in range(3):
        omega[k] = s0[k] * qd6[0] + s1[k] * qd6[1] + _E3[k] * qd6[2]
        c[k] = ds0[k] * qd6[0] + ds1[k] * qd6[1]
    tmv_to(R, qd6[3:], t)
    cross_to(omega, t, s0)
    for k in range(3):
        c[3 + k] = -s0[k]  # d/dt(R^T) delta_dot = -[omega×] R^T delta_dot


@njit(cache=True)
def hinge_bias(q6: np.ndarray, qd6: np.ndarray) -> np.ndarray:
    """``c_J = (d/dt S) q_dot`` (6) in A1 coordinates (rad/s², m/s²)."""
    R2, R3, R = hinge_rotations(q6)
    c = np.empty(6)
    hinge_bias_to(R2, R3, R, qd6, c)
    return c
