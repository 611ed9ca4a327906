"""A whole calibration as one call, and the two twins the demo shows beside the a-priori one.

:func:`calibrate` loads the trials, fits, analyses the uncertainty, optionally samples the
posterior and validates (leave-one-out, transfer between orientations), then writes everything
to an output folder: ``calibrated.yaml`` (the hinge set), ``calibration.json``, the PNGs and
``calibration.rrd``.

:func:`demo_twins` gives the demo (a) the twin calibrated on the OTHER trials (leave-one-out:
what the twin would have predicted before the test) and (b) the twin fitted to the trial itself,
as hinge-set files.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from origami_twin.calibration import diagnostics, outputs
from origami_twin.calibration.fit import FitResult, FitSettings, MapFn, fit, serial_map
from origami_twin.calibration.parameters import (
    DEFAULT_JOINT_FIT,
    DEFAULT_SELF_FIT,
    PER_TRIAL_SCATTER,
    ParameterSet,
    parameter_set,
)
from origami_twin.calibration.trials import CalibrationTrial, load_trial
from origami_twin.calibration.twin import apriori_trial
from origami_twin.calibration.uncertainty import Uncertainty, analyse, propagate_fixed
from origami_twin.calibration.validation import (
    HeldOut,
    TrialMetrics,
    fitted_metrics,
    leave_one_out,
    transfer,
    trial_metrics,
    uncalibrated_metrics,
)


def default_parameters(n_trials: int) -> ParameterSet:
    """The default estimate: the joint set for several trials, the self-fit set for one."""
    if n_trials > 1:
        return parameter_set(DEFAULT_JOINT_FIT, per_trial=PER_TRIAL_SCATTER)
    return parameter_set(DEFAULT_JOINT_FIT)


@dataclass
class Calibration:
    """Everything one calibration produced."""

    result: FitResult
    uncertainty: Uncertainty
    metrics: list[TrialMetrics]
    apriori: list[TrialMetrics]
    held_out: dict[str, list[HeldOut]] = field(default_factory=dict)
    posterior: Any = None
    files: dict[str, Path] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)


TRUTH_KEYS = {"tape_modulus_scale": "tape_stiffness_scale",
              "tape_peak_to_steady": "tape_peak_to_steady",
              "damping_4_3": "fold_4_3_damping_n_m_s_per_rad",
              "damping_kapton": "kapton_damping_n_m_s_per_rad", "initial_fold": "initial_fold_rad",
              "preload_onset": "closure_preload_from_rad",
              "preload_stiffness": "closure_preload_stiffness_n_m_per_rad",
              "stop_angle": "stop_angle_rad", "stop_stiffness": "stop_stiffness_n_m_per_rad",
              "stop_damping": "stop_damping_n_m_s_per_rad",
              "offload_line_length": "offload_line_length_m"}
"""Catalogue parameter -> its key (SI) in a synthetic trial's ``truth.yaml``. The release offset
is the truth's ``release_time_s`` minus the detected release; the tapes' pre-buckling scale is 1."""


def truth_check(result: FitResult, unc: Uncertainty) -> list[dict[str, Any]]:
    """For synthetic trials: each identifiable estimate against its truth (inside 2 sigma?)."""
    rows = []
    pb = result.problem
    for e, (_, owner) in zip(unc.estimates, pb.columns, strict=True):
        trials = [pb.trials[owner]] if owner is not None else list(pb.trials)
        for t in trials:
            if not t.truth:
                continue
            if e.name == "release_offset":  # both since the first stamp (= start_stamp_ns)
                truth = float(t.truth["release_time_s"]) - t.release_s
            elif e.name == "tape_prebuckling_scale" and "tape_stiffness_scale" in t.truth:
                truth = 1.0  # the truth tapes' pre-buckling stiffness is the default E I / L
            elif e.name in TRUTH_KEYS and TRUTH_KEYS[e.name] in t.truth:
                truth = float(t.truth[TRUTH_KEYS[e.name]])
            else:
                continue
            inside = None if e.sigma is None else bool(abs(e.value - truth) <= 2 * e.sigma)
            rows.append({"parameter": e.label, "trial": t.name, "unit": e.unit,
                         "estimate": e.value / e.scale, "truth": truth / e.scale,
                         "sigma": None if e.sigma is None else e.sigma / e.scale,
                         "identifiable": e.identifiable, "inside_2sigma": inside})
            if owner is None:
                break  # a shared parameter has one truth when the trials share it
    return rows


def calibrate(
    bags: Sequence[str | Path] | Sequence[CalibrationTrial],
    pset: ParameterSet | None = None,
    settings: FitSettings | None = None,
    out_dir: str | Path | None = None,
    *,
    validate: Sequence[str] = (),
    mcmc: dict[str, int] | None = None,
    map_fn: MapFn = serial_map,
    progress: Callable[[str], None] | None = None,
    command: str = "",
    plots: bool = True,
    upstream: Uncertainty | None = None,
) -> Calibration:
    """Calibrate on ``bags`` and write the outputs to ``out_dir`` (see the module docstring).

    Args:
        bags: trial bag directories (or already loaded trials).
        pset: what to estimate (default :func:`default_parameters`).
        settings: fit settings.
        out_dir: where to write; None writes nothing.
        validate: any of ``loo`` (leave-one-trial-out) and ``transfer`` (between orientations).
        mcmc: emcee settings (``walkers``, ``steps``, ``burn``, ``draws``), None to skip.
        map_fn: ``map``-like callable for the independent simulations.
        progress: one line per stage.
        command: the command line, for the provenance.
        plots: write the PNGs and the Rerun recording.
        upstream: the uncertainty of the fit whose estimates ``pset`` holds fixed (a joint
            calibration's shared shape): the reported sigmas then include what those values
            are unsure of (:func:`.uncertainty.propagate_fixed`), not only this fit's share.
    """
    say = progress or (lambda _line: None)
    trials = [b if isinstance(b, CalibrationTrial) else load_trial(b) for b in bags]
    pset = pset or default_parameters(len(trials))
    settings = settings or FitSettings()
    say(f"calibrating {len(pset.estimate)} parameters ({len(pset.shared)} shared) on "
        f"{len(trials)} trial(s): {', '.join(t.name for t in trials)}")
    result = fit(trials, pset, settings, map_fn, say)
    unc = analyse(result)
    if upstream is not None:
        unc = propagate_fixed(result, unc, upstream, map_fn)
        say(f"sigmas include the handed-over uncertainty of {', '.join(unc.propagated) or 'none'}")
    metrics = fitted_metrics(result)
    apri_sims = [apriori_trial(t, w, settings.engine) for t, w in zip(trials, result.problem.windows,
                                                                        strict=True)]
    apriori = [trial_metrics(t, s, w) for t, s, w in zip(trials, apri_sims,
                                                         result.problem.windows, strict=True)]
    cal = Calibration(result, unc, metrics, apriori)
    if "loo" in validate and len(trials) > 1:
        say("leave-one-trial-out validation")
        cal.held_out["leave_one_out"] = leave_one_out(trials, pset, settings, map_fn=map_fn,
                                                      warm=result, progress=say)
    if "transfer" in validate:
        say("transfer between orientations")
        cal.held_out.update(transfer(trials, pset, settings, map_fn=map_fn, warm=result,
                                     progress=say))
    for rows in cal.held_out.values():
        for h in rows:
            trial = next(t for t in trials if t.name == h.metrics.trial)
            h.uncalibrated = uncalibrated_metrics(trial, margin_s=settings.margin_s)
    if mcmc:
        from origami_twin.calibration.posterior import sample_posterior

        say("sampling the posterior (emcee)")
        cal.posterior = sample_posterior(result, unc, map_fn=map_fn, **mcmc)
    cal.summary = outputs.summary(result, unc, metrics, apriori=apriori, held_out=cal.held_out,
                                  truth_check=truth_check(result, unc),
                                  mcmc=cal.posterior.summary() if cal.posterior else None,
                                  command=command)
    if out_dir is not None:
        out = Path(out_dir)
        # A fit to one trial writes that trial's own values (its fitted start included).
        cal.files["hinge_set"] = outputs.write_hinge_set(
            out / "calibrated.yaml", result, unc, metrics, command=command,
            trial=0 if len(trials) == 1 else None)
        if len(trials) > 1 and pset.per_trial:
            for i, t in enumerate(trials):
                cal.files[f"hinge_set_{t.name}"] = outputs.write_hinge_set(
                    out / f"calibrated_{t.name}.yaml", result, unc, metrics, trial=i,
                    command=command)
        cal.files["summary"] = outputs.write_json(out / "calibration.json", cal.summary)
        if plots:
            diagnostics.plot_trials(out, result, {"apriori": apri_sims})
            diagnostics.plot_residuals(out, result)
            diagnostics.plot_correlation(out, unc)
            if cal.posterior is not None:
                diagnostics.plot_corner(out, cal.posterior.samples, cal.posterior.labels)
            cal.files["rrd"] = diagnostics.record_rerun(out / "calibration.rrd", result, unc,
                                                        {"apriori": apri_sims})
    return cal


@dataclass
class DemoTwins:
    """The demo's two calibrated twins of one trial, as hinge-set files.

    Attributes:
        leave_one_out: hinge set calibrated on the OTHER trials (per-trial values at their mean).
        self_fit: hinge set fitted to the trial itself (shared values from the other trials).
        loo_calibration, self_calibration: the calibrations behind them.
    """

    leave_one_out: Path
    self_fit: Path
    loo_calibration: Calibration
    self_calibration: Calibration


def demo_twins(
    trial_bag: str | Path,
    other_bags: Sequence[str | Path],
    out_dir: str | Path,
    settings: FitSettings | None = None,
    *,
    self_settings: FitSettings | None = None,
    map_fn: MapFn = serial_map,
    progress: Callable[[str], None] | None = None,
) -> DemoTwins:
    """(a) The twin calibrated leave-one-out on ``other_bags``, (b) the twin fitted to
    ``trial_bag`` itself with the shape (peak ratio, preload, stop) of (a) held fixed.

    ``settings`` run (a); ``self_settings`` (b) (default: ``settings`` with two screened
    candidates and one local run)."""
    out = Path(out_dir)
    settings = settings or FitSettings()
    others = [load_trial(b) for b in other_bags]
    loo = calibrate(others, parameter_set(DEFAULT_JOINT_FIT, per_trial=PER_TRIAL_SCATTER),
                    settings, out / "leave_one_out", map_fn=map_fn, progress=progress,
                    command="origami_twin.calibration.run.demo_twins", plots=False)
    shared = loo.result.shared_values()
    fixed = {p.name: shared[p.name] for p in loo.result.problem.pset.shared}
    own = parameter_set(DEFAULT_SELF_FIT, fixed=fixed)
    warm = self_settings or replace(settings, screen=2, starts=1)
    mine = calibrate([trial_bag], own, warm, out / "self_fit", map_fn=map_fn, progress=progress,
                     command="origami_twin.calibration.run.demo_twins", plots=False,
                     upstream=loo.uncertainty)
    return DemoTwins(loo.files["hinge_set"], mine.files["hinge_set"], loo, mine)
