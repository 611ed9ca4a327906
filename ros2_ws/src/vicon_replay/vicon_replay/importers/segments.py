"""Rigid-segment poses that Vicon itself solved, from Nexus CSV exports (``RX..TZ`` columns).

Nexus writes a segment (a Plug-in Gait bone, a rigid object) as 6 or 9 columns
``RX,RY,RZ,TX,TY,TZ[,SX,SY,SZ]`` in its "Model Outputs" or "Segments" section:

* ``RX, RY, RZ``: the segment orientation in the lab as a helical (rotation) vector, in the
  units row's angle unit (deg);
* ``TX, TY, TZ``: the segment origin in the lab (mm);
* ``SX, SY, SZ``: segment size, not imported.

The helical reading was checked on ``Movement_trial.csv`` against the bone points of the same
trial's C3D (``PELO`` origin, ``PELA``/``PELL``/``PELP`` along the segment's x, y, z axes): the
rotation vector's matrix has exactly those columns, and T is ``PELO``. A segment with any blank
cell in a frame has no pose in that frame. Lab axes are kept (Nexus CSV states none).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py.samples import Pose
from scipy.spatial.transform import Rotation

from vicon_replay.importers.marker_recording import (
    Capture,
    FloatArray,
    MocapImportError,
    implausible_to_missing,
    metres_per_unit,
)
from vicon_replay.importers.nexus_csv import AXES_NOTE, read_sections

POSE_COMPONENTS = ["RX", "RY", "RZ", "TX", "TY", "TZ"]
SEGMENT_SECTIONS = ("model outputs", "segments")
ANGLE_UNITS_RAD = {"deg": math.pi / 180.0, "degree": math.pi / 180.0, "rad": 1.0, "radian": 1.0}


class NoSegmentsError(MocapImportError):
    """A CSV export without segment (RX..TZ) channels."""


@dataclass(kw_only=True)
class SegmentRecording(Capture):
    """Poses of rigid segments over the frames of one file (see :class:`Capture` for the rest).

    Attributes:
        rotation_vectors_rad: ``(F, S, 3)`` helical vectors of world_R_segment (rad), NaN = none.
        translations_m: ``(F, S, 3)`` segment origins in the lab (m), NaN where no pose.
    """

    rotation_vectors_rad: FloatArray
    translations_m: FloatArray

    def __post_init__(self) -> None:
        super().__post_init__()
        self.rotation_vectors_rad = np.array(self.rotation_vectors_rad, dtype=np.float64)
        self.translations_m = np.array(self.translations_m, dtype=np.float64)
        expected = (self.n_frames, len(self.labels), 3)
        for name in ("rotation_vectors_rad", "translations_m"):
            if getattr(self, name).shape != expected:
                raise MocapImportError(
                    self.source, f"{name} has shape {getattr(self, name).shape}, not {expected}"
                )
        # A pose is whole or absent: any NaN component removes both parts.
        absent = ~(
            np.all(np.isfinite(self.rotation_vectors_rad), axis=2)
            & np.all(np.isfinite(self.translations_m), axis=2)
        )
        self.rotation_vectors_rad[absent] = np.nan
        self.translations_m[absent] = np.nan
        if (defect := implausible_to_missing(self.translations_m, "segment poses")) is not None:
            self.rotation_vectors_rad[np.isnan(self.translations_m[..., 0])] = np.nan
            self.defects.append(defect)

    @property
    def visible(self) -> NDArray[np.bool_]:
        """``(F, S)``: true where a segment has a pose."""
        return np.all(np.isfinite(self.translations_m), axis=2)

    def pose(self, row: int, segment: int) -> Pose:
        """The pose of ``segment`` at ``row`` (translation m, quaternion x, y, z, w)."""
        rotation = Rotation.from_rotvec(self.rotation_vectors_rad[row, segment])
        return Pose(self.translations_m[row, segment], rotation.as_quat())

    def select(self, patterns: list[str]) -> SegmentRecording:
        """A copy with only the segments whose label matches one of the ``patterns``."""
        keep = self.matching(patterns)
        return replace(
            self,
            labels=tuple(self.labels[i] for i in keep),
            rotation_vectors_rad=self.rotation_vectors_rad[:, keep],
            translations_m=self.translations_m[:, keep],
        )

    def rotated_to_z_up(self, up_axis: str | None = None) -> SegmentRecording:
        """A copy in lab axes rotated so that the up axis becomes +Z (world_R' = Q world_R)."""
        q, axes = self.z_up_rotation(up_axis)
        seen = self.visible
        rotvecs = self.rotation_vectors_rad.copy()
        rotvecs[seen] = (Rotation.from_matrix(q) * Rotation.from_rotvec(rotvecs[seen])).as_rotvec()
        return replace(
            self,
            rotation_vectors_rad=rotvecs,
            translations_m=self.translations_m @ q.T,
            axes=axes,
            up_axis="+Z",
        )


def read_nexus_segments(path: str | Path) -> SegmentRecording:
    """Read the segment poses (RX..TZ channels) of a Nexus CSV export's first section with any."""
    path = Path(path)
    sections, titles = read_sections(path, SEGMENT_SECTIONS)
    for title in SEGMENT_SECTIONS:
        section = sections.get(title)
        if section is None:
            continue
        picked = [
            (name, column)
            for index, (name, column) in enumerate(section.names)
            if section.components[column : column + 6] == POSE_COMPONENTS
            and section.width(index) in (6, 9)
        ]
        if picked:
            break
    else:
        raise NoSegmentsError(
            path,
            "no segment channels (RX, RY, RZ, TX, TY, TZ) in a Model Outputs or Segments "
            f"section (sections found: {', '.join(titles)})",
        )
    angle_unit, length_unit = "deg", "mm"
    notes = [f"{len(picked)} segment poses read from the {title.title()} section"]
    if section.units is None:
        notes.append("no units row; deg and mm assumed")
    else:
        angle_units = {section.units[c + k] for _, c in picked for k in range(3)}
        length_units = {section.units[c + k] for _, c in picked for k in range(3, 6)}
        if len(angle_units) != 1 or next(iter(angle_units)).lower() not in ANGLE_UNITS_RAD:
            raise MocapImportError(path, f"segment rotation units {sorted(angle_units)} unknown")
        if len(length_units) != 1:
            raise MocapImportError(path, f"segment translations mix units {sorted(length_units)}")
        angle_unit = next(iter(angle_units)).lower()
        length_unit = next(iter(length_units))
    other = len(section.names) - len(picked)
    if other:
        notes.append(f"{other} other {title.title()} channels (angles, forces ...) not imported")
    columns = [c + k for _, c in picked for k in range(6)]
    values = section.values(path, columns).reshape(len(section.cells), len(picked), 6)
    labels = [name for name, _ in picked]
    return SegmentRecording(
        source=path,
        format="nexus_csv",
        labels=tuple(labels),
        rate_hz=section.rate_hz,
        frames=section.frames,
        rotation_vectors_rad=values[..., :3] * ANGLE_UNITS_RAD[angle_unit],
        translations_m=values[..., 3:] * metres_per_unit(length_unit, path),
        units=f"rotation {angle_unit} (helical vector), translation {length_unit}",
        axes=AXES_NOTE,
        subjects=tuple(dict.fromkeys(lab.split(":", 1)[0] for lab in labels if ":" in lab)),
        defects=list(section.defects),
        notes=notes,
    )
