"""Unit-quaternion helpers for the comparison, ``[x, y, z, w]`` (the ROS order).

Plain numpy on single quaternions: the comparator and the replay's measurement evaluate these
hundreds of times per second of bag time, where building ``scipy.spatial.transform.Rotation``
objects costs ten to fifty times more than the arithmetic.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def multiply(a: FloatArray, b: FloatArray) -> FloatArray:
    """Hamilton product ``a * b`` (rotation b, then a, as matrices ``R(a) R(b)``)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def conjugate(q: FloatArray) -> FloatArray:
    """The inverse rotation of a unit quaternion."""
    return np.array([-q[0], -q[1], -q[2], q[3]])


def relative(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a^-1 * b``: the rotation from frame a to frame b, expressed in a."""
    return multiply(conjugate(a), b)


def to_matrix(q: FloatArray) -> FloatArray:
    """Rotation matrix (3x3) of ``q / |q|``; raises ``ValueError`` for a zero or non-finite q."""
    n2 = float(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    if not (math.isfinite(n2) and n2 > 0.0):
        raise ValueError(f"quaternion {list(q)} has no rotation (zero or non-finite norm)")
    x, y, z, w = (float(c) for c in q)
    s = 2.0 / n2
    return np.array(
        [
            [1.0 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w)],
            [s * (x * y + z * w), 1.0 - s * (x * x + z * z), s * (y * z - x * w)],
            [s * (x * z - y * w), s * (y * z + x * w), 1.0 - s * (x * x + y * y)],
        ]
    )


def normalized(q: FloatArray) -> FloatArray:
    """``q / |q|``."""
    return np.asarray(q, dtype=np.float64) / math.sqrt(float(np.dot(q, q)))


def rotvec(q: FloatArray) -> FloatArray:
    """Rotation vector (axis times angle, rad, angle in [0, pi]) of a unit quaternion."""
    if q[3] < 0.0:
        q = -q
    s = math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2)
    if s < 1e-12:
        return 2.0 * q[:3]  # small-angle limit
    return (2.0 * math.atan2(s, q[3]) / s) * q[:3]


def from_rotvec(v: FloatArray) -> FloatArray:
    """Unit quaternion of a rotation vector (rad)."""
    angle = float(np.linalg.norm(v))
    if angle < 1e-12:
        return np.array([0.5 * v[0], 0.5 * v[1], 0.5 * v[2], 1.0])
    return np.concatenate([math.sin(0.5 * angle) / angle * v, [math.cos(0.5 * angle)]])


def angle_between(a: FloatArray, b: FloatArray) -> float:
    """Angle (rad, in [0, pi]) of the rotation taking a to b; accurate near zero."""
    r = relative(a, b)
    return 2.0 * math.atan2(math.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2), abs(r[3]))


def slerp(a: FloatArray, b: FloatArray, w: float) -> FloatArray:
    """The rotation a fraction ``w`` of the shortest way from a to b."""
    return multiply(a, from_rotvec(w * rotvec(relative(a, b))))


def to_mrp(q: FloatArray) -> FloatArray:
    """Modified Rodrigues parameters ``v / (1 + w)`` of the set with ``|sigma| <= 1``."""
    if q[3] < 0.0:
        q = -q
    return q[:3] / (1.0 + q[3])
