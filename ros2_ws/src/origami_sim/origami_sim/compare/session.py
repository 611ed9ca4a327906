"""One comparison run, ROS-free: contract samples in, residual / pose-error / metric samples out.

The comparator node feeds it what it receives; the campaign batch feeds it bag samples and
simulated predictions directly. It pairs the streams (:mod:`~origami_sim.compare.align`),
computes residuals (:mod:`~origami_sim.compare.residuals`) and online metrics
(:mod:`~origami_sim.compare.metrics`), and logs everything to Rerun when given a
:class:`~origami_sim.compare.rerun_log.RerunLog`.

Outputs are ``(topic, sample)`` pairs on the contract's comparison topics:

* ``/comparison/residuals``: measured minus predicted hinge states, one per paired sample;
* ``/comparison/pose_errors``: ``<panel>/position`` (m) and ``<panel>/orientation`` (rad) of
  every panel paired at a stamp, one message per stamp;
* ``/comparison/metrics``: the metrics so far, every ``metrics_period_ns`` of bag time and at
  :meth:`ComparisonSession.finish`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.convert import Sample
from origami_msgs_py.samples import (
    Energy,
    HingeStates,
    MarkerFrame,
    Metrics,
    PanelPose,
    Twist,
)

from origami_sim.compare.align import (
    AlignCounts,
    AlignTolerances,
    Pair,
    StreamAligner,
    pose_lerp_slerp,
)
from origami_sim.compare.metrics import ComparisonMetrics, MetricSettings
from origami_sim.compare.rerun_log import RerunLog
from origami_sim.compare.residuals import hinge_residual, pack_pose, pose_error

Output = tuple[str, Sample]
HINGE_STREAM = "hinge_states"


@dataclass(frozen=True)
class SessionSettings:
    """Everything that shapes a comparison besides its inputs."""

    tolerances: AlignTolerances = field(default_factory=AlignTolerances)
    metrics: MetricSettings = field(default_factory=MetricSettings)
    subject: str = contract.SUBJECT
    metrics_period_ns: int = 1_000_000_000


def in_contract_order(states: HingeStates) -> np.ndarray:
    """Positions in :data:`~origami_msgs_py.contract.HINGE_STATES` order, NaN where absent."""
    if states.names == contract.HINGE_STATES:
        return states.position
    index = {name: k for k, name in enumerate(states.names)}
    return np.array(
        [states.position[index[n]] if n in index else math.nan for n in contract.HINGE_STATES]
    )


class ComparisonSession:
    """State of one measured-vs-predicted comparison (see the module docstring)."""

    def __init__(
        self, settings: SessionSettings | None = None, log: RerunLog | None = None
    ) -> None:
        self.settings = settings or SessionSettings()
        self.log = log
        s = self.settings
        self.metrics = ComparisonMetrics(s.metrics, panels=contract.PANELS)
        self.hinges = StreamAligner(s.tolerances)
        self.poses = {p: StreamAligner(s.tolerances, pose_lerp_slerp) for p in contract.PANELS}
        self._topics = {
            contract.panel_pose_topic(p, s.subject).name: ("measured", p) for p in contract.PANELS
        } | {
            contract.panel_pose_topic(p, s.subject, contract.PREDICTED_SOURCE).name: (
                "predicted",
                p,
            )
            for p in contract.PANELS
        }
        self._pose_rows: dict[int, dict[str, tuple[float, float]]] = {}
        self._next_metrics_ns: int | None = None
        self._latest_ns = 0
        self._announced: set[str] = set()
        self.received: dict[str, int] = {}

    # -- input ---------------------------------------------------------------------------

    def on_sample(self, topic: str, sample: Sample) -> list[Output]:
        """Take one received sample; returns the comparison samples it produced."""
        self.received[topic] = self.received.get(topic, 0) + 1
        out: list[Output] = []
        stamp = getattr(sample, "stamp_ns", 0)
        if topic in self._topics and isinstance(sample, PanelPose):
            source, panel = self._topics[topic]
            self._on_pose(source, panel, sample, out)
        elif topic == contract.MEASURED_HINGE_STATES.name and isinstance(sample, HingeStates):
            self._on_hinges("measured", sample, out)
        elif topic == contract.PREDICTED_HINGE_STATES.name and isinstance(sample, HingeStates):
            self._on_hinges("predicted", sample, out)
        elif topic == contract.RELEASE.name and isinstance(sample, HingeStates):
            self.metrics.set_release(sample.stamp_ns)
            if self.log:
                self.log.release(sample.stamp_ns, sample.names, sample.position)
        elif isinstance(sample, Twist) and topic in (
            contract.PREDICTED_CONSTRAINT_VIOLATION.name,
            contract.PREDICTED_CONSTRAINT_VIOLATION_RATE.name,
        ):
            rate = topic == contract.PREDICTED_CONSTRAINT_VIOLATION_RATE.name
            self.metrics.add_constraint_violation(sample.linear, sample.angular, rate=rate)
            if self.log:
                self.log.constraint_violation(stamp, sample.linear, sample.angular, rate=rate)
        elif self.log is not None:
            self._log_only(topic, sample, self.log)
        self._latest_ns = max(self._latest_ns, stamp)
        out += self._periodic_metrics()
        return out

    @staticmethod
    def _log_only(topic: str, sample: Sample, log: RerunLog) -> None:
        """Streams that are shown but not compared: markers, root rates, energy."""
        if topic == contract.MARKERS.name and isinstance(sample, MarkerFrame):
            log.markers(sample.stamp_ns, sample.labels, sample.positions)
        elif topic == contract.PREDICTED_ROOT_TWIST.name and isinstance(sample, Twist):
            log.root_twist(sample.stamp_ns, sample.angular)
        elif topic == contract.PREDICTED_ENERGY.name and isinstance(sample, Energy):
            log.energy(sample.stamp_ns, sample.kinetic, sample.strain, sample.total)

    def _on_pose(self, source: str, panel: str, sample: PanelPose, out: list[Output]) -> None:
        packed = pack_pose(sample.pose)
        if self.log:
            self.log.panel_pose(source, panel, sample.stamp_ns, packed)
        aligner = self.poses[panel]
        add = aligner.add_measured if source == "measured" else aligner.add_predicted
        pairs = add(sample.stamp_ns, packed)
        if pairs:
            self._take_pose_pairs(panel, pairs)
            out += self._pose_outputs(final=False)

    def _on_hinges(self, source: str, sample: HingeStates, out: list[Output]) -> None:
        position = in_contract_order(sample)
        if source == "measured":
            self.metrics.add_measured(sample.stamp_ns, contract.HINGE_STATES, position)
            pairs = self.hinges.add_measured(sample.stamp_ns, position)
        else:
            self.metrics.add_predicted(sample.stamp_ns, contract.HINGE_STATES, position)
            pairs = self.hinges.add_predicted(sample.stamp_ns, position)
        if self.log:
            self.log.hinge_states(source, sample.stamp_ns, contract.HINGE_STATES, position)
        self._announce_deployments()
        out += self._hinge_outputs(pairs)

    # -- pairing -------------------------------------------------------------------------

    def _hinge_outputs(self, pairs: list[Pair]) -> list[Output]:
        out: list[Output] = []
        for pair in pairs:
            residual = hinge_residual(pair.measured, pair.predicted)
            self.metrics.add_hinge_residual(pair.stamp_ns, residual)
            if self.log:
                self.log.residuals(pair.stamp_ns, contract.HINGE_STATES, residual)
            finite = np.isfinite(residual)
            if finite.any():  # never publish NaN: only the states both streams hold
                names = tuple(n for n, f in zip(contract.HINGE_STATES, finite, strict=True) if f)
                sample = HingeStates(pair.stamp_ns, residual[finite], names=names)
                out.append((contract.RESIDUALS.name, sample))
        return out

    def _take_pose_pairs(self, panel: str, pairs: list[Pair]) -> None:
        for pair in pairs:
            distance, angle = pose_error(pair.measured, pair.predicted)
            self.metrics.add_pose_error(pair.stamp_ns, panel, distance, angle)
            if self.log:
                self.log.pose_error(pair.stamp_ns, panel, distance, angle)
            self._pose_rows.setdefault(pair.stamp_ns, {})[panel] = (distance, angle)

    def _pose_outputs(self, final: bool) -> list[Output]:
        """One pose-error message per stamp, once every panel has decided that stamp."""
        horizon = math.inf if final else self._pose_horizon()
        out: list[Output] = []
        for stamp in sorted(s for s in self._pose_rows if s <= horizon):
            row = self._pose_rows.pop(stamp)
            names, values = [], []
            for panel in contract.PANELS:
                if panel in row:
                    names += [f"{panel}/position", f"{panel}/orientation"]
                    values += list(row[panel])
            out.append((contract.POSE_ERRORS.name, HingeStates(stamp, values, names=tuple(names))))
        return out

    def _pose_horizon(self) -> float:
        """Newest stamp every live panel stream has decided (a panel silent for longer than
        ``max_wait`` no longer holds the others back)."""
        latest = {
            name: (a.last_measured_ns, a.resolved_until_ns)
            for name, a in self.poses.items()
            if a.last_measured_ns is not None
        }
        if not latest:
            return -math.inf
        newest = max(last for last, _ in latest.values())
        wait = self.settings.tolerances.max_wait_ns
        decided = [
            -math.inf if resolved is None else resolved
            for last, resolved in latest.values()
            if newest - last <= wait
        ]
        return min(decided)

    # -- metrics -------------------------------------------------------------------------

    def _announce_deployments(self) -> None:
        for label, tracker in (
            ("measured", self.metrics.measured),
            ("predicted", self.metrics.predicted),
        ):
            if tracker.deployed_ns is not None and label not in self._announced:
                self._announced.add(label)
                if self.log:
                    self.log.deployment(label, int(tracker.deployed_ns))

    def counts(self) -> dict[str, AlignCounts]:
        """Alignment counts per stream (hinge states and each panel)."""
        return {HINGE_STREAM: self.hinges.counts} | {p: a.counts for p, a in self.poses.items()}

    def values(self) -> dict[str, float]:
        """The metrics now (SI, unit at the end of each name)."""
        return self.metrics.values(self.counts())

    def _metrics_output(self) -> Output:
        return (contract.METRICS.name, Metrics(self._latest_ns, self.values()))

    def _periodic_metrics(self) -> list[Output]:
        if self._latest_ns <= 0:
            return []
        if self._next_metrics_ns is None:
            self._next_metrics_ns = self._latest_ns + self.settings.metrics_period_ns
            return []
        if self._latest_ns < self._next_metrics_ns:
            return []
        self._next_metrics_ns = self._latest_ns + self.settings.metrics_period_ns
        return [self._metrics_output()]

    def finish(self) -> list[Output]:
        """End of input: decide every pending sample; returns the last outputs and metrics."""
        out = self._hinge_outputs(self.hinges.finish())
        for panel, aligner in self.poses.items():
            self._take_pose_pairs(panel, aligner.finish())
        out += self._pose_outputs(final=True)
        self._announce_deployments()
        out.append(self._metrics_output())
        if self.log:
            self.log.summary_document(self.values())
        return out
