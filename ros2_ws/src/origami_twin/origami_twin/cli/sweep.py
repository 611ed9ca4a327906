"""``origami_sweep``: Monte Carlo, Latin-hypercube, Sobol and grid sweeps of the deployment model.

Examples::

    origami_sweep --example manufacturing_scatter --out out/scatter      # a shipped example
    origami_sweep my_sweep.yaml --out out/my_sweep --workers 2
    origami_sweep my_sweep.yaml --out out/my_sweep --resume              # after an interruption
    origami_sweep my_sweep.yaml --out out/my_sweep --scheduler tcp://head:8786
    origami_sweep my_sweep.yaml --dry-run                                # print the design

Exit status: 0 every row recorded (diverged or invalid points are rows too); 1 bad sweep
file, output folder or cluster; 2 some tasks were lost (their rows are missing: rerun with
``--resume``); 130 interrupted (the rows recorded so far are kept: rerun with ``--resume``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

import numpy as np

from origami_twin.execution import SCHEDULER_ENV, ClusterSettings, ExecutionError
from origami_twin.sweep import metrics as metrics_doc
from origami_twin.sweep import spec as spec_doc
from origami_twin.sweep.design import design_runs
from origami_twin.sweep.driver import SweepReport, run_sweep
from origami_twin.sweep.spec import SweepFileError, load_sweep
from origami_twin.sweep.store import ResultStoreError


def examples() -> dict[str, Path]:
    """The shipped example sweep files by name."""
    folder = resources.files("origami_twin.sweep") / "examples"
    return {Path(str(p)).stem: Path(str(p)) for p in folder.iterdir() if str(p).endswith(".yaml")}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser; its epilog is the sweep-file reference."""
    p = argparse.ArgumentParser(
        prog="origami_sweep",
        description="Run many deployments of the origami model with varied parameters on Dask "
        "(a local cluster by default, an existing one with --scheduler) and write one Parquet "
        "row per run (parameters, metrics, status, reason), plots and optional Sobol indices.",
        epilog="THE SWEEP FILE\n" + (spec_doc.__doc__ or "").split("\n", 1)[1]
        + "\nMETRICS\n" + (metrics_doc.__doc__ or "").split("\n", 1)[1]
        + "\nOUTPUT: <out>/runs.parquet (one row per run), <out>/parts/ (incremental), "
        "<out>/manifest.json, <out>/plots/*.png, <out>/sobol.json (sobol designs).\n"
        + "\nUSE\n" + (__doc__ or "").split("\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("sweep", nargs="?", type=Path, help="sweep file (YAML)")
    p.add_argument("--example", choices=sorted(examples()), help="run a shipped example file")
    p.add_argument("--out", type=Path, help="output folder (default: out/sweeps/<name>)")
    p.add_argument("--resume", action="store_true",
                   help="continue the sweep already in --out, skipping its recorded rows")
    p.add_argument("--scheduler", help=f"existing Dask scheduler, e.g. tcp://host:8786 (default: "
                   f"${SCHEDULER_ENV}, else a local cluster)")
    p.add_argument("--workers", type=int, default=None,
                   help="local cluster: worker processes (default: one per core; 0: "
                   "one thread worker in this process)")
    p.add_argument("--chunk", type=int, default=None, help="rows per task (default: automatic)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--dry-run", action="store_true", help="print the design, run nothing")
    return p


def _print_design(spec_path: Path) -> int:
    spec = load_sweep(spec_path)
    runs = design_runs(spec)
    print(f"sweep {spec.name!r}: {spec.method}, {len(runs)} rows, seed {spec.seed}, "
          f"fingerprint {spec.fingerprint()}")
    for run in runs[:5] + ([] if len(runs) <= 10 else [None]) + runs[max(5, len(runs) - 5):]:
        print("  ..." if run is None else f"  {run.run_id}  {run.values}")
    return 0


def _summary(report: SweepReport) -> str:
    lines = [
        f"rows: {report.table.num_rows}/{report.rows} recorded ({report.skipped} from earlier "
        f"sessions, {report.ran} now) in {report.wall_s:.1f} s; status: {report.status_counts()}"
    ]
    ok = np.array([s == "ok" for s in report.table.column("status").to_pylist()], bool)
    for name in report.table.column_names:
        if name.endswith(("_s", "_rad", "_J", "_m", "_rad_per_s")) and name != "run_wall_s":
            y = report.table.column(name).to_numpy(zero_copy_only=False).astype(float)[ok]
            y = y[np.isfinite(y)]
            if y.size:
                lo, med, hi = np.percentile(y, [5, 50, 95])
                lines.append(f"  {name}: median {med:.5g}, 5-95 % [{lo:.5g}, {hi:.5g}] (n={y.size})")
    if report.sobol:
        for metric, res in report.sobol.items():
            if "ST" in res:
                top = ", ".join(f"{k} ST={v:.2f}" for k, v in
                                sorted(res["ST"].items(), key=lambda kv: -kv[1]))
                lines.append(f"  Sobol {metric}: {top}")
            else:
                lines.append(f"  Sobol {metric}: skipped ({res['skipped']})")
    lines.append(f"results: {report.out / 'runs.parquet'}")
    lines += [f"plot: {p}" for p in report.plots]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``origami_sweep``."""
    parser = build_parser()
    args = parser.parse_args(argv)
    path = examples()[args.example] if args.example else args.sweep
    if path is None:
        parser.error("give a sweep file or --example NAME")
    try:
        if args.dry_run:
            return _print_design(path)
        spec = load_sweep(path)
        out = args.out or Path("out") / "sweeps" / spec.name
        settings = ClusterSettings(scheduler=args.scheduler, n_workers=args.workers,
                                   progress=not args.no_progress)
        report = run_sweep(spec, out, settings, resume=args.resume, chunk=args.chunk,
                           plots=not args.no_plots)
    except (SweepFileError, ResultStoreError, ExecutionError, ValueError) as exc:
        print(f"origami_sweep: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("origami_sweep: interrupted before any row ran; nothing recorded", file=sys.stderr)
        return 130
    print(_summary(report))
    for failure in report.failed_tasks:
        print(f"origami_sweep: lost task: {failure}", file=sys.stderr)
    if report.interrupted:
        return 130
    if report.failed_tasks or not report.complete:
        missing = report.rows - report.table.num_rows
        print(f"origami_sweep: {missing} rows missing: rerun with --resume", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
