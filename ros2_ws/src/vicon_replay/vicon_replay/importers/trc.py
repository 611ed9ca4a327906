"""TRC (OpenSim / Motion Analysis "track row column") import, into a :class:`MarkerRecording`.

Layout (``PathFileType 4``)::

    PathFileType  4  (X/Y/Z)  <name>
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  ...
    <values of the keys above>
    Frame#  Time  <marker 1>  <blank>  <blank>  <marker 2> ...
            X1  Y1  Z1  X2 ...
    <blank line, optional>
    <frame number>  <time s>  x1 y1 z1 x2 ...

Accepted variations seen in real files: tab or comma delimiters; trailing delimiters; header
numbers padded with spaces; non-integer rates (119.88012); E-notation; missing values as blank
cells or NaN in any case, with or without padding; frame numbers that skip; rows shorter than
the header (the absent cells are missing). Reported as defects, not refused: a row count that
differs from ``NumFrames`` (truncated files), a ``Time`` column that disagrees with
``DataRate``, a marker-name row that is not aligned with the data columns.

Refused: no ``PathFileType`` line, no usable ``DataRate``, a name count that differs from
``NumMarkers``, no data rows, an unknown unit. TRC states no axes; the lab axes are kept
(OpenSim's convention is Y up).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from vicon_replay.importers.cells import cell_value, is_blank, numeric_rows, read_text
from vicon_replay.importers.marker_recording import (
    MarkerRecording,
    MocapImportError,
    metres_per_unit,
)


def _header_number(header: dict[str, str], key: str, path: Path) -> float | None:
    text = header.get(key, "").strip()
    if not text:
        return None
    try:
        return float(text)
    except ValueError:
        raise MocapImportError(path, f"header {key} is {text!r}, not a number") from None


def read_trc(path: str | Path) -> MarkerRecording:
    """Read a TRC file (tab or comma delimited)."""
    path = Path(path)
    lines = read_text(path).splitlines()
    if not lines or not lines[0].lstrip().startswith("PathFileType"):
        raise MocapImportError(path, "not a TRC file (the first line is not 'PathFileType ...')")
    if len(lines) < 5:
        raise MocapImportError(path, f"TRC header is incomplete ({len(lines)} lines, need 5)")
    delimiter = "\t" if "\t" in lines[0] else ","
    rows = [line.split(delimiter) for line in lines]
    header = {
        key.strip(): value.strip()
        for key, value in zip(rows[1], rows[2], strict=False)
        if key.strip()
    }
    defects: list[str] = []
    notes: list[str] = [] if delimiter == "\t" else ["comma-delimited (TRC is normally tabs)"]

    rate_hz = _header_number(header, "DataRate", path)
    if rate_hz is None or not rate_hz > 0:
        raise MocapImportError(path, f"no frame rate (DataRate is {header.get('DataRate')!r})")
    units = header.get("Units", "")
    if not units:
        units = "mm"
        notes.append("Units absent from the header; millimetres assumed")
    scale = metres_per_unit(units, path)

    name_row = rows[3]
    if not name_row or name_row[0].strip().lower() != "frame#":
        raise MocapImportError(path, f"line 4 should start with 'Frame#', found {name_row[:2]}")
    name_columns = [c for c, cell in enumerate(name_row) if c >= 2 and cell.strip()]
    labels = [name_row[c].strip() for c in name_columns]
    declared_markers = _header_number(header, "NumMarkers", path)
    if declared_markers is not None and int(declared_markers) != len(labels):
        raise MocapImportError(
            path,
            f"inconsistent header: NumMarkers is {int(declared_markers)} but line 4 names "
            f"{len(labels)} markers",
        )
    if not labels:
        raise MocapImportError(path, "no marker names on line 4")
    if name_columns != [2 + 3 * i for i in range(len(labels))]:
        defects.append(
            "marker-name row is not aligned with the data columns (names at columns "
            f"{[c + 1 for c in name_columns[:3]]}..., expected 3, 6, 9...); names taken in order"
        )

    width = 2 + 3 * len(labels)
    data_rows: list[list[str]] = []
    data_lines: list[int] = []
    short = long = 0
    for number, row in enumerate(rows[5:], start=6):
        if is_blank(row):
            continue
        if len(row) < width:
            short += 1
            row = row + [""] * (width - len(row))
        elif any(cell.strip() for cell in row[width:]):
            long += 1
        data_rows.append(row[:width])
        data_lines.append(number)
    if not data_rows:
        raise MocapImportError(path, "no data rows after the 5 header lines")
    if short:
        defects.append(f"{short} rows have fewer than {width} cells; absent cells read as missing")
    if long:
        defects.append(
            f"{long} rows have values beyond the {len(labels)} declared markers (ignored)"
        )

    frames = []
    for row, line in zip(data_rows, data_lines, strict=True):
        frame = cell_value(row[0], path, line, 1)
        if math.isnan(frame) or frame != int(frame):
            raise MocapImportError(path, f"line {line}: frame number {row[0]!r} is not an integer")
        frames.append(int(frame))
    times = np.array(
        [cell_value(row[1], path, line, 2) for row, line in zip(data_rows, data_lines, strict=True)]
    )
    values = numeric_rows([row[2:] for row in data_rows], path, data_lines[0], first_column=2)
    positions = values.reshape(len(data_rows), len(labels), 3) * scale

    declared_frames = _header_number(header, "NumFrames", path)
    if declared_frames is not None and int(declared_frames) != len(data_rows):
        state = "truncated" if len(data_rows) < declared_frames else "longer than declared"
        defects.append(
            f"{state}: header declares NumFrames {int(declared_frames)}, "
            f"the file holds {len(data_rows)} rows"
        )
    original_frames = _header_number(header, "OrigNumFrames", path)
    if (
        original_frames is not None
        and declared_frames is not None
        and original_frames < declared_frames
    ):
        defects.append(
            f"header OrigNumFrames {int(original_frames)} is smaller than NumFrames "
            f"{int(declared_frames)}"
        )
    frame_array = np.asarray(frames, dtype=np.int64)
    _check_time_column(times, frame_array, rate_hz, defects)

    return MarkerRecording(
        source=path,
        format="trc",
        labels=tuple(labels),
        rate_hz=rate_hz,
        frames=frame_array,
        positions=positions,
        units=f"{units} (TRC Units)",
        axes="lab axes as recorded (TRC states none; OpenSim files are usually Y up)",
        times_s=times,
        defects=defects,
        notes=notes,
    )


def _check_time_column(
    times: np.ndarray, frames: np.ndarray, rate_hz: float, defects: list[str]
) -> None:
    """Report a Time column that disagrees with the frame numbers and DataRate by > half a frame."""
    finite = np.isfinite(times)
    if not np.all(finite):
        defects.append(f"{int(np.count_nonzero(~finite))} rows have no Time value")
        return
    expected = (frames - frames[0]) / rate_hz
    deviation = np.abs((times - times[0]) - expected)
    if deviation.size and float(deviation.max()) > 0.5 / rate_hz:
        steps = np.diff(times)
        typical = float(np.median(steps)) if steps.size else float("nan")
        defects.append(
            f"inconsistent rate: the Time column steps by {typical:g} s (median) where DataRate "
            f"{rate_hz:g} Hz and the frame numbers give {1.0 / rate_hz:g} s per frame "
            f"(largest disagreement {float(deviation.max()):.4g} s); stamps follow the frame "
            "numbers unless timing from the Time column is chosen"
        )
