"""The fit recovers known parameters from trials generated with them (noise, dropouts, outliers),
names an unidentifiable parameter, and its calibrated hinge-set file loads in the tools that take
a hinge set and reproduces the fitted trajectory.

Short windows and few parameters keep each fit to a few dozen simulations of 0.3 s.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from origami_sim.hinges.registry import load_hinge_model
from origami_sim.simulate import SimOptions, Simulation
from origami_twin.calibration.fit import FitSettings, fit
from origami_twin.calibration.outputs import write_hinge_set
from origami_twin.calibration.parameters import CATALOGUE, parameter_set
from origami_twin.calibration.trials import CalibrationTrial, load_trial
from origami_twin.calibration.twin import simulate_trial
from origami_twin.calibration.uncertainty import analyse
from origami_twin.calibration.validation import fitted_metrics
from origami_twin.trial import compare_trial

ROOT = Path(__file__).resolve().parents[1]
# Each fit is tens of short simulations: well under a minute on a quiet 2-core machine with
# today's engine, several minutes under heavy shared load; the timeout only guards a hang.
pytestmark = pytest.mark.timeout(1200)
WINDOW_S = 0.3
"""Fitted time after the release (s): the first part of the deployment, before the stop."""
TRUE = {"tape_modulus_scale": 1.08, "damping_4_3": 4.0e-3, "tape_peak_to_steady": 2.5,
        "preload_onset": math.radians(175.0), "preload_stiffness": 30.0, "damping_kapton": 1e-3,
        "stop_stiffness": 2000.0, "stop_damping": 1.5, "release_offset": 0.0}


@pytest.fixture(scope="module")
def base() -> CalibrationTrial:
    return load_trial(ROOT / "bags" / "cup_down_01")


def _generated(base: CalibrationTrial, seed: int) -> tuple[CalibrationTrial, np.ndarray]:
    """``base``'s stamps and release, with states simulated from TRUE plus noise, dropped frames
    and a few outliers; and the noise-free states."""
    values = {**{n: p.nominal for n, p in CATALOGUE.items()}, **TRUE,
              "initial_fold": base.initial_fold}
    sim = simulate_trial(base, values, "tape_spring", WINDOW_S)
    assert sim.error is None
    rng = np.random.default_rng(seed)
    sigma = np.full(7, math.radians(0.05))
    measured = sim.states + sigma * rng.standard_normal(sim.states.shape)
    measured[rng.random(len(measured)) < 0.05] = np.nan  # dropped frames
    spikes = rng.choice(np.nonzero((base.t > 0) & (base.t < WINDOW_S))[0], 3, replace=False)
    measured[spikes, 0] += math.radians(3.0)  # outliers (marker swaps)
    return dataclasses.replace(base, measured=measured, sigma=sigma), sim.states


def _settings() -> FitSettings:
    return FitSettings(window_s=WINDOW_S, screen=1, starts=1, max_nfev=12)


@pytest.fixture(scope="module")
def recovered(base: CalibrationTrial):
    trial, clean = _generated(base, seed=3)
    fixed = {k: v for k, v in TRUE.items() if k not in ("tape_modulus_scale", "damping_4_3",
                                                          "stop_damping")}
    pset = parameter_set(["tape_modulus_scale", "damping_4_3", "stop_damping"], fixed=fixed)
    result = fit([trial], pset, _settings())
    return trial, result, analyse(result), clean


def test_known_parameters_are_recovered_within_their_sigma(recovered) -> None:
    _, result, unc, clean = recovered
    est = unc.by_label()
    for name in ("tape_modulus_scale", "damping_4_3"):
        e = est[name]
        assert e.identifiable, (name, e.reason)
        assert e.sigma is not None and e.sigma > 0
        assert abs(e.value - TRUE[name]) <= 3 * e.sigma, (name, e.value, e.sigma)
    assert est["tape_modulus_scale"].sigma < 0.06  # determined: the prior sd is 0.25
    # The fitted trajectory follows the noise-free truth, not the outliers.
    err = result.sims[0].states[:, 0] - clean[:, 0]
    assert np.degrees(np.sqrt(np.nanmean(err**2))) < 0.05


def test_stop_damping_is_named_unidentifiable_before_the_stop(recovered) -> None:
    _, _, unc, _ = recovered
    e = unc.by_label()["stop_damping"]
    assert not e.identifiable and e.sigma is None
    assert "does not depend on it" in e.reason


def test_the_calibrated_file_loads_everywhere_and_reproduces_the_fit(recovered, tmp_path: Path,
                                                                     base: CalibrationTrial) -> None:
    trial, result, unc, _ = recovered
    path = write_hinge_set(tmp_path / "calibrated.yaml", result, unc, fitted_metrics(result),
                           trial=0)
    model = load_hinge_model(path)  # what the sim node, batch, campaign and report call
    assert model.lab_loads is not None and set(model.other_folds) == {"fold_1_4", "fold_2_1",
                                                                     "fold_3_2"}
    fitted = result.sims[0].states[:, 0]
    again = simulate_trial(trial, result.values(0), "tape_spring", WINDOW_S, hinge_set=path)
    np.testing.assert_allclose(again.states[:, 0], fitted, atol=1e-9, equal_nan=True)
    # The simulator's own API (the node's path), from the measured release state at 100 Hz.
    start = {"fold_4_3/theta1": -trial.initial_fold}  # the fit's start (offset fixed at 0)
    sim = Simulation.from_hinge_states(start, variant="4dof", hinge_set=str(path),
                                       options=SimOptions(duration=WINDOW_S, step=2.5e-4,
                                                          output_rate=500.0),
                                       root_pose=base.root_pose)
    run = sim.run()
    inside = (trial.t >= 0) & (trial.t <= run.t[-1])
    theta1 = np.interp(trial.t[inside], run.t, run.hinge_states()["fold_4_3/theta1"])
    assert np.max(np.abs(theta1 - fitted[inside])) < math.radians(0.01)
    # The batch comparison of the bag with --hinge-set <file> runs with the file's lab loads.
    res = compare_trial(ROOT / "bags" / "cup_down_01", hinge_set=str(path),
                        options=SimOptions(step=2.5e-4))
    assert res.error is None and math.isfinite(res.metrics["predicted/deployment_time_s"])


def test_a_held_out_trial_is_predicted_with_a_band(recovered, base: CalibrationTrial) -> None:
    from origami_twin.calibration.validation import predict_held_out

    _, result, _, _ = recovered
    held = predict_held_out(result, base, window_s=0.6)
    lo, hi = held.deploy_band_s
    assert lo <= held.metrics.deploy_predicted_s <= hi and hi - lo > 0
    # The generating values are the truth's shape with a 6 % stiffer tape: the prediction
    # deploys within a few ms of the measured bag, and the theta1 band brackets the prediction.
    assert abs(held.metrics.deploy_error_ms) < 25
    band = held.theta1_band_rad[(base.t >= 0) & (base.t <= 0.6)]
    assert np.all(band[:, 0] <= band[:, 1])


def test_the_residual_model_is_converged_in_its_output_rate_through_the_bounce(
    base: CalibrationTrial,
) -> None:
    """The residual model samples the engine's output grid (500 Hz) at the measured stamps.
    At the shipped trial's truth (synthetic, bags/README.md) fold 4-3 bounces on the deployed
    stop, where straight lines between the outputs cut the corner by up to 14 noise sigmas (a
    systematic residual the fit traded against the stop); the cubic Hermite with the engine's
    rates agrees with an eight times finer grid within one sigma in every state."""
    from origami_twin.calibration.run import TRUTH_KEYS
    from origami_twin.calibration.twin import EngineSettings

    truth = base.truth
    values = {**{n: p.nominal for n, p in CATALOGUE.items()},
              **{n: float(truth[key]) for n, key in TRUTH_KEYS.items() if key in truth},
              "release_offset": truth["release_time_s"] - base.release_s}
    coarse, fine = (simulate_trial(base, values, "tape_spring", 0.8,
                                   settings=EngineSettings(output_rate=rate)).states
                    for rate in (500.0, 4000.0))
    both = np.isfinite(coarse[:, 0]) & np.isfinite(fine[:, 0])
    assert both.sum() > 50
    worst = np.max(np.abs(coarse[both] - fine[both]), axis=0) / base.sigma
    assert np.all(worst < 1.0), worst


def test_the_release_offset_column_from_the_engines_rates_is_the_forward_difference(
    base: CalibrationTrial,
) -> None:
    """The fit's release-offset Jacobian column comes from the engine's rates on the measured
    stamps (-rate / sigma), without a simulation; through the deployed stop (where theta1
    turns fastest) it equals the forward difference of two simulations."""
    from origami_twin.calibration import fit as fit_module
    from origami_twin.calibration.twin import EngineSettings

    pset = parameter_set(["tape_modulus_scale", "release_offset"],
                         fixed={k: v for k, v in TRUE.items()
                                if k not in ("tape_modulus_scale", "release_offset")})
    settings = FitSettings(window_s=0.8, engine=EngineSettings(output_rate=2000.0))
    pb = fit_module.make_problem([base], pset, settings)
    ev = fit_module.Evaluator(pb, fit_module.serial_map)
    z = pb.to_z(pb.start)
    r0, sims0 = ev.residuals(pb.start)
    assert sims0[0].deployment_time is not None  # the window reaches the stop
    j = [p.name for p, _ in pb.columns].index("release_offset")
    fd = ev.jacobian(z, r0)[:, j]
    analytic = ev.jacobian(z, r0, sims0)[:, j]
    assert np.abs(fd).max() > 100  # sigmas per unit box: the column is not trivially small
    np.testing.assert_allclose(analytic, fd, rtol=0, atol=2e-3 * np.abs(fd).max())
