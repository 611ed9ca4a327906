"""``origami_campaign``: every trial of a folder compared in one process, no DDS; one table.

Each trial bag goes through :func:`origami_twin.trial.compare_trial` (the same
derivations, simulation and comparison as the three nodes, as function calls). The printed
campaign table has one row per trial and, per orientation (cup-up vs cup-down), the mean and
standard deviation of the measured and predicted deployment times, of their difference and of
the fold 4-3 theta1 RMSE. ``--json`` also writes every trial's full metrics (SI) and
provenance; ``--rrd-dir`` writes each trial's ``.rrd`` and ``campaign.rrd``, one recording
comparing the trials.

The trials run through the execution layer (:mod:`origami_twin.execution`): an embedded local
Dask cluster by default (one worker per core), or an existing cluster with ``--scheduler
tcp://host:8786`` (or ``$DASK_SCHEDULER_ADDRESS``); the scheduler's and dashboard's addresses
and a progress bar go to stderr. On a cluster the workers must see the bags (and ``--rrd-dir``)
at the same absolute paths, e.g. on a shared file system. A trial that cannot be compared is
named and skipped; a trial lost to anything else (its worker lost after retries, an unexpected
error) is named too, and the exit status is 2.

``--rig my_rig.yaml`` reads recordings from another rig through its rig description
(:mod:`vicon_replay.rig`: topic map, model, registration; registered from each trial's motion
when the rig stores none).

Usage: ``origami_campaign bags/ [--rig my_rig.yaml] [--json out/campaign.json]
[--rrd-dir out/campaign] [--scheduler tcp://host:8786 | --workers N]``. Exit 1 when nothing
was compared (every reason printed), 2 when a trial was lost.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
import sys
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from origami_msgs_py import palette
from origami_msgs_py.output_files import OutputError, check_writable
from origami_msgs_py.provenance import Provenance
from origami_sim.compare.metrics import MetricSettings
from origami_sim.compare.session import SessionSettings
from origami_sim.compare.summary import write_json
from origami_sim.model.prototype import load_model
from origami_sim.simulate import SimOptions
from vicon_replay.rig import Rig, RigError, load_rig

from origami_twin.execution import (
    SCHEDULER_ENV,
    ClusterSettings,
    ExecutionError,
    run_campaign_jobs,
)
from origami_twin.trial import TrialError, TrialResult, compare_trial

DEG = 180.0 / math.pi


def trial_bags(folder: Path) -> list[Path]:
    """Every rosbag2 bag directly in ``folder`` (a directory with ``metadata.yaml``), sorted."""
    if (folder / "metadata.yaml").is_file():
        return [folder]
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: not a folder of trial bags")
    return sorted(p for p in folder.iterdir() if (p / "metadata.yaml").is_file())


def _cell(value: float, factor: float = 1.0, digits: int = 3) -> str:
    return "-" if not math.isfinite(value) else f"{value * factor:.{digits}f}"


def _stat(values: list[float], factor: float = 1.0, digits: int = 3) -> str:
    finite = [v * factor for v in values if math.isfinite(v)]
    if not finite:
        return "-"
    spread = float(np.std(finite, ddof=1)) if len(finite) > 1 else 0.0
    return f"{np.mean(finite):.{digits}f} ± {spread:.{digits}f} (n={len(finite)})"


def _table(rows: list[list[str]]) -> list[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = []
    for k, row in enumerate(rows):
        lines.append(
            "  ".join(
                [row[0].ljust(widths[0])]
                + [c.rjust(w) for c, w in zip(row[1:], widths[1:], strict=True)]
            )
        )
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    return lines


def campaign_table(results: list[TrialResult]) -> str:
    """Per-trial rows, then cup-up vs cup-down statistics."""
    rows = [
        [
            "trial",
            "orientation",
            "theta1 at release (deg)",
            "deploy meas (s)",
            "deploy pred (s)",
            "pred - meas (s)",
            "theta1 RMSE (deg)",
            "overshoot meas/pred (deg)",
            "note",
        ]
    ]
    for r in results:
        m = r.metrics
        rows.append(
            [
                r.name + (" [SYNTHETIC]" if r.synthetic else ""),
                r.orientation,
                _cell(r.release_state.get("fold_4_3/theta1", math.nan), DEG, 2),
                _cell(m["measured/deployment_time_s"]),
                _cell(m["predicted/deployment_time_s"]),
                _cell(m["deployment_time_error_s"]),
                _cell(m["fold_4_3/theta1/rmse_rad"], DEG, 2),
                f"{_cell(m['measured/overshoot_rad'], DEG, 1)}/{_cell(m['predicted/overshoot_rad'], DEG, 1)}",
                "; ".join(
                    note for note, on in (
                        ("prediction diverged", r.error),
                        ("registered from this trial",
                         r.registration and r.registration.get("made_from_this_trial")),
                    ) if on
                ),
            ]
        )
    lines = ["Campaign: measured vs predicted deployment", "", *_table(rows), ""]
    groups = sorted({r.orientation for r in results})
    stats = [["statistic (mean ± std)", *groups]]
    for label, key, factor in (
        ("theta1 at release (deg)", None, DEG),
        ("measured deployment time (s)", "measured/deployment_time_s", 1.0),
        ("predicted deployment time (s)", "predicted/deployment_time_s", 1.0),
        ("pred - meas deployment time (s)", "deployment_time_error_s", 1.0),
        ("theta1 RMSE (deg)", "fold_4_3/theta1/rmse_rad", DEG),
        ("measured overshoot (deg)", "measured/overshoot_rad", DEG),
    ):
        row = [label]
        for group in groups:
            members = [r for r in results if r.orientation == group]
            values = [
                r.release_state.get("fold_4_3/theta1", math.nan) if key is None else r.metrics[key]
                for r in members
            ]
            row.append(_stat(values, factor, 2 if factor == DEG else 3))
        stats.append(row)
    lines += _table(stats)
    means = {}
    for g in ("cup_up", "cup_down"):  # over the trials that deployed (none: NaN, no warning)
        times = [t for r in results if r.orientation == g
                 and math.isfinite(t := r.metrics["measured/deployment_time_s"])]
        means[g] = float(np.mean(times)) if times else math.nan
    if all(math.isfinite(v) for v in means.values()):
        faster = "cup-down" if means["cup_down"] < means["cup_up"] else "cup-up"
        lines += ["", f"measured: {faster} trials deploy faster on average"]
    return "\n".join(lines)


CAMPAIGN_TIMELINE = "trial"
"""Sequence timeline of the campaign recording: the trial's index in the table."""


