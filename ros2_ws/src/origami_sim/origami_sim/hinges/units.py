"""Units accepted in hinge coefficient files, and their conversion to SI at the file edge.

Table units are declared per quantity (``angle: deg``); scalar parameters are written as
quantity strings (``"0.15 mm"``, ``"200 GPa"``, ``"20 N*m/rad"``). Spellings with ``·``, ``.``
or ``*`` between factors are equivalent (``N·mm`` = ``N.mm`` = ``N*mm``).
"""

import math

_SI_PER_UNIT: dict[str, dict[str, float]] = {
    "angle": {"rad": 1.0, "deg": math.pi / 180.0},
    "length": {"m": 1.0, "mm": 1e-3},
    "moment": {"N*m": 1.0, "N*mm": 1e-3},
    "force": {"N": 1.0},
    "pressure": {"Pa": 1.0, "MPa": 1e6, "GPa": 1e9},
    "rotational_stiffness": {"N*m/rad": 1.0, "N*mm/rad": 1e-3, "N*m/deg": 180.0 / math.pi},
    "linear_stiffness": {"N/m": 1.0, "N/mm": 1e3},
    "rotational_damping": {"N*m*s/rad": 1.0, "N*mm*s/rad": 1e-3},
    "linear_damping": {"N*s/m": 1.0, "N*s/mm": 1e3},
    "acceleration": {"m/s^2": 1.0, "m/s2": 1.0},
    "time": {"s": 1.0, "ms": 1e-3},
}
QUANTITIES = tuple(_SI_PER_UNIT)


class UnitError(ValueError):
    """A unit that the file format does not know, or a malformed quantity."""


def _normalise(unit: str) -> str:
    return unit.strip().replace("·", "*").replace(".", "*").replace(" ", "")


def si_factor(quantity: str, unit: str) -> float:
    """SI value of one ``unit`` of ``quantity`` (e.g. ``si_factor("moment", "N·mm") == 1e-3``)."""
    table = _SI_PER_UNIT.get(quantity)
    if table is None:
        raise UnitError(f"unknown quantity {quantity!r} (known: {', '.join(QUANTITIES)})")
    u = _normalise(str(unit))
    if u not in table:
        raise UnitError(f"unknown {quantity} unit {unit!r} (accepted: {', '.join(table)})")
    return table[u]


def parse_quantity(text: str | float | int, quantity: str) -> float:
    """SI value of a quantity string ``"<number> <unit>"``; bare numbers are refused.

    Dimensionless numbers never go through here, so a missing unit is always an error.
    """
    if isinstance(text, int | float):
        raise UnitError(f"{quantity} value {text!r} has no unit (write e.g. '{text} <unit>')")
    parts = str(text).strip().split(maxsplit=1)
    if len(parts) != 2:
        raise UnitError(f"{quantity} value {text!r} is not '<number> <unit>'")
    try:
        value = float(parts[0])
    except ValueError as err:
        raise UnitError(f"{quantity} value {text!r}: {parts[0]!r} is not a number") from err
    return value * si_factor(quantity, parts[1])
