"""Online deployment metrics: deployment time, peak and overshoot, error statistics.

Definitions (all times on the bag clock, relative to the time origin ``t0``: the clamp-release
instant when it is known, otherwise the first predicted sample, otherwise the first measured
one):

* **Deployment time** of a stream: the first instant its fold 4-3 ``theta1`` comes within
  ``deployment_threshold_rad`` of ``deployed_theta1_rad``, minus ``t0``: the interpolated
  crossing between the two samples that bracket it (:func:`origami_sim.compare.crossings.
  band_entry`), so a swing through the whole band between two samples is found; its
  resolution is the stream's frame period (``*/frame_period_s``). When the stream left the band
  again within one frame period (a swing-through or a bounce the samples barely show),
  ``*/deployment_shorter_than_frame_count`` is 1.
* Theta1 is unwrapped along each stream, so a fold hovering near +-180 deg never jumps a turn.
* **Peak**: over the stream's deployment window (``t0`` to its deployment time plus
  ``window_margin_s``), the sample where ``theta1`` has gone furthest in the deploying
  direction (the direction from its first value towards deployed). **Overshoot**: how far that
  peak lies past deployed (rad, >= 0).
* **Error statistics** (RMSE, maximum absolute error, mean error) per hinge state and per panel
  pose error, over the comparison window: ``t0`` to the later of the two deployment times plus
  ``window_margin_s`` (to the end of the data while either stream has not deployed).

Every metric name ends with its unit (``_s``, ``_rad``, ``_m``, ``_count``); undefined values
(a stream that never deploys) are NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py.contract import HINGE_STATE_UNITS, HINGE_STATES

from origami_sim.compare.align import AlignCounts
from origami_sim.compare.crossings import band_entry
from origami_sim.compare.residuals import wrap_angle

FloatArray = NDArray[np.float64]

THETA1 = "fold_4_3/theta1"
"""The hinge state whose approach to deployed defines the deployment."""


@dataclass(frozen=True)
class MetricSettings:
    """Parameters of the metric definitions (see the module docstring).

    Attributes:
        deployment_threshold_rad: Fold 4-3 theta1 within this of deployed counts as deployed.
        deployed_theta1_rad: Theta1 of the deployed (zero-energy) state; 0 in the contract.
        window_margin_s: Seconds after the deployment time that still belong to the window.
    """

    deployment_threshold_rad: float = math.radians(5.0)
    deployed_theta1_rad: float = 0.0
    window_margin_s: float = 0.5

    def __post_init__(self) -> None:
        if not self.deployment_threshold_rad > 0.0:
            raise ValueError(
                f"deployment threshold must be positive, got {self.deployment_threshold_rad} rad"
            )
        if not self.window_margin_s >= 0.0:
            raise ValueError(f"window margin must be >= 0, got {self.window_margin_s} s")


class DeploymentTracker:
    """Deployment instant, peak and overshoot of one stream's fold 4-3 theta1."""

    def __init__(self, settings: MetricSettings) -> None:
        self.settings = settings
        self.deployed_ns: float | None = None
        """Interpolated instant theta1 first came within the threshold (ns, bag clock)."""
        self.peak_ns: int | None = None
        self.peak_theta1_rad = math.nan
        self.shorter_than_frame = False
        """The first stay within the band lasted less than one frame period."""
        self._gaps: list[int] = []
        """Spacings of the first 101 samples (ns), for :attr:`frame_period_ns`."""
        self._direction = 0.0
        self._previous: tuple[int, float] | None = None
        self._left_ns: float | None = None
        self._peak_progress = -math.inf

    @property
    def frame_period_ns(self) -> float:
        """Median spacing of the first samples (ns): the resolution of the deployment instant
        (NaN before two samples). Computed when read, not per sample: a sweep row feeds 750."""
        return float(np.median(self._gaps)) if self._gaps else math.nan

    def add(self, stamp_ns: int, theta1_rad: float) -> None:
        """Feed one sample (stamps increasing)."""
        s = self.settings
        if not math.isfinite(theta1_rad):
            return
        if self._previous is None:
            offset = float(wrap_angle(theta1_rad - s.deployed_theta1_rad))
            self._direction = -1.0 if offset > 0.0 else 1.0
        else:  # unwrapped: a fold hovering near +-180 deg must not jump a full turn
            offset = self._previous[1] + float(
                wrap_angle(theta1_rad - s.deployed_theta1_rad - self._previous[1])
            )
        if self._previous is not None and len(self._gaps) < 101:
            self._gaps.append(stamp_ns - self._previous[0])
        band = s.deployment_threshold_rad
        if self.deployed_ns is None:
            self.deployed_ns = self._crossing(stamp_ns, offset)
            if self.deployed_ns is not None and abs(offset) > band:
                # In and out again between two samples: out at the far edge of the band.
                assert self._previous is not None
                t_prev, off_prev = self._previous
                far = -band if off_prev > 0.0 else band
                self._left_ns = t_prev + (off_prev - far) / (off_prev - offset) * (stamp_ns - t_prev)
                self.shorter_than_frame = True
        elif self._left_ns is None and abs(offset) > band:
            assert self._previous is not None
            t_prev, off_prev = self._previous
            edge = band if offset > 0.0 else -band
            self._left_ns = t_prev + (edge - off_prev) / (offset - off_prev) * (stamp_ns - t_prev)
            if self._left_ns - self.deployed_ns < self.frame_period_ns:
                self.shorter_than_frame = True
        if self.deployed_ns is None or stamp_ns <= self.window_end_ns:
            progress = self._direction * offset
            if progress > self._peak_progress:
                self._peak_progress = progress
                self.peak_ns = stamp_ns
                self.peak_theta1_rad = theta1_rad
        self._previous = (stamp_ns, offset)

    def _crossing(self, stamp_ns: int, offset: float) -> float | None:
        """Entry into the band on the segment from the previous sample, or ``None``."""
        band = self.settings.deployment_threshold_rad
        if self._previous is None:
            return float(stamp_ns) if abs(offset) <= band else None  # deployed at the start
        t_prev, off_prev = self._previous
        return band_entry(float(t_prev), off_prev, float(stamp_ns), offset, band)

    @property
    def window_end_ns(self) -> float:
        """End of this stream's deployment window (ns), +inf until it has deployed."""
        if self.deployed_ns is None:
            return math.inf
        return self.deployed_ns + self.settings.window_margin_s * 1e9

    @property
    def overshoot_rad(self) -> float:
        """How far the peak went past deployed (rad, >= 0; NaN before any sample)."""
        if self.peak_ns is None:
            return math.nan
        return max(0.0, self._peak_progress)