def write_campaign_rrd(results: list[TrialResult], path: Path) -> Path:
    """One recording comparing the trials: measured (blue) and predicted (orange) deployment
    times per trial, cup-up (circles) vs cup-down (squares), on the ``trial`` timeline, beside
    the campaign table; every trial's provenance in the recording properties."""
    rec = rr.RecordingStream("origami_twin", recording_id=f"campaign-{path.stem}")
    path.parent.mkdir(parents=True, exist_ok=True)
    rec.save(str(path))
    rec.send_recording_name(f"campaign: {len(results)} trials")
    shapes = {"cup_up": "circle", "cup_down": "square"}
    for source, color in (("measured", palette.MEASURED), ("predicted", palette.A_PRIORI)):
        for orientation, shape in shapes.items():
            rec.log(
                f"/deployment_time/{source}/{orientation}",
                rr.SeriesPoints(
                    names=f"{source} {orientation.replace('_', '-')}",
                    colors=color,
                    markers=shape,
                    marker_sizes=6.0,
                ),
                static=True,
            )
    for k, result in enumerate(results):
        rec.set_time(CAMPAIGN_TIMELINE, sequence=k)
        for source in ("measured", "predicted"):
            value = result.metrics.get(f"{source}/deployment_time_s", math.nan)
            if math.isfinite(value) and result.orientation in shapes:
                rec.log(f"/deployment_time/{source}/{result.orientation}", rr.Scalars(value))
        rec.log("/trials", rr.TextLog(f"{k}: {result.name} ({result.orientation})"))
    fence = "`" * 3  # the plain-text table, verbatim: nothing in it is read as Markdown
    table = f"{fence}\n{campaign_table(results).replace(fence, '')}\n{fence}\n"
    rec.log("/table", rr.TextDocument(table, media_type="text/markdown"), static=True)
    for k, result in enumerate(results):
        rec.send_property(f"trial_{k}", rr.AnyValues(name=result.name, **result.provenance))
    rec.send_property("provenance", rr.AnyValues(**Provenance.of_process().as_dict()))
    rec.send_blueprint(
        rrb.Blueprint(
            rrb.Horizontal(
                rrb.TimeSeriesView(
                    origin="/deployment_time",
                    name="Deployment time (s) per trial: measured blue, predicted orange; "
                    "cup-up circles, cup-down squares",
                ),
                rrb.Vertical(
                    rrb.TextDocumentView(origin="/table", name="Campaign table"),
                    rrb.TextLogView(origin="/trials", name="Trials"),
                ),
            ),
            rrb.TimePanel(state="collapsed", timeline=CAMPAIGN_TIMELINE),
        )
    )
    rec.flush()
    rec.disconnect()
    return path


