"""Calibration benchmark: fit to itself, coverage of the truth, leave-one-out prediction, wall time.

Run: ``.venv/bin/python benchmarks/calibration.py [--quick] [--workers N | --scheduler ADDR]
[--campaign DIR] [--coverage-trials N] [--per-orientation K] [--max-nfev N] [--skip-loo]``

``--quick`` (a smoke run: 22 s on 2 workers): two shipped trials per orientation, one local
run of 3 evaluations per horizon (leave-one-out: 2) from the a-priori start, a 0.1 s margin
(so only the 0.03 s horizon is shorter), coverage from the joint fit's own pairs; its figures
are those of an unconverged fit and its ``wall_s`` is for 4 trials, not the target's 6.
``--workers N`` runs the independent simulations on a local Dask cluster
(:mod:`origami_twin.execution`).

1. Joint calibration of the 6 shipped trials (shared hinge shape: peak ratio, fold-closure
   preload, stop; per trial: tape stiffness, damping of fold 4-3 and of the Kapton folds,
   initial fold, release offset). Its per-trial fit is the twin "fitted to itself": theta1 RMSE
   and deployment-time error per trial (worst trial in the headline). Its wall time is
   ``wall_s`` (target <= 60 s warm; the numba cache is warmed first).
2. Coverage: the truth inside the reported 2-sigma interval over the (identifiable parameter,
   trial) pairs. Full mode: every trial of the 15 + 15 campaign (``origami_synth --full`` into a
   temporary folder unless ``--campaign`` names one) fitted to itself with the shared shape of
   step 1 held fixed, its sigmas widened by the shape's uncertainty in step 1 (two-stage
   covariance, :func:`origami_twin.calibration.uncertainty.propagate_fixed`). ``--quick``: the
   pairs of step 1's joint fit. ``--truth-shape`` (a diagnostic, not in the headline) fits each
   trial again with the shape held at its truth: it separates a miscalibrated per-trial fit from
   a joint fit whose shape is off (12 cup-down trials run to convergence, ``--max-nfev 200``:
   52/60 pairs inside, 0.867; the headline's, with the joint fit's shape, was 0.120; both with
   the fit's former forward-difference step 1e-3 at rtol 1e-8, see
   :class:`origami_twin.calibration.fit.FitSettings`). With the current step the joint fit
   reaches its optimum (74 evaluations from the best screened start to ``xtol``, 64 with the
   fit's ``ftol`` of 1e-5; with the secant Jacobian its local run takes 95 evaluations, 16
   forward differences and 1,434 simulations, where a forward difference at every step took
   3,126, and the skipped second start another 3,354; with the horizon continuation,
   :attr:`~origami_twin.calibration.fit.FitSettings.horizons_s`, 87 + 12 + 14 evaluations and
   1,542 simulations, most of them short: 32-38 s of ``wall_s`` against 47-49 s without it,
   alternated on one machine, to the same cost), and the first 10 campaign trials (cup-down)
   gave 49/50 pairs inside.
3. Leave-one-out on the shipped trials: each predicted by a joint fit of the other five, with
   its 95 % band; ``loo_scatter_ms`` is the truth's trial-to-trial scatter of the deployment
   time (pooled within-orientation sd, from ``truth.yaml``), ``loo_deploy_err_ms`` the RMS
   prediction error, ``loo_band_coverage`` the fraction of measured deployment times inside the
   band. Cup-down must be predicted faster than cup-up.

Synthetic data: the bags are origami_synth's (seed 20200211), labelled as such.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="fewer evaluations; coverage from the shipped joint fit (minutes)")
    ap.add_argument("--campaign", type=Path, help="an existing full-campaign folder")
    ap.add_argument("--coverage-trials", type=int, default=30,
                    help="campaign trials fitted for the coverage (full mode)")
    ap.add_argument("--skip-loo", action="store_true", help="skip the leave-one-out part")
    ap.add_argument("--truth-shape", action="store_true",
                    help="diagnostic (full mode): the coverage again with the shared shape held "
                         "at each trial's TRUTH instead of the joint fit's estimate")
    ap.add_argument("--per-orientation", type=int, default=None,
                    help="shipped trials per orientation used (default all 3; --quick: 2)")
    ap.add_argument("--max-nfev", type=int, default=None,
                    help="residual evaluations per local run (default 200: to convergence; --quick: 3)")
    ap.add_argument("--workers", type=int, default=None,
                    help="run the simulations on a local Dask cluster of this many processes")
    ap.add_argument("--scheduler", help="run the simulations on an existing Dask scheduler")
    args = ap.parse_args()
    if args.per_orientation is None:
        args.per_orientation = 2 if args.quick else 3
    if args.max_nfev is None:
        args.max_nfev = 3 if args.quick else 200  # full mode: every fit runs to convergence
    from origami_twin.calibration.fit import simulation_map
    from origami_twin.execution import ClusterSettings

    cluster = (ClusterSettings(scheduler=args.scheduler, n_workers=args.workers, progress=False,
                               log=print) if args.workers or args.scheduler else None)
    with simulation_map(cluster) as map_fn:
        return _run(args, map_fn)


def _run(args: argparse.Namespace, map_fn) -> int:
    """The three parts (see the module docstring), their simulations through ``map_fn``."""

    from origami_sim.simulate import SimOptions, simulate

    simulate("cup_down", options=SimOptions(duration=0.01))  # warm the numba cache first
    from origami_twin.calibration.fit import FitSettings, fit, serial_map
    from origami_twin.calibration.run import default_parameters, truth_check
    from origami_twin.calibration.trials import load_trial
    from origami_twin.calibration.uncertainty import analyse
    from origami_twin.calibration.validation import (
        fitted_metrics,
        leave_one_out,
        uncalibrated_metrics,
    )

    settings = FitSettings(screen=1 if args.quick else 4, starts=1 if args.quick else 2,
                           max_nfev=args.max_nfev, margin_s=0.1 if args.quick else 0.25)
    bags = sorted(p for p in (ROOT / "bags").iterdir() if (p / "truth.yaml").is_file()
                  and int(p.name.rsplit("_", 1)[-1]) <= args.per_orientation)
    trials = [load_trial(b) for b in bags]
    print(f"[1] joint calibration of {len(trials)} shipped trials (synthetic, seed 20200211)")
    t0 = time.perf_counter()
    joint = fit(trials, default_parameters(len(trials)), settings, map_fn, progress=print)
    wall = time.perf_counter() - t0
    unc = analyse(joint)
    metrics = fitted_metrics(joint)
    for trial, m in zip(trials, metrics, strict=True):
        apri = uncalibrated_metrics(trial)
        print(f"  {m.trial:<12} theta1 RMSE {m.theta1_rmse_deg:7.3f} deg (a priori "
              f"{apri.theta1_rmse_deg:6.2f}), deploy error {m.deploy_error_ms:7.2f} ms (a priori "
              f"{apri.deploy_error_ms:7.1f})")
    self_rmse = max(m.theta1_rmse_deg for m in metrics)
    self_err = max(abs(m.deploy_error_ms) for m in metrics)
    print(f"  joint fit: {joint.evaluations} simulations, {wall:.1f} s wall")
    print("[2] coverage of the truth by the 2-sigma intervals")
    rows = (truth_check(joint, unc) if args.quick
            else _campaign_coverage(args, joint, unc, settings, map_fn))
    judged = [r for r in rows if r["identifiable"]]
    inside = [r for r in judged if r["inside_2sigma"]]
    for r in rows:
        flag = "-" if not r["identifiable"] else ("in" if r["inside_2sigma"] else "OUT")
        print(f"  {r['parameter']:<40} {r['trial']:<12} est {r['estimate']:10.4g} truth "
              f"{r['truth']:10.4g} sigma {r['sigma'] if r['sigma'] is not None else float('nan'):9.3g}"
              f" {r['unit']:<10} {flag}")
    coverage = len(inside) / len(judged) if judged else float("nan")
    unident = sorted({r["parameter"].split("[")[0] for r in rows if not r["identifiable"]})
    print(f"  {len(inside)}/{len(judged)} identifiable pairs inside 2 sigma; unidentifiable: "
          f"{', '.join(unident) or 'none'}")
    loo_err = loo_cov = loo_rmse = float("nan")
    truth_dep = {t.name: t.truth["deployment_time_s"] for t in trials}
    scatter = _pooled_sd(trials, truth_dep) * 1e3
    if not args.skip_loo:
        print("[3] leave-one-trial-out prediction")
        held = leave_one_out(trials, default_parameters(len(trials) - 1),
                             replace(settings, max_nfev=max(2, settings.max_nfev // 2)),
                             map_fn=map_fn, warm=joint, progress=print)
        errs = np.array([h.metrics.deploy_error_ms for h in held])
        loo_err = float(np.sqrt(np.nanmean(errs**2)))
        loo_cov = float(np.mean([h.inside_band for h in held]))
        loo_rmse = float(np.nanmean([h.metrics.theta1_rmse_deg for h in held]))
        for h in held:
            print(f"  {h.metrics.trial:<12} measured {h.metrics.deploy_measured_s:.4f} s, "
                  f"predicted {h.metrics.deploy_predicted_s:.4f} s, 95 % band "
                  f"[{h.deploy_band_s[0]:.4f}, {h.deploy_band_s[1]:.4f}] "
                  f"{'in' if h.inside_band else 'OUT'}, theta1 RMSE {h.metrics.theta1_rmse_deg:.2f} deg")
        down = np.mean([h.metrics.deploy_predicted_s for h in held
                        if h.metrics.orientation == "cup_down"])
        up = np.mean([h.metrics.deploy_predicted_s for h in held
                      if h.metrics.orientation == "cup_up"])  # ("up" is in every "cup_...")
        print(f"  predicted mean deployment: cup-down {down:.4f} s, cup-up {up:.4f} s -> "
              f"{'cup-down faster (as the truth)' if down < up else 'cup-down NOT faster'}")
    print(f"  truth scatter of the deployment time (pooled within orientation): {scatter:.1f} ms")
    print(f"mode: {'quick' if args.quick else 'full'}, {len(trials)} shipped trials, "
          f"max_nfev {settings.max_nfev}, "
          f"{'serial' if map_fn is serial_map else 'through the Dask execution layer'}")
    own = f"{args.workers} workers of its own" if args.workers else "this process"
    print(f"load average: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores, {own} included "
          f"(timings inflated by any other load)")
    print(f"calibration: self_theta1_rmse_deg={self_rmse:.3f} self_deploy_err_ms={self_err:.2f} "
          f"coverage_2sigma={coverage:.3f} loo_deploy_err_ms={loo_err:.2f} "
          f"loo_scatter_ms={scatter:.2f} loo_band_coverage={loo_cov:.3f} "
          f"loo_theta1_rmse_deg={loo_rmse:.3f} wall_s={wall:.1f}")
    return 0


def _pooled_sd(trials, truth: dict[str, float]) -> float:
    """Pooled within-orientation standard deviation (s) of the truth deployment times."""
    groups: dict[str, list[float]] = {t.orientation: [] for t in trials}
    for t in trials:
        groups[t.orientation].append(truth[t.name])
    ss = sum(float(np.sum((np.array(v) - np.mean(v)) ** 2)) for v in groups.values())
    dof = sum(len(v) - 1 for v in groups.values())
    return float(np.sqrt(ss / dof)) if dof > 0 else float("nan")


def _campaign_coverage(args: argparse.Namespace, joint, joint_unc, settings, map_fn
                       ) -> list[dict]:
    """Self-fits of the full campaign's trials with the joint fit's shared shape fixed; their
    sigmas carry the shape's uncertainty from the joint fit (two-stage covariance)."""
    from origami_twin.calibration.fit import fit
    from origami_twin.calibration.parameters import DEFAULT_SELF_FIT, parameter_set
    from origami_twin.calibration.run import TRUTH_KEYS, truth_check
    from origami_twin.calibration.trials import load_trial
    from origami_twin.calibration.uncertainty import analyse, propagate_fixed

    folder = args.campaign
    tmp = None
    if folder is None:
        tmp = tempfile.TemporaryDirectory(prefix="origami_campaign_")
        folder = Path(tmp.name)
        print(f"  generating the full campaign into {folder} (origami_synth --full)")
        subprocess.run([sys.executable, "-m", "origami_sim.cli.synth", "--full", "--out",
                        str(folder), "--seed", "20200211"], check=True)
    shared = joint.shared_values()
    fixed = {p.name: shared[p.name] for p in joint.problem.pset.shared}
    pset = parameter_set(DEFAULT_SELF_FIT, fixed=fixed)
    rows: list[dict] = []
    at_truth: list[bool] = []
    bags = sorted(p for p in folder.iterdir() if (p / "truth.yaml").is_file())
    self_settings = replace(settings, screen=2, starts=1)
    for bag in bags[: args.coverage_trials]:
        trial = load_trial(bag)
        res = fit([trial], pset, self_settings, map_fn)
        rows += truth_check(res, propagate_fixed(res, analyse(res), joint_unc, map_fn))
        print(f"  {bag.name}: fitted ({res.evaluations} simulations)")
        if args.truth_shape:  # the same self-fit, the shape at this trial's truth
            truth_shape = {name: float(trial.truth[TRUTH_KEYS[name]]) for name in fixed}
            res = fit([trial], parameter_set(DEFAULT_SELF_FIT, fixed=truth_shape),
                      self_settings, map_fn)
            at_truth += [r["inside_2sigma"] for r in truth_check(res, analyse(res))
                         if r["identifiable"]]
    if at_truth:
        print(f"  diagnostic, the shared shape held at the truth: {sum(at_truth)}/"
              f"{len(at_truth)} pairs inside 2 sigma ({sum(at_truth) / len(at_truth):.3f}); "
              f"the gap to the headline's coverage is the joint fit's shape")
    if tmp is not None:
        tmp.cleanup()
    return rows


if __name__ == "__main__":
    sys.exit(main())
