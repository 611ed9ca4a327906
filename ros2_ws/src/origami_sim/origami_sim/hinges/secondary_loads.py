"""Eq. 4 secondary loads of the tape-spring hinge (kind ``SECONDARY_EQ4``; Table A2).

For each load ``P`` in the table (any of M01..M03 in a moment unit, N01..N03 in a force unit):
``P(x) = sum_i a_i x_i + sum_{j<=k} b_jk x_j x_k`` with the table state
``x_i = sign_i * state_scale_i * q_i`` (state_scale = table units per SI unit: rad or deg per
rad, mm or m per m). The SI generalized load on the outbound body conjugate to ``q_c`` is
``out_c = sign_c * load_sign * unit_c * P`` (unit_c = N·m or N per table unit). The polynomial
field need not derive from a potential, so the law reports none (NaN).
"""

from collections.abc import Mapping, Sequence

import numpy as np

from origami_sim.hinges import kinds
from origami_sim.hinges.base import HingeLaw
from origami_sim.numba_cache import kernel

STATE_NAMES = ("theta1", "theta2", "theta3", "delta1", "delta2", "delta3")
LOAD_NAMES = ("M01", "M02", "M03", "N01", "N02", "N03")
LINEAR_NAMES = tuple(f"a{i}" for i in range(1, 7))
QUADRATIC_PAIRS = tuple((j, k) for j in range(6) for k in range(j, 6))
"""Upper-triangle (j <= k) index pairs in packed (row-major) order."""
QUADRATIC_NAMES = tuple(f"b{j + 1}{k + 1}" for j, k in QUADRATIC_PAIRS)
TERM_NAMES = LINEAR_NAMES + QUADRATIC_NAMES
"""The 27 Eq. 4 term names in packed order (a1..a6, b11, b12, .., b66)."""

_BLOCK = 2 + len(TERM_NAMES)  # component, unit scale, 27 coefficients


@kernel
def eq4_polynomial(coef: np.ndarray, x: tuple[float, ...] | np.ndarray) -> float:
    """``sum a_i x_i + sum_{j<=k} b_jk x_j x_k`` with ``coef`` in :data:`TERM_NAMES` order."""
    p = 0.0
    for i in range(6):
        p += coef[i] * x[i]
    n = 6
    for j in range(6):
        for k in range(j, 6):
            p += coef[n] * x[j] * x[k]
            n += 1
    return p


@kernel
def eq4_load(p: np.ndarray, q: np.ndarray, qd: np.ndarray, out: np.ndarray) -> float:
    """Add the Eq. 4 loads to ``out``; return NaN (no potential).

    Packed ``p = [sign(6), state_scale(6), n_loads, n_loads × (component, load_scale, 27 coef)]``
    where load_scale already holds ``load_sign × unit``.
    """
    # a tuple, not an array: no heap allocation inside the engine's step loop
    x = (p[0] * p[6] * q[0], p[1] * p[7] * q[1], p[2] * p[8] * q[2],
         p[3] * p[9] * q[3], p[4] * p[10] * q[4], p[5] * p[11] * q[5])
    n_loads = int(p[12])
    for j in range(n_loads):
        base = 13 + j * _BLOCK
        c = int(p[base])
        out[c] += p[c] * p[base + 1] * eq4_polynomial(p[base + 2 : base + _BLOCK], x)
    return np.nan


class SecondaryLoadsEq4(HingeLaw):
    """Eq. 4 polynomial loads in the six hinge states, with their unit conversion and sign map."""

    kind = kinds.SECONDARY_EQ4
    evaluate = staticmethod(eq4_load)

    def __init__(
        self,
        loads: Mapping[str, Mapping[str, float]],
        *,
        state_scale: Sequence[float],
        load_unit: Mapping[str, float],
        state_sign: Sequence[float] = (-1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        load_sign: float = 1.0,
        name: str = "eq4",
    ) -> None:
        """Build from table coefficients.

        Args:
            loads: load name (M01..N03) -> {term name (a1.., b11..): coefficient}; absent terms
                are zero (the reduced models drop terms).
            state_scale: table units per SI unit for each of the 6 states.
            load_unit: SI per table unit for each load name present ("M.." N·m, "N.." N).
            state_sign: table state = sign × hinge state, per component (±1).
            load_sign: table load = load_sign × load on the outbound body (±1).
            name: label used in messages.
        """
        scale = np.asarray(state_scale, dtype=float)
        sign = np.asarray(state_sign, dtype=float)
        if scale.shape != (6,) or sign.shape != (6,) or np.any(scale <= 0):
            raise ValueError(f"{name}: state_scale (> 0) and state_sign need 6 values each")
        if not np.all(np.abs(sign) == 1.0) or load_sign not in (-1.0, 1.0):
            raise ValueError(f"{name}: signs must be +1 or -1")
        if not loads:
            raise ValueError(f"{name}: no loads given")
        self.name = name
        self.loads: dict[str, dict[str, float]] = {}
        blocks = []
        for load, terms in loads.items():
            if load not in LOAD_NAMES:
                raise ValueError(f"{name}: unknown load {load!r} (expected one of {LOAD_NAMES})")
            unknown = set(terms) - set(TERM_NAMES)
            if unknown:
                raise ValueError(f"{name}: {load}: unknown terms {sorted(unknown)}")
            if load not in load_unit:
                raise ValueError(f"{name}: no unit given for load {load}")
            coef = [float(terms.get(t, 0.0)) for t in TERM_NAMES]
            self.loads[load] = dict(zip(TERM_NAMES, coef, strict=True))
            blocks.append([LOAD_NAMES.index(load), load_sign * load_unit[load], *coef])
        self._params = np.concatenate([sign, scale, [len(blocks)], np.ravel(blocks)])

    def params(self) -> np.ndarray:
        """Packed parameters (see :func:`eq4_load`)."""
        return self._params

    @property
    def conservative(self) -> bool:
        """The Eq. 4 field is not, in general, a gradient: no potential."""
        return False
