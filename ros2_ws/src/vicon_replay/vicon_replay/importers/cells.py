"""Numbers in delimited text exports (Nexus CSV, TRC), with every spelling of a missing value.

A cell is missing when it is blank (spaces only) or a NaN in any case and padding (``NaN``,
``nan``, ``  NAN``, ``-nan``, Windows' ``1.#QNAN`` / ``-1.#IND``) or infinite; it becomes NaN,
never 0. Anything else that is not a number is an error naming the file, row and column.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from vicon_replay.importers.marker_recording import MocapImportError


def cell_value(text: str, path: Path, line: int, column: int) -> float:
    """The float in one cell (NaN when missing); ``line`` and ``column`` are 1-based, for errors."""
    cell = text.strip()
    if not cell or "#" in cell:  # blank, or an MSVC NaN spelling such as 1.#QNAN
        return math.nan
    try:
        value = float(cell)  # accepts nan/NaN/NAN/-nan and E-notation
    except ValueError:
        raise MocapImportError(
            path, f"line {line}, column {column}: {text!r} is not a number"
        ) from None
    return value if math.isfinite(value) else math.nan


def numeric_rows(
    rows: Sequence[Sequence[str]], path: Path, first_line: int, first_column: int = 0
) -> NDArray[np.float64]:
    """Rows of cells (all of the same length) as a float array, NaN for missing cells."""
    return np.array(
        [
            [
                cell_value(cell, path, first_line + r, first_column + c + 1)
                for c, cell in enumerate(row)
            ]
            for r, row in enumerate(rows)
        ],
        dtype=np.float64,
    ).reshape(len(rows), -1)


def is_blank(row: Sequence[str]) -> bool:
    """True for a row whose cells are all empty (a separator line, or commas only)."""
    return all(not cell.strip() for cell in row)


def read_text(path: Path) -> str:
    """A text export as str: UTF-8 (BOM tolerated), else Latin-1 (older Windows exports)."""
    if not path.is_file():
        raise MocapImportError(path, "no such file")
    raw = path.read_bytes()
    if b"\0" in raw[:4096]:
        raise MocapImportError(path, "binary data, not a text export")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        return raw.decode("latin-1")