def compare_trial_job(trial_settings: dict[str, Any], job: tuple[Path, Path | None]) -> TrialResult:
    """One trial on a worker: :func:`compare_trial` of ``job = (bag, rrd or None)`` with the
    campaign's keyword arguments (the options copied: the prediction sets their duration)."""
    bag, rrd = job
    kwargs = dict(trial_settings, options=dataclasses.replace(trial_settings["options"]))
    return compare_trial(bag, rrd=rrd, **kwargs)


def run_trials(
    bags: Sequence[Path],
    trial_settings: dict[str, Any],
    rrd_dir: Path | None = None,
    cluster: ClusterSettings | None = None,
) -> tuple[list[TrialResult], dict[str, str], list[str]]:
    """Compare every bag through the execution layer (see the module docstring).

    ``trial_settings`` are :func:`compare_trial`'s keyword arguments but ``rrd`` (with
    ``rrd_dir``, each trial writes ``<rrd_dir>/<bag name>.rrd``). Returns the results in bag
    order, ``{bag name: reason}`` of every trial not compared, and the names of those lost to
    something other than a :class:`TrialError`. Raises :class:`ExecutionError` when no cluster
    can run them.
    """
    cluster = cluster or ClusterSettings()
    jobs = [
        (bag.absolute(), (rrd_dir / f"{bag.name}.rrd").absolute() if rrd_dir else None)
        for bag in bags
    ]
    outcomes = run_campaign_jobs(jobs, functools.partial(compare_trial_job, trial_settings),
                                 cluster)
    results: list[TrialResult] = []
    failed: dict[str, str] = {}
    lost: list[str] = []
    for bag, outcome in zip(bags, outcomes, strict=True):
        if outcome.ok:
            results.append(outcome.value)
            if outcome.value.error:
                cluster.say(f"{bag.name}: prediction diverged: {outcome.value.error}")
        elif isinstance(outcome.error, TrialError):
            failed[bag.name] = str(outcome.error)
            cluster.say(f"{bag.name}: skipped: {outcome.error}")
        else:
            failed[bag.name] = f"{type(outcome.error).__name__}: {outcome.error}"
            lost.append(bag.name)
            cluster.say(f"{bag.name}: lost: {failed[bag.name]}")
    return results, failed, lost


