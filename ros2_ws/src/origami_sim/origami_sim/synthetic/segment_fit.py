"""Rigid segment pose from labelled markers, as a Vicon tracker computes it.

A segment (here a panel) is defined by its markers' positions in the segment frame. Given the
measured world positions of the visible ones, the least-squares rigid transform (Kabsch /
Horn, via the SVD of the cross-covariance) is the segment pose. Three non-collinear markers are
the minimum; with fewer the pose is undefined and is not reported.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

MIN_MARKERS = 3
"""Fewest visible markers that define a segment pose."""


def fit_segment_pose(
    model_points: FloatArray, measured_points: FloatArray
) -> tuple[FloatArray, FloatArray] | None:
    """Least-squares ``(R, p)`` with ``measured ≈ R @ model + p``, or None if underdetermined.

    Args:
        model_points: (n, 3) marker positions in the segment frame (m).
        measured_points: (n, 3) the same markers measured in world (m); NaN rows are occluded
            and ignored.

    Returns:
        Rotation matrix (3, 3) from segment to world and the segment origin in world (m), or
        None when fewer than :data:`MIN_MARKERS` markers are visible or they are collinear.
    """
    model = np.asarray(model_points, dtype=np.float64)
    measured = np.asarray(measured_points, dtype=np.float64)
    if model.shape != measured.shape or model.ndim != 2 or model.shape[1] != 3:
        raise ValueError(
            f"marker arrays must both be (n, 3), got {model.shape} and {measured.shape}"
        )
    seen = np.all(np.isfinite(measured), axis=1)
    if seen.sum() < MIN_MARKERS:
        return None
    a, b = model[seen], measured[seen]
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    h = (a - ca).T @ (b - cb)
    u, s, vt = np.linalg.svd(h)
    if s[1] < 1e-9 * max(s[0], 1e-30):
        return None  # collinear markers: rotation about their line is undefined
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rotation = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return rotation, cb - rotation @ ca
