"""Recordings as other labs make them: subjects, segment frames, layout, message types.

The shipped campaign records the model's own panel frames on ``/vicon/origami/P1..P4``. A
:class:`RigVariant` makes the same trial look like a recording from another rig (MODEL.md
section 5), with the answer in the truth file so the registration can be checked:

- ``subjects="per_panel"``: one Tracker subject per panel, ``/vicon/panel1/panel1`` ...;
- ``segment_frames="centroid"``: each segment frame has its origin at its markers' centroid and
  its axes along the world axes at the first frame (Tracker's default when an object is created);
- ``mirror=True``: the prototype is built in the mirror image of the model file's layout (every
  position reflected in the world's x-z plane, :data:`MIRROR`);
- ``sector_angle_deg``: the prototype's sector angle differs from the model file's;
- ``message``: ``transform`` (vicon_bridge, ``TransformStamped``), ``tf`` (the ROS 2 bridge:
  ``/tf`` ``TFMessage`` with child frames ``<subject>/<segment>``), ``pose`` (vrpn_mocap:
  ``PoseStamped`` on ``/vrpn_mocap/<tracker>/pose``, one tracker per panel: the subject, or
  ``<subject>_<segment>`` with a single subject).

Frames: ``P_i(t)`` is the model's panel frame of the truth motion; the physical panel frame is
``F_i = M P_i M`` (``M`` the reflection, identity without ``mirror``); the segment frame is
``S_i(t) = F_i(t) Y_i`` with a constant ``Y_i``. The true registration (what
``vicon_replay.registration`` must find) is ``X_i = (M Y_i M)^-1``: then
``P_i = (M S_i M) X_i``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py import contract
from scipy.spatial.transform import Rotation

FloatArray = NDArray[np.float64]

MIRROR = np.diag([1.0, -1.0, 1.0])
"""Reflection of a mirror-image build (world y -> -y)."""

SUBJECTS = ("single", "per_panel")
SEGMENT_FRAMES = ("model", "centroid")
MESSAGES = ("transform", "tf", "pose")
MSGTYPES = {
    "transform": "geometry_msgs/msg/TransformStamped",
    "tf": "tf2_msgs/msg/TFMessage",
    "pose": "geometry_msgs/msg/PoseStamped",
}


@dataclass(frozen=True)
class RigVariant:
    """How the trial is recorded (see the module docstring); the default is the shipped layout."""

    subjects: str = "single"
    segment_frames: str = "model"
    mirror: bool = False
    sector_angle_deg: float | None = None
    message: str = "transform"

    def __post_init__(self) -> None:
        for name, value, allowed in (
            ("subjects", self.subjects, SUBJECTS),
            ("segment_frames", self.segment_frames, SEGMENT_FRAMES),
            ("message", self.message, MESSAGES),
        ):
            if value not in allowed:
                raise ValueError(f"rig variant {name} must be one of {allowed}, got {value!r}")
        if self.sector_angle_deg is not None and not 0.0 < self.sector_angle_deg <= 90.0:
            raise ValueError(f"sector angle must be in (0, 90] deg, got {self.sector_angle_deg}")

    @property
    def is_default(self) -> bool:
        """The shipped campaign's recording layout."""
        return self == RigVariant()

    def to_dict(self) -> dict[str, Any]:
        """Plain YAML-able values."""
        return asdict(self)

    def subject_segment(self, panel: str) -> tuple[str, str]:
        """Vicon subject and segment names of a panel (``P1`` -> ``panel1``, ``panel1``)."""
        if self.subjects == "single":
            return contract.SUBJECT, panel
        name = f"panel{panel.lstrip('P')}"
        return name, name

    def topic(self, panel: str) -> str:
        """The recorded topic carrying ``panel``."""
        subject, segment = self.subject_segment(panel)
        if self.message == "tf":
            return "/tf"
        if self.message == "pose":  # one VRPN tracker per rigid body
            tracker = subject if self.subjects == "per_panel" else f"{subject}_{segment}"
            return f"/vrpn_mocap/{tracker}/pose"
        return f"/vicon/{subject}/{segment}"

    def child_frame(self, panel: str) -> str:
        """The ``/tf`` child frame of ``panel`` (``<subject>/<segment>``)."""
        subject, segment = self.subject_segment(panel)
        return f"{subject}/{segment}"

    def reflection(self) -> FloatArray:
        """``M``: :data:`MIRROR` for a mirrored build, identity otherwise."""
        return MIRROR if self.mirror else np.eye(3)


def physical_motion(
    variant: RigVariant, rotations: FloatArray, translations: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """``F = M P M``: the physical panels' frames from the model's (n, 4, 3, 3), (n, 4, 3)."""
    M = variant.reflection()
    return M @ rotations @ M, translations @ M


def segment_offsets(
    variant: RigVariant, rotations: FloatArray, markers: FloatArray, panel_of: NDArray[np.int_]
) -> tuple[FloatArray, FloatArray]:
    """``Y_i`` (4, 3, 3), (4, 3): each segment frame in its physical panel frame.

    Args:
        rotations: (n, 4, 3, 3) physical panel axes ``F`` in world (the first frame is used).
        markers: (m, 3) marker positions in their physical panel frame (m).
        panel_of: (m,) index of each marker's panel in contract order.
    """
    n_panels = len(contract.PANELS)
    if variant.segment_frames == "model":
        return np.repeat(np.eye(3)[None], n_panels, axis=0), np.zeros((n_panels, 3))
    R_y = np.empty((n_panels, 3, 3))
    p_y = np.empty((n_panels, 3))
    for i in range(n_panels):
        centroid_local = markers[panel_of == i].mean(axis=0)
        # Origin at the markers' centroid; axes along world at the first frame: R_F0 R_Y = I.
        R_y[i] = rotations[0, i].T
        p_y[i] = centroid_local
    return R_y, p_y


def true_registration(
    variant: RigVariant, R_y: FloatArray, p_y: FloatArray
) -> dict[str, dict[str, list[float]]]:
    """``X_i = (M Y_i M)^-1`` per panel, as ``translation_m`` and ``quaternion_xyzw``."""
    M = variant.reflection()
    out = {}
    for i, panel in enumerate(contract.PANELS):
        R = M @ R_y[i] @ M
        p = M @ p_y[i]
        R_x, p_x = R.T, -R.T @ p
        out[panel] = {
            "translation_m": [float(v) for v in p_x],
            "quaternion_xyzw": [float(v) for v in Rotation.from_matrix(R_x).as_quat(canonical=True)],
        }
    return out
