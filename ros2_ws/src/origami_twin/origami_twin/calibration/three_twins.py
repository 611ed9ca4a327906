"""One trial beside three twins: a-priori, calibrated on the other trials, fitted to itself.

What ``make demo`` shows after the live replay (:mod:`origami_twin.demo`):

- **a-priori**: the registry's default hinge set (``physical``), free-floating, from the
  measured release (:func:`.twin.apriori_trial`);
- **leave-one-out**: the hinge set calibrated jointly on the OTHER trials of the folder
  (:func:`.run.demo_twins`: shared hinge shape, per-trial stiffness and damping at their mean,
  the release offset at the training trials' mean); the trial starts from its measured fold
  angle at release. This is what the twin would have predicted before the test;
- **self-fit**: the same shape with the trial's own stiffness, damping, initial fold and release
  offset fitted to it (the best the twin can do on this trial).

Each twin is simulated by :func:`.twin.simulate_trial` (the one place the engine runs) from
its hinge-set file over the fitted window (measured deployment + ``margin_s``) and scored by
:func:`.validation.trial_metrics`: deployment time (s), fold 4-3 theta1 RMSE (deg), panel
position RMSE (mm). :func:`format_table` prints them, :func:`record_rerun` writes
``twins.rrd`` (one palette colour per twin), :func:`write_json` ``twins.json``.

The two calibrated files are shipped for the default trial, in
``fits/demo/<trial>/{leave_one_out,self_fit}/calibrated.yaml`` (about 2 min on two Dask workers;
the suite checks that they are what this command makes now), made by::

    python -m origami_twin.calibration.three_twins --trial bags/cup_down_01 --bags bags \\
        --out fits/demo/cup_down_01 --force

Their provenance names every trial and its sha256: :func:`load_twins` refuses files made from
other bags than the ones present (:class:`TwinFilesError`), so a regenerated bag never meets a
stale calibration silently. Synthetic bags make synthetic calibrations, labelled as such.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_msgs_py import contract, palette
from origami_sim.hinges.units import UnitError, parse_quantity

from origami_twin.calibration.fit import FitSettings, MapFn, serial_map, simulation_map
from origami_twin.calibration.outputs import MEASURED_START, metrics_rows, write_json
from origami_twin.calibration.trials import CalibrationTrial, bag_checksum, load_trial
from origami_twin.calibration.twin import SimulatedTrial, apriori_trial, simulate_trial
from origami_twin.calibration.validation import TrialMetrics, trial_metrics
from origami_twin.execution import ClusterSettings, ExecutionError

DEMO_SETTINGS = FitSettings(screen=1, starts=1, max_nfev=200, margin_s=0.25)
"""The leave-one-out fit of the shipped demo calibration: one local run from the a-priori
start, run to convergence (``ftol``, :class:`~.fit.FitSettings`; 52 + 10 + 17 evaluations
through its horizons), so the shipped file is a property of the bags and not of where a budget
cut the path (a cut fit lands on other digits on a CPU of another vector width).
``benchmarks/calibration.py`` measures the multi-start calibration."""
DEMO_SELF_SETTINGS = FitSettings(screen=2, starts=1, max_nfev=200, margin_s=0.25)
"""The self-fit of the demo (five unknowns of one trial), likewise run to convergence."""
TWINS: dict[str, tuple[str, palette.RGB]] = {
    "a_priori": ("a-priori", palette.A_PRIORI),
    "leave_one_out": ("leave-one-out", palette.CALIBRATED),
    "self_fit": ("self-fit", palette.SELF_FIT),
}
"""Twin key -> (label, palette colour), in table order."""
FILE = "calibrated.yaml"
"""The hinge-set file of each calibrated twin in its folder (``<folder>/<twin>/calibrated.yaml``)."""
PLOTTED = ("fold_4_3/theta1", "fold_2_1/angle", "fold_1_4/angle", "fold_3_2/angle")


class TwinFilesError(ValueError):
    """The calibrated twins' files are missing, unreadable or made from other bags."""


