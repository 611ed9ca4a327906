"""Motion-capture files to :class:`MarkerRecording` (and on to bags and panel poses).

:func:`read_recording` picks the reader from ``fmt`` or, with ``"auto"``, from the file: C3D by
its header signature or ``.c3d``, TRC by its ``PathFileType`` first line, Nexus CSV otherwise
for ``.csv`` / ``.txt``.
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from vicon_replay.importers.c3d import read_c3d
from vicon_replay.importers.marker_recording import MarkerRecording, MocapImportError
from vicon_replay.importers.nexus_csv import read_nexus_csv
from vicon_replay.importers.segments import NoSegmentsError, SegmentRecording, read_nexus_segments
from vicon_replay.importers.trc import read_trc

T = TypeVar("T")

READERS: dict[str, Callable[[Path], MarkerRecording]] = {
    "c3d": read_c3d,
    "csv": read_nexus_csv,
    "trc": read_trc,
}
"""Reader per ``--format`` name."""

__all__ = [
    "READERS",
    "MarkerRecording",
    "MocapImportError",
    "SegmentRecording",
    "detect_format",
    "read_capture",
    "read_recording",
]


def detect_format(path: Path) -> str:
    """``"c3d"``, ``"csv"`` or ``"trc"`` from the file's first bytes, then its extension."""
    if not path.is_file():
        raise MocapImportError(path, "no such file")
    with path.open("rb") as handle:
        head = handle.read(512)
    # C3D: byte 1 is the parameter-section block number, byte 2 the key 0x50 ('P').
    if len(head) >= 2 and head[1] == 0x50 and path.suffix.lower() == ".c3d":
        return "c3d"
    text = head.decode("latin-1").lstrip("\ufeff\xef\xbb\xbf")
    if text.startswith("PathFileType"):
        return "trc"
    suffix = path.suffix.lower()
    if suffix == ".c3d":
        return "c3d"
    if suffix in (".csv", ".txt"):
        return "csv"
    if suffix == ".trc":
        return "trc"
    if len(head) >= 2 and head[1] == 0x50:
        return "c3d"
    raise MocapImportError(
        path, f"unsupported format (suffix {suffix or 'none'!r}; C3D, Nexus CSV and TRC are read)"
    )


def read_recording(path: str | Path, fmt: str = "auto") -> MarkerRecording:
    """Read a C3D, Nexus CSV or TRC file; ``fmt`` is ``"auto"`` or a key of :data:`READERS`."""
    path = Path(path)
    name = detect_format(path) if fmt == "auto" else fmt
    if name not in READERS:
        raise MocapImportError(path, f"unsupported format {fmt!r} (choose auto, c3d, csv or trc)")
    return typed(path, READERS[name])


def typed(path: Path, reader: Callable[[Path], T]) -> T:
    """``reader(path)``, with any fault a corrupt file provokes in the Python readers (an
    overflow, a missing index, a wrong type, an undecodable byte, an OS error) turned into a
    :class:`MocapImportError` that names its kind: the readers raise only their own error."""
    try:
        return reader(path)
    except MocapImportError:
        raise
    except OSError as exc:
        raise MocapImportError(path, f"cannot read: {exc.strerror or exc}") from exc
    except (ArithmeticError, LookupError, TypeError, ValueError, UnicodeError, csv.Error) as exc:
        reason = " ".join(str(exc).split()) or "no detail"
        raise MocapImportError(path, f"unreadable content ({type(exc).__name__}: {reason})") from exc


def read_capture(
    path: str | Path, fmt: str = "auto"
) -> tuple[MarkerRecording | None, SegmentRecording | None]:
    """Markers and, from a Nexus CSV export, Vicon's own segment poses (RX..TZ channels).

    A CSV without a Trajectories section but with segment channels gives ``(None, segments)``;
    a file with neither is refused with the reason for the markers.
    """
    path = Path(path)
    name = detect_format(path) if fmt == "auto" else fmt
    if name != "csv":
        return read_recording(path, name), None
    try:
        segments: SegmentRecording | None = typed(path, read_nexus_segments)
    except NoSegmentsError:
        segments = None
    try:
        markers: MarkerRecording | None = typed(path, read_nexus_csv)
    except MocapImportError:
        if segments is None:
            raise
        markers = None
    return markers, segments
