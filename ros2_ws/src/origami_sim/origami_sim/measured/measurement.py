"""The one measured path (ROS-free): capture frames, measured hinge states, the release and the
measured state at release, for the replay node, the simulator node and the campaign alike.

- :class:`FrameAssembler` groups the per-panel poses of one capture frame (same header stamp;
  a frame with a panel missing, e.g. occluded, is never complete).
- :class:`Measurement` turns each complete frame into measured hinge states (when a deriver is
  given), keeps recorded or derived hinge states, and feeds the release detector
  (:mod:`origami_sim.measured.release`); once the release is confirmed it reports the measured
  state at that instant (:func:`state_at`).
- :func:`measured_start` is where a prediction starts: the release stamp, the hinge states then
  (from the release message or the kept hinge states), their rates, and the root (P4) pose.
- :func:`measure_trial` runs the same :class:`Measurement` over a whole recorded trial.

Tolerances (bag time): a hinge-state sample or a root pose is "at" the release when its stamp is
within :data:`STATE_TOLERANCE_NS` (1.5 capture periods at 100 Hz) of the release stamp; hinge
states are kept :data:`HISTORY_NS` back. A release recorded in the trial (``/measured/release``)
wins over detection.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, TypeVar

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.samples import HingeStates, PanelPose, Pose

from origami_sim.measured.deriver import HingeStateDeriver
from origami_sim.measured.release import Release, ReleaseDetector, relative_coordinates

HISTORY_NS = 2_000_000_000
"""How far back (bag time, ns) hinge states are kept to report the state at the release."""
STATE_TOLERANCE_NS = 15_000_000
"""Largest distance (ns) between the release stamp and the hinge states or root pose taken as
the state at release: 1.5 capture periods at 100 Hz (one dropped frame is tolerated)."""
ROOT = contract.PANELS[-1]
"""The root panel (P4): the release is detected on poses relative to it."""


class Stamped(Protocol):
    """Anything with a ``stamp_ns`` (ns)."""

    stamp_ns: int


S = TypeVar("S", bound=Stamped)


def nearest(
    samples: Iterable[S], stamp_ns: int, tolerance_ns: int = STATE_TOLERANCE_NS
) -> S | None:
    """The sample nearest to ``stamp_ns`` if within ``tolerance_ns``, else ``None``."""
    best = min(samples, key=lambda s: abs(s.stamp_ns - stamp_ns), default=None)
    if best is None or abs(best.stamp_ns - stamp_ns) > tolerance_ns:
        return None
    return best


def state_at(history: Iterable[HingeStates], stamp_ns: int) -> HingeStates | None:
    """The kept hinge states at ``stamp_ns`` (within tolerance), restamped; ``None`` if none."""
    found = nearest(history, stamp_ns)
    if found is None:
        return None
    return HingeStates(stamp_ns, found.position, found.velocity, names=found.names)


class FrameAssembler:
    """Collects panel poses until every panel has one with the same stamp (one capture frame)."""

    def __init__(self, panels: Sequence[str] = contract.PANELS) -> None:
        self.panels = tuple(panels)
        self._latest: dict[str, PanelPose] = {}

    def add(self, pose: PanelPose) -> dict[str, Pose] | None:
        """Add one panel pose; returns the frame (panel -> pose) once it is complete."""
        self._latest[pose.panel] = pose
        if len(self._latest) < len(self.panels):
            return None
        if any(p.stamp_ns != pose.stamp_ns for p in self._latest.values()):
            return None
        return {panel: p.pose for panel, p in self._latest.items()}


@dataclass(frozen=True)
class FrameResult:
    """What one frame produced: derived hinge states, a derivation failure, the release."""

    hinge_states: HingeStates | None = None
    failure: str | None = None
    release: Release | None = None
    release_state: HingeStates | None = None


class Measurement:
    """Hinge states and release detection over a stream of frames (see the module docstring).

    Args:
        deriver: Derives hinge states from a frame; ``None`` when the bag records them or no
            model is available.
        detector: The release detector (default settings when omitted).
    """

    def __init__(
        self, deriver: HingeStateDeriver | None = None, detector: ReleaseDetector | None = None
    ) -> None:
        self.deriver = deriver
        self.detector = detector or ReleaseDetector()
        self._history: deque[HingeStates] = deque()

    def remember(self, states: HingeStates) -> None:
        """Keep recorded (or derived) hinge states for the release state."""
        self._history.append(states)
        while states.stamp_ns - self._history[0].stamp_ns > HISTORY_NS:
            self._history.popleft()

    def on_frame(self, stamp_ns: int, frame: dict[str, Pose]) -> FrameResult:
        """Process one complete frame (header stamp ``stamp_ns``)."""
        derived, failure = None, None
        if self.deriver is not None:
            try:
                derived = self.deriver.derive(stamp_ns, frame)
            except ValueError as exc:
                failure = f"not derived ({exc})"
            else:
                if np.all(np.isfinite(derived.position)):
                    self.remember(derived)
                else:
                    derived, failure = None, "not derived (non-finite hinge state)"
        release = self.detector.update(stamp_ns, relative_coordinates(frame, ROOT))
        state = None if release is None else self.state_at(release.stamp_ns)
        return FrameResult(derived, failure, release, state)

    def state_at(self, stamp_ns: int) -> HingeStates:
        """The kept hinge states at ``stamp_ns`` (:func:`state_at`); empty when none is near."""
        found = state_at(self._history, stamp_ns)
        return found if found is not None else HingeStates(stamp_ns, np.empty(0), names=())


@dataclass(frozen=True)
class MeasuredStart:
    """Where a prediction from the measured state starts.

    Attributes:
        stamp_ns: The release instant (bag time, ns): the prediction's time zero.
        states: Hinge states then (rad or m, by contract name).
        rates: Their rates where measured (rad/s or m/s).
        root_pose: P4's measured pose then (``world``), or ``None`` when none is near.
    """

    stamp_ns: int
    states: dict[str, float]
    rates: dict[str, float] = field(default_factory=dict)
    root_pose: Pose | None = None

    def root_body_pose(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The root pose as ``(R, p)`` (rotation matrix, m), as the engine takes it."""
        if self.root_pose is None:
            return None
        from scipy.spatial.transform import Rotation  # lazily: 0.5 s of start-up otherwise

        return Rotation.from_quat(self.root_pose.quaternion).as_matrix(), self.root_pose.translation


