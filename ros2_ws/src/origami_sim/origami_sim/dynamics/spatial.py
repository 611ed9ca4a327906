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

The compiled kernels (``*_into``) write into a caller's buffer and are what the step loop
uses. The value-returning functions at the bottom are plain-Python conveniences for model
building, analysis and tests: each allocates its result and calls the one kernel.
"""

import numpy as np

from origami_sim.dynamics.linalg import dot
from origami_sim.numba_cache import kernel


@kernel
def skew_into(v: np.ndarray, m: np.ndarray) -> None:
    """``m[:] = [v×]`` (3x3): ``[v×] w = v × w``."""
    m[0, 0] = 0.0
    m[0, 1] = -v[2]
    m[0, 2] = v[1]
    m[1, 0] = v[2]
    m[1, 1] = 0.0
    m[1, 2] = -v[0]
    m[2, 0] = -v[1]
    m[2, 1] = v[0]
    m[2, 2] = 0.0


@kernel
def rot_axis_into(k: int, angle: float, r: np.ndarray) -> None:
    """``r[:] =`` the active rotation by ``angle`` (rad) about coordinate axis ``k`` (0, 1, 2)."""
    c = np.cos(angle)
    s = np.sin(angle)
    for a in range(3):
        for b in range(3):
            r[a, b] = 1.0 if a == b else 0.0
    i = (k + 1) % 3
    j = (k + 2) % 3
    r[i, i] = c
    r[j, j] = c
    r[i, j] = -s
    r[j, i] = s


@kernel
def rot_about_into(axis: np.ndarray, angle: float, r: np.ndarray) -> None:
    """``r[:] =`` the active rotation by ``angle`` (rad) about unit ``axis`` (Rodrigues' formula)."""
    s = np.sin(angle)
    c1 = 1.0 - np.cos(angle)
    x, y, z = axis[0], axis[1], axis[2]
    # R = I + sin(a) [k×] + (1 - cos(a)) [k×]^2,  [k×]^2 = k k^T - I
    r[0, 0] = 1.0 + c1 * (x * x - 1.0)
    r[1, 1] = 1.0 + c1 * (y * y - 1.0)
    r[2, 2] = 1.0 + c1 * (z * z - 1.0)
    r[0, 1] = -s * z + c1 * x * y
    r[1, 0] = s * z + c1 * x * y
    r[0, 2] = s * y + c1 * x * z
    r[2, 0] = -s * y + c1 * x * z
    r[1, 2] = -s * x + c1 * y * z
    r[2, 1] = s * x + c1 * y * z


@kernel
def mrp_to_rot_into(sigma: np.ndarray, R: np.ndarray) -> None:
    """``R[:] =`` the active rotation (body axes in world) of the MRP ``sigma``.

    ``R = I + (8 [s×]^2 + 4 (1 - s²) [s×]) / (1 + s²)^2``, ``[s×]^2 = s s^T - s² I``.
    """
    s2 = dot(sigma, sigma)
    d = 1.0 / (1.0 + s2) ** 2
    a = 4.0 * (1.0 - s2) * d
    b = 8.0 * d
    for i in range(3):
        for j in range(3):
            R[i, j] = b * sigma[i] * sigma[j] + (1.0 - b * s2 if i == j else 0.0)
    R[0, 1] -= a * sigma[2]
    R[1, 0] += a * sigma[2]
    R[0, 2] += a * sigma[1]
    R[2, 0] -= a * sigma[1]
    R[1, 2] -= a * sigma[0]
    R[2, 1] += a * sigma[0]


@kernel
def rot_to_quat_into(R: np.ndarray, q: np.ndarray) -> None:
    """``q[:] =`` the unit quaternion ``[x, y, z, w]`` (w >= 0) of ``R`` (Shepperd's method)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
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
    n = np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    if q[3] < 0.0:
        n = -n
    for k in range(4):
        q[k] /= n


@kernel
def rot_to_mrp_into(R: np.ndarray, quat: np.ndarray, sigma: np.ndarray) -> None:
    """``sigma[:] =`` the MRP with ``|sigma| <= 1`` of ``R`` (``quat`` [4] is scratch)."""
    rot_to_quat_into(R, quat)
    for k in range(3):
        sigma[k] = quat[k] / (1.0 + quat[3])


@kernel
def mrp_rate_into(sigma: np.ndarray, omega: np.ndarray, out: np.ndarray) -> None:
    """``out[:] = B(sigma) omega``: the MRP rate for the body-frame angular velocity ``omega``."""
    s2 = dot(sigma, sigma)
    so = dot(sigma, omega)
    cx = sigma[1] * omega[2] - sigma[2] * omega[1]
    cy = sigma[2] * omega[0] - sigma[0] * omega[2]
    cz = sigma[0] * omega[1] - sigma[1] * omega[0]
    out[0] = 0.25 * ((1.0 - s2) * omega[0] + 2.0 * cx + 2.0 * sigma[0] * so)
    out[1] = 0.25 * ((1.0 - s2) * omega[1] + 2.0 * cy + 2.0 * sigma[1] * so)
    out[2] = 0.25 * ((1.0 - s2) * omega[2] + 2.0 * cz + 2.0 * sigma[2] * so)


@kernel
def mrp_shadow_into(sigma: np.ndarray) -> bool:
    """Switch ``sigma`` in place to its shadow set ``-sigma / |sigma|^2`` when ``|sigma| > 1``;
    returns whether it switched."""
    s2 = dot(sigma, sigma)
    if s2 > 1.0:
        for k in range(3):
            sigma[k] = -sigma[k] / s2
        return True
    return False


@kernel
def xform_pose_into(R: np.ndarray, p: np.ndarray, X: np.ndarray) -> None:
    """``X[:] = BX_A`` for the pose ``(R, p)`` of B in A: ``E = R^T``, ``r = p``."""
    for a in range(3):
        for b in range(3):
            X[a, b] = R[b, a]
            X[3 + a, 3 + b] = R[b, a]
            X[a, 3 + b] = 0.0
    # lower-left block -E [p×]: row a is -(e^T [p×]) = -(e × p)^T with e = R[:, a] (row a of E)
    for a in range(3):
        e0, e1, e2 = R[0, a], R[1, a], R[2, a]
        X[3 + a, 0] = -(e1 * p[2] - e2 * p[1])
        X[3 + a, 1] = -(e2 * p[0] - e0 * p[2])
        X[3 + a, 2] = -(e0 * p[1] - e1 * p[0])


@kernel
def xform_inverse_pose_into(R: np.ndarray, p: np.ndarray, X: np.ndarray) -> None:
    """``X[:] = AX_B`` (B-coordinates to A-coordinates) for the pose ``(R, p)`` of B in A.

    ``AX_B = [[R, 0], [[p×] R, R]]``.
    """
    for a in range(3):
        for b in range(3):
            X[a, b] = R[a, b]
            X[3 + a, 3 + b] = R[a, b]
            X[a, 3 + b] = 0.0
    for b in range(3):
        r0, r1, r2 = R[0, b], R[1, b], R[2, b]
        X[3, b] = p[1] * r2 - p[2] * r1
        X[4, b] = p[2] * r0 - p[0] * r2
        X[5, b] = p[0] * r1 - p[1] * r0


@kernel
def xform_motion_into(E: np.ndarray, r: np.ndarray, m: np.ndarray, out: np.ndarray) -> None:
    """``out[:] = X m`` for ``X = [[E, 0], [-E [r×], E]]`` given as ``(E, r)`` (no 6x6 formed).

    ``X [w; v] = [E w; E (v - r × w)]``: 24 multiply-adds instead of the dense product's 36.
    """
    w0, w1, w2 = m[0], m[1], m[2]
    t0 = m[3] - (r[1] * w2 - r[2] * w1)  # v - r × w
    t1 = m[4] - (r[2] * w0 - r[0] * w2)
    t2 = m[5] - (r[0] * w1 - r[1] * w0)
    for a in range(3):
        out[a] = E[a, 0] * w0 + E[a, 1] * w1 + E[a, 2] * w2
        out[3 + a] = E[a, 0] * t0 + E[a, 1] * t1 + E[a, 2] * t2


@kernel
def xform_force_transpose_cols_into(E: np.ndarray, r: np.ndarray, F: np.ndarray, c0: int, c1: int,
                                    out: np.ndarray) -> None:
    """``out[:, c] = X^T F[:, c]`` for columns ``c0 <= c < c1`` and ``X = (E, r)``: B-coordinates
    forces carried to A-coordinates, the column loop innermost (it vectorises across them).

    ``X^T = [[E^T, [r×] E^T], [0, E^T]]``, so ``X^T [n; f] = [E^T n + r × E^T f; E^T f]``.
    """
    for a in range(3):
        for c in range(c0, c1):
            out[a, c] = E[0, a] * F[0, c] + E[1, a] * F[1, c] + E[2, a] * F[2, c]
            out[3 + a, c] = E[0, a] * F[3, c] + E[1, a] * F[4, c] + E[2, a] * F[5, c]
    for c in range(c0, c1):
        g0, g1, g2 = out[3, c], out[4, c], out[5, c]
        out[0, c] += r[1] * g2 - r[2] * g1
        out[1, c] += r[2] * g0 - r[0] * g2
        out[2, c] += r[0] * g1 - r[1] * g0


@kernel
def xform_motion_cols_into(E: np.ndarray, r: np.ndarray, M: np.ndarray, c0: int, c1: int,
                           out: np.ndarray) -> None:
    """``out[:, c] = X M[:, c]`` for columns ``c0 <= c < c1`` (:func:`xform_motion_into` on each;
    ``X [w; v] = [E w; E (v - r × w)]``)."""
    for c in range(c0, c1):
        w0, w1, w2 = M[0, c], M[1, c], M[2, c]
        t0 = M[3, c] - (r[1] * w2 - r[2] * w1)  # v - r × w
        t1 = M[4, c] - (r[2] * w0 - r[0] * w2)
        t2 = M[5, c] - (r[0] * w1 - r[1] * w0)
        for a in range(3):
            out[a, c] = E[a, 0] * w0 + E[a, 1] * w1 + E[a, 2] * w2
            out[3 + a, c] = E[a, 0] * t0 + E[a, 1] * t1 + E[a, 2] * t2


@kernel
def xform_compose_into(E1: np.ndarray, r1: np.ndarray, E2: np.ndarray, r2: np.ndarray,
                       E: np.ndarray, r: np.ndarray) -> None:
    """``(E, r)`` of the product ``X1 X2`` of two motion transforms given as ``(E, r)`` pairs.

    ``X1 X2 = [[E1 E2, 0], [-E1 E2 [(r2 + E2^T r1)×], E1 E2]]``, so ``E = E1 E2`` and
    ``r = r2 + E2^T r1``. ``E``, ``r`` must not overlap the operands.
    """
    for a in range(3):
        for b in range(3):
            E[a, b] = E1[a, 0] * E2[0, b] + E1[a, 1] * E2[1, b] + E1[a, 2] * E2[2, b]
        r[a] = r2[a] + E2[0, a] * r1[0] + E2[1, a] * r1[1] + E2[2, a] * r1[2]


@kernel
def xform_inertia_into(E: np.ndarray, r: np.ndarray, inertia: np.ndarray, W: np.ndarray,
                       out: np.ndarray) -> None:
    """``out[:] = X^T I X`` for a symmetric 6x6 inertia ``I`` and ``X = (E, r)`` (``W`` scratch).

    An inertia in B-coordinates carried to A-coordinates without forming ``X``: with
    ``X = diag(E, E) T``, ``T = [[1, 0], [-[r×], 1]]``, first the rotation
    ``diag(E, E)^T I diag(E, E) = [[A', B'], [B'^T, C']]`` (``A' = E^T A E`` etc.), then the
    shift ``T^T (.) T = [[A' + [r×] B'^T - Z [r×], Z], [Z^T, C']]`` with ``Z = B' + [r×] C'``.
    About 250 multiply-adds instead of the dense product's 432.
    """
    for a in range(6):  # W = I diag(E, E)
        for b0 in range(0, 6, 3):
            for b in range(3):
                W[a, b0 + b] = (inertia[a, b0] * E[0, b] + inertia[a, b0 + 1] * E[1, b]
                                + inertia[a, b0 + 2] * E[2, b])
    for a in range(3):  # A', B', C' = blocks of diag(E, E)^T W
        for b in range(6):
            out[a, b] = E[0, a] * W[0, b] + E[1, a] * W[1, b] + E[2, a] * W[2, b]
        for b in range(3, 6):
            out[3 + a, b] = E[0, a] * W[3, b] + E[1, a] * W[4, b] + E[2, a] * W[5, b]
    r0, r1, r2 = r[0], r[1], r[2]
    for b in range(3):  # W[:3, b] = column b of [r×] B'^T = r × (row b of B')
        z0, z1, z2 = out[b, 3], out[b, 4], out[b, 5]
        W[0, b] = r1 * z2 - r2 * z1
        W[1, b] = r2 * z0 - r0 * z2
        W[2, b] = r0 * z1 - r1 * z0
    for b in range(3):  # Z = B' + [r×] C', column by column
        c0, c1, c2 = out[3, 3 + b], out[4, 3 + b], out[5, 3 + b]
        out[0, 3 + b] += r1 * c2 - r2 * c1
        out[1, 3 + b] += r2 * c0 - r0 * c2
        out[2, 3 + b] += r0 * c1 - r1 * c0
    for a in range(3):  # A' + [r×] B'^T - Z [r×] (row a of Z [r×] is (row a of Z) × r); Z^T
        z0, z1, z2 = out[a, 3], out[a, 4], out[a, 5]
        out[a, 0] += W[a, 0] - (z1 * r2 - z2 * r1)
        out[a, 1] += W[a, 1] - (z2 * r0 - z0 * r2)
        out[a, 2] += W[a, 2] - (z0 * r1 - z1 * r0)
        out[3, a] = z0
        out[4, a] = z1
        out[5, a] = z2


@kernel
def crm_mv_into(v: np.ndarray, m: np.ndarray, out: np.ndarray) -> None:
    """``out[:] = v × m`` (spatial motion cross product, Featherstone's ``crm(v) m``)."""
    w0, w1, w2, l0, l1, l2 = v[0], v[1], v[2], v[3], v[4], v[5]
    a0, a1, a2, b0, b1, b2 = m[0], m[1], m[2], m[3], m[4], m[5]
    out[0] = w1 * a2 - w2 * a1
    out[1] = w2 * a0 - w0 * a2
    out[2] = w0 * a1 - w1 * a0
    out[3] = w1 * b2 - w2 * b1 + l1 * a2 - l2 * a1
    out[4] = w2 * b0 - w0 * b2 + l2 * a0 - l0 * a2
    out[5] = w0 * b1 - w1 * b0 + l0 * a1 - l1 * a0


@kernel
def crf_mv_into(v: np.ndarray, f: np.ndarray, out: np.ndarray) -> None:
    """``out[:] = v ×* f`` (spatial force cross product, Featherstone's ``crf(v) f``)."""
    w0, w1, w2, l0, l1, l2 = v[0], v[1], v[2], v[3], v[4], v[5]
    n0, n1, n2, f0, f1, f2 = f[0], f[1], f[2], f[3], f[4], f[5]
    out[0] = w1 * n2 - w2 * n1 + l1 * f2 - l2 * f1
    out[1] = w2 * n0 - w0 * n2 + l2 * f0 - l0 * f2
    out[2] = w0 * n1 - w1 * n0 + l0 * f1 - l1 * f0
    out[3] = w1 * f2 - w2 * f1
    out[4] = w2 * f0 - w0 * f2
    out[5] = w0 * f1 - w1 * f0


@kernel
def rotation_vector_into(R: np.ndarray, quat: np.ndarray, out: np.ndarray) -> None:
    """``out[:] =`` the rotation vector (axis × angle, angle in [0, pi]) of ``R`` (``quat`` scratch)."""
    rot_to_quat_into(R, quat)
    n = np.sqrt(quat[0] ** 2 + quat[1] ** 2 + quat[2] ** 2)
    f = 0.0 if n < 1e-300 else 2.0 * np.arctan2(n, quat[3]) / n
    for k in range(3):
        out[k] = quat[k] * f


# ------------------------------------------------------------- conveniences (plain Python)
def skew(v: np.ndarray) -> np.ndarray:
    """The 3x3 cross-product matrix ``[v×]``."""
    m = np.empty((3, 3))
    skew_into(np.asarray(v, float), m)
    return m


def rot_axis(k: int, angle: float) -> np.ndarray:
    """Active rotation by ``angle`` (rad) about coordinate axis ``k``."""
    r = np.empty((3, 3))
    rot_axis_into(k, float(angle), r)
    return r


def rot_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """Active rotation by ``angle`` (rad) about the unit vector ``axis``."""
    r = np.empty((3, 3))
    rot_about_into(np.asarray(axis, float), float(angle), r)
    return r


def spatial_inertia(mass: float, com: np.ndarray, inertia_com: np.ndarray) -> np.ndarray:
    """Spatial inertia (6x6) about the frame origin from mass (kg), CoM (m) and CoM inertia (kg·m²).

    ``I = [[I_c + m [c×][c×]^T, m [c×]], [m [c×]^T, m 1]]``.
    """
    c = skew(com)
    M = np.zeros((6, 6))
    M[:3, :3] = np.asarray(inertia_com, float) + mass * c @ c.T
    M[:3, 3:] = mass * c
    M[3:, :3] = mass * c.T
    M[3:, 3:] = mass * np.eye(3)
    return M


def mrp_to_rot(sigma: np.ndarray) -> np.ndarray:
    """Active rotation matrix (body axes in world) of the MRP ``sigma``."""
    R = np.empty((3, 3))
    mrp_to_rot_into(np.ascontiguousarray(sigma, float), R)
    return R


def rot_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``[x, y, z, w]`` (w >= 0) of the active rotation ``R``."""
    q = np.empty(4)
    rot_to_quat_into(np.ascontiguousarray(R, float), q)
    return q


def rot_to_mrp(R: np.ndarray) -> np.ndarray:
    """MRP with ``|sigma| <= 1`` of the active rotation ``R``."""
    q = rot_to_quat(R)
    return q[:3] / (1.0 + q[3])


def mrp_rate_matrix(sigma: np.ndarray) -> np.ndarray:
    """``B(sigma)`` with ``sigma_dot = B(sigma) omega_body`` (columns = the kernel on unit rates)."""
    B = np.empty((3, 3))
    s = np.ascontiguousarray(sigma, float)
    for k in range(3):
        col = np.empty(3)
        mrp_rate_into(s, np.eye(3)[k].copy(), col)
        B[:, k] = col
    return B


def mrp_shadow(sigma: np.ndarray) -> np.ndarray:
    """The shadow set ``-sigma / |sigma|^2`` when ``|sigma| > 1``, else a copy of ``sigma``."""
    s = np.array(sigma, float)
    mrp_shadow_into(s)
    return s


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Rotation vector (axis × angle, rad, angle in [0, pi]) of the rotation ``R``."""
    out = np.empty(3)
    rotation_vector_into(np.ascontiguousarray(R, float), np.empty(4), out)
    return out


def xform_from_pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``BX_A`` for the pose ``(R, p)`` of frame B in frame A."""
    X = np.empty((6, 6))
    xform_pose_into(np.ascontiguousarray(R, float), np.ascontiguousarray(p, float), X)
    return X


def xform_to_pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``AX_B`` (B-coordinates to A-coordinates) for the pose ``(R, p)`` of B in A."""
    X = np.empty((6, 6))
    xform_inverse_pose_into(np.ascontiguousarray(R, float), np.ascontiguousarray(p, float), X)
    return X

