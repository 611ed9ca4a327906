"""Physics-based tape-spring moment-rotation law (kind ``TAPE_SPRING``), from the tape geometry.

Classical theory (Seffen & Pellegrino): a tape spring bent about its fold axis responds
linearly (beam stiffness ``K = E I / L`` of the curved cross-section) until it snaps through at a
peak moment, then folds at a steady propagation moment ``M* = (1 - nu) D alpha`` for
equal-sense and ``(1 + nu) D alpha`` for opposite-sense bending, ``D = E t^3 / 12 (1 - nu^2)``,
``alpha = arc length / radius``. The peak moments are not given by the theory in closed form:
they are parameters.

This law makes that response smooth and conservative. With the fold coordinate
``x = angle_sign * theta1`` (rad, ``x > 0`` the equal-sense fold) and, per branch (equal
sense for ``x >= 0``, opposite for ``x < 0``), the magnitude of the restoring moment is
``|M|(u) = K u exp(-u^2 / 2 w^2) + M* tanh^3(u / w)`` with ``u = |x|``: the snap-through bump
has initial stiffness ``K`` (identical on both branches; with the cubic the moment is C2
through the flat state) and ``w`` is chosen so that the maximum equals the peak moment; at
large ``u`` the moment settles to ``M*``. Potential (J):
``V = K w^2 (1 - exp(-u^2 / 2 w^2)) + M* w (ln cosh(u / w) - tanh^2(u / w) / 2)``.
All values cover ``n_tapes`` identical tapes acting as one hinge.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from origami_sim.hinges import kinds
from origami_sim.hinges.base import HingeLaw
from origami_sim.numba_cache import kernel


@dataclass(frozen=True)
class TapeGeometry:
    """One tape spring's material and geometry, SI (Pa, m). Defaults: MODEL.md Table 2."""

    youngs_modulus: float = 200e9
    poisson_ratio: float = 0.3
    thickness: float = 0.15e-3
    radius: float = 22.46e-3
    arc_length: float = 29.21e-3
    length: float = 150e-3

    def __post_init__(self) -> None:
        """Refuse a geometry no tape has (a zero radius divided by zero deep in the law)."""
        for name in ("youngs_modulus", "thickness", "radius", "arc_length", "length"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"tape {name} must be a positive number (SI), got {value!r}")
        if not -1.0 < self.poisson_ratio < 0.5:
            raise ValueError(f"tape poisson_ratio must be in (-1, 0.5), got {self.poisson_ratio!r}")
        if self.arc_length >= 2.0 * np.pi * self.radius:
            raise ValueError(f"tape arc_length {self.arc_length!r} m is a full circle or more "
                             f"of its radius {self.radius!r} m")

    @property
    def bending_stiffness(self) -> float:
        """Plate bending stiffness ``D = E t^3 / 12 (1 - nu^2)`` (N·m)."""
        nu = self.poisson_ratio
        return self.youngs_modulus * self.thickness**3 / (12.0 * (1.0 - nu * nu))

    @property
    def subtended_angle(self) -> float:
        """Cross-section angle ``alpha = arc length / radius`` (rad)."""
        return self.arc_length / self.radius

    def steady_moment(self, equal_sense: bool) -> float:
        """Propagation moment of one tape (N·m): ``(1 -/+ nu) D alpha``."""
        nu = self.poisson_ratio
        return (1.0 - nu if equal_sense else 1.0 + nu) * self.bending_stiffness * self.subtended_angle

    @property
    def second_moment(self) -> float:
        """Second moment of area (m^4) of the circular-arc section about its centroidal axis.

        ``I = t R^3 (b + sin b cos b - 2 sin^2 b / b)`` with half-angle ``b = alpha / 2``.
        """
        b = 0.5 * self.subtended_angle
        return self.thickness * self.radius**3 * (b + np.sin(b) * np.cos(b) - 2 * np.sin(b) ** 2 / b)

    @property
    def linear_stiffness(self) -> float:
        """Pre-buckling rotational stiffness of one tape as a beam, ``E I / L`` (N·m/rad)."""
        return self.youngs_modulus * self.second_moment / self.length


@kernel
def _branch(k: float, w: float, m_steady: float, u: float) -> tuple[float, float]:
    """(restoring moment magnitude N·m, potential J) of one branch at fold magnitude ``u``."""
    s = u / w
    g = np.exp(-0.5 * s * s)
    e2 = np.exp(-2.0 * s)  # tanh and an overflow-free log cosh from one exponential (s >= 0)
    th = (1.0 - e2) / (1.0 + e2)
    log_cosh = s + np.log1p(e2) - np.log(2.0)
    moment = k * u * g + m_steady * th * th * th
    energy = k * w * w * (1.0 - g) + m_steady * w * (log_cosh - 0.5 * th * th)
    return moment, energy


@kernel
def tape_spring_load(p: np.ndarray, q: np.ndarray, qd: np.ndarray, out: np.ndarray) -> float:
    """Add the tape-spring M01 (N·m) to ``out[0]``; return its potential (J).

    Packed ``p = [angle_sign, K, w_equal, M*_equal, w_opposite, M*_opposite]`` (SI, all tapes).
    """
    sign = p[0]
    x = sign * q[0]
    if x >= 0.0:
        m, e = _branch(p[1], p[2], p[3], x)
        out[0] -= sign * m
    else:
        m, e = _branch(p[1], p[4], p[5], -x)
        out[0] += sign * m
    return e


PEAK_POSITION_BRACKET = (1.0 + 1e-12, 3.0)
"""Where :func:`_bump_for_peak_ratio` looks for the unit branch's peak position ``s*`` (widths):
``R`` is :data:`MAX_PEAK_RATIO` at the start and below 1 at the end."""


