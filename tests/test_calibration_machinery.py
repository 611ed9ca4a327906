"""The fit's machinery (joint layout, multi-start, covariance, leave-one-out, transfer, posterior)
on a closed-form stand-in for the engine, so it runs in seconds.

The stand-in deploys theta1 from -initial_fold as a cosine quarter-wave whose rate grows with the
tape modulus scale and falls with the fold 4-3 damping, starting at the release offset; the
Kapton folds follow at fixed ratios. Trials are generated with per-trial stiffness scatter, so a
held-out trial's deployment time scatters like the campaign's.
"""

from __future__ import annotations

import dataclasses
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


RATIOS = np.array([1.0, 0.0, 0.0, 0.0, -0.5, 0.3, 0.2])
"""Each contract state of the stand-in as a multiple of theta1."""


def _states(t: np.ndarray, v: dict[str, float], derivative: bool = False) -> np.ndarray:
    """The stand-in's states at ``t`` (or, with ``derivative``, their time derivatives)."""
    rate = 2.0 * v["tape_modulus_scale"] / (1.0 + 100.0 * v["damping_4_3"])
    raw = (t - v["release_offset"]) * rate
    phase = np.clip(raw, 0.0, math.pi / 2)
    moving = (raw > 0.0) & (raw < math.pi / 2)
    theta1 = (v["initial_fold"] * rate * np.sin(phase) * moving if derivative
              else -v["initial_fold"] * np.cos(phase))
    return theta1[:, None] * RATIOS


def fake_simulate(trial, values, law, window_s, *, settings=None, model=None, hinge_set=None):
    states = _states(trial.t, values)
    rates = _states(trial.t, values, derivative=True)
    states[trial.t > window_s] = rates[trial.t > window_s] = np.nan
    return SimulatedTrial(states, deployment_time(trial.t, states[:, 0], trial.deploy_threshold_rad),
                          rates=rates)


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


def test_a_fit_to_the_noise_skips_its_other_starts(trials) -> None:
    """The second start runs only while the first has not fitted the data to their noise."""
    pset = parameter_set(**PSET, fixed={"damping_kapton": 1e-3})
    settings = FitSettings(window_s=0.9, screen=4, starts=2, max_nfev=60)
    res = fit(trials, pset, settings)
    assert len(res.starts) == 1
    assert fit_module.reduced_chi2(res.problem, res.residuals)[0] < 1.5
    every = fit(trials, pset, dataclasses.replace(settings, good_fit_chi2=None))
    assert len(every.starts) == 2
    # Noise three times the stated sigma: reduced chi-square about 9, every start runs.
    understated = [dataclasses.replace(t, sigma=t.sigma / 3.0) for t in trials]
    assert len(fit(understated, pset, settings).starts) == 2


def test_the_release_offset_column_is_the_forward_difference_without_a_simulation(trials) -> None:
    """The analytic release-offset column (-rate / sigma) equals the forward difference."""
    pset = parameter_set(**PSET, fixed={"damping_kapton": 1e-3})
    pb = fit_module.make_problem(trials, pset, FitSettings(window_s=0.9))
    ev = fit_module.Evaluator(pb, fit_module.serial_map)
    z = pb.to_z(pb.start)
    r0, sims0 = ev.residuals(pb.start)
    fd = ev.jacobian(z, r0)
    before = ev.evaluations
    analytic = ev.jacobian(z, r0, sims0)
    cols = [j for j, (p, i) in enumerate(pb.columns) if p.name == "release_offset"]
    assert len(cols) == len(trials)
    assert ev.evaluations - before == sum(
        len(trials) if i is None else 1 for p, i in pb.columns if p.name != "release_offset")
    for j in cols:
        assert np.linalg.norm(fd[:, j]) > 0
        np.testing.assert_allclose(analytic[:, j], fd[:, j], rtol=0,
                                   atol=1e-4 * np.abs(fd[:, j]).max())
    others = [j for j in range(pb.n) if j not in cols]
    np.testing.assert_array_equal(analytic[:, others], fd[:, others])


