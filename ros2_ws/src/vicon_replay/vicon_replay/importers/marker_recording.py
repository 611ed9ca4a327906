"""The in-memory form of a motion-capture file: labelled marker trajectories in metres.

Every importer (:mod:`~vicon_replay.importers.c3d`, :mod:`~vicon_replay.importers.nexus_csv`,
:mod:`~vicon_replay.importers.trc`) returns a :class:`MarkerRecording`; the bag writer and the
rigid fit only ever see this class.

Conventions:

* ``positions[i, j]`` is marker ``labels[j]`` at row ``i`` of the file, in metres, in the lab
  (capture volume) axes exactly as recorded; nothing is rotated unless
  :meth:`MarkerRecording.rotated_to_z_up` is called.
* A missing sample (gap, occlusion, NaN of any spelling, blank cell, negative C3D residual) is a
  row of three NaN, never a zero.
* ``frames[i]`` is the file's own frame number of row ``i``; rows may skip frame numbers (TRC
  files from OpenSim do). Time of row ``i`` is ``(frames[i] - first_frame) / rate_hz`` seconds
  after the first frame.
"""

from __future__ import annotations

import fnmatch
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Self

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

LENGTH_UNITS_M: dict[str, float] = {
    "m": 1.0,
    "meter": 1.0,
    "meters": 1.0,
    "metre": 1.0,
    "metres": 1.0,
    "cm": 1e-2,
    "mm": 1e-3,
    "millimeter": 1e-3,
    "millimeters": 1e-3,
    "millimetre": 1e-3,
    "millimetres": 1e-3,
}
"""Length unit spellings found in C3D, CSV and TRC headers, and their size in metres."""

AXES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")

MAX_PLAUSIBLE_COORDINATE_M = 100.0
"""Largest lab coordinate (m) read as a measurement: capture volumes are under 30 m across, so a
coordinate beyond 100 m is a corrupt sample (or a wrong unit) and is read as missing, with a
defect that says so."""


def implausible_to_missing(points: FloatArray, what: str) -> str | None:
    """Make samples (last axis: x, y, z in m) with a coordinate beyond
    :data:`MAX_PLAUSIBLE_COORDINATE_M` missing, in place; the defect text, or ``None``."""
    with np.errstate(invalid="ignore"):
        far = np.any(np.abs(points) > MAX_PLAUSIBLE_COORDINATE_M, axis=-1)
    if not np.any(far):
        return None
    largest = float(np.max(np.abs(points[far])))
    points[far] = np.nan
    return (
        f"{int(np.count_nonzero(far))} {what} beyond {MAX_PLAUSIBLE_COORDINATE_M:g} m of the lab "
        f"origin (largest {largest:.3g} m) read as missing: corrupt samples or a wrong unit"
    )


