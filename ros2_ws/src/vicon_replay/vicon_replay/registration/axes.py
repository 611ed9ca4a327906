"""Functional joint axes and centres from the relative motion of two tracked segments (ROS-free).

The two estimators of Ehrig et al. (J. Biomech. 2006, "A survey of formal methods for
determining the centre of rotation of ball joints", SCoRE; J. Biomech. 2007, "A survey of
formal methods for determining functional joint axes", SARA), in their symmetric form: neither
segment is assumed fixed, both segments' poses in the world enter the least squares.

Inputs are per-frame segment poses in ``world``: rotations ``R`` (n, 3, 3, segment axes in
world) and origins ``p`` (n, 3, m). Outputs are expressed in each segment's own frame.

- :func:`sara_direction`: the unit direction ``n_a`` (in segment a) and ``n_b`` (in segment b)
  with ``R_a(t) n_a = R_b(t) n_b`` for every frame: the direction of a revolute joint's axis,
  the smallest right singular vector of the stacked ``[R_a, -R_b]`` (3n x 6).
- :func:`common_point`: points ``c_i`` fixed in several segments at once with
  ``R_a c_a + p_a = R_b c_b + p_b`` for chosen pairs (a, b): SCoRE's centre, here for a chain of
  revolute joints whose axes meet (the origami vertex); linear least squares.

Both report their residuals (deg, m) and the singular values that say how well the motion
determines the answer; the caller decides what is too little.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class AxisFit:
    """A SARA axis direction.

    Attributes:
        in_a: Unit axis direction in segment a's frame.
        in_b: Unit axis direction in segment b's frame (same world direction as ``in_a``).
        rms_residual_rad: RMS angle between ``R_a in_a`` and ``R_b in_b`` over the frames (rad).
        singular_values: Two smallest singular values of ``[R_a, -R_b] / sqrt(n)``; the first
            is the residual, the second measures how much the relative rotation varied (it is
            ``~ |2 sin(spread / 2)|`` for a rotation spread about the axis; 0 when the two
            segments never moved relative to each other).
        turned_rad: Range of the relative rotation about the axis over the frames (rad).
    """

    in_a: FloatArray
    in_b: FloatArray
    rms_residual_rad: float
    singular_values: tuple[float, float]
    turned_rad: float


def relative_angle(rot_a: FloatArray, rot_b: FloatArray, axis_a: FloatArray) -> FloatArray:
    """Signed rotation angle (rad) of b relative to a about ``axis_a`` (in a), per frame.

    It is the twist part (swing-twist decomposition) of ``R_a^T R_b`` about ``axis_a``, in
    (-pi, pi]: exact for a pure rotation about that axis, zero where the frames coincide.
    """
    rel = np.einsum("nji,njk->nik", rot_a, rot_b)  # R_a^T R_b
    # Quaternion (w, v) of R_a^T R_b with w = sqrt(1 + trace) / 2 >= 0 and v = vee / (4 w);
    # the twist about u is 2 atan2(v . u, w) = 2 atan2(vee . u / 4, w^2) (both scaled by w).
    w = 0.5 * np.sqrt(np.clip(1.0 + np.trace(rel, axis1=1, axis2=2), 0.0, None))
    vee = np.stack(
        [rel[:, 2, 1] - rel[:, 1, 2], rel[:, 0, 2] - rel[:, 2, 0], rel[:, 1, 0] - rel[:, 0, 1]],
        axis=1,
    )
    projection = vee @ axis_a / 4.0
    return 2.0 * np.arctan2(projection, w * w)


def sara_direction(rot_a: FloatArray, rot_b: FloatArray) -> AxisFit:
    """The revolute axis direction between two segments (see the module docstring)."""
    n = rot_a.shape[0]
    if rot_a.shape != (n, 3, 3) or rot_b.shape != (n, 3, 3) or n < 2:
        raise ValueError(f"need (n >= 2, 3, 3) rotations, got {rot_a.shape} and {rot_b.shape}")
    stacked = np.concatenate([rot_a, -rot_b], axis=2).reshape(3 * n, 6) / np.sqrt(n)
    _, s, vt = np.linalg.svd(stacked, full_matrices=False)
    v = vt[-1]
    in_a, in_b = v[:3] / np.linalg.norm(v[:3]), v[3:] / np.linalg.norm(v[3:])
    world_a = np.einsum("nij,j->ni", rot_a, in_a)
    world_b = np.einsum("nij,j->ni", rot_b, in_b)
    cosine = np.clip(np.sum(world_a * world_b, axis=1), -1.0, 1.0)
    rms = float(np.sqrt(np.mean(np.arccos(cosine) ** 2)))
    angle = np.unwrap(relative_angle(rot_a, rot_b, in_a))
    return AxisFit(
        in_a=in_a,
        in_b=in_b,
        rms_residual_rad=rms,
        singular_values=(float(s[-1]), float(s[-2])),
        turned_rad=float(angle.max() - angle.min()),
    )


@dataclass(frozen=True)
class PointFit:
    """A point fixed in several segments at once (SCoRE, joint form).

    Attributes:
        points: Segment name -> the point in that segment's frame (m).
        rms_residual_m: RMS distance between the pairs' world images of the point (m).
        max_residual_m: Largest such distance over frames and pairs (m).
        singular_values: Singular values of the least-squares matrix, largest first
            (dimensionless: rotation blocks, scaled by ``1 / sqrt(n)``).
    """

    points: dict[str, FloatArray]
    rms_residual_m: float
    max_residual_m: float
    singular_values: FloatArray

    @property
    def condition_number(self) -> float:
        """Largest over smallest singular value (inf when the point is undetermined)."""
        smallest = float(self.singular_values[-1])
        return float(self.singular_values[0]) / smallest if smallest > 0.0 else float("inf")


def common_point(
    rotations: Mapping[str, FloatArray],
    origins: Mapping[str, FloatArray],
    pairs: Sequence[tuple[str, str]],
) -> PointFit:
    """Points ``c_i`` (one per segment in ``pairs``) whose world images coincide pairwise.

    Args:
        rotations: segment -> (n, 3, 3) rotations in world, the same n frames for all.
        origins: segment -> (n, 3) origins in world (m).
        pairs: segment pairs (a, b) joined by a joint through the common point.
    """
    names = sorted({name for pair in pairs for name in pair})
    column = {name: 3 * i for i, name in enumerate(names)}
    n = next(iter(rotations.values())).shape[0]
    blocks, rhs = [], []
    for a, b in pairs:
        block = np.zeros((n, 3, 3 * len(names)))
        block[:, :, column[a] : column[a] + 3] = rotations[a]
        block[:, :, column[b] : column[b] + 3] = -rotations[b]
        blocks.append(block.reshape(3 * n, -1))
        rhs.append((origins[b] - origins[a]).reshape(-1))
    matrix = np.concatenate(blocks) / np.sqrt(n)
    target = np.concatenate(rhs) / np.sqrt(n)
    solution, *_ = np.linalg.lstsq(matrix, target, rcond=None)
    singular = np.linalg.svd(matrix, compute_uv=False)
    points = {name: solution[column[name] : column[name] + 3] for name in names}
    gaps = []
    for a, b in pairs:
        wa = np.einsum("nij,j->ni", rotations[a], points[a]) + origins[a]
        wb = np.einsum("nij,j->ni", rotations[b], points[b]) + origins[b]
        gaps.append(np.linalg.norm(wa - wb, axis=1))
    gap = np.concatenate(gaps)
    return PointFit(
        points=points,
        rms_residual_m=float(np.sqrt(np.mean(gap**2))),
        max_residual_m=float(gap.max()),
        singular_values=singular,
    )


def mean_rotation(rotations: FloatArray) -> FloatArray:
    """Chordal L2 mean of (n, 3, 3) rotations: the rotation nearest their arithmetic mean."""
    u, _, vt = np.linalg.svd(rotations.mean(axis=0))
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1.0, 1.0, d]) @ vt
