"""Eq. 5 primary moment of the tape-spring hinge (kind ``PRIMARY_EQ5``; Tables A1, A3).

In table coordinates (fold angle ``x`` in the table's angle unit, moment in its moment unit):

- ``x >= 0`` (equal-sense fold): ``M(x) = sum_{i=2..6} a_i x^i + sum_{i=1..4} b_i / (x + eps)^i``
- ``x < 0`` (opposite-sense fold): ``M(x) = c1 x + c2 x^2``

``eps`` is the paper's numerical buffer, in table angle units. ``M`` is read as the moment
conjugate to ``x`` (negative drives the fold towards deployed, ``x = 0``). The map from the
hinge state is ``x = angle_sign * angle_scale * theta1`` (``angle_scale`` = table units per rad)
and the SI generalized moment conjugate to ``theta1`` on the outbound body is
``M01 = angle_sign * load_sign * moment_scale * M(x)`` (``moment_scale`` = N·m per table unit).
The law is conservative: ``V(theta1) = -(load_sign * moment_scale / angle_scale) * int_0^x M``,
zero at the deployed state; the moment jumps at ``x = 0`` (the inverse terms), ``V`` does not.
"""

from collections.abc import Mapping

import numpy as np

from origami_sim.hinges import kinds
from origami_sim.hinges.base import HingeLaw
from origami_sim.numba_cache import kernel

A_NAMES = ("a2", "a3", "a4", "a5", "a6")
B_NAMES = ("b1", "b2", "b3", "b4")
C_NAMES = ("c1", "c2")
COEFFICIENT_NAMES = A_NAMES + B_NAMES + C_NAMES
"""Eq. 5 coefficient names in packed order."""

# packed layout: [angle_sign, angle_scale, load_scale, eps, a2..a6, b1..b4, c1, c2]
_N_HEAD = 4


@kernel
def eq5_moment_table(p: np.ndarray, x: float) -> float:
    """Eq. 5 moment in table units at table angle ``x`` (packed parameters ``p``)."""
    if x >= 0.0:
        m = 0.0
        xi = x
        for i in range(5):  # a2..a6
            xi *= x
            m += p[_N_HEAD + i] * xi
        inv = 1.0 / (x + p[3])
        inv_i = 1.0
        for i in range(4):  # b1..b4
            inv_i *= inv
            m += p[_N_HEAD + 5 + i] * inv_i
        return m
    return p[_N_HEAD + 9] * x + p[_N_HEAD + 10] * x * x


@kernel
def eq5_integral_table(p: np.ndarray, x: float) -> float:
    """``int_0^x M(s) ds`` in table units (moment unit × angle unit)."""
    if x >= 0.0:
        eps = p[3]
        w = 0.0
        xi = x
        for i in range(5):  # a_{i+2} x^{i+3} / (i + 3)
            xi *= x
            w += p[_N_HEAD + i] * xi * x / (i + 3)
        w += p[_N_HEAD + 5] * np.log((x + eps) / eps)
        inv, inv_eps = 1.0 / (x + eps), 1.0 / eps
        inv_k, inv_eps_k = 1.0, 1.0
        for n in range(2, 5):  # b_n [(x+eps)^(1-n) - eps^(1-n)] / (1-n), by products not pow
            inv_k *= inv
            inv_eps_k *= inv_eps
            w += p[_N_HEAD + 4 + n] * (inv_k - inv_eps_k) / (1 - n)
        return w
    return p[_N_HEAD + 9] * x * x / 2.0 + p[_N_HEAD + 10] * x * x * x / 3.0


@kernel
def eq5_load(p: np.ndarray, q: np.ndarray, qd: np.ndarray, out: np.ndarray) -> float:
    """Add the Eq. 5 M01 (N·m) to ``out[0]``; return the potential (J)."""
    sign, angle_scale, load_scale = p[0], p[1], p[2]
    x = sign * angle_scale * q[0]
    out[0] += sign * load_scale * eq5_moment_table(p, x)
    return -load_scale / angle_scale * eq5_integral_table(p, x)


class PrimaryMomentEq5(HingeLaw):
    """Eq. 5 piecewise primary moment M01(theta1) with its unit conversion and sign map."""

    kind = kinds.PRIMARY_EQ5
    evaluate = staticmethod(eq5_load)

    def __init__(
        self,
        coefficients: Mapping[str, float],
        *,
        angle_scale: float,
        moment_scale: float,
        angle_sign: float = -1.0,
        load_sign: float = 1.0,
        eps: float = 1e-3,
        name: str = "eq5",
    ) -> None:
        """Build from table coefficients.

        Args:
            coefficients: a2..a6, b1..b4, c1, c2 in the table's units (moment unit per
                angle unit to the power).
            angle_scale: table angle units per rad (1 for rad, 180/pi for deg).
            moment_scale: N·m per table moment unit (1e-3 for N·mm).
            angle_sign: table angle = angle_sign × hinge theta1 (±1).
            load_sign: table moment = load_sign × moment on the outbound body (±1).
            eps: numerical buffer of the inverse terms, in table angle units (> 0).
            name: label used in messages.
        """
        missing = [k for k in COEFFICIENT_NAMES if k not in coefficients]
        if missing:
            raise ValueError(f"{name}: Eq. 5 coefficients missing: {', '.join(missing)}")
        if angle_sign not in (-1.0, 1.0) or load_sign not in (-1.0, 1.0):
            raise ValueError(f"{name}: angle_sign and load_sign must be +1 or -1")
        if not (eps > 0 and angle_scale > 0 and moment_scale > 0):
            raise ValueError(f"{name}: eps, angle_scale and moment_scale must be > 0")
        self.name = name
        self.coefficients = {k: float(coefficients[k]) for k in COEFFICIENT_NAMES}
        self._params = np.array(
            [angle_sign, angle_scale, load_sign * moment_scale, eps]
            + [self.coefficients[k] for k in COEFFICIENT_NAMES]
        )

    def params(self) -> np.ndarray:
        """Packed ``[angle_sign, angle_scale, load_scale, eps, a2..a6, b1..b4, c1, c2]``."""
        return self._params

    @property
    def conservative(self) -> bool:
        """Eq. 5 is a function of theta1 alone, hence has a potential."""
        return True

    def table_moment(self, x: float) -> float:
        """The Eq. 5 moment in table units at table angle ``x`` (for checks against the paper)."""
        return float(eq5_moment_table(self._params, float(x)))
