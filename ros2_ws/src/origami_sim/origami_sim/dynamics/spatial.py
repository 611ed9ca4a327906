"""Spatial (6-D) vector algebra in Featherstone's conventions, and attitude (MRP) maths.

Spatial motion vectors are ``[angular; linear]`` (rad/s, m/s), spatial force vectors
``[moment; force]`` (N·m, N); both are expressed in a frame's coordinates with that frame's
origin as reference point. A motion transform ``BX_A`` (6x6) maps A-coordinates to
B-coordinates; it is built from ``E`` (the 3x3 rotation taking A-coordinates to B-coordinates)
and ``r`` (B's origin in A-coordinates, m): ``BX_A = [[E, 0], [-E [r×], E]]``. The matching
force transform is ``BX*_A = BX_A^-T``; in particular ``AX*_B = (BX_A)^T``.

A pose ``(R, p)`` of frame B in frame A is the active rotation of B's axes in A (columns are
B's axes in A-coordinates) and B's origin in A (m); then ``E = R^T`` and ``r = p``.

Attitude: modified Rodrigues parameters ``sigma = axis * tan(angle / 4)`` of the active rotation
``R(sigma)`` (body axes in world coordinates). ``|sigma| <= 1`` is kept by switching to the
shadow set ``-sigma / |sigma|^2`` (same attitude). Kinematics with the body-frame angular
velocity ``omega``: ``sigma_dot = B(sigma) omega``, ``B = ((1 - s²) I + 2 [sigma×] + 2 sigma sigma^T) / 4``.

Every function is numba-``njit`` compiled (cache on disk); the same maths runs interpreted
through ``.py_func`` (see :mod:`origami_sim.dynamics.backend`).
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.linalg import dot, mm, mm_to


@njit(cache=True)
def skew(v: np.ndarray) -> np.ndarray:
    """The 3x3 cross-product matrix ``[v×]`` (``[v×] w = v × w``)."""
    m = np.zeros((3, 3))
    m[0, 1] = -v[2]
    m[0, 2] = v[1]
    m[1, 0] = v[2]
    m[1, 2] = -v[0]
    m[2, 0] = -v[1]
    m[2, 1] = v[0]
    return m


@njit(cache=True)
def rot_axis(k: int, angle: float) -> np.ndarray:
    """Active rotation by ``angle`` (rad) about coordinate axis ``k`` (0, 1, 2)."""
    c = np.cos(angle)
    s = np.sin(angle)
    r = np.eye(3)
    i = (k + 1) % 3
    j = (k + 2) % 3
    r[i, i] = c
    r[j, j] = c
    r[i, j] = -s
    r[j, i] = s
    return r


@njit(cache=True)
def rot_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """Active rotation by ``angle`` (rad) about the unit vector ``axis`` (Rodrigues)."""
    k = skew(axis)
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * mm(k, k)


@njit(cache=True)
def skew_to(v: np.ndarray, m: np.ndarray) -> None:
    """``m[:] = [v×]`` (3x3) in place."""
    m[0, 0] = 0.0
    m[0, 1] = -v[2]
    m[0, 2] = v[1]
    m[1, 0] = v[2]
    m[1, 1] = 0.0
    m[1, 2] = -v[0]
    m[2, 0] = -v[1]
    m[2, 1] = v[0]
    m[2, 2] = 0.0


@njit(cache=True)
def xform_to(E: np.ndarray, r: np.ndarray, X: np.ndarray) -> None:
    """``X[:] = BX_A`` (6x6) in place from rotation ``E`` (A->B coordinates) and B's origin ``r`` in A."""
    K = X[:3, 3:]  # the upper-right block holds [r×] until it is zeroed
    skew_to(r, K)
    mm_to(E, K, X[3:, :3])
    for a in range(3):
        for b in range(3):
            X[3 + a, b] = -X[3 + a, b]
            X[a, 3 + b] = 0.0
            X[a, b] = E[a, b]
            X[3 + a, 3 + b] = E[a, b]


