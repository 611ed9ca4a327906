"""Linear spring-damper hinge law (kind ``SPRING_DAMPER``): Kapton folds or added damping.

Per hinge-state component i (q = [theta1..3 rad, delta1..3 m], hinge frame A0):
``out_i += -k_i (q_i - r_i) - c_i qd_i`` with potential ``sum_i k_i (q_i - r_i)^2 / 2`` (J).
Stiffness in N·m/rad (angles) or N/m (displacements), damping in N·m·s/rad or N·s/m.
"""

from collections.abc import Sequence

import numpy as np

from origami_sim.hinges import kinds
from origami_sim.hinges.base import HingeLaw
from origami_sim.numba_cache import kernel


@kernel
def spring_damper_load(p: np.ndarray, q: np.ndarray, qd: np.ndarray, out: np.ndarray) -> float:
    """Add the spring-damper load to ``out``; return the spring potential (J).

    ``p = [k_0..k_5, c_0..c_5, r_0..r_5]`` in SI (see module docstring).
    """
    energy = 0.0
    for i in range(6):
        d = q[i] - p[12 + i]
        out[i] += -p[i] * d - p[6 + i] * qd[i]
        energy += 0.5 * p[i] * d * d
    return energy


class LinearSpringDamper(HingeLaw):
    """Independent linear spring and viscous damper on each of the six hinge-state components."""

    kind = kinds.SPRING_DAMPER
    evaluate = staticmethod(spring_damper_load)

    def __init__(
        self,
        stiffness: Sequence[float],
        damping: Sequence[float] = (0.0,) * 6,
        rest: Sequence[float] = (0.0,) * 6,
        name: str = "spring_damper",
    ) -> None:
        """Stiffness, damping, rest state: 6 values each, SI (N·m/rad or N/m, ·s, rad or m)."""
        k, c, r = (np.asarray(v, dtype=float) for v in (stiffness, damping, rest))
        for label, v in (("stiffness", k), ("damping", c), ("rest", r)):
            if v.shape != (6,) or not np.all(np.isfinite(v)):
                raise ValueError(f"{name}: {label} must be 6 finite numbers, got {v!r}")
        if np.any(k < 0) or np.any(c < 0):
            raise ValueError(f"{name}: stiffness and damping must be >= 0")
        self.name = name
        self._params = np.concatenate([k, c, r])

    def params(self) -> np.ndarray:
        """Packed parameters ``[k(6), c(6), rest(6)]`` in SI."""
        return self._params

    @property
    def conservative(self) -> bool:
        """A spring potential always exists (damping only dissipates)."""
        return True
