"""Typed, ROS-free data classes for one sample of each contract stream.

Every sample carries ``stamp_ns``: the time of the measurement or prediction, in integer
nanoseconds on the bag / simulation clock. Arrays are float64 numpy arrays in SI units.
A missing measurement is NaN in memory and is never turned into a zero or an identity pose on the
wire (see :mod:`origami_msgs_py.convert`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from origami_msgs_py.contract import HINGE_STATES

FloatArray = NDArray[np.float64]


def _vector(values: object, length: int, what: str) -> FloatArray:
    array = np.asarray(values, dtype=np.float64).reshape(-1)
    if array.shape != (length,):
        raise ValueError(f"{what} must have {length} components, got shape {array.shape}")
    return array


@dataclass
class Pose:
    """A rigid transform: ``translation`` (m) and unit ``quaternion`` (x, y, z, w)."""

    translation: FloatArray
    quaternion: FloatArray

    def __post_init__(self) -> None:
        self.translation = _vector(self.translation, 3, "translation")
        self.quaternion = _vector(self.quaternion, 4, "quaternion")

    @property
    def is_valid(self) -> bool:
        """Finite, with a quaternion of unit norm (to 1e-6)."""
        finite = bool(
            np.all(np.isfinite(self.translation)) and np.all(np.isfinite(self.quaternion))
        )
        return finite and abs(float(np.linalg.norm(self.quaternion)) - 1.0) < 1e-6


@dataclass
class PanelPose:
    """Pose of one panel (a Vicon segment) in ``world``; ``source`` is "vicon" or "predicted"."""

    stamp_ns: int
    panel: str
    pose: Pose
    subject: str = "origami"
    source: str = "vicon"


@dataclass
class MarkerFrame:
    """The labelled markers of one capture frame, in ``world`` (m).

    ``positions[i]`` belongs to ``labels[i]`` (``subject:marker`` or a bare marker name);
    a row of NaN is a marker that is occluded or missing in this frame.
    """

    stamp_ns: int
    labels: tuple[str, ...]
    positions: FloatArray

    def __post_init__(self) -> None:
        self.labels = tuple(self.labels)
        self.positions = np.asarray(self.positions, dtype=np.float64).reshape(len(self.labels), 3)

    @property
    def visible(self) -> NDArray[np.bool_]:
        """True for the markers seen in this frame."""
        return np.all(np.isfinite(self.positions), axis=1)


@dataclass
class HingeStates:
    """Hinge states in contract order (:data:`~origami_msgs_py.contract.HINGE_STATES`).

    ``position`` in rad or m (see ``HINGE_STATE_UNITS``); ``velocity`` in rad/s or m/s and
    ``effort`` (generalized hinge load, N*m or N) may be empty when not known.
    """

    stamp_ns: int
    position: FloatArray
    velocity: FloatArray = field(default_factory=lambda: np.empty(0))
    effort: FloatArray = field(default_factory=lambda: np.empty(0))
    names: tuple[str, ...] = HINGE_STATES

    def __post_init__(self) -> None:
        self.names = tuple(self.names)
        n = len(self.names)
        self.position = _vector(self.position, n, "position")
        self.velocity = np.asarray(self.velocity, dtype=np.float64).reshape(-1)
        self.effort = np.asarray(self.effort, dtype=np.float64).reshape(-1)
        for what, array in (("velocity", self.velocity), ("effort", self.effort)):
            if array.size not in (0, n):
                raise ValueError(f"{what} must be empty or have {n} entries, got {array.size}")


@dataclass
class Twist:
    """A stamped 6-vector: ``linear`` and ``angular`` parts (units per topic), in ``frame_id``."""

    stamp_ns: int
    linear: FloatArray
    angular: FloatArray
    frame_id: str = "world"

    def __post_init__(self) -> None:
        self.linear = _vector(self.linear, 3, "linear")
        self.angular = _vector(self.angular, 3, "angular")


@dataclass
class Energy:
    """Energy budget of the predicted structure (J)."""

    stamp_ns: int
    kinetic: float
    strain: float

    @property
    def total(self) -> float:
        """Kinetic plus hinge strain energy (J)."""
        return self.kinetic + self.strain


@dataclass
class Metrics:
    """Named scalar metrics; each name ends with its unit (``_s``, ``_rad``, ``_m``, ``_count``)."""

    stamp_ns: int
    values: dict[str, float]
    name: str = "origami_twin/comparison"


@dataclass
class PanelMeshes:
    """Panel outlines as triangle meshes placed at their poses in ``world`` (RViz, Foxglove).

    ``triangles[panel]`` is ``(k, 3, 3)``: ``k`` triangles of three vertices in the panel frame
    (m); ``poses[panel]`` places that frame in ``world``. ``color`` is 8-bit RGBA (the palette's
    colour of ``source``: ``vicon`` measured, ``predicted``). Only panels known at ``stamp_ns``
    are present.
    """

    stamp_ns: int
    poses: dict[str, Pose]
    triangles: dict[str, FloatArray]
    color: tuple[int, int, int, int]
    source: str = "vicon"
    subject: str = "origami"

    def __post_init__(self) -> None:
        self.color = tuple(int(c) for c in self.color)  # type: ignore[assignment]
        self.triangles = {
            panel: np.asarray(t, dtype=np.float64).reshape(-1, 3, 3)
            for panel, t in self.triangles.items()
        }
        if set(self.triangles) != set(self.poses):
            raise ValueError(
                f"panel meshes: poses for {sorted(self.poses)} but triangles for "
                f"{sorted(self.triangles)}"
            )
