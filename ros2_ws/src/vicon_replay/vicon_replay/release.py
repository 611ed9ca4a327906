"""Release detection: the instant the clamp lets go and the structure starts to deploy (ROS-free).

Input is a stream of configuration coordinates of the structure, sampled at the capture rate:
hinge states, or (model-free) the poses of the panels relative to the root panel
(:func:`relative_coordinates`: metres and radians). Before release the clamped structure is at
rest, so the first ``reference_s`` of the recording give the rest configuration (median) and the
measurement noise (scaled median absolute deviation, floored at ``min_noise``).

Deployment is confirmed when the largest deviation from rest, in noise units, stays above
``threshold`` for ``persist_s``. The onset is then found from the times ``t_lo`` and ``t_hi`` at
which the deviation last crossed ``onset`` and ``threshold`` sigmas: a structure released from
rest moves with a finite acceleration and zero velocity, so the deviation grows as ``(t - t0)^2``
and ``t0 = (t_lo - r t_hi) / (1 - r)`` with ``r = sqrt(onset / threshold)``.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py.samples import Pose
from scipy.spatial.transform import Rotation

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
    """

    reference_s: float = 0.2
    threshold: float = 12.0
    onset: float = 4.0
    persist_s: float = 0.05
    min_noise: float = 1e-4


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
        self._previous: tuple[int, float] | None = None
        self._t_lo: float | None = None  # last upward crossing of `onset` (ns, interpolated)
        self._t_hi: float | None = None  # last upward crossing of `threshold`
        self._recent: deque[tuple[int, float]] = deque()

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
        if self._previous is not None:
            self._cross(self._previous, (stamp_ns, deviation))
        self._previous = (stamp_ns, deviation)
        if deviation < cfg.threshold:
            self._recent.clear()
            return None
        self._recent.append((stamp_ns, deviation))
        if stamp_ns - self._recent[0][0] < cfg.persist_s * 1e9:
            return None
        t_hi = self._t_hi if self._t_hi is not None else float(self._recent[0][0])
        t_lo = self._t_lo if self._t_lo is not None else t_hi
        r = np.sqrt(cfg.onset / cfg.threshold)
        t0 = (t_lo - r * t_hi) / (1.0 - r)
        reference_end = (self._first_ns or 0) + cfg.reference_s * 1e9
        self.release = Release(
            stamp_ns=round(min(max(t0, reference_end), t_lo)),
            detected_ns=stamp_ns,
            rest=self._rest,
            noise=self._noise,
        )
        return self.release

    def _cross(self, a: tuple[int, float], b: tuple[int, float]) -> None:
        """Record upward crossings of the onset and threshold levels between samples a and b."""
        for level, attr in ((self.config.onset, "_t_lo"), (self.config.threshold, "_t_hi")):
            if a[1] < level <= b[1]:
                fraction = (level - a[1]) / (b[1] - a[1])
                setattr(self, attr, a[0] + fraction * (b[0] - a[0]))


def relative_coordinates(poses: Mapping[str, Pose], root: str) -> FloatArray:
    """Model-free configuration: each non-root panel's pose in the root panel's frame.

    Returns translation (m) then rotation vector (rad) per panel, panels in name order.
    """
    base = poses[root]
    base_rotation = Rotation.from_quat(base.quaternion)
    parts = []
    for name in sorted(p for p in poses if p != root):
        pose = poses[name]
        parts.append(base_rotation.inv().apply(pose.translation - base.translation))
        parts.append((base_rotation.inv() * Rotation.from_quat(pose.quaternion)).as_rotvec())
    return np.concatenate(parts)