@dataclass
class Twin:
    """One twin of the trial: its label, colour, hinge set, simulation and metrics."""

    key: str
    label: str
    color: palette.RGB
    hinge_set: str
    sim: SimulatedTrial
    metrics: TrialMetrics


def other_trials(trial_bag: Path, bags_dir: Path) -> list[Path]:
    """The trial bags of ``bags_dir`` except ``trial_bag`` (those carrying a ``truth.yaml`` or a
    ``metadata.yaml``), by name."""
    trial_bag = trial_bag.resolve()
    return sorted(p for p in bags_dir.resolve().iterdir()
                  if p.is_dir() and p != trial_bag
                  and ((p / "metadata.yaml").is_file() or any(p.glob("*.mcap"))))


def make(trial_bag: Path, bags_dir: Path, out: Path, *, map_fn: MapFn = serial_map,
         progress: Callable[[str], None] | None = None) -> Path:
    """Calibrate the two twins of ``trial_bag`` (:func:`.run.demo_twins` with
    :data:`DEMO_SETTINGS`, :data:`DEMO_SELF_SETTINGS`) into ``out``; returns ``out``."""
    from origami_twin.calibration.run import demo_twins

    others = other_trials(trial_bag, bags_dir)
    if len(others) < 2:
        raise TwinFilesError(f"{bags_dir}: a leave-one-out calibration needs at least two other "
                             f"trials beside {trial_bag.name}, found {len(others)}")
    demo_twins(trial_bag, others, out, DEMO_SETTINGS, self_settings=DEMO_SELF_SETTINGS,
               map_fn=map_fn, progress=progress)
    return out


def _read(path: Path) -> dict[str, Any]:
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise TwinFilesError(f"{path}: cannot read the calibrated hinge set: {err}") from err
    if not isinstance(doc, dict) or "provenance" not in doc or "trial_start" not in doc:
        raise TwinFilesError(f"{path}: not a calibrated hinge set of origami_calibrate "
                             "(no provenance or trial_start)")
    return doc


def check_provenance(path: Path, doc: dict[str, Any], bags_dir: Path) -> None:
    """Raise :class:`TwinFilesError` unless every trial the file was fitted to is in
    ``bags_dir`` with the same sha256."""
    for entry in doc["provenance"].get("trials", []):
        bag = bags_dir / entry["name"]
        if not bag.is_dir():
            raise TwinFilesError(f"{path}: fitted to {entry['name']}, which is not in {bags_dir}")
        if bag_checksum(bag) != entry["sha256"]:
            raise TwinFilesError(
                f"{path}: fitted to another {entry['name']} than {bag} (sha256 differs): "
                "regenerate the calibration (python -m origami_twin.calibration.three_twins)")


def _start(doc: dict[str, Any], trial: CalibrationTrial, path: Path) -> dict[str, float]:
    """The ``initial_fold`` (rad) and ``release_offset`` (s) the file starts ``trial`` from."""
    start = doc["trial_start"]
    try:
        fold = (trial.initial_fold if start["initial_fold"] == MEASURED_START
                else parse_quantity(start["initial_fold"], "angle"))
        return {"initial_fold": fold,
                "release_offset": parse_quantity(start["release_offset"], "time")}
    except (KeyError, UnitError) as err:
        raise TwinFilesError(f"{path}: trial_start: {err}") from err


