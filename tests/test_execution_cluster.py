"""The execution layer on a real cluster: ``dask scheduler`` + ``dask worker`` processes.

A sweep through ``--scheduler`` survives a worker killed mid-sweep (every row exactly once,
equal to the single-process rows); campaign-style per-trial callables run through the layer,
a failing trial is an outcome; a worker that cannot import the engine is named and retired.
Everything listens on 127.0.0.1 only and is killed at the end, even on failure.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from helpers.dask_procs import DaskProcesses, wait_for
from helpers.sweep_cases import reference_rows, same_rows, write_monte_carlo
from origami_twin.execution import ClusterSettings, DaskPool, open_client, run_campaign_jobs


@pytest.mark.slow
@pytest.mark.timeout(900)  # real processes on a shared 2-core machine
def test_sweep_through_scheduler_survives_a_killed_worker(procs: DaskProcesses,
                                                          tmp_path: Path) -> None:
    sweep = write_monte_carlo(tmp_path, runs=10, duration_s=0.4)
    reference = reference_rows(sweep)
    address = procs.start_scheduler()
    procs.start_worker("w1")
    procs.start_worker("w2")
    procs.wait_workers(2)
    out = tmp_path / "out"
    parts = out / "parts"
    cli = procs.start("cli", [sys.executable, "-m", "origami_twin.cli.sweep", sweep, "--out", out,
                              "--scheduler", address, "--chunk", "1", "--no-plots",
                              "--no-progress"])
    wait_for(lambda: len(list(parts.glob("part-*.parquet"))) >= 2, 180,
             "the first rows of the sweep", procs.logs)
    procs.kill("w2")  # mid-sweep: w2 holds a running task (one row per task, both busy)
    assert cli.wait(timeout=600) == 0, procs.logs()
    table = pq.read_table(out / "runs.parquet")
    ids = table.column("run_id").to_pylist()
    assert sorted(ids) == sorted(reference.column("run_id").to_pylist())
    assert len(set(ids)) == len(ids) == 10
    assert len(list(parts.glob("part-*.parquet"))) == 10  # no task's rows recorded twice
    assert same_rows(table, reference)
    assert "dask cluster: scheduler tcp://127.0.0.1" in procs.log("cli")


@pytest.mark.timeout(600)
def test_campaign_jobs_run_through_the_layer_and_a_broken_worker_is_named(
        procs: DaskProcesses, tmp_path: Path) -> None:
    blocker = tmp_path / "no_engine.py"
    blocker.write_text("import sys\nsys.modules['origami_sim'] = None  # this worker lacks it\n")
    address = procs.start_scheduler()
    procs.start_worker("good")
    procs.start_worker("broken", preload=blocker)
    procs.wait_workers(2)
    lines: list[str] = []
    settings = ClusterSettings(scheduler=address, progress=False, log=lines.append)
    outcomes = run_campaign_jobs([4.0, -1.0, 9.0, 16.0], math.sqrt, settings)
    assert [o.index for o in outcomes] == [0, 1, 2, 3]
    assert [o.value for o in outcomes if o.ok] == [2.0, 3.0, 4.0]
    assert isinstance(outcomes[1].error, ValueError)  # a failing trial is an outcome
    named = [line for line in lines if "'broken'" in line]
    assert named and "cannot import the engine" in named[0], lines
    assert not any("'good'" in line for line in lines)
    with open_client(settings) as client:  # the calibration-style map on the same cluster
        assert DaskPool(client).map(abs, [-1, 2, -3]) == [1, 2, 3]