@njit(cache=True)
def xform(E: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Motion transform ``BX_A`` from rotation ``E`` (A->B coordinates) and B's origin ``r`` in A."""
    X = np.empty((6, 6))
    xform_to(E, r, X)
    return X


@njit(cache=True)
def xform_from_pose_to(R: np.ndarray, p: np.ndarray, X: np.ndarray) -> None:
    """``X[:] = BX_A`` in place for the pose ``(R, p)`` of frame B in frame A."""
    xform_to(R.T, p, X)


@njit(cache=True)
def xform_from_pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``BX_A`` for the pose ``(R, p)`` of frame B in frame A."""
    X = np.empty((6, 6))
    xform_from_pose_to(R, p, X)
    return X


@njit(cache=True)
def xform_to_pose_to(R: np.ndarray, p: np.ndarray, X: np.ndarray) -> None:
    """``X[:] = AX_B`` (B-coordinates to A-coordinates) in place for the pose ``(R, p)`` of B in A."""
    K = X[:3, 3:]  # the upper-right block holds [p×] until it is zeroed
    skew_to(p, K)
    mm_to(K, R, X[3:, :3])
    for a in range(3):
        for b in range(3):
            X[a, 3 + b] = 0.0
            X[a, b] = R[a, b]
            X[3 + a, 3 + b] = R[a, b]


@njit(cache=True)
def xform_to_pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``AX_B`` (B-coordinates to A-coordinates) for the pose ``(R, p)`` of B in A."""
    X = np.empty((6, 6))
    xform_to_pose_to(R, p, X)
    return X


@njit(cache=True)
def crm_to(v: np.ndarray, m: np.ndarray) -> None:
    """``m[:] = [v×]``, the spatial motion cross-product matrix (6x6), in place."""
    m[:] = 0.0
    for o in range(0, 6, 3):
        m[o, o + 1] = -v[2]
        m[o, o + 2] = v[1]
        m[o + 1, o] = v[2]
        m[o + 1, o + 2] = -v[0]
        m[o + 2, o] = -v[1]
        m[o + 2, o + 1] = v[0]
    m[3, 1] = -v[5]
    m[3, 2] = v[4]
    m[4, 0] = v[5]
    m[4, 2] = -v[3]
    m[5, 0] = -v[4]
    m[5, 1] = v[3]


@njit(cache=True)
def crm(v: np.ndarray) -> np.ndarray:
    """Spatial motion cross-product matrix ``[v×]`` (6x6)."""
    m = np.empty((6, 6))
    crm_to(v, m)
    return m


@njit(cache=True)
def crf_to(v: np.ndarray, m: np.ndarray) -> None:
    """``m[:] = [v×*] = -[v×]^T``, the spatial force cross-product matrix (6x6), in place."""
    crm_to(v, m)
    for i in range(6):
        for j in range(i + 1):
            t = m[i, j]
            m[i, j] = -m[j, i]
            m[j, i] = -t


@njit(cache=True)
def crf(v: np.ndarray) -> np.ndarray:
    """Spatial force cross-product matrix ``[v×*] = -[v×]^T`` (6x6)."""
    m = np.empty((6, 6))
    crf_to(v, m)
    return m


@njit(cache=True)
def spatial_inertia(mass: float, com: np.ndarray, inertia_com: np.ndarray) -> np.ndarray:
    """Spatial inertia (6x6) about the frame origin from mass (kg), CoM (m) and CoM inertia (kg·m²)."""
    c = skew(com)
    M = np.zeros((6, 6))
    M[:3, :3] = inertia_com + mass * mm(c, c.T)
    M[:3, 3:] = mass * c
    M[3:, :3] = mass * c.T
    M[3:, 3:] = mass * np.eye(3)
    return M


@njit(cache=True)
def mrp_to_rot(sigma: np.ndarray) -> np.ndarray:
    """Active rotation matrix (body axes in world) of the MRP ``sigma``."""
    s2 = dot(sigma, sigma)
    S = skew(sigma)
    return np.eye(3) + (8.0 * mm(S, S) + 4.0 * (1.0 - s2) * S) / (1.0 + s2) ** 2


@njit(cache=True)
def rot_to_mrp(R: np.ndarray) -> np.ndarray:
    """MRP with ``|sigma| <= 1`` of the active rotation ``R`` (via the unit quaternion, w >= 0)."""
    q = rot_to_quat(R)
    return q[:3] / (1.0 + q[3])


@njit(cache=True)
def rot_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``[x, y, z, w]`` (w >= 0) of the active rotation ``R`` (Shepperd's method)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    q = np.zeros(4)
    if tr > 0.0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q[3] = 0.25 * s
        q[0] = (R[2, 1] - R[1, 2]) / s
        q[1] = (R[0, 2] - R[2, 0]) / s
        q[2] = (R[1, 0] - R[0, 1]) / s
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q[3] = (R[2, 1] - R[1, 2]) / s
        q[0] = 0.25 * s
        q[1] = (R[0, 1] + R[1, 0]) / s
        q[2] = (R[0, 2] + R[2, 0]) / s
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q[3] = (R[0, 2] - R[2, 0]) / s
        q[0] = (R[0, 1] + R[1, 0]) / s
        q[1] = 0.25 * s
        q[2] = (R[1, 2] + R[2, 1]) / s
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q[3] = (R[1, 0] - R[0, 1]) / s
        q[0] = (R[0, 2] + R[2, 0]) / s
        q[1] = (R[1, 2] + R[2, 1]) / s
        q[2] = 0.25 * s
    if q[3] < 0.0:
        q = -q
    return q / np.sqrt(dot(q, q))


@njit(cache=True)
def mrp_rate_matrix(sigma: np.ndarray) -> np.ndarray:
    """``B(sigma)`` with ``sigma_dot = B(sigma) omega_body``."""
    s2 = dot(sigma, sigma)
    return ((1.0 - s2) * np.eye(3) + 2.0 * skew(sigma) + 2.0 * np.outer(sigma, sigma)) / 4.0


@njit(cache=True)
def mrp_shadow(sigma: np.ndarray) -> np.ndarray:
    """The shadow set ``-sigma / |sigma|^2`` when ``|sigma| > 1``, else ``sigma`` unchanged."""
    s2 = dot(sigma, sigma)
    if s2 > 1.0:
        return -sigma / s2
    return sigma.copy()


@njit(cache=True)
def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Rotation vector (axis × angle, rad, angle in [0, pi]) of the rotation ``R``."""
    q = rot_to_quat(R)
    n = np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2)
    if n < 1e-300:
        return np.zeros(3)
    return q[:3] * (2.0 * np.arctan2(n, q[3]) / n)