def test_the_secant_update_keeps_each_trial_to_its_own_unknowns(trials) -> None:
    """Broyden's update per trial block: the new Jacobian maps the step onto the residual change
    it caused (the secant condition) in every trial's rows, and a trial's rows never gain a
    column of another trial's unknowns; the prior rows stay as they are."""
    pset = parameter_set(["tape_modulus_scale", "damping_4_3", "initial_fold"],
                         per_trial=["tape_modulus_scale"])
    pb = fit_module.make_problem(trials, pset, FitSettings(window_s=0.9))
    ev = fit_module.Evaluator(pb, fit_module.serial_map)
    z0 = pb.to_z(pb.start)
    r0, sims0 = ev.residuals(pb.start)
    J0 = ev.jacobian(z0, r0, sims0)
    dz = 0.01 * np.random.default_rng(2).standard_normal(pb.n)
    r1, sims1 = ev.residuals(pb.to_x(z0 + dz))
    J1 = fit_module.broyden_update(pb, J0, dz, r1 - r0, sims1)
    offsets = pb.row_offsets()
    for i in range(len(trials)):
        rows = slice(offsets[i], offsets[i + 1])
        own = [j for j, (_, owner) in enumerate(pb.columns) if owner in (None, i)]
        other = [j for j in range(pb.n) if j not in own]
        np.testing.assert_allclose(J1[rows][:, own] @ dz[own], (r1 - r0)[rows], atol=1e-9)
        assert not np.any(J1[rows][:, other])
        assert not np.allclose(J1[rows], J0[rows])  # the step did move this block
    np.testing.assert_array_equal(J1[offsets[-1]:], J0[offsets[-1]:])


def test_the_horizon_continuation_fits_the_shorter_windows_first(trials, monkeypatch) -> None:
    """Each local run simulates its trials through ``deployment + horizon`` first (shorter
    than the full window), then over the full window, and reaches the optimum of the fit
    without horizons; a horizon at or past every full window adds no stage."""
    windows: list[tuple[str, float]] = []

    def recording(trial, values, law, window_s, **kwargs):
        windows.append((trial.name, window_s))
        return fake_simulate(trial, values, law, window_s, **kwargs)

    monkeypatch.setattr(fit_module, "simulate_trial", recording)
    pset = parameter_set(["tape_modulus_scale", "initial_fold", "release_offset"],
                         per_trial=["tape_modulus_scale"], fixed={"damping_4_3": 4e-3})
    plain = fit(trials, pset, FitSettings(screen=2, starts=1, max_nfev=60, horizons_s=()))
    full = {t.name: w for t, w in zip(trials, plain.problem.windows, strict=True)}
    assert {w for name, w in windows} == set(full.values())
    windows.clear()
    staged = fit(trials, pset, FitSettings(screen=2, starts=1, max_nfev=60, horizons_s=(0.0,)))
    short = {t.name: t.deployment_time for t in trials}  # the data end 0.04-0.13 s after it
    assert all(short[t.name] < full[t.name] for t in trials)
    kinds = [("short" if w == pytest.approx(short[n]) else "full" if w == full[n] else "other")
             for n, w in windows]
    assert "other" not in kinds
    n_screen = 2 * len(trials)  # the screening runs over the full window
    assert kinds[:n_screen] == ["full"] * n_screen
    first_full = kinds.index("full", n_screen)
    assert first_full > n_screen and set(kinds[n_screen:first_full]) == {"short"}
    assert set(kinds[first_full:]) == {"full"}  # then the full window to the end
    assert staged.evaluations == len(windows)
    np.testing.assert_allclose(staged.x, plain.x, rtol=1e-3)
    assert staged.cost == pytest.approx(plain.cost, rel=1e-3)
    windows.clear()
    fit(trials, pset, FitSettings(screen=2, starts=1, max_nfev=60, horizons_s=(5.0,)))
    assert {w for name, w in windows} == set(full.values())