def main(argv: Sequence[str] | None = None) -> int:
    """Command line (see the module docstring)."""
    parser = argparse.ArgumentParser(description="Compare every trial of a folder with the model.")
    parser.add_argument(
        "folder", type=Path, nargs="?", default=Path("bags"), help="folder of trial bags"
    )
    parser.add_argument("--model", help="model file (default: the shipped prototype)")
    parser.add_argument("--rig", type=Path, help="rig description (YAML) the trials were "
                        "recorded on: topic map, model, registration (not with --model)")
    parser.add_argument("--variant", help="model variant (1dof, 4dof; default the rig's, 4dof)")
    parser.add_argument("--hinge-set", help="fold 4-3 hinge law (default: the simulator's default)")
    parser.add_argument("--integrator", default="adaptive", choices=("adaptive", "rk4"))
    parser.add_argument("--step", type=float, default=1e-4, help="RK4 step (s)")
    parser.add_argument("--deployment-threshold-deg", type=float, default=5.0)
    parser.add_argument("--json", type=Path, help="write every trial's metrics here")
    parser.add_argument("--rrd-dir", type=Path, help="also write <trial>.rrd files here")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--scheduler", help=f"existing Dask scheduler, e.g. tcp://host:8786 "
                        f"(default: ${SCHEDULER_ENV}, else a local cluster)")
    parser.add_argument("--workers", type=int, default=None,
                        help="local cluster: worker processes (default: one per core; 0: "
                        "one thread worker in this process)")
    parser.add_argument("--force", action="store_true", help="replace existing --json / .rrd files")
    args = parser.parse_args(argv)
    try:
        bags = trial_bags(args.folder)
        rrds = [args.rrd_dir / f"{bag.name}.rrd" for bag in bags] if args.rrd_dir else []
        check_writable([*rrds, *([args.json] if args.json else [])], args.force)  # before the runs
    except (FileNotFoundError, OutputError) as exc:
        print(f"origami_campaign: error: {exc}", file=sys.stderr)
        return 1
    if not bags:
        print(f"origami_campaign: error: no trial bag in {args.folder}", file=sys.stderr)
        return 1
    rig: Rig | None = None
    try:
        if args.rig is not None:
            if args.model:
                raise RigError(f"--model with --rig {args.rig}: the rig names its model; give one")
            rig = load_rig(args.rig)
    except RigError as exc:
        print(f"origami_campaign: error: {exc}", file=sys.stderr)
        return 1
    variant = args.variant or (rig.variant if rig is not None else "4dof")
    model = load_model(args.model) if args.model else None if rig is not None else load_model()
    settings = SessionSettings(
        metrics=MetricSettings(deployment_threshold_rad=math.radians(args.deployment_threshold_deg))
    )
    trial_settings = {
        "model": model,
        "variant": variant,
        "hinge_set": args.hinge_set,
        "options": SimOptions(integrator=args.integrator, step=args.step),
        "settings": settings,
        "rig": rig,
    }
    cluster = ClusterSettings(scheduler=args.scheduler, n_workers=args.workers,
                              progress=not args.no_progress)
    try:
        results, failed, lost = run_trials(bags, trial_settings, args.rrd_dir, cluster)
    except ExecutionError as exc:
        print(f"origami_campaign: error: {exc}", file=sys.stderr)
        return 1
    if results:
        print("\n" + campaign_table(results))
    for name, reason in failed.items():
        print(f"not compared: {name}: {reason}")
    if args.rrd_dir and results:
        print(f"campaign recording: {write_campaign_rrd(results, args.rrd_dir / 'campaign.rrd')}")
    if args.json:
        try:
            document = {"trials": [asdict(r) for r in results], "failed": failed}
            write_json(args.json, document, overwrite=args.force)
        except OutputError as exc:
            print(f"origami_campaign: error: {exc}", file=sys.stderr)
            return 1
        print(f"\nmetrics of every trial: {args.json}")
    if lost:
        print(f"origami_campaign: {len(lost)} trials lost: {', '.join(lost)}", file=sys.stderr)
        return 2
    if not results:
        print(f"origami_campaign: error: no trial of {args.folder} compared", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
