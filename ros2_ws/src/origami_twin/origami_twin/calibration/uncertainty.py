"""Gauss-Newton covariance, correlation and identifiability of a fit.

At the estimate, ``C = s^2 (J^T J)^-1`` (unit box, then SI) with ``J`` the Jacobian of the
normalised residuals (priors included) and ``s^2`` the reduced chi-square of the data residuals,
floored at 1 (a fit better than the noise estimate does not shrink the sigmas).

A parameter is named **unidentifiable** (no sigma is reported for it) when the data alone do
not determine it: the fitted window does not depend on it; or it has a share of a near-null
direction of the data-only information ``J_d^T J_d`` (prior rows removed; eigenvalue below
``rcond`` of the largest: only a combination with other parameters is determined); or the data
alone give it a marginal standard deviation larger than ``prior_fraction`` of its prior sd (the
estimate is the prior's) or, with a flat prior, larger than ``range_fraction`` of its bound range.
The reason says which.

A fit that holds parameters fixed at a previous fit's estimates (a trial fitted to itself with
the shared shape of a joint calibration) is conditional on them: its ``C`` alone is too narrow
by what the handed-over values are unsure of. :func:`propagate_fixed` adds that part to first
order, ``C = C_cond + S C_f S^T`` with ``S = dx/df = -(J^T J)^-1 J^T J_f`` the sensitivity of
the estimate to the fixed values ``f`` (``J_f`` from :func:`.fit.fixed_jacobian`) and ``C_f``
their covariance in the previous fit (the two-stage, or Murphy-Topel, covariance).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from origami_twin.calibration.fit import (
    FitResult,
    MapFn,
    fixed_jacobian,
    reduced_chi2,
    serial_map,
)
from origami_twin.calibration.parameters import CATALOGUE


@dataclass
class ParameterEstimate:
    """One unknown's estimate (SI).

    Attributes:
        label: parameter name, with ``[trial]`` for a per-trial one.
        name: catalogue name.
        trial: trial name, or None for a shared parameter.
        unit, scale: display unit and the SI value of one display unit.
        value: the estimate (SI).
        sigma: its standard deviation (SI), None when unidentifiable.
        identifiable: whether the data determine it.
        reason: why not (empty when identifiable).
        at_bound: the estimate sits on a bound (its sigma is then a local figure only).
    """

    label: str
    name: str
    trial: str | None
    unit: str
    scale: float
    value: float
    sigma: float | None
    identifiable: bool
    reason: str
    at_bound: bool


@dataclass
class Uncertainty:
    """The fit's uncertainty: per-unknown estimates, covariance and correlation (SI)."""

    estimates: list[ParameterEstimate]
    covariance: np.ndarray
    correlation: np.ndarray
    reduced_chi2: float
    dof: int
    propagated: tuple[str, ...] = ()
    """Fixed parameters whose previous fit's uncertainty is included (:func:`propagate_fixed`)."""

    def by_label(self) -> dict[str, ParameterEstimate]:
        """Estimates keyed by label."""
        return {e.label: e for e in self.estimates}


