"""Diagnostic PNG plots of a hinge fit (matplotlib, Agg backend, no display needed)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy import stats

from origami_sim.fitting.eq5_fit import Eq5Fit
from origami_sim.fitting.linear_fit import LinearFit


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def residual_histogram(path: Path, residuals: np.ndarray, unit: str, title: str) -> Path:
    """Histogram of raw residuals (data - fit) with the matching normal density."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(residuals, bins="auto", density=True, color="tab:blue", alpha=0.7, label="residuals")
    sd = float(np.std(residuals))
    if sd > 0:
        r = np.linspace(residuals.min(), residuals.max(), 200)
        ax.plot(r, stats.norm.pdf(r, residuals.mean(), sd), "k-", label=f"normal, sd {sd:.3g}")
    ax.set_xlabel(f"raw residual [{unit}]")
    ax.set_ylabel("density")
    ax.set_title(title)
    ax.legend()
    return _save(fig, path)


def normal_probability(path: Path, residuals: np.ndarray, unit: str, title: str) -> Path:
    """Normal probability plot of the raw residuals (straight line = normal residuals)."""
    fig, ax = plt.subplots(figsize=(6, 4))
    (osm, osr), (slope, intercept, r) = stats.probplot(residuals, dist="norm")
    ax.plot(osm, osr, ".", color="tab:blue", label="residuals")
    ax.plot(osm, slope * osm + intercept, "r-", label=f"normal fit (r = {r:.4f})")
    ax.set_xlabel("theoretical normal quantile")
    ax.set_ylabel(f"ordered residual [{unit}]")
    ax.set_title(title)
    ax.legend()
    return _save(fig, path)


def eq5_fit_over_data(path: Path, fit: Eq5Fit, angle_unit: str, moment_unit: str,
                      title: str) -> Path:
    """Data and fitted Eq. 5 curve over the table fold angle (both branches)."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(fit.x, fit.moment, ".", ms=3, color="0.5", label="data")
    for mask, fitted, colour in ((fit.x >= 0, fit.equal, "tab:red"),
                                 (fit.x < 0, fit.opposite, "tab:green")):
        if fitted is None or not mask.any():
            continue
        grid = np.linspace(fit.x[mask].min(), fit.x[mask].max(), 600)
        ax.plot(grid, fit.predict(grid), "-", color=colour,
                label=f"Eq. 5 {'equal' if colour == 'tab:red' else 'opposite'}-sense fit "
                      f"(R² {fitted.r2:.4f}, RMSE {fitted.rmse:.3g})")
    lo, hi = np.percentile(fit.moment, [1, 99])
    pad = 0.15 * (hi - lo) + 1e-12
    ax.set_ylim(lo - pad, hi + pad)  # the inverse terms dwarf everything near flat
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel(f"table fold angle theta1 [{angle_unit}]")
    ax.set_ylabel(f"M01 [{moment_unit}]")
    ax.set_title(title)
    ax.legend(fontsize=8)
    return _save(fig, path)


def eq4_fit_over_data(path: Path, fit: LinearFit, data: np.ndarray, unit: str,
                      title: str) -> Path:
    """Fitted against measured load, with the 1:1 line."""
    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.plot(data, fit.fitted, ".", ms=3, color="tab:blue",
            label=f"R² {fit.r2:.4f}, RMSE {fit.rmse:.3g} {unit}")
    lims = [min(data.min(), fit.fitted.min()), max(data.max(), fit.fitted.max())]
    ax.plot(lims, lims, "k-", lw=0.8, label="1:1")
    ax.set_xlabel(f"data [{unit}]")
    ax.set_ylabel(f"Eq. 4 fit [{unit}]")
    ax.set_title(title)
    ax.legend(fontsize=8)
    return _save(fig, path)
