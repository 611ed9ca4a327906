"""Least-squares rigid fit of a panel's markers: the panel pose from labelled marker positions.

One fit serves the motion-capture importers (``vicon_replay.importers``) and the synthetic
recording emulator (``origami_sim.synthetic``), as a Vicon tracker computes segment poses.

Given a panel's marker coordinates ``p_i`` in the panel frame (from the test-article description)
and their measured positions ``q_i`` in ``world``, the fit finds the rotation ``R`` and
translation ``t`` minimising ``sum |R p_i + t - q_i|^2`` (Kabsch / Horn, via the SVD of the
cross-covariance, with the reflection fix so that ``det R = +1``). ``(R, t)`` is the pose of the
panel frame in ``world``: ``q = R p + t``, metres.

The fit is refused (:class:`FitRefusedError`) with fewer than :data:`MIN_MARKERS` visible markers, when
the visible markers are (nearly) collinear in the panel frame (the rotation about their line is
then undetermined), or when the RMS residual exceeds a bound (a marker swapped, knocked or
mislabelled; a panel that is not rigid).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py.samples import Pose
from scipy.spatial.transform import Rotation

FloatArray = NDArray[np.float64]

MIN_MARKERS = 3
"""Fewest non-collinear markers that fix a rigid pose."""

MIN_SPREAD_M = 1e-3
"""Markers whose second principal spread (RMS distance from their best line) is below this are
treated as collinear (m)."""


class Refusal(Enum):
    """Why a frame got no pose."""

    TOO_FEW_MARKERS = "too few markers"
    COLLINEAR = "collinear markers"
    RESIDUAL = "residual too large"


class FitRefusedError(ValueError):
    """A rigid fit that must not become a pose; ``reason`` says why."""

    def __init__(self, reason: Refusal, detail: str) -> None:
        self.reason = reason
        super().__init__(f"{reason.value}: {detail}")


@dataclass(frozen=True)
class RigidFit:
    """Pose of a panel frame in ``world`` and how well the markers fit it.

    Attributes:
        rotation: ``R`` (3x3), world_R_panel.
        translation: ``t`` (m), origin of the panel frame in ``world``.
        rms_residual_m: RMS distance between fitted and measured markers (m).
        residuals_m: Per marker distance (m), NaN for markers not seen.
        n_markers: Markers used.
    """

    rotation: FloatArray
    translation: FloatArray
    rms_residual_m: float
    residuals_m: FloatArray
    n_markers: int

    def pose(self) -> Pose:
        """The contract :class:`~origami_msgs_py.samples.Pose` (quaternion x, y, z, w)."""
        return Pose(self.translation, Rotation.from_matrix(self.rotation).as_quat())


def fit_rigid(
    model_m: FloatArray,
    measured_m: FloatArray,
    *,
    max_rms_m: float = np.inf,
    min_markers: int = MIN_MARKERS,
) -> RigidFit:
    """Fit the panel pose that carries ``model_m`` (N, 3) onto ``measured_m`` (N, 3).

    Rows of ``measured_m`` with a NaN are markers not seen in this frame and are left out.
    Raises :class:`FitRefusedError` (too few markers, collinear markers, RMS above ``max_rms_m``).
    """
    model = np.asarray(model_m, dtype=np.float64).reshape(-1, 3)
    measured = np.asarray(measured_m, dtype=np.float64).reshape(-1, 3)
    if model.shape != measured.shape:
        raise ValueError(f"model {model.shape} and measured {measured.shape} differ in shape")
    seen = np.all(np.isfinite(measured), axis=1) & np.all(np.isfinite(model), axis=1)
    n = int(np.count_nonzero(seen))
    if n < max(min_markers, MIN_MARKERS):
        raise FitRefusedError(
            Refusal.TOO_FEW_MARKERS, f"{n} of {len(model)} markers seen, need {max(min_markers, 3)}"
        )
    p, q = model[seen], measured[seen]
    p_mean, q_mean = p.mean(axis=0), q.mean(axis=0)
    p0, q0 = p - p_mean, q - q_mean
    spread = np.linalg.svd(p0, compute_uv=False)[1] / np.sqrt(n)
    if spread < MIN_SPREAD_M:
        raise FitRefusedError(
            Refusal.COLLINEAR,
            f"the {n} markers seen lie within {spread * 1e3:.2g} mm of a line",
        )
    u, _, vt = np.linalg.svd(p0.T @ q0)  # H = sum p q^T = U S V^T, R = V diag(1,1,d) U^T
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rotation = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    translation = q_mean - rotation @ p_mean
    distances = np.full(len(model), np.nan)
    distances[seen] = np.linalg.norm(p @ rotation.T + translation - q, axis=1)
    rms = float(np.sqrt(np.mean(distances[seen] ** 2)))
    if rms > max_rms_m:
        worst = int(np.nanargmax(distances))
        raise FitRefusedError(
            Refusal.RESIDUAL,
            f"RMS {rms * 1e3:.2f} mm > {max_rms_m * 1e3:.2f} mm (worst marker #{worst}: "
            f"{distances[worst] * 1e3:.2f} mm)",
        )
    return RigidFit(rotation, translation, rms, distances, n)


@dataclass(frozen=True)
class TrackFit:
    """Rigid fits of one panel over every frame of a recording.

    Attributes:
        fits: Per frame, the fit or ``None`` when refused.
        refusals: Per frame, the reason of a refusal or ``None``.
        rms_residual_m: Per frame RMS residual (m), also for frames refused for their residual
            (NaN when no fit could be made).
    """

    fits: list[RigidFit | None]
    refusals: list[Refusal | None]
    rms_residual_m: FloatArray

    @property
    def n_published(self) -> int:
        """Frames with a pose."""
        return sum(fit is not None for fit in self.fits)

    def refused(self, reason: Refusal) -> int:
        """Frames refused for ``reason``."""
        return sum(r is reason for r in self.refusals)


def fit_track(model_m: FloatArray, measured_m: FloatArray, max_rms_m: float) -> TrackFit:
    """Fit every frame of ``measured_m`` (F, N, 3) to ``model_m`` (N, 3); see :func:`fit_rigid`."""
    fits: list[RigidFit | None] = []
    refusals: list[Refusal | None] = []
    rms = np.full(len(measured_m), np.nan)
    for i, frame in enumerate(measured_m):
        try:
            fit = fit_rigid(model_m, frame)
        except FitRefusedError as refusal:
            fits.append(None)
            refusals.append(refusal.reason)
            continue
        rms[i] = fit.rms_residual_m
        ok = fit.rms_residual_m <= max_rms_m
        fits.append(fit if ok else None)
        refusals.append(None if ok else Refusal.RESIDUAL)
    return TrackFit(fits, refusals, rms)
