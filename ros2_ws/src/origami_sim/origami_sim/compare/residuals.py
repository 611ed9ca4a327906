"""Residuals of one pair: hinge states (measured minus predicted) and panel pose errors.

Hinge states follow :data:`origami_msgs_py.contract.HINGE_STATES` (rad or m, see
``HINGE_STATE_UNITS``). Angle residuals are wrapped to (-pi, pi] so that a fold at -179 deg
measured against +179.9 deg predicted is 1.1 deg apart, not 358.9 deg. Poses are packed as
``[x, y, z (m), qx, qy, qz, qw]`` in ``world``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py.contract import HINGE_STATE_UNITS, HINGE_STATES
from origami_msgs_py.samples import Pose

from origami_sim.compare import quaternion

FloatArray = NDArray[np.float64]


def angle_mask(names: tuple[str, ...] = HINGE_STATES) -> NDArray[np.bool_]:
    """True for the hinge states that are angles (rad)."""
    unknown = [n for n in names if n not in HINGE_STATE_UNITS]
    if unknown:
        raise KeyError(f"hinge states {unknown} are not in the contract's HINGE_STATE_UNITS")
    return np.array([HINGE_STATE_UNITS[n] == "rad" for n in names])


def wrap_angle(angle: FloatArray | float) -> FloatArray:
    """Angle(s) in rad wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(angle, dtype=np.float64), 2.0 * np.pi)


def hinge_residual(
    measured: FloatArray, predicted: FloatArray, names: tuple[str, ...] = HINGE_STATES
) -> FloatArray:
    """Measured minus predicted hinge state (rad or m per state), angles wrapped."""
    residual = np.asarray(measured, dtype=np.float64) - np.asarray(predicted, dtype=np.float64)
    mask = angle_mask(names)
    residual[mask] = wrap_angle(residual[mask])
    return residual


def pack_pose(pose: Pose) -> FloatArray:
    """A contract :class:`Pose` as ``[x, y, z, qx, qy, qz, qw]``."""
    return np.concatenate([pose.translation, pose.quaternion])


def pose_error(measured: FloatArray, predicted: FloatArray) -> tuple[float, float]:
    """Distance between the origins (m) and angle of the relative rotation (rad, in [0, pi])."""
    distance = float(np.linalg.norm(measured[:3] - predicted[:3]))
    return distance, quaternion.angle_between(measured[3:], predicted[3:])
