"""Energy-budget plausibility check of a fold-4-3 hinge law against the tapes' strain energy.

A tape spring folded by an angle ``theta`` stores at most about ``M* theta``: the steady
propagation moment times the rotation (Seffen & Pellegrino), ``M* = (1 - nu) D alpha`` for
equal-sense and ``(1 + nu) D alpha`` for opposite-sense folds, per tape. For the prototype's
two tapes over a 179 deg fold that is 0.35 J (equal) to 0.65 J (opposite). A law that
releases much more than that between the folded start and its resting point cannot describe
these tapes. The check integrates the law's primary moment along the fold coordinate (other
hinge states at zero), so it needs no potential and applies to any law.
"""

from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid

from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.kernel import hinge_load
from origami_sim.hinges.tape_spring import TapeGeometry

REST_TOLERANCE_DEG = 2.0
"""A law whose resting point is further than this from flat does not deploy the fold (deg)."""


@dataclass(frozen=True)
class EnergyBudget:
    """Figures and verdict of :func:`energy_budget` (energies J, moments N·m, angles deg)."""

    law: str
    start_deg: float
    rest_deg: float
    """Fold angle of the lowest potential reachable from the start towards flat."""
    released_j: float
    """Energy released between the start and the resting point."""
    capacity_equal_j: float
    capacity_opposite_j: float
    ratio: float
    """released / capacity_opposite (the generous bound)."""
    moment_at_start_nm: float
    """Deploying moment at the start (> 0 deploys)."""
    steady_moment_nm: float
    """Theoretical equal-sense steady moment of all tapes."""
    plausible: bool
    verdict: str

    def summary(self) -> str:
        """One line with the figures."""
        return (
            f"{self.law}: releases {self.released_j:.4g} J from {self.start_deg:g} deg to rest at "
            f"{self.rest_deg:.3g} deg; capacity {self.capacity_equal_j:.3f}-"
            f"{self.capacity_opposite_j:.3f} J (ratio {self.ratio:.3g}); moment at start "
            f"{self.moment_at_start_nm:.4g} N·m vs steady {self.steady_moment_nm:.4g} N·m: "
            f"{self.verdict}"
        )


def tape_capacity(geometry: TapeGeometry, n_tapes: int, fold: float) -> tuple[float, float]:
    """(equal-sense, opposite-sense) strain-energy capacity (J) of ``n_tapes`` over ``fold`` rad."""
    return (
        n_tapes * geometry.steady_moment(equal_sense=True) * fold,
        n_tapes * geometry.steady_moment(equal_sense=False) * fold,
    )


def energy_budget(
    model: HingeModel,
    *,
    start_deg: float = 179.0,
    geometry: TapeGeometry | None = None,
    n_tapes: int = 2,
    fold_sign: float = -1.0,
    tolerance: float = 1.5,
    samples: int = 40_000,
) -> EnergyBudget:
    """Compare the energy a law releases from ``start_deg`` to its resting point with the tapes'.

    Args:
        model: the hinge model; its M01 is integrated along theta1 = fold_sign × x, x from
            ``start_deg`` to 0, with the other five hinge states at zero.
        start_deg: folded start (deg of fold).
        geometry: one tape (default: the prototype's, MODEL.md Table 2).
        n_tapes: tapes in the hinge.
        fold_sign: hinge theta1 = fold_sign × fold angle (the paper: folded is -180 deg).
        tolerance: plausible when released <= tolerance × opposite-sense capacity.
        samples: integration points (geometric spacing towards flat resolves the inverse terms).

    Returns:
        The figures and a verdict (``plausible`` False with the reasons otherwise).
    """
    geometry = geometry or TapeGeometry()
    x_start = np.radians(start_deg)
    x = np.concatenate([[0.0], np.geomspace(1e-7, x_start, samples)])
    q, qd, load = np.zeros(6), np.zeros(6), np.zeros(6)
    m_x = np.empty_like(x)  # moment conjugate to the fold angle x (negative deploys)
    packed = model.pack()  # the engine's kernel: a fifth of HingeModel.load's cost per point
    for i, xi in enumerate(x):
        q[0] = fold_sign * xi
        hinge_load(*packed, q, qd, load)
        m_x[i] = fold_sign * load[0]
    # released(x) = V(x_start) - V(x) = -int_x^{x_start} M_x
    released = cumulative_trapezoid(m_x[::-1], x[::-1], initial=0.0)[::-1]
    finite = np.isfinite(released)
    if not finite.any():
        raise ValueError(f"{model.name}: moment not finite anywhere on 0..{start_deg} deg")
    i_rest = int(np.argmax(np.where(finite, released, -np.inf)))
    cap_e, cap_o = tape_capacity(geometry, n_tapes, x_start)
    e = float(released[i_rest])
    rest_deg = float(np.degrees(x[i_rest]))
    moment_start = float(-m_x[-1])
    reasons = []
    if moment_start <= 0:
        reasons.append("does not deploy from the start (moment closes the fold)")
    if rest_deg > REST_TOLERANCE_DEG:
        reasons.append(f"rests at {rest_deg:.3g} deg, not near flat")
    if e > tolerance * cap_o:
        reasons.append(f"releases {e / cap_o:.3g} x the tapes' capacity")
    verdict = "plausible" if not reasons else "IMPLAUSIBLE: " + "; ".join(reasons)
    return EnergyBudget(
        law=model.name,
        start_deg=start_deg,
        rest_deg=rest_deg,
        released_j=e,
        capacity_equal_j=cap_e,
        capacity_opposite_j=cap_o,
        ratio=e / cap_o,
        moment_at_start_nm=moment_start,
        steady_moment_nm=n_tapes * geometry.steady_moment(equal_sense=True),
        plausible=not reasons,
        verdict=verdict,
    )