def _peak_ratio_at(s: float) -> float:
    """``R(s)``: the peak-to-steady ratio of the unit branch whose maximum lies at ``s`` (> 1)."""
    t2 = np.tanh(s) ** 2
    return float(3.0 * s * t2 * (1.0 - t2) / (s * s - 1.0) + t2 * np.sqrt(t2))


MAX_PEAK_RATIO = _peak_ratio_at(PEAK_POSITION_BRACKET[0])
"""The largest peak-to-steady ratio a law can have (3.6e11): ``R`` at the bracket's start."""


def _bump_for_peak_ratio(ratio: float) -> float:
    """The ``a = K w / M*`` whose branch peak is ``ratio`` × ``M*`` (``ratio`` > 1).

    A branch's moment is ``M*`` times the unit branch ``m(s) = a s g + T^3`` at ``s = u / w``
    (``g = exp(-s^2 / 2)``, ``T = tanh s``), so the peak depends on ``K``, ``w`` and ``M*``
    only through ``a``, and ``w`` is exactly proportional to ``M* / K`` for a given ratio (no
    solver noise in a finite difference of the stiffness). At the maximum ``s*`` (> 1: the
    bump alone peaks at 1 and the tanh term still rises there) ``m' = 0`` gives
    ``a = 3 T^2 (1 - T^2) / (g (s*^2 - 1))``, and then the peak is
    ``R(s*) = 3 s* T^2 (1 - T^2) / (s*^2 - 1) + T^3`` (:func:`_peak_ratio_at`), which falls
    from +inf at ``s* -> 1`` below 1 by ``s* = 2.78`` and stays below 1 beyond (it returns to 1
    from below): one root in :data:`PEAK_POSITION_BRACKET` for every ratio above 1. (The brute-force
    maximum of the branch is checked in the tests; the former search, bounded minimisations
    nested in a root search, took 1.2-1.9 ms per ratio against 45 us, and agreed to 4e-13.)
    """
    s_peak = brentq(lambda s: _peak_ratio_at(s) - ratio, *PEAK_POSITION_BRACKET, xtol=1e-15,
                    rtol=4.0 * np.finfo(float).eps)
    t2 = np.tanh(s_peak) ** 2
    return float(3.0 * t2 * (1.0 - t2) / (np.exp(-0.5 * s_peak * s_peak) * (s_peak * s_peak - 1.0)))


def _width_for_peak(k: float, m_steady: float, m_peak: float, name: str) -> float:
    """The width ``w`` (rad) whose branch maximum equals ``m_peak``."""
    if not m_peak > m_steady:
        raise ValueError(f"{name}: peak moment {m_peak} N·m must exceed steady {m_steady} N·m")
    ratio = m_peak / m_steady
    w = _bump_for_peak_ratio(ratio) * m_steady / k if ratio < MAX_PEAK_RATIO else np.inf
    if w > 1e3:
        raise ValueError(f"{name}: peak moment {m_peak} N·m unreachable with K={k} N·m/rad")
    return w


class TapeSpringLaw(HingeLaw):
    """Smooth conservative Seffen-Pellegrino moment-rotation law of ``n_tapes`` identical tapes."""

    kind = kinds.TAPE_SPRING
    evaluate = staticmethod(tape_spring_load)

    def __init__(
        self,
        geometry: TapeGeometry,
        *,
        peak_moment_equal: float,
        peak_moment_opposite: float,
        n_tapes: int = 2,
        angle_sign: float = -1.0,
        linear_stiffness: float | None = None,
        name: str = "tape_spring",
    ) -> None:
        """Build from geometry.

        Args:
            geometry: one tape's material and cross-section (SI).
            peak_moment_equal: snap-through peak moment of ONE tape, equal sense (N·m).
            peak_moment_opposite: the same for opposite-sense bending (N·m).
            n_tapes: identical tapes in parallel (the prototype hinge has 2).
            angle_sign: fold coordinate x = angle_sign × theta1; x > 0 is the equal-sense fold.
            linear_stiffness: pre-buckling stiffness of ONE tape (N·m/rad); default E I / L.
            name: label used in messages.
        """
        if n_tapes < 1 or angle_sign not in (-1.0, 1.0):
            raise ValueError(f"{name}: n_tapes must be >= 1 and angle_sign +1 or -1")
        self.name = name
        self.geometry = geometry
        self.n_tapes = n_tapes
        k1 = geometry.linear_stiffness if linear_stiffness is None else linear_stiffness
        if not k1 > 0:
            raise ValueError(f"{name}: linear stiffness must be > 0, got {k1}")
        self.stiffness = n_tapes * k1
        self.steady_equal = n_tapes * geometry.steady_moment(equal_sense=True)
        self.steady_opposite = n_tapes * geometry.steady_moment(equal_sense=False)
        self.peak_equal = n_tapes * peak_moment_equal
        self.peak_opposite = n_tapes * peak_moment_opposite
        w_e = _width_for_peak(self.stiffness, self.steady_equal, self.peak_equal, name)
        w_o = _width_for_peak(self.stiffness, self.steady_opposite, self.peak_opposite, name)
        self._params = np.array(
            [angle_sign, self.stiffness, w_e, self.steady_equal, w_o, self.steady_opposite]
        )

    def params(self) -> np.ndarray:
        """Packed ``[angle_sign, K, w_equal, M*_equal, w_opposite, M*_opposite]`` (SI)."""
        return self._params

    @property
    def conservative(self) -> bool:
        """The law is the gradient of its potential."""
        return True
