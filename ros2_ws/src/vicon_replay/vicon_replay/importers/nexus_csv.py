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
sections are not markers (Devices, Joints; Model Outputs and Segments, whose RX..TZ segment
poses :mod:`~vicon_replay.importers.segments` reads through :func:`read_sections`); a file
without a Trajectories section, or without its header (a headerless export), is refused as a
marker file since it states no rate or names. Nexus states no axes in CSV; the lab axes are
kept (Vicon's default is Z up).
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vicon_replay.importers.cells import cell_value, is_blank, numeric_rows, read_text
from vicon_replay.importers.marker_recording import (
    MarkerRecording,
    MocapImportError,
    metres_per_unit,
)

SECTIONS = ("trajectories", "devices", "model outputs", "joints", "segments")
"""Section titles Nexus writes (compared in lower case)."""

MODEL_OUTPUT_SUFFIXES = ("Angles", "Angle", "Force", "Moment", "Power")
"""Plug-in Gait model-output names; the older layout mixes them in with the trajectories."""


@dataclass
class CsvSection:
    """One section of a Nexus CSV export: its header rows split out, its data rows padded.

    Attributes:
        title: Section title in lower case (``"trajectories"`` ...).
        rate_hz: The section's rate (Hz).
        names: ``(name, column)`` of every channel, column 0-based, in file order.
        components: Upper-cased component cell of every column (``X``, ``RX`` ...).
        units: Unit cell of every column, or ``None`` when the section has no units row.
        frames: Frame number of every data row.
        cells: Data rows, each padded to the section width.
        first_line: 1-based line number of the first data row (for error messages).
        defects: Inconsistencies found while splitting the section.
    """

    title: str
    rate_hz: float
    names: list[tuple[str, int]]
    components: list[str]
    units: list[str] | None
    frames: np.ndarray
    cells: list[list[str]]
    first_line: int
    defects: list[str] = field(default_factory=list)

    def width(self, index: int) -> int:
        """Number of columns of channel ``index`` (up to the next name or the last component)."""
        start = self.names[index][1]
        if index + 1 < len(self.names):
            return self.names[index + 1][1] - start
        end = start
        while end < len(self.components) and self.components[end]:
            end += 1
        return end - start

    def values(self, path: Path, columns: list[int]) -> np.ndarray:
        """The numbers in ``columns`` of every data row (F, len(columns)); blanks are NaN."""
        return numeric_rows(
            [[row[c] for c in columns] for row in self.cells], path, self.first_line
        )


def _section_starts(rows: list[list[str]]) -> dict[str, int]:
    """Line index of each section title (a known title alone on its line)."""
    starts: dict[str, int] = {}
    for i, row in enumerate(rows):
        first = row[0].strip().lower() if row else ""
        if first in SECTIONS and is_blank(row[1:]):
            starts.setdefault(first, i)
    return starts


def _read_section(path: Path, rows: list[list[str]], top: int, title: str) -> CsvSection:
    """Split the section whose title is on line index ``top``."""
    label = title.title()
    if top + 4 > len(rows):
        raise MocapImportError(path, f"the {label} header is incomplete")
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
    names = [(cell.strip(), c) for c, cell in enumerate(name_row) if cell.strip()]
    if not names or names[0][1] < n_index:
        raise MocapImportError(path, f"line {top + 3}: names must start at column {n_index + 1}")
    components = [cell.strip().upper() for cell in component_row]

    data_top = top + 4
    units_row = rows[data_top] if data_top < len(rows) else []
    has_units = n_index == 2 and bool(units_row) and not units_row[0].strip()
    has_units = has_units and any(cell.strip() for cell in units_row)
    units = [cell.strip() for cell in units_row] if has_units else None
    if has_units:
        data_top += 1

    data_rows: list[list[str]] = []
    for row in rows[data_top:]:
        if is_blank(row):
            break  # a blank line ends the section
        data_rows.append(row)
    if not data_rows:
        raise MocapImportError(path, f"the {label} section has no data rows")
    width = max(len(components), names[-1][1] + 3)
    components += [""] * (width - len(components))
    if units is not None:
        units += [""] * (width - len(units))
    section = CsvSection(title, rate_hz, names, components, units, np.empty(0), [], data_top + 1)
    last = names[-1][1] + section.width(len(names) - 1)
    short = sum(len(row) < last for row in data_rows)
    if short:
        section.defects.append(
            f"{short} rows have fewer than {last} cells; absent cells read as missing"
        )
    section.cells = [(row + [""] * width)[:width] for row in data_rows]
    frames = []
    for r, row in enumerate(section.cells):
        frame = cell_value(row[0], path, data_top + r + 1, 1)
        if not np.isfinite(frame) or frame != int(frame):
            raise MocapImportError(
                path, f"line {data_top + r + 1}: frame {row[0]!r} is not an integer"
            )
        frames.append(int(frame))
    section.frames = np.asarray(frames, dtype=np.int64)
    if n_index == 2:
        sub_frames = numeric_rows([row[1:2] for row in section.cells], path, data_top + 1, 1)
        if np.any(np.nan_to_num(sub_frames) != 0):
            section.defects.append(
                "non-zero Sub Frame values (sub-frame samples) read as their frame"
            )
    return section


def read_sections(path: Path, wanted: tuple[str, ...]) -> tuple[dict[str, CsvSection], list[str]]:
    """The ``wanted`` sections (lower-case titles) of a Nexus CSV export that it holds, and the
    titles of all its sections; refuses a file with no section at all."""
    rows = list(csv.reader(io.StringIO(read_text(path))))
    starts = _section_starts(rows)
    if not starts:
        first = rows[0][0].strip() if rows and rows[0] else ""
        hint = ""
        try:
            float(first)
            hint = "; it starts with numbers: a headerless export has no rate and no names"
        except ValueError:
            pass
        raise MocapImportError(
            path, f"no Nexus CSV section (Trajectories, Model Outputs ...){hint}"
        )
    sections = {
        title: _read_section(path, rows, top, title)
        for title, top in starts.items()
        if title in wanted
    }
    return sections, [title.title() for title in starts]


def read_nexus_csv(path: str | Path) -> MarkerRecording:
    """Read the Trajectories section of a Vicon Nexus CSV export."""
    path = Path(path)
    sections, titles = read_sections(path, ("trajectories",))
    if "trajectories" not in sections:
        raise MocapImportError(
            path, f"no Trajectories section (sections found: {', '.join(titles)})"
        )
    section = sections["trajectories"]
    defects = list(section.defects)
    notes: list[str] = []
    others = [title for title in titles if title != "Trajectories"]
    if others:
        notes.append(f"other sections not imported as markers: {', '.join(others)}")

    labels = [name for name, _ in section.names]
    for index, (label, c) in enumerate(section.names):
        axes = section.components[c : c + section.width(index)]
        if axes != ["X", "Y", "Z"]:
            raise MocapImportError(
                path,
                f"inconsistent header: marker {label!r} (column {c + 1}) has components {axes}, "
                "expected X, Y, Z",
            )
    scales = np.full(len(labels), 1e-3)
    if section.units is not None:
        unit_names: set[str] = set()
        for m, (label, c) in enumerate(section.names):
            column_units = set(section.units[c : c + 3])
            if len(column_units) != 1:
                raise MocapImportError(path, f"marker {label!r} mixes units {sorted(column_units)}")
            unit = column_units.pop()
            unit_names.add(unit)
            scales[m] = metres_per_unit(unit, path)
        units = f"{'/'.join(sorted(unit_names))} (units row)"
    else:
        units = "mm (assumed: this layout has no units row)"
        notes.append("no units row; millimetres assumed (Nexus writes mm)")

    columns = [c + k for _, c in section.names for k in range(3)]
    values = section.values(path, columns)
    positions = values.reshape(len(section.cells), len(labels), 3) * scales[None, :, None]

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
        rate_hz=section.rate_hz,
        frames=section.frames,
        positions=positions,
        units=units,
        axes=AXES_NOTE,
        subjects=subjects,
        defects=defects,
        notes=notes,
    )


AXES_NOTE = "lab axes as recorded (Nexus CSV states none; Vicon's default is Z up)"
