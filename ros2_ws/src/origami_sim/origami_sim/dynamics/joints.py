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

The compiled kernels (``*_into``) are the step loop's; the value-returning functions at the
bottom are plain-Python conveniences (model building, analysis, tests) around them.
"""

import numpy as np

from origami_sim.numba_cache import kernel


@kernel
def joint_rotations_into(q6: np.ndarray, R2: np.ndarray, R3: np.ndarray, RJ: np.ndarray) -> None:
    """``R2 = R2(theta2)``, ``R3 = R3(theta3)``, ``RJ = R1(theta1) R2 R3`` (A1 axes in A0)."""
    c1, s1 = np.cos(q6[0]), np.sin(q6[0])
    c2, s2 = np.cos(q6[1]), np.sin(q6[1])
    c3, s3 = np.cos(q6[2]), np.sin(q6[2])
    R2[0, 0], R2[0, 1], R2[0, 2] = c2, 0.0, s2
    R2[1, 0], R2[1, 1], R2[1, 2] = 0.0, 1.0, 0.0
    R2[2, 0], R2[2, 1], R2[2, 2] = -s2, 0.0, c2
    R3[0, 0], R3[0, 1], R3[0, 2] = c3, -s3, 0.0
    R3[1, 0], R3[1, 1], R3[1, 2] = s3, c3, 0.0
    R3[2, 0], R3[2, 1], R3[2, 2] = 0.0, 0.0, 1.0
    # R1 R2 R3 multiplied out
    RJ[0, 0] = c2 * c3
    RJ[0, 1] = -c2 * s3
    RJ[0, 2] = s2
    RJ[1, 0] = s1 * s2 * c3 + c1 * s3
    RJ[1, 1] = -s1 * s2 * s3 + c1 * c3
    RJ[1, 2] = -s1 * c2
    RJ[2, 0] = -c1 * s2 * c3 + s1 * s3
    RJ[2, 1] = c1 * s2 * s3 + s1 * c3
    RJ[2, 2] = c1 * c2


@kernel
def motion_subspace_into(R2: np.ndarray, R3: np.ndarray, RJ: np.ndarray, S: np.ndarray) -> None:
    """``S[:] =`` the joint's motion subspace (6x6, A1 coordinates), one column per component.

    Angular columns: ``R3^T R2^T e1``, ``R3^T e2``, ``e3``; linear columns ``R^T e_k``
    (``delta_dot`` is expressed in A0, the velocity in A1).
    """
    for a in range(6):
        for b in range(6):
            S[a, b] = 0.0
    # R3^T R2^T e1 = R3^T (row 0 of R2)
    S[0, 0] = R3[0, 0] * R2[0, 0] + R3[1, 0] * R2[0, 1] + R3[2, 0] * R2[0, 2]
    S[1, 0] = R3[0, 1] * R2[0, 0] + R3[1, 1] * R2[0, 1] + R3[2, 1] * R2[0, 2]
    S[2, 0] = R3[0, 2] * R2[0, 0] + R3[1, 2] * R2[0, 1] + R3[2, 2] * R2[0, 2]
    S[0, 1] = R3[1, 0]
    S[1, 1] = R3[1, 1]
    S[2, 1] = R3[1, 2]
    S[2, 2] = 1.0
    for k in range(3):
        for j in range(3):
            S[3 + j, 3 + k] = RJ[k, j]


@kernel
def joint_bias_into(
    R2: np.ndarray, R3: np.ndarray, RJ: np.ndarray, qd6: np.ndarray, c: np.ndarray
) -> None:
    """``c[:] = c_J = (d/dt S) q_dot`` (6, A1 coordinates; rad/s², m/s²).

    With ``s0 = R3^T R2^T e1``, ``s1 = R3^T e2`` and ``d(R_k^T)/dt = -[e_k×] R_k^T theta_k_dot``:
    ``ds0 = -qd3 e3 × s0 - qd2 R3^T (e2 × R2^T e1)``, ``ds1 = -qd3 e3 × s1``; angular part
    ``ds0 qd1 + ds1 qd2``; linear part ``d/dt(R^T) delta_dot = -omega × (R^T delta_dot)``.
    """
    a, b, d = qd6[0], qd6[1], qd6[2]
    s00 = R3[0, 0] * R2[0, 0] + R3[1, 0] * R2[0, 1] + R3[2, 0] * R2[0, 2]
    s01 = R3[0, 1] * R2[0, 0] + R3[1, 1] * R2[0, 1] + R3[2, 1] * R2[0, 2]
    s02 = R3[0, 2] * R2[0, 0] + R3[1, 2] * R2[0, 1] + R3[2, 2] * R2[0, 2]
    s10, s11, s12 = R3[1, 0], R3[1, 1], R3[1, 2]
    # e2 × (R2^T e1) with R2^T e1 = (R2[0,0], R2[0,1], R2[0,2]): (r2, 0, -r0)
    t0, t1, t2 = R2[0, 2], 0.0, -R2[0, 0]
    w0 = R3[0, 0] * t0 + R3[1, 0] * t1 + R3[2, 0] * t2  # R3^T t
    w1 = R3[0, 1] * t0 + R3[1, 1] * t1 + R3[2, 1] * t2
    w2 = R3[0, 2] * t0 + R3[1, 2] * t1 + R3[2, 2] * t2
    # e3 × s = (-s1, s0, 0)
    ds00 = -d * (-s01) - b * w0
    ds01 = -d * s00 - b * w1
    ds02 = -b * w2
    ds10 = -d * (-s11)
    ds11 = -d * s10
    c[0] = ds00 * a + ds10 * b
    c[1] = ds01 * a + ds11 * b
    c[2] = ds02 * a
    om0 = s00 * a + s10 * b
    om1 = s01 * a + s11 * b
    om2 = s02 * a + s12 * b + d
    # R^T delta_dot
    e0 = RJ[0, 0] * qd6[3] + RJ[1, 0] * qd6[4] + RJ[2, 0] * qd6[5]
    e1 = RJ[0, 1] * qd6[3] + RJ[1, 1] * qd6[4] + RJ[2, 1] * qd6[5]
    e2 = RJ[0, 2] * qd6[3] + RJ[1, 2] * qd6[4] + RJ[2, 2] * qd6[5]
    c[3] = -(om1 * e2 - om2 * e1)
    c[4] = -(om2 * e0 - om0 * e2)
    c[5] = -(om0 * e1 - om1 * e0)


# ------------------------------------------------------------- conveniences (plain Python)
def _rotations(q6: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    R2, R3, RJ = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    q = np.zeros(6)
    q[: len(q6)] = q6
    joint_rotations_into(q, R2, R3, RJ)
    return R2, R3, RJ


def euler123(theta: np.ndarray) -> np.ndarray:
    """``R1(theta1) R2(theta2) R3(theta3)``: orientation of A1 in A0 (rad in)."""
    return _rotations(np.asarray(theta, float)[:3])[2]


def euler123_from_rot(R: np.ndarray) -> np.ndarray:
    """1-2-3 Euler angles (rad) of ``R``; theta1, theta3 in (-pi, pi], theta2 in [-pi/2, pi/2]."""
    R = np.asarray(R, float)
    return np.array(
        [
            np.arctan2(-R[1, 2], R[2, 2]),
            np.arctan2(R[0, 2], np.sqrt(R[1, 2] ** 2 + R[2, 2] ** 2)),
            np.arctan2(-R[0, 1], R[0, 0]),
        ]
    )


def hinge_motion_subspace(q6: np.ndarray) -> np.ndarray:
    """Motion subspace ``S`` (6x6): column k is the A1 spatial velocity per unit rate of ``q6[k]``."""
    S = np.empty((6, 6))
    motion_subspace_into(*_rotations(np.asarray(q6, float)), S)
    return S


def hinge_bias(q6: np.ndarray, qd6: np.ndarray) -> np.ndarray:
    """``c_J = (d/dt S) q_dot`` (6) in A1 coordinates (rad/s², m/s²)."""
    c = np.empty(6)
    joint_bias_into(*_rotations(np.asarray(q6, float)), np.ascontiguousarray(qd6, float), c)
    return c
