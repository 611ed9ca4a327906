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
``threshold`` for ``persist_s``. The onset is then dated from the samples that led there: their
deviation from rest is projected on the direction of the confirmed excursion (a matched
signal ``s(t)``, unit noise), and a structure released from rest at ``t0`` moves as
``s = a (t - t0)^2 + b (t - t0)^3`` (finite acceleration, zero velocity, a changing
acceleration as the hinge moment falls off), zero before ``t0``. ``t0`` is the least-squares
fit of that model to the samples from ``onset_window_s`` before the first one above ``onset``
sigmas up to the confirming sample (a grid of 1 ms, then 20 us, over ``t0``; ``a``, ``b``
linear at each ``t0``).

Measured error on the synthetic campaign (shipped bags, truth.yaml's ``release_stamp_ns``;
``tests/test_registration_release.py``): within 2 ms on every trial (the six shipped bags:
+0.5 to +1.5 ms; the release falls between frames, 10 ms apart). The former onset
extrapolation (a line through the square root of the largest deviation) was 2.3 to 6.5 ms
early on the same bags.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py.samples import Pose

from origami_sim.compare import quaternion

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ReleaseConfig:
    """Tuning of :class:`ReleaseDetector` (times in s, noise in coordinate units).

    Attributes:
        reference_s: Longest quiet (clamped) stretch at the start used as reference.
        min_reference_samples: Samples the rest and noise estimates need before anything is
            detected; a release before their end is refused.
        threshold: Deviation (noise sigmas) that, held for ``persist_s``, confirms deployment.
        onset: Lower deviation (sigmas): the first sample above it starts the excursion.
        persist_s: How long the deviation must stay above ``threshold``.
        min_noise: Floor of the noise estimate (m or rad), for noiseless or quantized data.
        onset_window_s: How far before the excursion's first sample the onset may lie (and
            the fit's samples start).
    """

    reference_s: float = 0.2
    min_reference_samples: int = 8
    threshold: float = 12.0
    onset: float = 4.0
    persist_s: float = 0.05
    min_noise: float = 1e-4
    onset_window_s: float = 0.1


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
        self._excursion_start: int | None = None  # stamp of the first sample above `onset`
        self._recent: deque[tuple[int, FloatArray]] = deque()  # samples since the reference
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
        if self._reference_open and within and deviation < cfg.onset:
            # Early on, the estimates rest on a few samples: every quiet one improves them.
            self._add_reference(coordinates)
            deviation = float(np.max(np.abs(coordinates - self._rest) / self._noise))
        self._recent.append((stamp_ns, coordinates))
        horizon = (cfg.onset_window_s + cfg.persist_s) * 1e9 + 0.2e9
        while stamp_ns - self._recent[0][0] > horizon:
            self._recent.popleft()
        if deviation < cfg.onset:
            self._excursion_start = None
            self._above_since = None
            return None
        if self._excursion_start is None:
            self._excursion_start = stamp_ns
        if deviation < cfg.threshold:
            self._above_since = None
            return None
        self._reference_open = False  # a real excursion: the rest is what came before it
        if self._above_since is None:
            self._above_since = stamp_ns
        if stamp_ns - self._above_since < cfg.persist_s * 1e9:
            return None
        assert self._reference_end_ns is not None and self._excursion_start is not None
        onset = self._fitted_onset(
            coordinates, max(self._first_ns, self._excursion_start - cfg.onset_window_s * 1e9)
        )
        if onset < self._reference_end_ns:
            period = (self._reference_end_ns - self._first_ns) / max(
                cfg.min_reference_samples - 1, 1
            )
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

    def _fitted_onset(self, confirming: FloatArray, earliest: float) -> float:
        """Least-squares onset ``t0`` of ``s = a tau^2 + b tau^3`` (see the module docstring)."""
        assert self._rest is not None and self._noise is not None
        direction = (confirming - self._rest) / self._noise
        direction /= np.linalg.norm(direction)
        stamps = np.array([t for t, _ in self._recent], dtype=np.float64)
        signal = np.array([((c - self._rest) / self._noise) @ direction for _, c in self._recent])
        keep = stamps >= earliest
        stamps, signal = stamps[keep], signal[keep]
        latest = float(self._excursion_start if self._excursion_start is not None else stamps[-1])

        def misfits(t0: FloatArray) -> FloatArray:
            """Least-squares misfit at each candidate ``t0`` (one batched solve, not a loop of
            ``lstsq``: the replay runs this in the thread that publishes)."""
            tau = np.clip(stamps[None, :] - t0[:, None], 0.0, None) * 1e-9  # s
            basis = np.stack([tau**2, tau**3], axis=-1)  # (candidates, samples, 2)
            coef = np.linalg.pinv(basis, rtol=None) @ signal  # (candidates, 2); lstsq's rcond
            return np.sum((signal - np.einsum("csk,ck->cs", basis, coef)) ** 2, axis=1)

        coarse = np.arange(earliest, latest + 1.0, 1e6)
        best = float(coarse[int(np.argmin(misfits(coarse)))])
        fine = np.arange(max(earliest, best - 1e6), min(latest, best + 1e6) + 1.0, 2e4)
        return float(fine[int(np.argmin(misfits(fine)))])


def relative_coordinates(poses: Mapping[str, Pose], root: str) -> FloatArray:
    """Model-free configuration: each non-root panel's pose in the root panel's frame.

    Returns translation (m) then rotation vector (rad) per panel, panels in name order.
    """
    base = poses[root]
    base_q = quaternion.normalized(base.quaternion)
    to_base = quaternion.to_matrix(base_q).T
    parts = []
    for name in sorted(p for p in poses if p != root):
        pose = poses[name]
        parts.append(to_base @ (pose.translation - base.translation))
        parts.append(
            quaternion.rotvec(quaternion.relative(base_q, quaternion.normalized(pose.quaternion)))
        )
    return np.concatenate(parts)