def measured_start(
    release: HingeStates,
    hinge_history: Iterable[HingeStates] = (),
    root_history: Iterable[PanelPose] = (),
) -> MeasuredStart | None:
    """The start at ``release`` (a ``/measured/release`` sample; its state, else the kept hinge
    states at its stamp), or ``None`` while no hinge state at the stamp is known.

    Raises:
        ValueError: The state at release has no value for a hinge state (names them).
    """
    source = release if len(release.names) and len(release.position) else None
    source = source or state_at(hinge_history, release.stamp_ns)
    if source is None:
        return None
    states = dict(zip(source.names, (float(x) for x in source.position), strict=True))
    bad = [name for name, x in states.items() if not math.isfinite(x)]
    if bad:
        raise ValueError(
            f"measured state at release (stamp {release.stamp_ns} ns) has no value for {bad}"
        )
    rates = {}
    if len(source.velocity) == len(source.names):
        rates = {
            n: float(v)
            for n, v in zip(source.names, source.velocity, strict=True)
            if math.isfinite(v)
        }
    root = nearest(root_history, release.stamp_ns)
    return MeasuredStart(release.stamp_ns, states, rates, None if root is None else root.pose)


@dataclass
class MeasuredTrial:
    """A recorded trial's measured streams and where a prediction from it starts.

    Attributes:
        samples: ``(topic, sample)`` in stamp order, with derived hinge states added when the
            trial records none.
        start: The release and the state then (:func:`measured_start`).
        detected: The detected release (``None`` when the trial records one).
        end_ns: The last stamp (ns).
    """

    samples: list[tuple[str, Any]]
    start: MeasuredStart
    detected: Release | None
    end_ns: int


class TrialMeasurementError(ValueError):
    """A trial without the measured streams a comparison needs (the text says which)."""


def measure_trial(
    samples: Iterable[tuple[str, Any]],
    deriver: HingeStateDeriver | None,
    subject: str = contract.SUBJECT,
) -> MeasuredTrial:
    """Run the measured path over a recorded trial's ``(topic, sample)`` pairs, as the replay
    node does while it publishes them (``deriver`` is used only when no hinge states are
    recorded).

    Raises:
        TrialMeasurementError: No complete frame of the panel poses, or no release.
    """
    ordered = sorted(samples, key=lambda item: item[1].stamp_ns)
    panels = {contract.panel_pose_topic(p, subject).name for p in contract.PANELS}
    recorded = any(t == contract.MEASURED_HINGE_STATES.name for t, _ in ordered)
    measurement = Measurement(None if recorded else deriver)
    frames, poses = FrameAssembler(), []
    out: list[tuple[str, Any]] = []
    recorded_release: HingeStates | None = None
    detected: Release | None = None
    complete = 0
    for topic, sample in ordered:
        out.append((topic, sample))
        if topic == contract.RELEASE.name and recorded_release is None:
            recorded_release = sample
        elif topic == contract.MEASURED_HINGE_STATES.name:
            measurement.remember(sample)
        elif topic in panels and isinstance(sample, PanelPose) and sample.pose.is_valid:
            if sample.panel == ROOT:
                poses.append(sample)
            frame = frames.add(sample)
            if frame is None:
                continue
            complete += 1
            result = measurement.on_frame(sample.stamp_ns, frame)
            if result.hinge_states is not None:
                out.append((contract.MEASURED_HINGE_STATES.name, result.hinge_states))
            detected = detected or result.release
    if not complete:
        raise TrialMeasurementError("no complete frame of the four panel poses")
    if recorded_release is not None:
        release, detected = recorded_release, None
    elif detected is not None:
        release = measurement.state_at(detected.stamp_ns)
    else:
        raise TrialMeasurementError("no clamp release detected (the structure never moves)")
    hinges = [s for t, s in out if t == contract.MEASURED_HINGE_STATES.name]
    start = measured_start(release, hinges, poses)
    if start is None:
        raise TrialMeasurementError(
            f"no hinge state within {STATE_TOLERANCE_NS / 1e6:.0f} ms of the release "
            f"(stamp {release.stamp_ns} ns)"
        )
    out.sort(key=lambda item: item[1].stamp_ns)
    return MeasuredTrial(out, start, detected, out[-1][1].stamp_ns)
