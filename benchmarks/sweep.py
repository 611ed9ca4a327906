"""Sweep throughput on the execution layer: a 1,000-run Monte Carlo, scaling, task overhead.

Measures, on an embedded local cluster (the default of ``origami_sweep``):

1. **Headline**: the shipped ``manufacturing_scatter`` Monte Carlo (1.5 s 4-DOF deployments,
   physical law; ``--runs`` of them) on ``--workers`` workers, wall time from nothing to the
   last row written *including the cluster's start* (processes, engine probe, warm kernels).
   Target: 1,000 runs <= 20 s on this 2-core machine with the engine at its speed target.
2. **Efficiency 1 -> 2 workers**: the same ``--scaling-runs`` rows on a 1-worker and on a
   2-worker cluster (cluster start excluded), ``efficiency_2w = T1 / (2 T2)``. Target >= 85 %.
   256 rows by default (about 9 s on one worker): with 64 (1.3 s on two workers) a 0.1 s
   hiccup moved the ratio by 7 %, and five quiet runs read 0.83..0.94.
3. **Per-task overhead**: ``--overhead-tasks`` empty tasks through :func:`map_jobs` on the
   2-worker cluster, wall time per task (submit, schedule, run, gather, progress bar), and the
   overhead of the headline sweep: wall time beyond ``sum(run_wall_s) / workers``, per task.

Timings on a shared machine are inflated by its load: the load average is printed.
Run: ``.venv/bin/python benchmarks/sweep.py [--runs 1000] [--workers 2]``. Ends with
``sweep: runs=<n> wall_s=<s> runs_per_s=<r> efficiency_2w=<e> overhead_ms_per_task=<ms>``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
import time
from pathlib import Path

from origami_twin.execution import ClusterSettings, map_jobs, open_client, worker_count
from origami_twin.sweep.driver import run_sweep
from origami_twin.sweep.spec import SweepSpec, load_sweep

EXAMPLE = (Path(__file__).resolve().parents[1] / "ros2_ws/src/origami_twin/origami_twin/sweep"
           / "examples/manufacturing_scatter.yaml")


def _spec(runs: int, seed_offset: int = 0) -> SweepSpec:
    spec = load_sweep(EXAMPLE)
    return dataclasses.replace(spec, runs=runs, seed=spec.seed + seed_offset)


def _sweep_wall(spec: SweepSpec, workers: int, folder: Path, client=None) -> tuple[float, object]:
    t0 = time.perf_counter()
    report = run_sweep(spec, folder, ClusterSettings(n_workers=workers, progress=False,
                                                     log=lambda s: None),
                       client=client, plots=False)
    return time.perf_counter() - t0, report


def main() -> int:
    """Run the three measurements and print the headline."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=1000, help="rows of the headline sweep")
    parser.add_argument("--workers", type=int, default=2, help="workers of the headline sweep")
    parser.add_argument("--scaling-runs", type=int, default=256, help="rows of the 1-vs-2 test")
    parser.add_argument("--overhead-tasks", type=int, default=400, help="empty tasks")
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()}")
    with tempfile.TemporaryDirectory(prefix="origami_sweep_bench_") as tmp:
        folder = Path(tmp)
        wall, report = _sweep_wall(_spec(args.runs), args.workers, folder / "headline")
        table = report.table
        runs = table.num_rows
        busy = sum(table.column("run_wall_s").to_pylist())
        tasks = len(list((folder / "headline" / "parts").glob("part-*.parquet")))
        print(f"headline: {runs} runs on {args.workers} workers in {wall:.2f} s wall "
              f"(cluster start included), {runs / wall:.1f} runs/s; mean run "
              f"{1e3 * busy / max(runs, 1):.1f} ms on its worker; {tasks} tasks; "
              f"status {report.status_counts()}")
        sweep_overhead_ms = 1e3 * max(0.0, wall - busy / args.workers) / max(tasks, 1)
        print(f"headline overhead beyond the runs themselves (start included): "
              f"{sweep_overhead_ms:.1f} ms per task")
        times = {}
        for n in (1, 2):
            settings = ClusterSettings(n_workers=n, progress=False, log=lambda s: None)
            with open_client(settings) as client:
                assert worker_count(client) == n
                t, _ = _sweep_wall(_spec(args.scaling_runs, 1), n, folder / f"scale{n}", client)
                times[n] = t
                if n == 2:
                    t0 = time.perf_counter()
                    outcomes = list(map_jobs(client, abs, list(range(args.overhead_tasks)),
                                             progress=False))
                    per_task_ms = 1e3 * (time.perf_counter() - t0) / len(outcomes)
            print(f"scaling: {args.scaling_runs} runs on {n} worker(s): {t:.2f} s")
        efficiency = times[1] / (2 * times[2])
        print(f"efficiency 1 -> 2 workers: {100 * efficiency:.1f} % (target >= 85 %)")
        print(f"per-task overhead (empty tasks, 2 workers): {per_task_ms:.2f} ms")
    print(f"load average at end: {os.getloadavg()}")
    if runs != 1000:
        print(f"note: {runs} runs, not the 1,000 of the target (--runs)")
    print(f"sweep: runs={runs} wall_s={wall:.2f} runs_per_s={runs / wall:.1f} "
          f"efficiency_2w={efficiency:.3f} overhead_ms_per_task={per_task_ms:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
