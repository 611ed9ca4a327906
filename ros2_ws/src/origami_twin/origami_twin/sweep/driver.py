"""Run a sweep end to end: design, execution layer, Parquet rows, plots, Sobol indices.

:func:`run_sweep` makes the design on the client, skips the rows already recorded (resume),
sends the rest to the cluster in chunks (one task = several rows, to keep the per-task overhead
small against the runs), records every finished task as a Parquet part the moment it arrives,
and at the end (also after Ctrl-C) rewrites ``runs.parquet`` from the parts, then plots.
"""

from __future__ import annotations

import contextlib
import json
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import pyarrow as pa
from distributed import Client

from origami_twin.execution import (
    ClusterSettings,
    chunk_size,
    chunked,
    map_jobs,
    open_client,
    worker_count,
)
from origami_twin.sweep.design import design_runs
from origami_twin.sweep.plots import plot_sweep
from origami_twin.sweep.runner import run_rows
from origami_twin.sweep.sensitivity import sobol_indices
from origami_twin.sweep.spec import SweepSpec
from origami_twin.sweep.store import ResultStore


@dataclass
class SweepReport:
    """What a sweep session did."""

    out: Path
    table: pa.Table
    """Every recorded row (this session's and earlier ones'), sorted by index."""
    rows: int
    """Rows of the design."""
    skipped: int
    """Rows already recorded before this session (resume)."""
    ran: int
    """Rows recorded by this session."""
    wall_s: float
    interrupted: bool = False
    failed_tasks: list[str] = field(default_factory=list)
    """Tasks whose rows are missing (lost after retries): what happened to each."""
    plots: list[Path] = field(default_factory=list)
    sobol: dict | None = None

    @property
    def complete(self) -> bool:
        """Every row of the design is recorded."""
        return self.table.num_rows == self.rows

    def status_counts(self) -> dict[str, int]:
        """Rows per status."""
        return dict(Counter(self.table.column("status").to_pylist()))


def run_sweep(
    spec: SweepSpec,
    out: Path,
    settings: ClusterSettings | None = None,
    *,
    resume: bool = False,
    chunk: int | None = None,
    client: Client | None = None,
    plots: bool = True,
) -> SweepReport:
    """Run (or resume) a sweep into ``out``; see the module docstring.

    ``client``: an open client to reuse (else one is opened from ``settings``); ``chunk``: rows
    per task (default :func:`origami_twin.execution.chunk_size`).
    """
    settings = settings or ClusterSettings()
    t0 = time.perf_counter()
    runs = design_runs(spec)
    store = ResultStore(out, spec, runs, resume)
    done = store.finished() if resume else set()
    todo = [r for r in runs if r.run_id not in done]
    settings.say(f"sweep {spec.name!r} ({spec.method}): {len(runs)} rows, "
                 f"{len(runs) - len(todo)} already recorded, {len(todo)} to run -> {out}")
    report = SweepReport(out, store.schema.empty_table(), len(runs), len(runs) - len(todo), 0, 0.0)
    try:
        if todo:
            with contextlib.ExitStack() as stack:
                if client is None:
                    client = stack.enter_context(open_client(settings))
                size = chunk or chunk_size(len(todo), worker_count(client))
                chunks = chunked(todo, size)
                for outcome in map_jobs(
                    client, run_rows, chunks, common=(spec,), weights=[len(c) for c in chunks],
                    unit="runs", description=spec.name, progress=settings.progress,
                    key_prefix=f"sweep-{spec.fingerprint()}",
                ):
                    rows = chunks[outcome.index]
                    if outcome.ok:
                        store.write(outcome.value)
                        report.ran += len(outcome.value)
                    else:
                        err = outcome.error
                        report.failed_tasks.append(
                            f"rows {rows[0].index}..{rows[-1].index}: {type(err).__name__}: {err}"
                        )
    except KeyboardInterrupt:
        report.interrupted = True
        settings.say("interrupted: the rows recorded so far are kept; rerun with --resume")
    report.table = store.consolidate()
    report.wall_s = time.perf_counter() - t0
    if report.complete and spec.method == "sobol":
        report.sobol = sobol_indices(spec, report.table)
        (Path(out) / "sobol.json").write_text(json.dumps(report.sobol, indent=2))
    if plots and report.table.num_rows and not report.interrupted:
        report.plots = plot_sweep(spec, report.table, Path(out) / "plots", report.sobol)
    return report
