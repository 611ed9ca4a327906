"""The fit's machinery (joint layout, multi-start, covariance, leave-one-out, transfer, posterior)
on a closed-form stand-in for the engine, so it runs in seconds.

The stand-in deploys theta1 from -initial_fold as a cosine quarter-wave whose rate grows with the
tape modulus scale and falls with the fold 4-3 damping, starting at the release offset; the
Kapton folds follow at fixed ratios. Trials are generated with per-trial stiffness scatter, so a
held-out trial's deployment time scatters like the campaign's.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from origami_twin.calibration import fit as fit_module
from origami_twin.calibration import validation
from origami_twin.calibration.fit import FitSettings, fit
from origami_twin.calibration.parameters import parameter_set
from origami_twin.calibration.posterior import sample_posterior
from origami_twin.calibration.trials import CalibrationTrial, deployment_time
from origami_twin.calibration.twin import SimulatedTrial
from origami_twin.calibration.uncertainty import analyse

NOISE = math.radians(0.05)


def _states(t: np.ndarray, v: dict[str, float]) -> np.ndarray:
    rate = 2.0 * v["tape_modulus_scale"] / (1.0 + 100.0 * v["damping_4_3"])
    phase = np.clip((t - v["release_offset"]) * rate, 0.0, math.pi / 2)
    theta1 = -v["initial_fold"] * np.cos(phase)
    return np.column_stack([theta1, 0 * theta1, 0 * theta1, 0 * theta1, -0.5 * theta1,
                            0.3 * theta1, 0.2 * theta1])


def fake_simulate(trial, values, law, window_s, *, settings=None, model=None, hinge_set=None):
    states = _states(trial.t, values)
    states[trial.t > window_s] = np.nan
    return SimulatedTrial(states, deployment_time(trial.t, states[:, 0], trial.deploy_threshold_rad))


def _trial(name: str, orientation: str, scale: float, fold_deg: float, offset: float,
           rng: np.random.Generator) -> CalibrationTrial:
    t = np.arange(-0.3, 1.2, 0.01)
    truth = {"tape_modulus_scale": scale, "damping_4_3": 4e-3, "release_offset": offset,
             "initial_fold": math.radians(fold_deg)}
    measured = _states(t, truth) + NOISE * rng.standard_normal((t.size, 7))
    measured[rng.random(t.size) < 0.05] = np.nan
    return CalibrationTrial(
        name=name, orientation=orientation, bag=Path(name), sha256="0" * 64, t=t,
        measured=measured, sigma=np.full(7, NOISE), release_s=0.3,
        release_state={"fold_4_3/theta1": -math.radians(fold_deg) + 0.0},
        root_pose=(np.eye(3), np.zeros(3)), gravity_m_per_s2=None, offload_line_length_m=None,
        truth={"tape_stiffness_scale": scale, "fold_4_3_damping_n_m_s_per_rad": 4e-3,
               "initial_fold_rad": math.radians(fold_deg), "release_time_s": 0.3 + offset})


@pytest.fixture
def trials(monkeypatch: pytest.MonkeyPatch) -> list[CalibrationTrial]:
    monkeypatch.setattr(fit_module, "simulate_trial", fake_simulate)
    rng = np.random.default_rng(7)
    scales = 1.0 + 0.06 * rng.standard_normal(6)
    return [_trial(f"{o}_{k}", o, s, 179.0 if o == "cup_down" else 177.0, 0.004, rng)
            for (o, k), s in zip([(o, k) for o in ("cup_down", "cup_up") for k in (1, 2, 3)],
                                 scales, strict=True)]


PSET = dict(names=["damping_4_3", "tape_modulus_scale", "initial_fold", "release_offset"],
            per_trial=["tape_modulus_scale"])


def test_joint_fit_recovers_per_trial_scatter_and_names_a_degenerate_parameter(trials) -> None:
    pset = parameter_set(**PSET, fixed={"damping_kapton": 1e-3})
    res = fit(trials, pset, FitSettings(window_s=0.9, screen=4, starts=2, max_nfev=60))
    unc = analyse(res)
    est = unc.by_label()
    # The stand-in only sees modulus / (1 + 100 damping): a shared damping and the per-trial
    # moduli are one degenerate family, and the analysis must say so rather than give a sigma.
    e = est["damping_4_3"]
    assert not e.identifiable and e.sigma is None and "combination" in e.reason
    for t in trials:
        e = est[f"tape_modulus_scale[{t.name}]"]
        assert not e.identifiable and "combination" in e.reason
        assert est[f"release_offset[{t.name}]"].identifiable
    # The ratio the data do determine is recovered for every trial.
    for i, t in enumerate(trials):
        v = res.values(i)
        ratio = v["tape_modulus_scale"] / (1 + 100 * v["damping_4_3"])
        assert ratio == pytest.approx(t.truth["tape_stiffness_scale"] / 1.4, rel=0.01)


def test_leave_one_out_transfer_and_posterior_bands(trials) -> None:
    pset = parameter_set(["tape_modulus_scale", "initial_fold", "release_offset"],
                         per_trial=["tape_modulus_scale"], fixed={"damping_4_3": 4e-3})
    settings = FitSettings(screen=2, starts=1, max_nfev=40)  # window: deployment + margin
    warm = fit(trials, pset, settings)
    unc = analyse(warm)
    for e in unc.estimates:
        assert e.identifiable, e
    truth = {t.name: t.truth["tape_stiffness_scale"] for t in trials}
    inside = [abs(e.value - truth[e.trial]) <= 2 * e.sigma for e in unc.estimates
              if e.name == "tape_modulus_scale"]
    assert np.mean(inside) >= 0.5
    held = validation.leave_one_out(trials, pset, settings, warm=warm)
    assert len(held) == len(trials)
    assert np.mean([h.inside_band for h in held]) >= 0.8  # bands carry the stiffness scatter
    for h in held:
        assert h.deploy_band_s[1] - h.deploy_band_s[0] > 0
    moved = validation.transfer(trials, pset, settings, warm=warm)
    assert set(moved) == {"cup_down->cup_up", "cup_up->cup_down"}
    post = sample_posterior(warm, unc, steps=30, burn=10, draws=10)
    assert post.samples.shape[1] == warm.problem.n and 0 < post.acceptance < 1
    lo, mid, hi = post.deploy_band_s["cup_down_1"]
    assert lo <= mid <= hi


@pytest.mark.parametrize("loss", ["linear", "soft_l1", "huber", "cauchy", "arctan"])
def test_candidates_are_ranked_by_the_cost_least_squares_minimises(loss: str) -> None:
    """The screening ranks its candidates by the cost ``least_squares`` reports, so they are
    ranked on the scale the local runs minimise (robust loss, f_scale, priors)."""
    from scipy.optimize import least_squares

    rng = np.random.default_rng(1)
    r = np.concatenate([rng.standard_normal(50), [40.0, -25.0]])  # two outliers
    settings = FitSettings(loss=loss, f_scale=5.0)
    res = least_squares(lambda z: r + 0.0 * z, np.zeros(1), loss=loss, f_scale=5.0, max_nfev=1)
    assert fit_module._robust_cost(r, settings) == pytest.approx(res.cost, rel=1e-12)
