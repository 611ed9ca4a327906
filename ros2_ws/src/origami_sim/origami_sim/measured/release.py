"""Release detection: the instant the clamp lets go and the structure starts to deploy (ROS-free).

Input is a stream of configuration coordinates of the structure, sampled at the capture rate:
hinge states, or (model-free) the poses of the panels relative to the root panel
(:func:`relative_coordinates`: metres and radians). Before release the clamped structure is at
rest, so the first ``reference_s`` of the recording give the rest configuration (median) and the
measurement noise (scaled median absolute deviation, floored at ``min_noise``).

Deployment is confirmed when the largest deviation from rest, in noise units, stays above
``threshold`` for ``persist_s``. The onset is then dated from the excursion that led there (the
run of samples above ``onset`` sigmas): a structure released from rest moves with a finite
acceleration and zero velocity, so the deviation grows as ``(t - t0)^2`` and its square root is
linear in time; a least-squares line through ``sqrt(deviation)`` of the excursion's first
``fit_samples`` samples crosses zero at the release instant ``t0``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py.samples import Pose

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ReleaseConfig:
    """Tuning of :class:`ReleaseDetector` (times in s, noise in coordinate units).

    Attributes:
        reference_s: Length of the quiet (clamped) stretch at the start used as reference.
        threshold: Deviation (noise sigmas) that, held for ``persist_s``, confirms deployment.
        onset: Lower deviation (sigmas) whose crossing, with ``threshold``'s, dates the onset.
        persist_s: How long the deviation must stay above ``threshold``.
        min_noise: Floor of the noise estimate (m or rad), for noiseless or quantized data.
        fit_samples: Samples of the excursion used to extrapolate back to the onset.
    """

    reference_s: float = 0.2
    threshold: float = 12.0
    onset: float = 4.0
    persist_s: float = 0.05
    min_noise: float = 1e-4
    fit_samples: int = 6


@dataclass(frozen=True)
class Release:
    """A detected release.

    Attributes:
        stamp_ns: The release instant (bag time, ns).
        detected_ns: Bag time of the sample that confirmed it (ns).
        rest: Rest configuration before release (median of the reference stretch).
        noise: Noise estimate per coordinate (same units).
    """

    stamp_ns: int
    detected_ns: int
    rest: FloatArray
    noise: FloatArray


class ReleaseDetector:
    """Streaming release detection (see the module docstring); memory is bounded."""

    def __init__(self, config: ReleaseConfig | None = None) -> None:
        self.config = config or ReleaseConfig()
        self.release: Release | None = None
        self._reference: list[FloatArray] = []
        self._first_ns: int | None = None
        self._rest: FloatArray | None = None
        self._noise: FloatArray | None = None
        self._excursion: list[tuple[int, float]] = []  # first samples above `onset`
        self._above_since: int | None = None  # start of the current run above `threshold`

    def update(self, stamp_ns: int, coordinates: FloatArray) -> Release | None:
        """Feed one sample (NaN samples are ignored); returns the release once, when confirmed."""
        if self.release is not None:
            return None
        coordinates = np.asarray(coordinates, dtype=np.float64)
        if not np.all(np.isfinite(coordinates)):
            return None
        cfg = self.config
        if self._rest is None:
            self._first_ns = self._first_ns if self._first_ns is not None else stamp_ns
            self._reference.append(coordinates)
            if stamp_ns - self._first_ns >= cfg.reference_s * 1e9 and len(self._reference) >= 5:
                stack = np.stack(self._reference)
                self._rest = np.median(stack, axis=0)
                mad = np.median(np.abs(stack - self._rest), axis=0)
                self._noise = np.maximum(1.4826 * mad, cfg.min_noise)
                self._reference = []
            return None
        assert self._noise is not None
        deviation = float(np.max(np.abs(coordinates - self._rest) / self._noise))
        if deviation < cfg.onset:
            self._excursion.clear()
            self._above_since = None
            return None
        if len(self._excursion) < cfg.fit_samples:
            self._excursion.append((stamp_ns, deviation))
        if deviation < cfg.threshold:
            self._above_since = None
            return None
        if self._above_since is None:
            self._above_since = stamp_ns
        if stamp_ns - self._above_since < cfg.persist_s * 1e9:
            return None
        reference_end = (self._first_ns or 0) + cfg.reference_s * 1e9
        first = float(self._excursion[0][0])
        self.release = Release(
            stamp_ns=round(min(max(self._extrapolated_onset(first), reference_end), first)),
            detected_ns=stamp_ns,
            rest=self._rest,
            noise=self._noise,
        )
        return self.release

    def _extrapolated_onset(self, fallback: float) -> float:
        """Zero crossing of the least-squares line through sqrt(deviation) of the excursion."""
        if len(self._excursion) < 2:
            return fallback
        times = np.array([t for t, _ in self._excursion], dtype=np.float64)
        roots = np.sqrt([d for _, d in self._excursion])
        slope, intercept = np.polyfit(times - times[0], roots, 1)
        return fallback if slope <= 0.0 else times[0] - intercept / slope


def relative_coordinates(poses: Mapping[str, Pose], root: str) -> FloatArray:
    """Model-free configuration: each non-root panel's pose in the root panel's frame.

    Returns translation (m) then rotation vector (rad) per panel, panels in name order.
    """
    from scipy.spatial.transform import Rotation  # lazily: 0.5 s of start-up for pose-free bags
    base = poses[root]
    base_rotation = Rotation.from_quat(base.quaternion)
    parts = []
    for name in sorted(p for p in poses if p != root):
        pose = poses[name]
        parts.append(base_rotation.inv().apply(pose.translation - base.translation))
        parts.append((base_rotation.inv() * Rotation.from_quat(pose.quaternion)).as_rotvec())
    return np.concatenate(parts)
