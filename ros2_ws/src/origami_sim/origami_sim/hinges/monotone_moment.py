"""Shape-constrained primary moment (kind ``MONOTONE_MOMENT``): a monotone spline M(theta1).

For when no parametric law fits the deployment tests: the restoring moment magnitude is a
monotone (non-decreasing) piecewise-cubic Hermite interpolant (PCHIP, Fritsch-Carlson slopes,
which preserve monotonicity) through a few knots ``(x_k, M_k)`` of the fold coordinate
``x = angle_sign * theta1`` (rad, ``x = 0`` deployed, ``x > 0`` folded); ``x_0 = 0``. Beyond the
last knot the moment stays at ``M_last``; for ``x < 0`` (over-deployed) it continues linearly with
the first segment's slope, so the law is restoring on both sides. ``M01 = -angle_sign * M(x)``.
Potential (J): ``V(x) = integral_0^x M``, exact on every cubic segment.
"""

from collections.abc import Sequence
from itertools import pairwise

import numpy as np
from scipy.interpolate import PchipInterpolator

from origami_sim.hinges import kinds
from origami_sim.hinges.base import HingeLaw
from origami_sim.numba_cache import kernel


@kernel
def monotone_moment_load(p: np.ndarray, q: np.ndarray, qd: np.ndarray, out: np.ndarray) -> float:
    """Add the monotone-spline M01 (N·m) to ``out[0]``; return its potential (J).

    Packed ``p = [angle_sign, n, x(n), M(n), dM/dx(n), V(n)]`` (SI; V the potential at knots).
    """
    sign = p[0]
    n = int(p[1])
    xs = p[2 : 2 + n]
    ms = p[2 + n : 2 + 2 * n]
    ds = p[2 + 2 * n : 2 + 3 * n]
    vs = p[2 + 3 * n : 2 + 4 * n]
    x = sign * q[0]
    if x <= 0.0:
        m = ms[0] + ds[0] * x
        e = ms[0] * x + 0.5 * ds[0] * x * x
    elif x >= xs[n - 1]:
        m = ms[n - 1]
        e = vs[n - 1] + ms[n - 1] * (x - xs[n - 1])
    else:
        k = 0
        while xs[k + 1] < x:
            k += 1
        h = xs[k + 1] - xs[k]
        t = (x - xs[k]) / h
        t2 = t * t
        t3 = t2 * t
        t4 = t3 * t
        m = ((2 * t3 - 3 * t2 + 1) * ms[k] + (t3 - 2 * t2 + t) * h * ds[k]
             + (-2 * t3 + 3 * t2) * ms[k + 1] + (t3 - t2) * h * ds[k + 1])
        e = vs[k] + h * ((0.5 * t4 - t3 + t) * ms[k] + (0.25 * t4 - 2 * t3 / 3 + 0.5 * t2) * h * ds[k]
                         + (-0.5 * t4 + t3) * ms[k + 1] + (0.25 * t4 - t3 / 3) * h * ds[k + 1])
    out[0] -= sign * m
    return e


class MonotoneMomentLaw(HingeLaw):
    """Monotone PCHIP moment curve M(x) through knots, restoring toward the deployed state."""

    kind = kinds.MONOTONE_MOMENT
    evaluate = staticmethod(monotone_moment_load)

    def __init__(
        self,
        knots: Sequence[float],
        moments: Sequence[float],
        angle_sign: float = -1.0,
        name: str = "monotone_moment",
    ) -> None:
        """Build from knots.

        Args:
            knots: fold coordinates ``x_k`` (rad), strictly increasing, the first 0.
            moments: restoring moment magnitudes ``M_k`` (N·m) at the knots, >= 0, non-decreasing.
            angle_sign: fold coordinate x = angle_sign × theta1 (x > 0 folded).
            name: label used in messages.
        """
        x = np.asarray(knots, dtype=float)
        m = np.asarray(moments, dtype=float)
        if x.ndim != 1 or x.shape != m.shape or x.size < 2:
            raise ValueError(f"{name}: need at least two knots and one moment per knot")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(m))):
            raise ValueError(f"{name}: knots and moments must be finite")
        if x[0] != 0.0 or np.any(np.diff(x) <= 0):
            raise ValueError(f"{name}: knots must start at 0 rad and increase strictly")
        if m[0] < 0 or np.any(np.diff(m) < 0):
            raise ValueError(f"{name}: moments must be >= 0 and non-decreasing (monotone law)")
        if angle_sign not in (-1.0, 1.0):
            raise ValueError(f"{name}: angle_sign must be +1 or -1")
        self.name = name
        self.knots, self.moments = x, m
        spline = PchipInterpolator(x, m)
        slopes = spline.derivative()(x)
        energy = np.concatenate([[0.0], np.cumsum([spline.integrate(a, b)
                                                   for a, b in pairwise(x)])])
        self._params = np.concatenate([[angle_sign, x.size], x, m, slopes, energy])

    def params(self) -> np.ndarray:
        """Packed ``[angle_sign, n, x(n), M(n), dM/dx(n), V(n)]`` (SI)."""
        return self._params

    @property
    def conservative(self) -> bool:
        """The law is the gradient of its potential."""
        return True