@dataclass
class ErrorStats:
    """Running RMSE, maximum absolute and mean error of one scalar channel (its own unit)."""

    count: int = 0
    sum_sq: float = 0.0
    sum: float = 0.0
    max_abs: float = math.nan

    def add(self, error: float) -> None:
        """Accumulate one error sample (ignored when NaN)."""
        if not math.isfinite(error):
            return
        self.count += 1
        self.sum_sq += error * error
        self.sum += error
        self.max_abs = abs(error) if self.count == 1 else max(self.max_abs, abs(error))

    @property
    def rmse(self) -> float:
        """Root-mean-square error (NaN without samples)."""
        return math.sqrt(self.sum_sq / self.count) if self.count else math.nan

    @property
    def mean(self) -> float:
        """Mean (signed) error, the bias (NaN without samples)."""
        return self.sum / self.count if self.count else math.nan


class ComparisonMetrics:
    """All online metrics of one measured/predicted comparison.

    Feed it the hinge states of each stream (:meth:`add_measured`, :meth:`add_predicted`), the
    residuals of each pair (:meth:`add_hinge_residual`, :meth:`add_pose_error`), the predicted
    constraint violations (:meth:`add_constraint_violation`) and the release instant
    (:meth:`set_release`); :meth:`values` gives the current metrics.
    """

    def __init__(
        self, settings: MetricSettings | None = None, panels: tuple[str, ...] = ()
    ) -> None:
        self.settings = settings or MetricSettings()
        self.measured = DeploymentTracker(self.settings)
        self.predicted = DeploymentTracker(self.settings)
        self.release_ns: int | None = None
        self._first_measured_ns: int | None = None
        self._first_predicted_ns: int | None = None
        self.hinge_errors = {name: ErrorStats() for name in HINGE_STATES}
        self.pose_errors = {
            f"{panel}/{part}": ErrorStats()
            for panel in panels
            for part in ("position", "orientation")
        }
        self.max_violation = {"linear": 0.0, "angular": 0.0}
        self.max_violation_rate = {"linear": 0.0, "angular": 0.0}
        self.violation_count = 0

    def set_release(self, stamp_ns: int) -> None:
        """The clamp-release instant (ns, bag clock): the time origin of every metric."""
        self.release_ns = int(stamp_ns)

    @property
    def t0_ns(self) -> int | None:
        """Time origin: release, else first prediction, else first measurement (ns)."""
        for stamp in (self.release_ns, self._first_predicted_ns, self._first_measured_ns):
            if stamp is not None:
                return stamp
        return None

    def add_measured(self, stamp_ns: int, names: tuple[str, ...], position: FloatArray) -> None:
        """A measured hinge-state sample (contract names, rad or m)."""
        if self._first_measured_ns is None:
            self._first_measured_ns = stamp_ns
        if self.release_ns is None or stamp_ns >= self.release_ns:
            self.measured.add(stamp_ns, _theta1(names, position))

    def add_predicted(self, stamp_ns: int, names: tuple[str, ...], position: FloatArray) -> None:
        """A predicted hinge-state sample (contract names, rad or m)."""
        if self._first_predicted_ns is None:
            self._first_predicted_ns = stamp_ns
        self.predicted.add(stamp_ns, _theta1(names, position))

    def in_window(self, stamp_ns: int) -> bool:
        """Whether a pair at ``stamp_ns`` belongs to the comparison window."""
        t0 = self.t0_ns
        if t0 is None or stamp_ns < t0:
            return False
        return stamp_ns <= max(self.measured.window_end_ns, self.predicted.window_end_ns)

    def add_hinge_residual(
        self, stamp_ns: int, residual: FloatArray, names: tuple[str, ...] = HINGE_STATES
    ) -> None:
        """One pair's measured-minus-predicted hinge states (rad or m)."""
        if not self.in_window(stamp_ns):
            return
        for name, value in zip(names, residual, strict=True):
            if name in self.hinge_errors:
                self.hinge_errors[name].add(float(value))

    def add_pose_error(
        self, stamp_ns: int, panel: str, position_m: float, orientation_rad: float
    ) -> None:
        """One pair's panel pose error: origin distance (m) and rotation angle (rad)."""
        if not self.in_window(stamp_ns):
            return
        self.pose_errors.setdefault(f"{panel}/position", ErrorStats()).add(position_m)
        self.pose_errors.setdefault(f"{panel}/orientation", ErrorStats()).add(orientation_rad)

    def add_constraint_violation(
        self, linear_m: FloatArray, angular_rad: FloatArray, rate: bool = False
    ) -> None:
        """A predicted closure error (m, rad) or, with ``rate``, its rate (m/s, rad/s)."""
        target = self.max_violation_rate if rate else self.max_violation
        target["linear"] = max(target["linear"], float(np.linalg.norm(linear_m)))
        target["angular"] = max(target["angular"], float(np.linalg.norm(angular_rad)))
        self.violation_count += not rate

    def values(self, counts: dict[str, AlignCounts] | None = None) -> dict[str, float]:
        """The metrics now, by name (unit at the end of each name); ``counts`` per aligner."""
        t0 = self.t0_ns
        out: dict[str, float] = {"release_time_s": math.nan if t0 is None else t0 * 1e-9}
        for label, tracker in (("measured", self.measured), ("predicted", self.predicted)):
            out[f"{label}/deployment_time_s"] = _since(tracker.deployed_ns, t0)
            out[f"{label}/peak_time_s"] = _since(tracker.peak_ns, t0)
            out[f"{label}/peak_theta1_rad"] = tracker.peak_theta1_rad
            out[f"{label}/overshoot_rad"] = tracker.overshoot_rad
            out[f"{label}/frame_period_s"] = tracker.frame_period_ns * 1e-9
            out[f"{label}/deployment_shorter_than_frame_count"] = float(tracker.shorter_than_frame)
        out["deployment_time_error_s"] = (
            out["predicted/deployment_time_s"] - out["measured/deployment_time_s"]
        )
        out["overshoot_error_rad"] = out["predicted/overshoot_rad"] - out["measured/overshoot_rad"]
        for name, stats in self.hinge_errors.items():
            unit = HINGE_STATE_UNITS[name]
            _add_stats(out, name, stats, unit)
        for name, stats in self.pose_errors.items():
            _add_stats(out, name, stats, "m" if name.endswith("position") else "rad")
        if self.violation_count:
            out["constraint_violation/max_linear_m"] = self.max_violation["linear"]
            out["constraint_violation/max_angular_rad"] = self.max_violation["angular"]
            out["constraint_violation_rate/max_linear_m_per_s"] = self.max_violation_rate["linear"]
            out["constraint_violation_rate/max_angular_rad_per_s"] = self.max_violation_rate[
                "angular"
            ]
        for stream, c in (counts or {}).items():
            out[f"pairs/{stream}/exact_count"] = c.exact
            out[f"pairs/{stream}/interpolated_count"] = c.interpolated
            out[f"pairs/{stream}/unpaired_measured_count"] = c.unpaired_measured
            out[f"pairs/{stream}/unpaired_predicted_count"] = c.unpaired_predicted
            out[f"pairs/{stream}/out_of_order_count"] = (
                c.out_of_order_measured + c.out_of_order_predicted
            )
        return out


def _theta1(names: tuple[str, ...], position: FloatArray) -> float:
    try:
        return float(position[names.index(THETA1)])
    except ValueError:
        raise KeyError(f"hinge states {names} lack {THETA1!r}") from None


def _since(stamp_ns: float | None, t0_ns: int | None) -> float:
    if stamp_ns is None or t0_ns is None:
        return math.nan
    return (stamp_ns - t0_ns) * 1e-9


def _add_stats(out: dict[str, float], name: str, stats: ErrorStats, unit: str) -> None:
    out[f"{name}/rmse_{unit}"] = stats.rmse
    out[f"{name}/max_abs_error_{unit}"] = stats.max_abs
    out[f"{name}/mean_error_{unit}"] = stats.mean
    out[f"{name}/samples_count"] = stats.count
