"""Release detection: the instant the clamp lets go and the structure starts to deploy (ROS-free).

Input is a stream of configuration coordinates of the structure, sampled at the capture rate:
hinge states, or (model-free) the poses of the panels relative to the root panel
(:func:`relative_coordinates`: metres and radians). Before release the clamped structure is at
rest, so the first quiet samples of the recording give the rest configuration (median) and the
measurement noise (the larger of the scaled median absolute deviation and the standard
deviation, floored at ``min_noise``). The reference
starts with the first ``min_reference_samples`` samples (the minimum the detector needs) and
grows with every later quiet sample up to ``reference_s``; there is no fixed minimum hold, so a
release 60 ms into the recording is dated as well as one after seconds. A release dated before
the end of those first samples is refused (:attr:`ReleaseDetector.refusal` names the minimum)
rather than reported at a clamped instant.

Deployment is confirmed when the largest deviation from rest, in noise units, stays above
``threshold`` for ``persist_s``. The onset is then dated from the excursion that led there (the
run of samples above ``onset`` sigmas): a structure released from rest moves with a finite
acceleration and zero velocity, so the deviation grows as ``(t - t0)^2`` and its square root is
linear in time; a least-squares line through ``sqrt(deviation)`` of the excursion's first
``fit_samples`` samples crosses zero at the release instant ``t0``.

Measured error on the synthetic campaign (shipped bags, truth.yaml's ``release_stamp_ns``;
``tests/test_release.py::test_release_error_on_the_shipped_synthetic_trials``): within
+-2 ms on every trial (the release falls between frames; the onset extrapolation is what
resolves it below the 10 ms frame period).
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
        reference_s: Longest quiet (clamped) stretch at the start used as reference.
        min_reference_samples: Samples the rest and noise estimates need before anything is
            detected; a release before their end is refused.
        threshold: Deviation (noise sigmas) that, held for ``persist_s``, confirms deployment.
        onset: Lower deviation (sigmas) whose crossing, with ``threshold``'s, dates the onset.
        persist_s: How long the deviation must stay above ``threshold``.
        min_noise: Floor of the noise estimate (m or rad), for noiseless or quantized data.
        fit_samples: Samples of the excursion used to extrapolate back to the onset.
    """

    reference_s: float = 0.2
    min_reference_samples: int = 8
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
        self.refusal: str | None = None
        """Why no release can be reported (set once; the detector then stays silent)."""
        self._reference: list[FloatArray] = []
        self._reference_end_ns: int | None = None  # stamp of the min_reference_samples-th sample
        self._reference_open = True
        self._first_ns: int | None = None
        self._rest: FloatArray | None = None
        self._noise: FloatArray | None = None
        self._excursion: list[tuple[int, float]] = []  # first samples above `onset`
        self._above_since: int | None = None  # start of the current run above `threshold`

    def update(self, stamp_ns: int, coordinates: FloatArray) -> Release | None:
        """Feed one sample (NaN samples are ignored); returns the release once, when confirmed."""
        if self.release is not None or self.refusal is not None:
            return None
        coordinates = np.asarray(coordinates, dtype=np.float64)
        if not np.all(np.isfinite(coordinates)):
            return None
        cfg = self.config
        if self._first_ns is None:
            self._first_ns = stamp_ns
        if self._rest is None or self._noise is None:
            self._add_reference(coordinates)
            if len(self._reference) >= cfg.min_reference_samples:
                self._reference_end_ns = stamp_ns
            return None
        deviation = float(np.max(np.abs(coordinates - self._rest) / self._noise))
        within = stamp_ns - self._first_ns <= cfg.reference_s * 1e9
        if self._reference_open and within and deviation < cfg.threshold:
            # Early on the noise estimate rests on a few samples; a quiet-enough sample
            # improves it (a real excursion soon crosses the threshold and closes the window).
            self._add_reference(coordinates)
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
        self._reference_open = False  # a real excursion: the rest is what came before it
        if self._above_since is None:
            self._above_since = stamp_ns
        if stamp_ns - self._above_since < cfg.persist_s * 1e9:
            return None
        first = float(self._excursion[0][0])
        onset = min(self._extrapolated_onset(first), first)
        assert self._reference_end_ns is not None
        if onset < self._reference_end_ns:
            period = (self._reference_end_ns - self._first_ns) / max(cfg.min_reference_samples - 1, 1)
            self.refusal = (
                f"the structure moved {(onset - self._first_ns) * 1e-6:.0f} ms after the first "
                f"sample, within the first {cfg.min_reference_samples} samples "
                f"({(self._reference_end_ns - self._first_ns) * 1e-6:.0f} ms at "
                f"{1e9 / period if period > 0 else float('nan'):.0f} Hz): the release detector "
                f"needs at least {cfg.min_reference_samples} samples of the clamped rest before "
                "the release"
            )
            return None
        self.release = Release(
            stamp_ns=round(onset), detected_ns=stamp_ns, rest=self._rest, noise=self._noise
        )
        return self.release

    def _add_reference(self, coordinates: FloatArray) -> None:
        """One more quiet sample: re-estimate the rest (median) and the noise.

        The noise is the larger of the scaled MAD and the standard deviation: from a handful of
        samples the MAD alone is often far too small for some coordinate, which then reads as
        a persistent excursion.
        """
        self._reference.append(coordinates)
        if len(self._reference) < self.config.min_reference_samples:
            return
        stack = np.stack(self._reference)
        self._rest = np.median(stack, axis=0)
        mad = np.median(np.abs(stack - self._rest), axis=0)
        spread = np.maximum(1.4826 * mad, np.std(stack, axis=0, ddof=1))
        self._noise = np.maximum(spread, self.config.min_noise)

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
