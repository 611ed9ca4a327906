"""Validation built in: per-trial metrics, held-out prediction with a band, leave-one-out, transfer.

A held-out trial is predicted with the shared parameters of a fit on OTHER trials and, for the
per-trial scatter parameters (tape stiffness, damping), the mean of the training trials'
estimates; its own start is the measured release state, its release offset the training mean
(the release detector's bias). The 95 % prediction band combines the training estimates'
population scatter (their sample covariance: what no prediction made before a trial can know)
and the fit's parameter covariance, propagated linearly through forward-difference sensitivities
of the held-out simulation; the band is Student-t with the training trials' degrees of freedom.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

from origami_twin.calibration.fit import (
    FitResult,
    FitSettings,
    MapFn,
    SimulationJob,
    fit,
    run_simulation_job,
    serial_map,
)
from origami_twin.calibration.parameters import ParameterSet
from origami_twin.calibration.trials import CalibrationTrial
from origami_twin.calibration.twin import SimulatedTrial


@dataclass
class TrialMetrics:
    """Predicted vs measured for one trial (deg, ms, s).

    Attributes:
        trial: trial name.
        orientation: ``cup_up`` / ``cup_down``.
        theta1_rmse_deg: fold 4-3 theta1 RMSE over [release, window end] (deg).
        deploy_measured_s, deploy_predicted_s: deployment times after the release (s).
        deploy_error_ms: predicted - measured (ms), NaN when the prediction never deploys.
        overshoot_measured_deg, overshoot_predicted_deg: the largest theta1 over the window
            (deg): positive past the flat deployed sheet, negative = stops that far short of it.
        position_rmse_mm: RMS over the window and the four panels of the distance between the
            predicted and the measured panel origins (mm); NaN when either has no positions.
    """

    trial: str
    orientation: str
    theta1_rmse_deg: float
    deploy_measured_s: float
    deploy_predicted_s: float
    deploy_error_ms: float
    overshoot_measured_deg: float
    overshoot_predicted_deg: float
    position_rmse_mm: float = float("nan")


def trial_metrics(trial: CalibrationTrial, sim: SimulatedTrial, window_s: float) -> TrialMetrics:
    """Metrics of ``sim`` against ``trial`` over [0, ``window_s``] after the release."""
    inside = (trial.t >= 0) & (trial.t <= window_s)
    meas, pred = trial.measured[inside, 0], sim.states[inside, 0]
    ok = np.isfinite(meas)
    err = np.where(np.isfinite(pred[ok]), pred[ok] - meas[ok], np.nan)
    rmse = float(np.degrees(np.sqrt(np.mean(err * err)))) if ok.any() else float("nan")
    measured = trial.deployment_time
    predicted = sim.deployment_time
    position_rmse = float("nan")
    if trial.panel_positions is not None and sim.panel_positions is not None:
        dist = np.linalg.norm(sim.panel_positions[inside] - trial.panel_positions[inside], axis=2)
        dist = dist[np.isfinite(trial.panel_positions[inside, :, 0])]
        # A sample the prediction did not reach (divergence) counts as missing, not as zero.
        if dist.size and np.isfinite(dist).all():
            position_rmse = float(np.sqrt(np.mean(dist**2)) * 1e3)
    return TrialMetrics(
        trial=trial.name, orientation=trial.orientation, theta1_rmse_deg=rmse,
        deploy_measured_s=measured,
        deploy_predicted_s=float("nan") if predicted is None else predicted,
        deploy_error_ms=float("nan") if predicted is None else (predicted - measured) * 1e3,
        overshoot_measured_deg=float(np.degrees(np.nanmax(meas))),
        overshoot_predicted_deg=float(np.degrees(np.nanmax(pred))) if np.isfinite(pred).any()
        else float("nan"),
        position_rmse_mm=position_rmse,
    )


def fitted_metrics(result: FitResult) -> list[TrialMetrics]:
    """Metrics of every fitted trial at the estimate (the fit to itself)."""
    pb = result.problem
    return [trial_metrics(t, s, w) for t, s, w in zip(pb.trials, result.sims, pb.windows,
                                                      strict=True)]


@dataclass
class HeldOut:
    """A trial predicted by a fit it was not part of.

    Attributes:
        metrics: predicted vs measured.
        deploy_band_s: (low, high) 95 % prediction band of the deployment time (s after release).
        inside_band: whether the measured deployment time lies in the band.
        theta1_band_rad: (n, 2) 95 % band of theta1 on the trial's stamps (rad).
        sim: the central prediction.
        values: the catalogue values (SI) it was predicted with.
        uncalibrated: metrics of the a-priori twin on the same trial, when computed.
    """

    metrics: TrialMetrics
    deploy_band_s: tuple[float, float]
    inside_band: bool
    theta1_band_rad: np.ndarray
    sim: SimulatedTrial
    values: dict[str, float]
    uncalibrated: TrialMetrics | None = None


def population(result: FitResult) -> tuple[dict[str, float], np.ndarray, list[str]]:
    """Values (SI) for a trial the fit has not seen, and the scatter of the per-trial ones.

    Returns ``(values, covariance, names)``: the catalogue values with the shared estimates and
    the means of the per-trial ones ``names`` (all but the initial fold; the release offset's
    mean is the detector's bias), and their sample covariance (SI) over the training trials
    inflated by the uncertainty of the mean (zero with one training trial: no scatter is known).
    """
    pb = result.problem
    names = [p.name for p in pb.pset.per_trial if p.name != "initial_fold"]
    per = np.array([[result.values(i)[n] for n in names] for i in range(len(pb.trials))])
    values = result.shared_values()
    values.update({n: float(v) for n, v in zip(names, per.mean(axis=0), strict=True)})
    k = per.shape[0]
    cov = (np.cov(per.T, ddof=1).reshape(len(names), len(names)) * (1 + 1 / k) if k > 1
           else np.zeros((len(names), len(names))))
    return values, cov, names


def predict_held_out(
    result: FitResult,
    trial: CalibrationTrial,
    *,
    window_s: float | None = None,
    map_fn: MapFn = serial_map,
    step: float = 0.02,
) -> HeldOut:
    """Predict ``trial`` from ``result`` (a fit on other trials), with its 95 % band."""
    pb = result.problem
    values, cov_pop, names = population(result)
    values["initial_fold"] = trial.initial_fold
    window = window_s if window_s is not None else trial.deployment_time + pb.settings.margin_s
    window = min(window, float(trial.t[-1]))
    shared = [(j, p.name) for j, (p, i) in enumerate(pb.columns) if i is None]
    scatter = [n for n in names if n != "release_offset"]
    offsets_ok = "release_offset" in names
    directions = [n for _, n in shared] + scatter + (["release_offset"] if offsets_ok else [])
    # Covariance over `directions`: the shared parameters' (from the fit) and the population's.
    from origami_twin.calibration.uncertainty import analyse

    unc = analyse(result)
    n_s = len(shared)
    cov = np.zeros((len(directions), len(directions)))
    idx = [j for j, _ in shared]
    cov[:n_s, :n_s] = unc.covariance[np.ix_(idx, idx)]
    pop_index = [names.index(n) for n in directions[n_s:]]
    cov[n_s:, n_s:] = cov_pop[np.ix_(pop_index, pop_index)]
    hs = []
    for n in directions:
        par_span = pb.pset.values()[n]  # scale of the step: the value, or 1 ms for an offset
        hs.append(max(abs(par_span) * step, 1e-3 if n == "release_offset" else 1e-9))
    tasks = [dict(values)] + [dict(values, **{n: values[n] + h}) for n, h in
                              zip(directions, hs, strict=True)]
    jobs = [SimulationJob(trial, v, pb.pset.law, window, pb.settings.engine) for v in tasks]
    sims = map_fn(run_simulation_job, jobs)
    centre = sims[0]
    metrics = trial_metrics(trial, centre, window)
    d0 = centre.deployment_time
    dof = max(1, len(pb.trials) - 1)
    q = float(stats.t.ppf(0.975, dof))
    if d0 is None:
        band = (float("nan"), float("nan"))
        theta_band = np.full((trial.t.size, 2), np.nan)
    else:
        g = np.array([((s.deployment_time if s.deployment_time is not None else np.nan) - d0) / h
                      for s, h in zip(sims[1:], hs, strict=True)])
        g = np.nan_to_num(g)
        sd = float(np.sqrt(max(g @ cov @ g, 0.0)))
        band = (d0 - q * sd, d0 + q * sd)
        G = np.stack([(s.states[:, 0] - centre.states[:, 0]) / h for s, h in
                      zip(sims[1:], hs, strict=True)], axis=1)
        G = np.nan_to_num(G)
        sd_t = np.sqrt(np.clip(np.einsum("ij,jk,ik->i", G, cov, G), 0.0, None))
        theta_band = np.column_stack([centre.states[:, 0] - q * sd_t,
                                      centre.states[:, 0] + q * sd_t])
    inside = bool(band[0] <= trial.deployment_time <= band[1])
    return HeldOut(metrics, band, inside, theta_band, centre, values)


def uncalibrated_metrics(trial: CalibrationTrial, window_s: float | None = None,
                         margin_s: float = 0.25) -> TrialMetrics:
    """Metrics of the a-priori twin (the default ``physical`` hinge set, free-floating)."""
    from origami_twin.calibration.twin import apriori_trial

    window = window_s if window_s is not None else trial.deployment_time + margin_s
    window = min(window, float(trial.t[-1]))
    return trial_metrics(trial, apriori_trial(trial, window), window)


def leave_one_out(
    trials: Sequence[CalibrationTrial],
    pset: ParameterSet,
    settings: FitSettings | None = None,
    *,
    map_fn: MapFn = serial_map,
    warm: FitResult | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[HeldOut]:
    """Each trial predicted by a joint fit of the others (warm-started from ``warm`` if given)."""
    settings = settings or FitSettings()
    out = []
    for i, held in enumerate(trials):
        train = [t for k, t in enumerate(trials) if k != i]
        res = fit(train, pset, _warm_settings(settings, warm), map_fn, progress,
                  start=_warm_start(warm, train))
        out.append(predict_held_out(res, held, map_fn=map_fn))
    return out


def transfer(
    trials: Sequence[CalibrationTrial],
    pset: ParameterSet,
    settings: FitSettings | None = None,
    *,
    map_fn: MapFn = serial_map,
    warm: FitResult | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict[str, list[HeldOut]]:
    """Fit on one orientation, predict the other: ``{"cup_down->cup_up": [...], ...}``."""
    settings = settings or FitSettings()
    out: dict[str, list[HeldOut]] = {}
    for src, dst in (("cup_down", "cup_up"), ("cup_up", "cup_down")):
        train = [t for t in trials if t.orientation == src]
        test = [t for t in trials if t.orientation == dst]
        if not train or not test:
            continue
        res = fit(train, pset, _warm_settings(settings, warm), map_fn, progress,
                  start=_warm_start(warm, train))
        out[f"{src}->{dst}"] = [predict_held_out(res, t, map_fn=map_fn) for t in test]
    return out


def _warm_settings(settings: FitSettings, warm: FitResult | None) -> FitSettings:
    from dataclasses import replace

    return settings if warm is None else replace(settings, screen=1, starts=1)


def _warm_start(warm: FitResult | None, train: Sequence[CalibrationTrial]) -> dict[str, float] | None:
    """Start values by unknown label from a fit of a superset of ``train``."""
    if warm is None:
        return None
    names = {t.name for t in train}
    return {warm.problem.label(j): float(v) for j, v in enumerate(warm.x)
            if warm.problem.columns[j][1] is None
            or warm.problem.trials[warm.problem.columns[j][1]].name in names}