def load_twins(trial: CalibrationTrial, folder: Path, bags_dir: Path) -> list[Twin]:
    """The three twins of ``trial`` simulated with the files in ``folder`` (see the module
    docstring); raises :class:`TwinFilesError` for missing or stale files."""
    window = min(trial.deployment_time + DEMO_SETTINGS.margin_s, float(trial.t[-1]))
    twins = []
    sim = apriori_trial(trial, window)
    label, color = TWINS["a_priori"]
    twins.append(Twin("a_priori", label, color, "physical (registry default)", sim,
                      trial_metrics(trial, sim, window)))
    for key in ("leave_one_out", "self_fit"):
        path = folder / key / FILE
        if not path.is_file():
            raise TwinFilesError(f"{path}: no calibrated twin; make it with python -m "
                                 f"origami_twin.calibration.three_twins --trial {trial.bag} "
                                 f"--bags {bags_dir} --out {folder}")
        doc = _read(path)
        check_provenance(path, doc, bags_dir)
        names = [t["name"] for t in doc["provenance"]["trials"]]
        honest = names == [trial.name] if key == "self_fit" else trial.name not in names
        if not honest:
            raise TwinFilesError(f"{path}: a {TWINS[key][0]} twin of {trial.name} cannot be "
                                 f"fitted to {names}")
        sim = simulate_trial(trial, _start(doc, trial, path), doc["provenance"].get(
            "law", "tape_spring"), window, hinge_set=path)
        if sim.error:
            raise TwinFilesError(f"{path}: the twin does not run: {sim.error}")
        label, color = TWINS[key]
        twins.append(Twin(key, label, color, str(path), sim, trial_metrics(trial, sim, window)))
    return twins


def format_table(trial: CalibrationTrial, twins: Sequence[Twin]) -> str:
    """Console table: the three metrics (rows) measured and for each twin (columns)."""
    m = [t.metrics for t in twins]
    window = float(trial.deployment_time + DEMO_SETTINGS.margin_s)
    width = max(14, *(len(t.label) + 2 for t in twins))

    def deployed(x: TrialMetrics) -> str:  # a twin still folded at the window's end
        return f"{x.deploy_predicted_s:.3f}" if np.isfinite(x.deploy_predicted_s) else (
            f"> {window:.3f}")

    head = f"{'':<26}{'measured':>{width}}" + "".join(f"{t.label:>{width}}" for t in twins)
    rows = [
        ("deployment time (s)", f"{m[0].deploy_measured_s:.3f}", [deployed(x) for x in m]),
        ("theta1 RMSE (deg)", "", [f"{x.theta1_rmse_deg:.2f}" for x in m]),
        ("position RMSE (mm)", "", [f"{x.position_rmse_mm:.1f}" for x in m]),
    ]
    lines = [f"Calibrated twins: {trial.name} (release to {window:.3f} s; the twins' colours in "
             f"Rerun: " + ", ".join(f"{t.label} {palette.COLOR_NAMES[t.color]}" for t in twins)
             + f", measured {palette.COLOR_NAMES[palette.MEASURED]})", head]
    lines += [f"{name:<26}{meas:>{width}}" + "".join(f"{v:>{width}}" for v in values)
              for name, meas, values in rows]
    return "\n".join(lines)


def summary(trial: CalibrationTrial, twins: Sequence[Twin]) -> dict[str, Any]:
    """JSON-ready: per twin its hinge set and metrics (SI units named in the keys)."""
    return {"trial": trial.name, "bag": str(trial.bag), "sha256": trial.sha256,
            "twins": {t.key: {"label": t.label, "hinge_set": t.hinge_set,
                              "metrics": metrics_rows([t.metrics])[0]} for t in twins}}


