"""Measurement from replayed panel poses (ROS-free): capture frames, hinge states, the release.

:class:`FrameAssembler` groups the per-panel poses of one capture frame (same header stamp);
:class:`Measurement` turns each complete frame into measured hinge states (when a deriver is
given) and feeds the release detector; when the release is confirmed it reports the measured
state at that instant: the hinge states nearest to it (recorded or derived), or none.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from origami_msgs_py.samples import HingeStates, PanelPose, Pose

from origami_sim.measured.deriver import HingeStateDeriver
from origami_sim.measured.release import Release, ReleaseDetector, relative_coordinates

HISTORY_NS = 2_000_000_000
"""How far back (bag time, ns) hinge states are kept to report the state at the release."""


class FrameAssembler:
    """Collects panel poses until every panel has one with the same stamp (one capture frame)."""

    def __init__(self, panels: Sequence[str]) -> None:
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
        root: The root panel (the release is detected on poses relative to it).
        deriver: Derives hinge states from a frame; ``None`` when the bag records them or no
            model is available.
        detector: The release detector (default settings when omitted).
    """

    def __init__(
        self,
        root: str,
        deriver: HingeStateDeriver | None = None,
        detector: ReleaseDetector | None = None,
    ) -> None:
        self.root = root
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
        release = self.detector.update(stamp_ns, relative_coordinates(frame, self.root))
        state = None if release is None else self.state_at(release.stamp_ns)
        return FrameResult(derived, failure, release, state)

    def state_at(self, stamp_ns: int) -> HingeStates:
        """The kept hinge states nearest to ``stamp_ns``, restamped; empty when none are kept."""
        if not self._history:
            return HingeStates(stamp_ns, np.empty(0), names=())
        nearest = min(self._history, key=lambda s: abs(s.stamp_ns - stamp_ns))
        return HingeStates(stamp_ns, nearest.position, names=nearest.names)
