"""Vicon Nexus CSV export ("Trajectories" section) import, into a :class:`MarkerRecording`.

Two layouts are read:

* Current (Nexus 2.x)::

      Trajectories
      100                       <- rate (Hz)
      ,,boite:gauche_ext,,,...  <- Subject:Marker names, each above its X column
      Frame,Sub Frame,X,Y,Z,... <- components
      ,,mm,mm,mm,...            <- units per column
      1,0,44.16,-276.86,...     <- data; a gap is an empty cell

* Older (Nexus 1.x, "TRAJECTORIES")::

      <Title/Date/Time/Type/Description/Notes lines>
      TRAJECTORIES
      100,Hz
      ,LFHD,,,RFHD,...          <- names (no subject prefix)
      Field #,X,Y,Z,...         <- no Sub Frame column, no units row (millimetres assumed)

Line endings (CRLF or LF) and the comma padding Nexus adds to every line are accepted. Other
sections (Devices, Model Outputs, Joints, Segments) are skipped; a file without a Trajectories
section, or without its header (a headerless export), is refused since it states no rate or
names. Nexus states no axes in CSV; the lab axes are kept (Vicon's default is Z up).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from vicon_replay.importers.cells import cell_value, is_blank, numeric_rows, read_text
from vicon_replay.importers.recording import MarkerRecording, MocapImportError, metres_per_unit

SECTIONS = ("trajectories", "devices", "model outputs", "joints", "segments")
"""Section titles Nexus writes (compared in lower case)."""


MODEL_OUTPUT_SUFFIXES = ("Angles", "Angle", "Force", "Moment", "Power")
"""Plug-in Gait model-output names; the older layout mixes them in with the trajectories."""


def _section_starts(rows: list[list[str]]) -> dict[str, int]:
    """Line index of each section title (a known title alone on its line)."""
    starts: dict[str, int] = {}
    for i, row in enumerate(rows):
        first = row[0].strip().lower() if row else ""
        if first in SECTIONS and is_blank(row[1:]):
            starts.setdefault(first, i)
    return starts


def read_nexus_csv(path: str | Path) -> MarkerRecording:
    """Read the Trajectories section of a Vicon Nexus CSV export."""
    path = Path(path)
    rows = list(csv.reader(io.StringIO(read_text(path))))
    starts = _section_starts(rows)
    if "trajectories" not in starts:
        found = ", ".join(name.title() for name in starts) or "none"
        first = rows[0][0].strip() if rows and rows[0] else ""
        hint = ""
        try:
            float(first)
            hint = "; it starts with numbers: a headerless export has no rate and no marker names"
        except ValueError:
            pass
        raise MocapImportError(path, f"no Trajectories section (sections found: {found}){hint}")
    top = starts["trajectories"]
    defects: list[str] = []
    notes: list[str] = []
    others = [name.title() for name in starts if name != "trajectories"]
    if others:
        notes.append(f"other sections not imported: {', '.join(others)}")

    if top + 4 > len(rows):
        raise MocapImportError(path, "the Trajectories header is incomplete")
    rate_row, name_row, component_row = rows[top + 1], rows[top + 2], rows[top + 3]
    rate_text = rate_row[0].strip() if rate_row else ""
    try:
        rate_hz = float(rate_text)
    except ValueError:
        raise MocapImportError(
            path, f"no frame rate: line {top + 2} should hold the rate in Hz, found {rate_text!r}"
        ) from None
    if len(rate_row) > 1 and rate_row[1].strip() and rate_row[1].strip().lower() != "hz":
        raise MocapImportError(path, f"line {top + 2}: rate unit {rate_row[1]!r} is not Hz")

    lead = [cell.strip().lower() for cell in component_row[:2]]
    if lead == ["frame", "sub frame"]:
        n_index = 2
    elif lead[:1] == ["field #"]:
        n_index = 1
    else:
        raise MocapImportError(
            path,
            f"line {top + 4} should start with 'Frame,Sub Frame' or 'Field #', found "
            f"{component_row[:2]}",
        )
    name_columns = [c for c, cell in enumerate(name_row) if cell.strip()]
    if not name_columns or name_columns[0] < n_index:
        raise MocapImportError(
            path, f"line {top + 3}: marker names must start at column {n_index + 1}"
        )
    labels = [name_row[c].strip() for c in name_columns]
    for c, label in zip(name_columns, labels, strict=True):
        axes = [cell.strip().upper() for cell in component_row[c : c + 3]]
        if axes != ["X", "Y", "Z"]:
            raise MocapImportError(
                path,
                f"inconsistent header: marker {label!r} (column {c + 1}) has components {axes}, "
                "expected X, Y, Z",
            )

    data_top = top + 4
    scales = np.full(len(labels), np.nan)
    unit_names: set[str] = set()
    units_row = rows[data_top] if data_top < len(rows) else []
    has_units = (
        n_index == 2
        and units_row
        and not units_row[0].strip()
        and any(cell.strip() for cell in units_row)
    )
    if has_units:
        for m, c in enumerate(name_columns):
            column_units = {cell.strip() for cell in units_row[c : c + 3]}
            if len(column_units) != 1:
                raise MocapImportError(
                    path, f"marker {labels[m]!r} mixes units {sorted(column_units)}"
                )
            unit = column_units.pop()
            unit_names.add(unit)
            scales[m] = metres_per_unit(unit, path)
        data_top += 1
        units = f"{'/'.join(sorted(unit_names))} (units row)"
    else:
        scales[:] = 1e-3
        units = "mm (assumed: this layout has no units row)"
        notes.append("no units row; millimetres assumed (Nexus writes mm)")

    data_rows: list[list[str]] = []
    for row in rows[data_top:]:
        if is_blank(row):
            break  # a blank line ends the section
        data_rows.append(row)
    if not data_rows:
        raise MocapImportError(path, "the Trajectories section has no data rows")
    width = name_columns[-1] + 3
    short = sum(len(row) < width for row in data_rows)
    if short:
        defects.append(f"{short} rows have fewer than {width} cells; absent cells read as missing")
    padded = [(row + [""] * width)[:width] for row in data_rows]
    frames = []
    for r, row in enumerate(padded):
        frame = cell_value(row[0], path, data_top + r + 1, 1)
        if not np.isfinite(frame) or frame != int(frame):
            raise MocapImportError(
                path, f"line {data_top + r + 1}: frame {row[0]!r} is not an integer"
            )
        frames.append(int(frame))
    if n_index == 2:
        sub_frames = numeric_rows([row[1:2] for row in padded], path, data_top + 1, 1)
        if np.any(np.nan_to_num(sub_frames) != 0):
            defects.append("non-zero Sub Frame values (sub-frame samples) read as their frame")
    columns = np.concatenate([np.arange(c, c + 3) for c in name_columns])
    values = numeric_rows([[row[c] for c in columns] for row in padded], path, data_top + 1)
    positions = values.reshape(len(padded), len(labels), 3) * scales[None, :, None]

    model_outputs = [lab for lab in labels if lab.split(":")[-1].endswith(MODEL_OUTPUT_SUFFIXES)]
    if model_outputs:
        notes.append(
            f"{len(model_outputs)} channels are named like model outputs ({model_outputs[0]}...) "
            "and were read as positions in the stated unit; the C3D export tells them apart"
        )
    subjects = tuple(dict.fromkeys(lab.split(":", 1)[0] for lab in labels if ":" in lab))
    return MarkerRecording(
        source=path,
        format="nexus_csv",
        labels=tuple(labels),
        rate_hz=rate_hz,
        frames=np.asarray(frames),
        positions=positions,
        units=units,
        axes="lab axes as recorded (Nexus CSV states none; Vicon's default is Z up)",
        subjects=subjects,
        defects=defects,
        notes=notes,
    )
