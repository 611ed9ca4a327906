"""Online pairing of a measured and a predicted stream by stamp.

The measured stream is the reference: every measured sample is either paired with the
prediction at its stamp or counted as unpaired. A pair is

* **exact** when a predicted sample lies within ``exact_tolerance_ns`` of the measured stamp
  (both streams on the shared 100 Hz grid), or
* **interpolated** from the two predicted samples that bracket the measured stamp, both within
  ``interpolation_tolerance_ns`` of it: linear for vectors, linear translation plus slerp for
  poses.

Samples further apart than the tolerances are never paired. Both streams may arrive in any
interleaving (the simulator runs behind or ahead of the replay); a measured sample is decided as
soon as the predicted stream has reached its stamp, or after ``max_wait_ns`` of measured time
without any prediction reaching it, or at :meth:`StreamAligner.finish`. Stamps are integer
nanoseconds on the bag clock. A sample whose stamp does not increase on its stream is counted
as out of order and dropped.
"""

from __future__ import annotations

import bisect
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import NDArray

from origami_sim.compare import quaternion

FloatArray = NDArray[np.float64]

Interpolator = Callable[[FloatArray, FloatArray, float], FloatArray]
"""``interpolate(a, b, w)``: the value a fraction ``w`` in [0, 1] of the way from a to b."""


def lerp(a: FloatArray, b: FloatArray, w: float) -> FloatArray:
    """Linear interpolation of two vectors (any units)."""
    return a + w * (b - a)


def pose_lerp_slerp(a: FloatArray, b: FloatArray, w: float) -> FloatArray:
    """Interpolate poses packed as ``[x, y, z (m), qx, qy, qz, qw]``: lerp + slerp."""
    return np.concatenate([a[:3] + w * (b[:3] - a[:3]), quaternion.slerp(a[3:], b[3:], w)])


class PairKind(Enum):
    """How a pair was formed."""

    EXACT = "exact"
    INTERPOLATED = "interpolated"


@dataclass(frozen=True)
class Pair:
    """A measured sample and the prediction at its stamp (``stamp_ns``, bag clock)."""

    stamp_ns: int
    measured: FloatArray
    predicted: FloatArray
    kind: PairKind


@dataclass(frozen=True)
class AlignTolerances:
    """Pairing tolerances, in nanoseconds of bag time.

    Attributes:
        exact_ns: A predicted sample this close to the measured stamp is the same grid point.
        interpolation_ns: Each bracketing predicted sample must lie this close to the measured
            stamp for an interpolated pair.
        max_wait_ns: A measured sample that no prediction has reached after this much newer
            measured data is declared unpaired (bounds memory when the predictor is absent).
    """

    exact_ns: int = 1_000_000
    interpolation_ns: int = 20_000_000
    max_wait_ns: int = 5_000_000_000

    def __post_init__(self) -> None:
        if not 0 <= self.exact_ns <= self.interpolation_ns:
            raise ValueError(
                f"tolerances must satisfy 0 <= exact ({self.exact_ns} ns) <= interpolation "
                f"({self.interpolation_ns} ns)"
            )
        if self.max_wait_ns < self.interpolation_ns:
            raise ValueError(
                f"max wait ({self.max_wait_ns} ns) must be at least the interpolation "
                f"tolerance ({self.interpolation_ns} ns)"
            )


@dataclass
class AlignCounts:
    """What an aligner did with the samples it was given."""

    exact: int = 0
    interpolated: int = 0
    unpaired_measured: int = 0
    unpaired_predicted: int = 0
    out_of_order_measured: int = 0
    out_of_order_predicted: int = 0

    @property
    def paired(self) -> int:
        """Measured samples that got a prediction."""
        return self.exact + self.interpolated


@dataclass
class _Predicted:
    stamp_ns: int
    value: FloatArray
    used: bool = False


