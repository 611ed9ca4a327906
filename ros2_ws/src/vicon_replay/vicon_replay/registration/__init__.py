"""Segment-frame registration from the motion itself (ROS-free).

- :mod:`~vicon_replay.registration.axes`: functional axes (SARA) and common points (SCoRE).
- :mod:`~vicon_replay.registration.segments`: the transform from each Vicon segment frame to its
  model panel frame, the layout (model or mirror), the sector angle, residuals, refusals.
"""

from vicon_replay.registration.segments import (
    MIRROR,
    Registration,
    RegistrationError,
    RegistrationLimits,
    SegmentTrack,
    SegmentTransform,
    apply,
    register_segments,
)

__all__ = [
    "MIRROR",
    "Registration",
    "RegistrationError",
    "RegistrationLimits",
    "SegmentTrack",
    "SegmentTransform",
    "apply",
    "register_segments",
]
