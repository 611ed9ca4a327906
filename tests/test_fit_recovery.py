"""Hinge regression tool: recovery of known coefficients from SYNTHETIC noisy data.

All data here are SYNTHETIC, generated in this file with numpy's default_rng and the seeds
named in each test. Tolerances come from the noise: the coefficient covariance
sigma^2 (A^T W A)^-1 of the design, computed here independently of the library; R^2 and RMSE
are recomputed here from the residuals.
"""

import numpy as np
import pytest
from origami_sim.fitting.eq4_fit import fit_eq4, select_terms
from origami_sim.fitting.eq5_fit import fit_eq5

EPS = 1e-3
EQ5_TRUTH = dict(a2=-40.0, a3=15.0, a5=-0.8, a6=0.12, b1=-2.0, b2=0.03, b3=-2e-4, b4=4e-7,
                 c1=800.0, c2=150.0)


def eq5_columns(x: np.ndarray) -> dict[str, np.ndarray]:
    """Eq. 5 design columns written out by hand (equal branch x >= 0, opposite x < 0)."""
    return {"a2": x**2, "a3": x**3, "a5": x**5, "a6": x**6, "b1": 1 / (x + EPS),
            "b2": 1 / (x + EPS) ** 2, "b3": 1 / (x + EPS) ** 3, "b4": 1 / (x + EPS) ** 4,
            "c1": x, "c2": x**2}


def stats_by_hand(y: np.ndarray, fitted: np.ndarray) -> tuple[float, float]:
    r = y - fitted
    return 1 - np.sum(r**2) / np.sum((y - y.mean()) ** 2), float(np.sqrt(np.mean(r**2)))


def synthetic_eq5(seed: int, sigma: float, n_eq: int = 400, n_op: int = 80):
    rng = np.random.default_rng(seed)
    x_eq = np.sort(rng.uniform(0.002, 3.1, n_eq))
    x_op = np.sort(rng.uniform(-0.6, -0.001, n_op))
    ce, co = eq5_columns(x_eq), eq5_columns(x_op)
    eq_terms = ["a2", "a3", "a5", "a6", "b1", "b2", "b3", "b4"]
    a_eq = np.column_stack([ce[t] for t in eq_terms])
    a_op = np.column_stack([co[t] for t in ("c1", "c2")])
    y_eq = a_eq @ [EQ5_TRUTH[t] for t in eq_terms] + rng.normal(0, sigma, n_eq)
    y_op = a_op @ [EQ5_TRUTH["c1"], EQ5_TRUTH["c2"]] + rng.normal(0, sigma, n_op)
    return x_eq, y_eq, a_eq, eq_terms, x_op, y_op, a_op


def test_eq5_recovers_known_coefficients_within_noise_tolerance() -> None:
    sigma = 0.5  # N·mm
    x_eq, y_eq, a_eq, eq_terms, x_op, y_op, a_op = synthetic_eq5(seed=101, sigma=sigma)
    fit = fit_eq5(np.concatenate([x_eq, x_op]), np.concatenate([y_eq, y_op]),
                  eps=EPS, terms=(*eq_terms, "c1", "c2"))
    assert fit.coefficients["a4"] == 0.0  # dropped terms are written as zero
    for a, terms, branch, y in ((a_eq, eq_terms, fit.equal, y_eq),
                                (a_op, ["c1", "c2"], fit.opposite, y_op)):
        cov = sigma**2 * np.linalg.inv(a.T @ a)
        tol = 5 * np.sqrt(np.diag(cov))
        got = np.array([fit.coefficients[t] for t in terms])
        truth = np.array([EQ5_TRUTH[t] for t in terms])
        assert np.all(np.abs(got - truth) < tol), (terms, got - truth, tol)
        # the library's standard errors estimate the same covariance
        np.testing.assert_allclose(branch.stderr, np.sqrt(np.diag(cov)), rtol=0.15)
        r2, rmse = stats_by_hand(y, a @ got)
        assert branch.r2 == pytest.approx(r2, abs=1e-12)
        assert branch.rmse == pytest.approx(rmse, rel=1e-9)
        assert 0.85 * sigma < branch.rmse < 1.15 * sigma


