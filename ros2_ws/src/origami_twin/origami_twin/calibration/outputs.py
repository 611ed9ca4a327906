"""What a calibration writes: the calibrated hinge-set file, the summary (console and JSON).

The hinge-set file is a ``laws:`` coefficient file (:mod:`origami_sim.hinges.loader`) for fold
4-3 with the Kapton folds' laws (``other_folds``) and the rig's loads (``lab_loads``), so
``--hinge-set fits/calibrated.yaml`` (batch, campaign, report) and ``hinge_set:=...yaml`` (the
simulator node) load it as they load any set. Its ``provenance`` (the suite's
:class:`~origami_msgs_py.provenance.Provenance` fields, plus each trial with its sha256),
``parameters`` (value, sigma or the reason it has none, unit; ``fit.sigma_includes_fixed``
names the held values whose previous fit's uncertainty the sigmas carry), ``trial_start`` (the fold 4-3
angle at release and the release-time offset the written values start a trial from: the
trial's own for a fit to it, the training mean for a new trial) and ``fit`` (metrics) are
documentation the loader ignores. ``calibration.json`` carries the same ``provenance`` object.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_msgs_py.provenance import MEASURED, SYNTHETIC, UNKNOWN, Provenance, data_kind

from origami_twin.calibration.fit import FitResult
from origami_twin.calibration.twin import VARIANT, hinge_set_document
from origami_twin.calibration.uncertainty import Uncertainty
from origami_twin.calibration.validation import HeldOut, TrialMetrics

MEASURED_START = "measured"
"""``trial_start.initial_fold`` of a file for new trials: each starts from its measured fold."""
SYNTHETIC_NOTE = ("fitted to SYNTHETIC trials (origami_synth, labelled in each bag); the "
                  "parameters have a known truth, see bags/README.md")


def calibration_provenance(result: FitResult, command: str = "") -> Provenance:
    """What a calibration was made from: its trials' bags (comma-separated, as their sha256),
    synthetic when any trial is, the law fitted, the command line."""
    trials = result.problem.trials
    kinds = {data_kind(t.bag) for t in trials}
    return Provenance.of_process(
        source=", ".join(str(t.bag) for t in trials),
        source_sha256=", ".join(t.sha256 for t in trials),
        data=SYNTHETIC if SYNTHETIC in kinds or any(t.truth for t in trials)
        else MEASURED if kinds == {MEASURED} else UNKNOWN,
        hinge_set=f"calibrated {result.problem.pset.law} ({VARIANT})",
        **({"command_line": command} if command else {}),
    )


def _num(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def parameter_table(unc: Uncertainty) -> list[dict[str, Any]]:
    """One row per unknown: value and sigma in display units, identifiability, reason."""
    return [{
        "parameter": e.label, "unit": e.unit, "value": e.value / e.scale,
        "sigma": None if e.sigma is None else e.sigma / e.scale,
        "identifiable": e.identifiable, "reason": e.reason or None, "at_bound": e.at_bound,
    } for e in unc.estimates]


def metrics_rows(metrics: Sequence[TrialMetrics]) -> list[dict[str, Any]]:
    """JSON-ready per-trial metrics."""
    return [{k: (_num(v) if isinstance(v, float) else v) for k, v in vars(m).items()}
            for m in metrics]


def write_hinge_set(
    path: str | Path,
    result: FitResult,
    unc: Uncertainty,
    metrics: Sequence[TrialMetrics],
    *,
    trial: int | None = None,
    command: str = "",
) -> Path:
    """Write the calibrated hinge set (see the module docstring).

    ``trial``: write that trial's own values (a fit to itself, or one trial of a joint fit);
    None: the shared values with the per-trial ones at their mean over the fitted trials (what a
    new trial would be predicted with).
    """
    from origami_twin.calibration.validation import population

    pb = result.problem
    values = result.values(trial) if trial is not None else population(result)[0]
    gravity = next((t.gravity_m_per_s2 for t in pb.trials if t.gravity_m_per_s2 is not None), None)
    body = hinge_set_document(values, pb.pset.law, gravity)
    synthetic = any(t.truth for t in pb.trials)
    doc: dict[str, Any] = {
        "name": Path(path).stem,
        "description": (f"calibrated twin ({pb.pset.law}, {VARIANT}) from "
                        f"{', '.join(t.name for t in pb.trials)}"
                        + (f", values of {pb.trials[trial].name}" if trial is not None else
                           ", per-trial parameters at their mean")),
        **body,
        "provenance": {
            **calibration_provenance(result, command).as_dict(),
            "generator": "origami_calibrate (origami_twin.calibration)",
            "variant": VARIANT,
            "law": pb.pset.law,
            "trials": [{"name": t.name, "bag": str(t.bag), "sha256": t.sha256,
                        "orientation": t.orientation} for t in pb.trials],
            **({"note": SYNTHETIC_NOTE} if synthetic else {}),
        },
        "parameters": parameter_table(unc),
        "trial_start": {"initial_fold": (f"{values['initial_fold']!r} rad" if trial is not None
                                         else MEASURED_START),
                        "release_offset": f"{values['release_offset']!r} s"},
        "fit": {
            "cost": result.cost, "reduced_chi2": unc.reduced_chi2, "dof": unc.dof,
            "sigma_includes_fixed": list(unc.propagated),
            "simulations": result.evaluations, "penalised_candidates": len(result.rejected),
            "wall_s": result.wall_s, "engine": asdict(pb.settings.engine),
            "trials": metrics_rows(metrics),
        },
    }
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(json.loads(json.dumps(doc, default=float)), sort_keys=False, width=100)
    path.write_text("# Calibrated hinge set written by origami_calibrate: load it with "
                    "--hinge-set <this file> or hinge_set:=<this file>.\n" + text)
    return path


def summary(
    result: FitResult,
    unc: Uncertainty,
    metrics: Sequence[TrialMetrics],
    *,
    apriori: Sequence[TrialMetrics] = (),
    held_out: Mapping[str, Sequence[HeldOut]] | None = None,
    truth_check: Sequence[Mapping[str, Any]] = (),
    mcmc: Mapping[str, Any] | None = None,
    command: str = "",
) -> dict[str, Any]:
    """The JSON summary of a calibration (``command``: the command line, for the provenance)."""
    return {
        "trials": [t.name for t in result.problem.trials],
        "law": result.problem.pset.law,
        "parameters": parameter_table(unc),
        "unidentifiable": [e.label for e in unc.estimates if not e.identifiable],
        "correlation": {"labels": [e.label for e in unc.estimates],
                        "matrix": np.round(unc.correlation, 4).tolist()},
        "fit": {"cost": result.cost, "reduced_chi2": unc.reduced_chi2,
                "sigma_includes_fixed": list(unc.propagated),
                "simulations": result.evaluations, "wall_s": result.wall_s,
                "engine": asdict(result.problem.settings.engine),
                "penalised_candidates": result.rejected[:20]},
        "calibrated": metrics_rows(metrics),
        "uncalibrated": metrics_rows(apriori),
        "held_out": {key: [{**metrics_rows([h.metrics])[0],
                            "deploy_band_s": [_num(h.deploy_band_s[0]), _num(h.deploy_band_s[1])],
                            "inside_band": h.inside_band,
                            "uncalibrated": metrics_rows([h.uncalibrated])[0] if h.uncalibrated
                            else None} for h in rows]
                     for key, rows in (held_out or {}).items()},
        "truth_check": list(truth_check),
        **({"mcmc": dict(mcmc)} if mcmc else {}),
        "provenance": calibration_provenance(result, command).as_dict(),
    }


def write_json(path: str | Path, doc: Mapping[str, Any]) -> Path:
    """Write ``doc`` as indented JSON (NaN written as null)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_clean(doc), indent=2) + "\n")
    return path


