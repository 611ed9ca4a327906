"""Fit the Eq. 5 primary moment: piecewise in the table fold angle x, linear in its coefficients.

Equal-sense branch (``x >= 0``): terms ``a2..a6`` (``x^i``) and ``b1..b4`` (``(x + eps)^-i``,
``eps`` the numerical buffer, in the table angle unit, held fixed); opposite-sense branch
(``x < 0``): ``c1`` (``x``), ``c2`` (``x^2``). Each branch is fitted on its own points; dropped
terms are written as zero. A branch whose terms are kept must be covered by data.
"""

from dataclasses import dataclass, field

import numpy as np

from origami_sim.fitting.linear_fit import FitError, LinearFit, fit_linear
from origami_sim.hinges.primary_moment import A_NAMES, B_NAMES, C_NAMES, COEFFICIENT_NAMES

EQUAL_TERMS = A_NAMES + B_NAMES
OPPOSITE_TERMS = C_NAMES


def eq5_column(term: str, x: np.ndarray, eps: float) -> np.ndarray:
    """The design column of one Eq. 5 term at table angles ``x``."""
    power = int(term[1])
    if term[0] == "a":
        return x**power
    if term[0] == "b":
        return (x + eps) ** -power
    if term[0] == "c":
        return x**power
    raise KeyError(f"unknown Eq. 5 term {term!r}")


def eq5_design(x: np.ndarray, eps: float, terms: tuple[str, ...]) -> np.ndarray:
    """(n, len(terms)) design matrix of Eq. 5 terms."""
    return np.column_stack([eq5_column(t, x, eps) for t in terms])


@dataclass(frozen=True)
class Eq5Fit:
    """Fitted Eq. 5 in table units (coefficients of all 11 terms; dropped terms are 0)."""

    coefficients: dict[str, float]
    eps: float
    equal: LinearFit | None
    opposite: LinearFit | None
    x: np.ndarray
    moment: np.ndarray
    notes: list[str] = field(default_factory=list)

    def predict(self, x: np.ndarray) -> np.ndarray:
        """The fitted Eq. 5 moment (table units) at table angles ``x``."""
        x = np.asarray(x, dtype=float)
        out = np.zeros_like(x)
        pos = x >= 0
        eq = [t for t in EQUAL_TERMS if self.coefficients[t] != 0.0]
        op = [t for t in OPPOSITE_TERMS if self.coefficients[t] != 0.0]
        for t in eq:
            out[pos] += self.coefficients[t] * eq5_column(t, x[pos], self.eps)
        for t in op:
            out[~pos] += self.coefficients[t] * eq5_column(t, x[~pos], self.eps)
        return out


def fit_eq5(
    x: np.ndarray,
    moment: np.ndarray,
    *,
    eps: float = 1e-3,
    terms: tuple[str, ...] = COEFFICIENT_NAMES,
    weights: np.ndarray | None = None,
    loss: str = "linear",
    f_scale: float = 1.0,
    label: str = "M01",
) -> Eq5Fit:
    """Fit Eq. 5 to moments ``moment`` at table fold angles ``x`` (both in table units).

    Raises:
        FitError: unknown terms, a kept branch without data, fewer points than coefficients on
            a branch, or a singular design.
    """
    unknown = set(terms) - set(COEFFICIENT_NAMES)
    if unknown:
        raise FitError(f"{label}: unknown Eq. 5 terms {sorted(unknown)}")
    if not eps > 0:
        raise FitError(f"{label}: eps must be > 0, got {eps}")
    x = np.asarray(x, dtype=float)
    moment = np.asarray(moment, dtype=float)
    w = None if weights is None else np.asarray(weights, dtype=float)
    coefficients = dict.fromkeys(COEFFICIENT_NAMES, 0.0)
    notes: list[str] = []
    results: dict[str, LinearFit | None] = {}
    for branch, branch_terms, mask in (
        ("equal-sense", EQUAL_TERMS, x >= 0),
        ("opposite-sense", OPPOSITE_TERMS, x < 0),
    ):
        kept = tuple(t for t in branch_terms if t in terms)
        n = int(mask.sum())
        results[branch] = None
        if not kept:
            if n:
                notes.append(f"{n} {branch} points unused: no {branch} terms kept")
            continue
        if n == 0:
            raise FitError(
                f"{label}: the data do not cover the {branch} branch "
                f"({'x >= 0' if branch == 'equal-sense' else 'x < 0'}); drop its terms "
                f"({', '.join(kept)}) or add data"
            )
        fit = fit_linear(eq5_design(x[mask], eps, kept), moment[mask], kept,
                         weights=None if w is None else w[mask], loss=loss, f_scale=f_scale,
                         label=f"{label} {branch} branch")
        coefficients.update(fit.coefficient_dict())
        results[branch] = fit
    return Eq5Fit(coefficients, eps, results["equal-sense"], results["opposite-sense"], x,
                  moment, notes)