def test_eq5_robust_loss_resists_outliers() -> None:
    sigma = 0.5
    x_eq, y_eq, a_eq, eq_terms, *_ = synthetic_eq5(seed=202, sigma=sigma)
    rng = np.random.default_rng(203)
    bad = rng.choice(x_eq.size, size=x_eq.size // 20, replace=False)
    y_bad = y_eq.copy()
    y_bad[bad] += rng.choice([-1, 1], bad.size) * rng.uniform(30, 60, bad.size)  # 5 % outliers
    tol = 5 * np.sqrt(np.diag(sigma**2 * np.linalg.inv(a_eq.T @ a_eq)))
    truth = np.array([EQ5_TRUTH[t] for t in eq_terms])
    plain = fit_eq5(x_eq, y_bad, eps=EPS, terms=tuple(eq_terms))
    robust = fit_eq5(x_eq, y_bad, eps=EPS, terms=tuple(eq_terms), loss="soft_l1",
                     f_scale=2 * sigma)
    err_plain = np.abs([plain.coefficients[t] for t in eq_terms] - truth) / tol
    err_robust = np.abs([robust.coefficients[t] for t in eq_terms] - truth) / tol
    assert err_plain.max() > 1.0  # the outliers wreck the plain fit ...
    assert err_robust.max() < 1.5  # ... not the robust one (clean-data tolerance x 1.5)


STATES = ("theta1", "theta2", "delta2", "delta3")


def test_eq4_weighted_fit_recovers_reduced_model_coefficients() -> None:
    """SYNTHETIC data, seed 303: four states (theta3, delta1 frozen), heteroscedastic noise."""
    rng = np.random.default_rng(303)
    n = 600
    x = np.zeros((n, 6))
    x[:, 0] = rng.uniform(0.05, 3.1, n)  # rad
    x[:, 1] = rng.uniform(-0.1, 0.1, n)  # rad
    x[:, 4] = rng.uniform(-4, 4, n)  # mm
    x[:, 5] = rng.uniform(-25, 0, n)  # mm
    terms = select_terms(STATES)
    assert len(terms) == 4 + 10
    truth = {ld: rng.normal(0, 1, len(terms)) * s for ld, s in (("N02", 0.5), ("M03", 20.0))}
    # hand-built design: every product of the kept states
    idx = {"theta1": 0, "theta2": 1, "delta2": 4, "delta3": 5}
    cols = [x[:, idx[s]] for s in STATES]
    pairs = [(i, j) for i in range(4) for j in range(i, 4)]
    a = np.column_stack(cols + [cols[i] * cols[j] for i, j in pairs])
    sigma = np.where(rng.uniform(size=n) < 0.5, 0.02, 0.2)  # two noise classes
    loads = {}
    for ld, c in truth.items():
        # reorder the hand design's columns into the library's term order
        names = [f"a{idx[s] + 1}" for s in STATES] + [
            f"b{idx[STATES[i]] + 1}{idx[STATES[j]] + 1}" for i, j in pairs]
        order = [names.index(t) for t in terms]
        truth[ld] = c
        loads[ld] = a[:, order] @ c + rng.normal(0, 1, n) * sigma * (20 if ld == "M03" else 1)
    w = 1 / sigma**2
    fits = fit_eq4(x, loads, terms, weights=w)
    a_lib = a[:, order]
    for ld, fit in fits.items():
        s = 20 if ld == "M03" else 1
        cov = s**2 * np.linalg.inv(a_lib.T @ (w[:, None] * a_lib))
        tol = 5 * np.sqrt(np.diag(cov))
        assert np.all(np.abs(fit.coefficients - truth[ld]) < tol), ld
        r2, rmse = stats_by_hand(loads[ld], a_lib @ fit.coefficients)
        assert fit.r2 == pytest.approx(r2, abs=1e-12)
        assert fit.rmse == pytest.approx(rmse, rel=1e-9)