def record_rerun(path: Path, trial: CalibrationTrial, twins: Sequence[Twin]) -> Path:
    """``twins.rrd``: on the ``time_since_release`` timeline (s), per plotted hinge state
    ``/twins/<state>/<twin>`` (deg) for measured and each twin, ``/twins/residual/theta1/<twin>``
    (deg) and ``/twins/position_error/<twin>`` (mm, RMS over the panels), in palette colours;
    ``/twins/table`` the console table."""
    import rerun as rr
    import rerun.blueprint as rrb

    rec = rr.RecordingStream("origami_twin", recording_id=uuid.uuid4())
    rec.save(str(path))
    keep = (trial.t >= -0.05) & (trial.t <= trial.deployment_time + DEMO_SETTINGS.margin_s)
    times = rr.TimeColumn("time_since_release", duration=trial.t[keep])

    def series(entity: str, label: str, color: palette.RGB, values: np.ndarray) -> None:
        rec.log(entity, rr.SeriesLines(colors=[color], names=label), static=True)
        rec.send_columns(entity, indexes=[times], columns=rr.Scalars.columns(scalars=values))

    for name in PLOTTED:
        j = contract.HINGE_STATES.index(name)
        series(f"/twins/{name}/measured", "measured", palette.MEASURED,
               np.degrees(trial.measured[keep, j]))
        for t in twins:
            series(f"/twins/{name}/{t.key}", t.label, t.color, np.degrees(t.sim.states[keep, j]))
    for t in twins:
        series(f"/twins/residual/theta1/{t.key}", t.label, t.color,
               np.degrees(t.sim.states[keep, 0] - trial.measured[keep, 0]))
        if t.sim.panel_positions is not None and trial.panel_positions is not None:
            err = np.linalg.norm(t.sim.panel_positions[keep] - trial.panel_positions[keep], axis=2)
            series(f"/twins/position_error/{t.key}", t.label, t.color,
                   1e3 * np.sqrt(np.nanmean(err**2, axis=1)))
    rec.log("/twins/table", rr.TextDocument(format_table(trial, twins)), static=True)
    views = [rrb.TimeSeriesView(origin=f"/twins/{name}", name=f"{name} (deg)") for name in PLOTTED]
    views += [rrb.TimeSeriesView(origin="/twins/residual/theta1",
                                 name="theta1: twin - measured (deg)"),
              rrb.TimeSeriesView(origin="/twins/position_error",
                                 name="panel position error, RMS over panels (mm)"),
              rrb.TextDocumentView(origin="/twins/table", name="Table")]
    rec.send_blueprint(rrb.Blueprint(rrb.Grid(*views), collapse_panels=True))
    rec.flush(timeout_sec=10.0)
    rec.disconnect()
    return path


def show(trial_bag: Path, folder: Path, bags_dir: Path, out: Path) -> str:
    """Load, simulate and score the three twins; write ``twins.rrd`` and ``twins.json`` into
    ``out``; return the console table."""
    trial = load_trial(trial_bag)
    twins = load_twins(trial, folder, bags_dir)
    out.mkdir(parents=True, exist_ok=True)
    record_rerun(out / "twins.rrd", trial, twins)
    write_json(out / "twins.json", summary(trial, twins))
    return format_table(trial, twins)


def main(argv: Sequence[str] | None = None) -> int:
    """Make (regenerate) the demo's calibrated twins of one trial (see the module docstring)."""
    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--trial", type=Path, required=True, help="the demo's trial bag")
    ap.add_argument("--bags", type=Path, required=True, help="folder of the trials (the others "
                    "are the leave-one-out training set)")
    ap.add_argument("--out", type=Path, required=True, help="folder of the two twins")
    ap.add_argument("--force", action="store_true", help="replace an existing folder")
    ap.add_argument("--workers", type=int, default=None,
                    help="run the simulations on a local Dask cluster of this many processes "
                    "(the result is the same as in this process)")
    args = ap.parse_args(argv)
    if args.out.exists() and not args.force:
        print(f"three_twins: error: {args.out} exists (pass --force to replace it)",
              file=sys.stderr)
        return 1
    try:
        cluster = ClusterSettings(n_workers=args.workers, progress=False) if args.workers else None
        with simulation_map(cluster) as map_fn:
            if args.out.exists():
                shutil.rmtree(args.out)
            make(args.trial, args.bags, args.out, map_fn=map_fn,
                 progress=lambda line: print(line, flush=True))
    except (TwinFilesError, ValueError, ExecutionError) as err:
        print(f"three_twins: error: {err}", file=sys.stderr)
        return 1
    print(json.dumps({"wrote": sorted(str(p) for p in args.out.rglob(FILE))}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
