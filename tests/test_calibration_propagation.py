"""A fit that holds values handed over by a previous fit carries their uncertainty.

The self-fit of a trial holds the shared shape (here the stiffness of the fold-closure preload,
which acts from the release) at a joint calibration's estimate; its own covariance is
conditional on that value. The two-stage
covariance adds ``S C_f S^T`` with ``S = dx/df`` from the normal equations. The test checks the
sensitivity against an independent computation, a second fit with the fixed value moved, and
that the propagated sigmas are the conditional ones widened by exactly that term.

Short windows and two parameters keep each fit to a few dozen simulations of 0.3 s.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from origami_twin.calibration.fit import FitSettings, fit
from origami_twin.calibration.parameters import CATALOGUE, parameter_set
from origami_twin.calibration.trials import CalibrationTrial, load_trial
from origami_twin.calibration.twin import simulate_trial
from origami_twin.calibration.uncertainty import (
    ParameterEstimate,
    Uncertainty,
    analyse,
    fixed_sensitivity,
    propagate_fixed,
)

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.timeout(1200)  # tens of short simulations; guards a hang only
WINDOW_S = 0.3
TRUE = {"tape_modulus_scale": 1.08, "damping_4_3": 4.0e-3, "tape_peak_to_steady": 2.5,
        "preload_onset": math.radians(175.0), "preload_stiffness": 30.0, "damping_kapton": 1e-3,
        "stop_stiffness": 2000.0, "stop_damping": 1.5, "release_offset": 0.0}
ESTIMATED = ("tape_modulus_scale", "damping_4_3")
HANDED = "preload_stiffness"
SIGMA = 0.3
"""The handed-over preload stiffness's sd in the 'previous fit' (N*m/rad)."""
MOVE = 0.1
"""The refit's change of the handed-over value (N*m/rad): small, the check is of first order
(a 1 N*m/rad move already drives the damping onto its zero bound in this short window)."""


@pytest.fixture(scope="module")
def trial() -> CalibrationTrial:
    """cup_down_01's stamps and release, states simulated from TRUE plus 0.05 deg noise."""
    base = load_trial(ROOT / "bags" / "cup_down_01")
    values = {**{n: p.nominal for n, p in CATALOGUE.items()}, **TRUE,
              "initial_fold": base.initial_fold}
    sim = simulate_trial(base, values, "tape_spring", WINDOW_S)
    assert sim.error is None
    sigma = np.full(7, math.radians(0.05))
    noise = sigma * np.random.default_rng(11).standard_normal(sim.states.shape)
    return dataclasses.replace(base, measured=sim.states + noise, sigma=sigma)


def _fit(trial: CalibrationTrial, preload: float):
    fixed = {k: v for k, v in TRUE.items() if k not in ESTIMATED} | {HANDED: preload}
    settings = FitSettings(window_s=WINDOW_S, screen=1, starts=1, max_nfev=25, loss="linear")
    return fit([trial], parameter_set(ESTIMATED, fixed=fixed), settings)


@pytest.fixture(scope="module")
def fits(trial):
    return _fit(trial, TRUE[HANDED]), _fit(trial, TRUE[HANDED] + MOVE)


def _upstream(value: float) -> Uncertainty:
    """A previous fit's output: the preload stiffness estimated at ``value`` with sd SIGMA."""
    est = ParameterEstimate(HANDED, HANDED, None, "N*m/rad", 1.0, value, SIGMA, True, "", False)
    return Uncertainty([est], np.array([[SIGMA**2]]), np.ones((1, 1)), 1.0, 100)


def test_the_sensitivity_to_a_fixed_value_is_what_a_refit_shows(fits) -> None:
    a, b = fits
    S = fixed_sensitivity(a, [HANDED])[:, 0]
    moved = (b.x - a.x) / MOVE
    for j, name in enumerate(ESTIMATED):
        # The refit moves the estimate by more than its own sigma (the handed-over value
        # matters), and the normal equations predict that move (measured: within 2 %).
        assert abs(moved[j]) * MOVE > analyse(a).estimates[j].sigma, name
        assert abs(S[j] - moved[j]) <= 0.1 * abs(moved[j]), (name, S[j], moved[j])


def test_propagated_sigmas_widen_by_the_handed_over_uncertainty(fits) -> None:
    a, _ = fits
    cond = analyse(a)
    full = propagate_fixed(a, cond, _upstream(TRUE[HANDED]))
    assert full.propagated == (HANDED,)
    S = fixed_sensitivity(a, [HANDED])[:, 0]
    for j, (c, f) in enumerate(zip(cond.estimates, full.estimates, strict=True)):
        assert f.sigma > c.sigma
        assert f.sigma == pytest.approx(math.hypot(c.sigma, S[j] * SIGMA), rel=1e-9)
    # The cross term too: both estimates move with the same handed-over value.
    np.testing.assert_allclose(full.covariance - cond.covariance,
                               np.outer(S, S) * SIGMA**2, rtol=1e-9, atol=0.0)


def test_a_value_the_previous_fit_did_not_hand_over_carries_nothing(fits) -> None:
    a, _ = fits
    cond = analyse(a)
    other = propagate_fixed(a, cond, _upstream(TRUE[HANDED] + 1.0))  # not the value this fit held
    assert other.propagated == ()
    assert [e.sigma for e in other.estimates] == [e.sigma for e in cond.estimates]