class StreamAligner:
    """Pairs one measured stream with one predicted stream (see the module docstring).

    Args:
        tolerances: Pairing tolerances.
        interpolate: How to interpolate between two predicted values (:func:`lerp` or
            :func:`pose_lerp_slerp`).
    """

    def __init__(
        self, tolerances: AlignTolerances | None = None, interpolate: Interpolator = lerp
    ) -> None:
        self.tolerances = tolerances or AlignTolerances()
        self.interpolate = interpolate
        self.counts = AlignCounts()
        self.resolved_until_ns: int | None = None
        """Stamp of the newest measured sample decided (paired or unpaired) so far."""
        self._pending: deque[tuple[int, FloatArray]] = deque()
        self._predicted: list[_Predicted] = []
        self._stamps: list[int] = []  # of _predicted, for bisection
        self._last_measured_ns: int | None = None
        self._last_predicted_ns: int | None = None

    @property
    def last_measured_ns(self) -> int | None:
        """Stamp of the newest measured sample accepted."""
        return self._last_measured_ns

    def add_measured(self, stamp_ns: int, value: FloatArray) -> list[Pair]:
        """Queue a measured sample; returns the pairs this makes decidable."""
        if self._last_measured_ns is not None and stamp_ns <= self._last_measured_ns:
            self.counts.out_of_order_measured += 1
            return []
        self._last_measured_ns = stamp_ns
        self._pending.append((stamp_ns, np.asarray(value, dtype=np.float64)))
        return self._resolve()

    def add_predicted(self, stamp_ns: int, value: FloatArray) -> list[Pair]:
        """Buffer a predicted sample; returns the pairs this makes decidable."""
        if self._last_predicted_ns is not None and stamp_ns <= self._last_predicted_ns:
            self.counts.out_of_order_predicted += 1
            return []
        self._last_predicted_ns = stamp_ns
        self._predicted.append(_Predicted(stamp_ns, np.asarray(value, dtype=np.float64)))
        self._stamps.append(stamp_ns)
        return self._resolve()

    def finish(self) -> list[Pair]:
        """Decide every pending measured sample with the predictions received; end of stream."""
        pairs = self._resolve(final=True)
        self.counts.unpaired_predicted += sum(not p.used for p in self._predicted)
        self._predicted.clear()
        self._stamps.clear()
        return pairs

    def _decidable(self, stamp_ns: int, final: bool) -> bool:
        if final:
            return True
        if self._last_predicted_ns is not None and self._last_predicted_ns >= stamp_ns:
            return True
        assert self._last_measured_ns is not None
        return self._last_measured_ns - stamp_ns > self.tolerances.max_wait_ns

    def _resolve(self, final: bool = False) -> list[Pair]:
        pairs: list[Pair] = []
        while self._pending and self._decidable(self._pending[0][0], final):
            stamp_ns, measured = self._pending.popleft()
            pair = self._pair(stamp_ns, measured)
            if pair is None:
                self.counts.unpaired_measured += 1
            else:
                if pair.kind is PairKind.EXACT:
                    self.counts.exact += 1
                else:
                    self.counts.interpolated += 1
                pairs.append(pair)
            self.resolved_until_ns = stamp_ns
            self._prune(stamp_ns)
        return pairs

    def _pair(self, stamp_ns: int, measured: FloatArray) -> Pair | None:
        stamps = self._stamps
        i = bisect.bisect_left(stamps, stamp_ns)  # first predicted at or after the stamp
        tol = self.tolerances
        near = [j for j in (i - 1, i) if 0 <= j < len(stamps)]
        if near:
            j = min(near, key=lambda k: abs(stamps[k] - stamp_ns))
            if abs(stamps[j] - stamp_ns) <= tol.exact_ns:
                self._predicted[j].used = True
                return Pair(stamp_ns, measured, self._predicted[j].value, PairKind.EXACT)
        if 0 < i < len(stamps):
            before, after = self._predicted[i - 1], self._predicted[i]
            if (
                stamp_ns - before.stamp_ns <= tol.interpolation_ns
                and after.stamp_ns - stamp_ns <= tol.interpolation_ns
            ):
                before.used = after.used = True
                w = (stamp_ns - before.stamp_ns) / (after.stamp_ns - before.stamp_ns)
                value = self.interpolate(before.value, after.value, w)
                return Pair(stamp_ns, measured, value, PairKind.INTERPOLATED)
        return None

    def _prune(self, decided_ns: int) -> None:
        """Drop predictions no later measured sample can use (keep one before the horizon)."""
        horizon = decided_ns - self.tolerances.interpolation_ns
        keep_from = 0
        while (
            keep_from + 1 < len(self._predicted)
            and self._predicted[keep_from + 1].stamp_ns < horizon
        ):
            keep_from += 1
        for dropped in self._predicted[:keep_from]:
            self.counts.unpaired_predicted += not dropped.used
        del self._predicted[:keep_from]
        del self._stamps[:keep_from]