class MocapImportError(ValueError):
    """A motion-capture file that cannot be imported; the message names the file and the reason."""

    def __init__(self, path: str | Path, reason: str) -> None:
        self.path = Path(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


def metres_per_unit(unit: str, path: str | Path) -> float:
    """Size of one ``unit`` (as spelled in a file header) in metres; refuses unknown units."""
    key = unit.strip().lower()
    if key not in LENGTH_UNITS_M:
        raise MocapImportError(path, f"unknown length unit {unit!r} (expected mm, cm or m)")
    return LENGTH_UNITS_M[key]


@dataclass(kw_only=True)
class Capture(ABC):
    """What every capture file read has: labelled channels sampled at numbered frames.

    Attributes:
        source: The file read.
        format: ``"c3d"``, ``"nexus_csv"`` or ``"trc"``.
        labels: Channel labels as written in the file (``Subject:Name`` or bare names).
        rate_hz: Sampling rate of the channels (Hz).
        frames: File frame number of each row, strictly increasing, shape ``(F,)``.
        units: Units the file stated (``"mm"`` ...) and how they were found.
        axes: The axis convention, as stated by the file or assumed (lab axes kept).
        up_axis: The lab's vertical axis (``"+Z"`` ...) when the file states it, else ``None``.
        subjects: Subject names the file declares (may be empty).
        times_s: The file's own time column (s), when it has one (TRC), else ``None``.
        defects: Inconsistencies found in the file that did not stop the import.
        notes: Other facts worth printing (content not imported, assumptions made).
    """

    source: Path
    format: str
    labels: tuple[str, ...]
    rate_hz: float
    frames: IntArray
    units: str
    axes: str
    up_axis: str | None = None
    subjects: tuple[str, ...] = ()
    times_s: FloatArray | None = None
    defects: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.source = Path(self.source)
        self.labels = tuple(self.labels)
        try:
            self.frames = np.asarray(self.frames, dtype=np.int64).reshape(-1)
        except (OverflowError, ValueError, TypeError) as exc:
            raise MocapImportError(self.source, f"frame numbers are not 64-bit integers ({exc})") from exc
        if not (np.isfinite(self.rate_hz) and self.rate_hz > 0):
            raise MocapImportError(self.source, f"no usable frame rate ({self.rate_hz!r} Hz)")
        if self.frames.size == 0:
            raise MocapImportError(self.source, "no frames of data")
        if np.any(np.diff(self.frames) <= 0):
            row = int(np.argmax(np.diff(self.frames) <= 0)) + 1
            raise MocapImportError(
                self.source,
                f"frame numbers do not increase at row {row} "
                f"({self.frames[row - 1]} then {self.frames[row]})",
            )
        if len(set(self.labels)) != len(self.labels):
            raise MocapImportError(self.source, "duplicate labels")

    @property
    def first_frame(self) -> int:
        """File frame number of the first row."""
        return int(self.frames[0])

    @property
    def n_frames(self) -> int:
        """Number of rows of data."""
        return int(self.frames.size)

    @property
    @abstractmethod
    def visible(self) -> NDArray[np.bool_]:
        """``(F, channels)``: true where a channel was measured."""

    @property
    def missing_samples(self) -> int:
        """Number of channel x frame samples that are missing."""
        return int(np.count_nonzero(~self.visible))

    def time_s(self) -> FloatArray:
        """Time of each row after the first frame (s), from the frame numbers and the rate."""
        return (self.frames - self.first_frame) / self.rate_hz

    def index(self, label: str) -> int:
        """Column of ``label``; ``KeyError`` lists a few labels that do exist."""
        try:
            return self.labels.index(label)
        except ValueError:
            shown = ", ".join(self.labels[:8]) + (" ..." if len(self.labels) > 8 else "")
            raise KeyError(f"{self.source.name} has no {label!r} (it has {shown})") from None

    def row(self, frame: int) -> int:
        """Row of the file frame number ``frame``; ``KeyError`` gives the valid range."""
        hits = np.flatnonzero(self.frames == frame)
        if hits.size == 0:
            raise KeyError(
                f"{self.source.name} has no frame {frame} (frames {self.first_frame}"
                f"..{int(self.frames[-1])})"
            )
        return int(hits[0])

    def longest_gap(self) -> NDArray[np.int64]:
        """Per channel, the longest run of consecutive rows in which it is missing."""
        longest = np.zeros(len(self.labels), dtype=np.int64)
        run = np.zeros(len(self.labels), dtype=np.int64)
        for row in ~self.visible:
            run = np.where(row, run + 1, 0)
            longest = np.maximum(longest, run)
        return longest

    def matching(self, patterns: list[str]) -> list[int]:
        """Columns whose label matches one of the shell-style ``patterns`` (refuses none)."""
        keep = [
            i
            for i, label in enumerate(self.labels)
            if any(fnmatch.fnmatchcase(label, pattern) for pattern in patterns)
        ]
        if not keep:
            raise MocapImportError(self.source, f"no label matches {', '.join(patterns)}")
        return keep

    def z_up_rotation(self, up_axis: str | None = None) -> tuple[FloatArray, str]:
        """The rotation taking the lab's up axis (``up_axis`` or the file's) onto +Z, and the
        axis note of the rotated copy.

        The rotation is the smallest one (a quarter turn about a lab axis, or a half turn about
        X for ``-Z``), so the axes stay right-handed.
        """
        up = up_axis or self.up_axis
        if up is None:
            raise MocapImportError(
                self.source, "the file does not state its vertical axis; name it (--up-axis)"
            )
        return rotation_to_z_up(up), f"{self.axes}; rotated so that lab {up} is +Z"

    def with_subject(self, subject: str) -> Self:
        """A copy whose bare labels are qualified as ``subject:label`` (prefixed ones kept)."""
        labels = tuple(lab if ":" in lab else f"{subject}:{lab}" for lab in self.labels)
        return replace(self, labels=labels)


@dataclass(kw_only=True)
class MarkerRecording(Capture):
    """Labelled marker trajectories read from one file (see :class:`Capture` for the rest).

    Attributes:
        positions: Marker positions (m), shape ``(F, M, 3)``, NaN rows = missing samples.
    """

    positions: FloatArray

    def __post_init__(self) -> None:
        super().__post_init__()
        self.positions = np.array(self.positions, dtype=np.float64)
        expected = (self.n_frames, len(self.labels), 3)
        if self.positions.shape != expected:
            raise MocapImportError(
                self.source, f"positions have shape {self.positions.shape}, expected {expected}"
            )
        # A sample is a point: one NaN coordinate makes the whole sample missing.
        self.positions[~np.all(np.isfinite(self.positions), axis=2)] = np.nan
        if (defect := implausible_to_missing(self.positions, "marker samples")) is not None:
            self.defects.append(defect)
        # Some exporters write gaps as an exact (0, 0, 0); no real marker sits there to 1e-12.
        zeros = np.all(self.positions == 0.0, axis=2)
        if np.any(zeros):
            self.positions[zeros] = np.nan
            self.defects.append(
                f"{int(np.count_nonzero(zeros))} samples exactly at (0, 0, 0) read as missing"
            )

    @property
    def n_markers(self) -> int:
        """Number of labelled markers."""
        return len(self.labels)

    @property
    def visible(self) -> NDArray[np.bool_]:
        """``(F, M)``: true where a marker was measured."""
        return np.all(np.isfinite(self.positions), axis=2)

    def select(self, patterns: list[str]) -> MarkerRecording:
        """A copy with only the markers whose label matches one of the shell-style ``patterns``."""
        keep = self.matching(patterns)
        kept = f"kept {len(keep)} of {self.n_markers} markers ({', '.join(patterns)})"
        return replace(
            self,
            labels=tuple(self.labels[i] for i in keep),
            positions=self.positions[:, keep],
            notes=[*self.notes, kept],
        )

    def rotated_to_z_up(self, up_axis: str | None = None) -> MarkerRecording:
        """A copy rotated so that the lab's up axis (``up_axis`` or the file's) becomes +Z."""
        rotation, axes = self.z_up_rotation(up_axis)
        return replace(self, positions=self.positions @ rotation.T, axes=axes, up_axis="+Z")


def rotation_to_z_up(up_axis: str) -> FloatArray:
    """Rotation matrix R (3x3) with ``R @ up = +Z`` for a signed lab axis such as ``"+Y"``."""
    key = up_axis.strip().upper()
    if key in ("X", "Y", "Z"):
        key = "+" + key
    if key not in AXES:
        raise ValueError(f"up axis must be one of {', '.join(AXES)}, got {up_axis!r}")
    up = np.zeros(3)
    up["XYZ".index(key[1])] = 1.0 if key[0] == "+" else -1.0
    z = np.array([0.0, 0.0, 1.0])
    if up @ z > 0.5:
        return np.eye(3)
    if up @ z < -0.5:
        return np.diag([1.0, -1.0, -1.0])
    axis = np.cross(up, z)  # unit, since up is perpendicular to z
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + k + k @ k  # Rodrigues for a quarter turn