def _clean(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    if isinstance(x, float | np.floating):
        return _num(float(x))
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def format_parameters(unc: Uncertainty) -> str:
    """Console table of the estimates (display units; unidentifiable ones named, no sigma)."""
    lines = [f"{'parameter':<42} {'value':>12} {'sigma':>11}  unit        note"]
    for e in unc.estimates:
        sigma = "-" if e.sigma is None else f"{e.sigma / e.scale:.4g}"
        note = ("UNIDENTIFIABLE: " + e.reason) if not e.identifiable else (
            "at a bound" if e.at_bound else "")
        lines.append(f"{e.label:<42} {e.value / e.scale:>12.5g} {sigma:>11}  {e.unit:<10}  {note}")
    lines.append(f"reduced chi2 {unc.reduced_chi2:.3g} ({unc.dof} dof)")
    return "\n".join(lines)


def format_metrics(rows: Sequence[tuple[str, TrialMetrics]]) -> str:
    """Console table: one line per (label, trial)."""
    head = (f"{'twin':<14} {'trial':<14} {'theta1 RMSE':>12} {'deploy meas':>12} "
            f"{'deploy pred':>12} {'error':>9} {'overshoot m/p':>15}")
    lines = [head, f"{'':<14} {'':<14} {'(deg)':>12} {'(s)':>12} {'(s)':>12} {'(ms)':>9} "
             f"{'(deg)':>15}"]
    for label, m in rows:
        lines.append(f"{label:<14} {m.trial:<14} {m.theta1_rmse_deg:>12.3f} "
                     f"{m.deploy_measured_s:>12.4f} {m.deploy_predicted_s:>12.4f} "
                     f"{m.deploy_error_ms:>9.2f} {m.overshoot_measured_deg:>7.2f}/"
                     f"{m.overshoot_predicted_deg:<7.2f}")
    return "\n".join(lines)
