"""Weighted, optionally robust least squares for models linear in their coefficients.

``y ≈ A c``: with ``loss="linear"`` a weighted linear least-squares solve; with a robust loss
(``soft_l1``, ``huber``, ``cauchy``, ``arctan``) scipy's ``least_squares`` started from the
linear solution, ``f_scale`` being the residual size beyond which points count as outliers.
Columns are scaled to unit norm before solving; a design whose scaled columns are (nearly)
linearly dependent is refused, naming the entangled terms.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

LOSSES = ("linear", "soft_l1", "huber", "cauchy", "arctan")
RCOND = 1e-10
"""Smallest accepted ratio of singular values of the column-scaled, weighted design."""


class FitError(ValueError):
    """An ill-posed fit (too few points, a singular design, an uncovered branch)."""


@dataclass(frozen=True)
class LinearFit:
    """Result of :func:`fit_linear`; residuals and statistics are raw (unweighted)."""

    terms: tuple[str, ...]
    coefficients: np.ndarray
    stderr: np.ndarray
    """Standard errors from the weighted normal equations and the residual variance."""
    fitted: np.ndarray
    residuals: np.ndarray
    """y - fitted, in the data's units."""
    r2: float
    rmse: float
    condition: float
    """Condition number of the column-scaled weighted design."""
    loss: str

    def coefficient_dict(self) -> dict[str, float]:
        """Term name -> fitted coefficient."""
        return {t: float(c) for t, c in zip(self.terms, self.coefficients, strict=True)}


def fit_linear(
    design: np.ndarray,
    y: np.ndarray,
    terms: tuple[str, ...],
    *,
    weights: np.ndarray | None = None,
    loss: str = "linear",
    f_scale: float = 1.0,
    label: str = "fit",
) -> LinearFit:
    """Fit ``y ≈ design @ c``.

    Args:
        design: (n, p) design matrix, one column per term.
        y: (n,) observations.
        terms: p term names (used in messages and results).
        weights: (n,) positive weights (inverse variances), default all 1.
        loss: one of :data:`LOSSES`.
        f_scale: robust-loss soft threshold, in the units of ``y`` (× sqrt(weight)).
        label: what is being fitted, for messages.

    Raises:
        FitError: fewer points than coefficients, a singular design, or a fit that is not
            finite (values out of range).
    """
    n, p = design.shape
    if loss not in LOSSES:
        raise FitError(f"{label}: unknown loss {loss!r} (one of {LOSSES})")
    if p == 0:
        raise FitError(f"{label}: no terms to fit")
    if n < p:
        raise FitError(f"{label}: {n} points for {p} coefficients ({', '.join(terms)})")
    w = np.ones(n) if weights is None else np.asarray(weights, dtype=float)
    sw = np.sqrt(w)
    aw = design * sw[:, None]
    scale = np.linalg.norm(aw, axis=0)
    zero = [t for t, s in zip(terms, scale, strict=True) if s == 0]
    if zero:
        raise FitError(f"{label}: singular design: terms {zero} are zero on every point")
    a_s = aw / scale
    u, s, vt = np.linalg.svd(a_s, full_matrices=False)
    if s[-1] < RCOND * s[0]:
        v = np.abs(vt[-1])
        tangled = [terms[i] for i in np.argsort(v)[::-1] if v[i] > 0.1]
        raise FitError(
            f"{label}: singular design (condition {s[0] / s[-1]:.3g}): terms {tangled} are "
            "linearly dependent on these data; drop some or add data that separates them"
        )
    c_s = vt.T @ ((u.T @ (y * sw)) / s)
    if loss != "linear":
        res = least_squares(lambda c: a_s @ c - y * sw, c_s, loss=loss, f_scale=f_scale,
                            method="trf", x_scale="jac")
        c_s = res.x
    coef = c_s / scale
    if not np.all(np.isfinite(coef)):  # an overflow: never a coefficient file of NaN
        raise FitError(f"{label}: the fit is not finite (data up to |y| = {np.max(np.abs(y)):.3g}"
                       f" and a design up to {np.max(np.abs(design)):.3g}: values out of range?)")
    fitted = design @ coef
    resid = y - fitted
    dof = max(n - p, 1)
    sigma2 = float(np.sum(w * resid**2) / dof)
    cov_s = (vt.T / s**2) @ vt
    stderr = np.sqrt(sigma2 * np.diag(cov_s)) / scale
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    ss_res = float(np.sum(resid**2))
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")
    return LinearFit(terms, coef, stderr, fitted, resid, r2, float(np.sqrt(ss_res / n)),
                     float(s[0] / s[-1]), loss)
