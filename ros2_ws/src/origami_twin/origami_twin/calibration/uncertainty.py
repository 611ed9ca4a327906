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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from origami_twin.calibration.fit import FitResult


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

    def by_label(self) -> dict[str, ParameterEstimate]:
        """Estimates keyed by label."""
        return {e.label: e for e in self.estimates}


def analyse(result: FitResult, *, prior_fraction: float = 0.7, range_fraction: float = 0.25,
            rcond: float = 1e-8) -> Uncertainty:
    """Covariance, correlation and identifiability of ``result`` (see the module docstring)."""
    pb = result.problem
    n = pb.n
    n_data = sum(int(m.sum()) for m in pb.masks)
    J = result.jacobian
    Jd = J[:n_data]
    r = result.residuals[:n_data]
    dof = max(1, n_data - n)
    chi2 = float(np.sum(np.minimum(r * r, pb.settings.divergence_penalty)) / dof)
    s2 = max(1.0, chi2)
    span = pb.upper - pb.lower
    cov_z = s2 * np.linalg.pinv(J.T @ J, rcond=1e-12, hermitian=True)
    cov = cov_z * np.outer(span, span)
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    corr = np.nan_to_num(corr)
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