def _sd_and_correlation(cov: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Standard deviations and correlation matrix of ``cov`` (0 where a variance is 0)."""
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        return sd, np.nan_to_num(cov / np.outer(sd, sd))


def analyse(result: FitResult, *, prior_fraction: float = 0.7, range_fraction: float = 0.25,
            rcond: float = 1e-8) -> Uncertainty:
    """Covariance, correlation and identifiability of ``result`` (see the module docstring)."""
    pb = result.problem
    n_data = int(pb.row_offsets()[-1])
    J = result.jacobian
    Jd = J[:n_data]
    chi2, dof = reduced_chi2(pb, result.residuals)
    s2 = max(1.0, chi2)
    span = pb.upper - pb.lower
    cov_z = s2 * np.linalg.pinv(J.T @ J, rcond=1e-12, hermitian=True)
    cov = cov_z * np.outer(span, span)
    sd, corr = _sd_and_correlation(cov)
    info = Jd.T @ Jd
    eigval, eigvec = np.linalg.eigh(info)
    floor = rcond * max(float(eigval.max()), 1e-300)
    tiny = eigval < floor
    # Data-only marginal variances: near-null directions count with the floor as eigenvalue,
    # so a parameter that only a combination determines gets a huge variance (not pinv's 0).
    data_var = s2 * (eigvec**2) @ (1.0 / np.maximum(eigval, floor))
    data_sd = np.sqrt(data_var) * span
    z = pb.to_z(result.x)
    estimates = []
    for j, (p, owner) in enumerate(pb.columns):
        reasons = []
        if not np.any(Jd[:, j]):
            reasons.append("the fitted window does not depend on it at all")
        elif tiny.any() and float(np.sum(eigvec[j, tiny] ** 2)) > 1e-3:
            null = eigvec[:, tiny][:, 0]
            others = [pb.label(k) for k in np.argsort(-np.abs(null)) if k != j][:3]
            reasons.append(f"only a combination with {', '.join(others)} is determined")
        elif np.isfinite(pb.prior_sd[j]) and data_sd[j] > prior_fraction * pb.prior_sd[j]:
            reasons.append(f"the data alone give sigma {p.display(data_sd[j]):.3g} {p.unit}, "
                           f"wider than {prior_fraction:g} x its prior sd: the estimate is the prior's")
        elif not np.isfinite(pb.prior_sd[j]) and data_sd[j] > range_fraction * span[j]:
            reasons.append(f"the data alone give sigma {p.display(data_sd[j]):.3g} {p.unit}, "
                           f"over {range_fraction:g} of its bound range")
        ok = not reasons
        estimates.append(ParameterEstimate(
            label=pb.label(j), name=p.name,
            trial=None if owner is None else pb.trials[owner].name, unit=p.unit,
            scale=p.display_scale, value=float(result.x[j]), sigma=float(sd[j]) if ok else None,
            identifiable=ok, reason="; ".join(reasons),
            at_bound=bool(z[j] < 1e-6 or z[j] > 1 - 1e-6)))
    return Uncertainty(estimates, cov, corr, chi2, dof)


def fixed_sensitivity(result: FitResult, names: list[str], map_fn: MapFn = serial_map
                      ) -> np.ndarray:
    """``S = dx/df`` (SI per SI, ``n_unknowns x len(names)``): how ``result``'s estimate moves
    with the values of the fixed parameters ``names``, to first order at the estimate (the
    Gauss-Newton normal equations, ``-(J^T J)^-1 J^T J_f``, in the unit boxes, then SI)."""
    pb = result.problem
    J = result.jacobian
    J_f = fixed_jacobian(result, names, map_fn)
    S_z = -np.linalg.pinv(J.T @ J, rcond=1e-12, hermitian=True) @ (J.T @ J_f)
    span_f = np.array([CATALOGUE[n].upper - CATALOGUE[n].lower for n in names])
    return (pb.upper - pb.lower)[:, None] * S_z / span_f[None, :]


def propagate_fixed(result: FitResult, unc: Uncertainty, upstream: Uncertainty,
                    map_fn: MapFn = serial_map) -> Uncertainty:
    """``unc`` with the uncertainty of the values ``result`` held fixed at ``upstream``'s
    estimates (see the module docstring); identifiability is kept as ``unc`` judged it.

    The fixed parameters carried are those ``upstream`` estimated as shared (label = name) at
    the value ``result`` held (within 1e-12 relative: the same hand-over); the others (a
    constant of the rig, a nominal value) are exact by definition and carry nothing.
    """
    held = result.problem.pset.fixed
    up = {e.label: k for k, e in enumerate(upstream.estimates) if e.trial is None}
    names = [n for n in held if n in up
             and abs(upstream.estimates[up[n]].value - held[n]) <= 1e-12 * max(1.0, abs(held[n]))]
    if not names:
        return unc
    S = fixed_sensitivity(result, names, map_fn)
    idx = [up[n] for n in names]
    cov = unc.covariance + S @ upstream.covariance[np.ix_(idx, idx)] @ S.T
    sd, corr = _sd_and_correlation(cov)
    estimates = [replace(e, sigma=float(sd[j]) if e.identifiable else None)
                 for j, e in enumerate(unc.estimates)]
    return Uncertainty(estimates, cov, corr, unc.reduced_chi2, unc.dof,
                       tuple(unc.propagated) + tuple(names))
