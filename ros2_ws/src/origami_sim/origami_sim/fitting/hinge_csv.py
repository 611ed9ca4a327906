"""Tabular hinge data: a CSV whose headers declare units, e.g. ``theta1 [deg]``, ``M01 [N*mm]``.

Recognised columns: hinge states ``theta1..theta3`` (angle unit), ``delta1..delta3`` (length
unit), loads ``M01..M03`` (moment unit), ``N01..N03`` (force unit), and an optional
``weight`` (dimensionless, > 0). States and loads stay in the declared units: those become the
table units of the fitted coefficients (written into the coefficient file), so coefficients
read like the paper's. All angle columns must share one unit, likewise lengths, moments.
"""

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from origami_sim.hinges.secondary_loads import LOAD_NAMES, STATE_NAMES
from origami_sim.hinges.units import UnitError, si_factor

_HEADER = re.compile(r"^\s*([A-Za-z0-9_]+)\s*\[\s*([^\]]+?)\s*\]\s*$")


MAX_TABLE_BYTES = 64 * 2**20
"""Largest hinge CSV read (bytes): about a million rows, far beyond any test campaign."""

PLAUSIBLE_MAGNITUDE_SI = {"angle": 4 * math.pi, "length": 1.0, "moment": 1e3, "force": 1e5}
"""Largest magnitude of a value per quantity (rad, m, N·m, N): two turns, a metre, 1 kN·m, 100 kN,
far beyond any tape-spring hinge; a value past it is a corrupt table, not data (a 1e308 N·mm
moment made the fit overflow into non-finite coefficients)."""


class HingeDataError(ValueError):
    """Unusable hinge data; the message names the file and the reason."""


def quantity_of(column: str) -> str:
    """The unit quantity of a state or load column name."""
    if column.startswith("theta"):
        return "angle"
    if column.startswith("delta"):
        return "length"
    return "moment" if column.startswith("M") else "force"


@dataclass
class HingeTable:
    """Hinge states and loads in the units declared by the CSV (the fit's table units)."""

    source: str
    states: np.ndarray
    """(n, 6) table states, order theta1..delta3; absent columns are zero."""
    present_states: tuple[str, ...]
    loads: dict[str, np.ndarray]
    """Load name -> (n,) values."""
    units: dict[str, str]
    """Quantity (angle, length, moment, force) -> unit as written in the header."""
    weights: np.ndarray | None = None
    comments: list[str] = field(default_factory=list)
    """The file's ``#`` comment lines (provenance, e.g. a SYNTHETIC label), kept for the output."""

    @property
    def n(self) -> int:
        """Number of data points."""
        return self.states.shape[0]


def read_hinge_csv(path: str | Path) -> HingeTable:
    """Read a unit-declaring hinge CSV; refuse unknown columns/units, NaN and mixed units."""
    path = Path(path)
    try:
        if (size := path.stat().st_size) > MAX_TABLE_BYTES:
            raise HingeDataError(f"{path}: {size} bytes; the limit is {MAX_TABLE_BYTES}")
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as err:
        raise HingeDataError(f"{path}: cannot read: {err.strerror or err}") from err
    except UnicodeDecodeError as err:
        raise HingeDataError(
            f"{path}: not UTF-8 text (byte 0x{err.object[err.start]:02x} at offset {err.start})"
        ) from err
    except csv.Error as err:
        raise HingeDataError(f"{path}: not a CSV file ({err})") from err
    comments = [",".join(r).lstrip("# ").strip() for r in rows
                if r and r[0].lstrip().startswith("#")]
    rows = [r for r in rows if r and not r[0].lstrip().startswith("#")]
    if len(rows) < 2:
        raise HingeDataError(f"{path}: needs a header row and at least one data row")
    columns: list[tuple[str, str | None]] = []
    units: dict[str, str] = {}
    for head in rows[0]:
        if head.strip() == "weight":
            columns.append(("weight", None))
            continue
        m = _HEADER.match(head)
        if not m:
            raise HingeDataError(f"{path}: header {head!r} is not 'name [unit]' (or 'weight')")
        name, unit = m.group(1), m.group(2)
        if name not in STATE_NAMES + LOAD_NAMES:
            raise HingeDataError(
                f"{path}: unknown column {name!r} (states {STATE_NAMES}, loads {LOAD_NAMES})"
            )
        quantity = quantity_of(name)
        try:
            si_factor(quantity, unit)
        except UnitError as err:
            raise HingeDataError(f"{path}: column {name!r}: {err}") from err
        if units.setdefault(quantity, unit) != unit:
            raise HingeDataError(
                f"{path}: mixed {quantity} units ({units[quantity]!r} and {unit!r}); use one"
            )
        columns.append((name, unit))
    names = [c[0] for c in columns]
    if len(set(names)) != len(names):
        raise HingeDataError(f"{path}: duplicate columns in {names}")
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != len(columns):
            raise HingeDataError(
                f"{path}: data row {number} has {len(row)} values, the header {len(columns)}"
            )
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
    except ValueError as err:
        raise HingeDataError(f"{path}: non-numeric value ({err})") from err
    bad = ~np.isfinite(data)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise HingeDataError(f"{path}: non-finite value in column {names[col]!r}, row {row + 2}")
    for col, (name, unit) in enumerate(columns):
        if name == "weight":
            continue
        quantity = quantity_of(name)
        limit = PLAUSIBLE_MAGNITUDE_SI[quantity] / si_factor(quantity, unit)
        if (far := np.flatnonzero(np.abs(data[:, col]) > limit)).size:
            row = int(far[0])
            raise HingeDataError(
                f"{path}: column {name!r}, row {row + 2}: {data[row, col]:.6g} {unit} is beyond "
                f"the plausible {limit:.6g} {unit} of a hinge {quantity}"
            )
    states = np.zeros((data.shape[0], 6))
    present = tuple(s for s in STATE_NAMES if s in names)
    for s in present:
        states[:, STATE_NAMES.index(s)] = data[:, names.index(s)]
    loads = {ld: data[:, names.index(ld)] for ld in LOAD_NAMES if ld in names}
    if not present or not loads:
        raise HingeDataError(f"{path}: needs at least one state column and one load column")
    weights = data[:, names.index("weight")] if "weight" in names else None
    if weights is not None and np.any(weights <= 0):
        raise HingeDataError(f"{path}: weights must be > 0")
    return HingeTable(str(path), states, present, loads, units, weights, comments)
