"""One-sided stiff, damped penalty contact at a stop (kind ``CONTACT_STOP``).

On one hinge-state component ``c`` with the coordinate ``x = sign * q_c`` the stop limits
``x`` from below at ``x_stop`` (for fold 4-3: the deployed state, ``x = 0``, with ``x > 0``
folded). Past the stop, penetration ``p = x_stop - x > 0`` produces the repulsive load
``f = max(0, k p - c dx/dt)`` pushing ``x`` back (the clamp keeps the contact from pulling,
so it only ever dissipates); before the stop the law is exactly zero. Potential: ``k p^2 / 2``
past the stop, else 0 (J).
"""

import numpy as np

from origami_sim.hinges import kinds
from origami_sim.hinges.base import HingeLaw
from origami_sim.numba_cache import kernel


@kernel
def contact_penetration(p: np.ndarray, q: np.ndarray) -> float:
    """Penetration ``x_stop - sign * q_c`` past the stop (rad or m; > 0 in contact).

    Packed ``p = [component, sign, x_stop, ...]`` (SI).
    """
    return p[2] - p[1] * q[int(p[0])]


@kernel
def contact_load(p: np.ndarray, q: np.ndarray, qd: np.ndarray, out: np.ndarray) -> float:
    """Add the contact load to ``out``; return its elastic potential (J).

    Packed ``p = [component, sign, x_stop, stiffness, damping]`` (SI).
    """
    c = int(p[0])
    sign = p[1]
    pen = contact_penetration(p, q)
    if pen <= 0.0:
        return 0.0
    f = p[3] * pen - p[4] * sign * qd[c]
    if f > 0.0:
        out[c] += sign * f
    return 0.5 * p[3] * pen * pen


class ContactStop(HingeLaw):
    """Penalty contact with damping that acts only past a stop on one hinge-state component."""

    kind = kinds.CONTACT_STOP
    evaluate = staticmethod(contact_load)

    def __init__(
        self,
        *,
        component: int,
        stiffness: float,
        damping: float,
        stop: float = 0.0,
        sign: float = -1.0,
        name: str = "contact_stop",
    ) -> None:
        """Build a stop.

        Args:
            component: hinge-state index 0..5 (0 = theta1).
            stiffness: penalty stiffness (N·m/rad or N/m), > 0.
            damping: penalty damping (N·m·s/rad or N·s/m), >= 0.
            stop: stop position in the coordinate x = sign × q_c (rad or m).
            sign: ±1; the stop engages when sign × q_c < stop.
            name: label used in messages.
        """
        if component not in range(6) or sign not in (-1.0, 1.0):
            raise ValueError(f"{name}: component must be 0..5 and sign +1 or -1")
        if not (stiffness > 0 and damping >= 0):
            raise ValueError(f"{name}: need stiffness > 0 and damping >= 0")
        self.name = name
        self._params = np.array([component, sign, stop, stiffness, damping], dtype=float)

    def params(self) -> np.ndarray:
        """Packed ``[component, sign, x_stop, stiffness, damping]`` (SI)."""
        return self._params

    @property
    def conservative(self) -> bool:
        """The elastic part has a potential; damping only dissipates."""
        return True
