"""The execution layer on a real cluster: ``dask scheduler`` + ``dask worker`` processes.

A sweep and a campaign through ``--scheduler``: one worker is killed while it holds a sweep
task (the worker's sweep tasks wait at a gate the test opens, so the kill lands mid-task
whatever the engine's speed) and a new worker joins; every sweep row is present exactly once
and equal to the single-process rows, and every campaign trial once, equal to the trial
compared in this process. Campaign-style per-trial callables run through the layer, a failing
trial is an outcome; a worker that cannot import the engine is named and retired. Everything
listens on 127.0.0.1 only and is killed at the end, even on failure.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from helpers.dask_procs import DaskProcesses, wait_for
from helpers.sweep_cases import RowGate, reference_rows, same_rows, write_monte_carlo
from origami_sim.compare.metrics import MetricSettings
from origami_sim.compare.session import SessionSettings
from origami_sim.simulate import SimOptions
from origami_twin import campaign
from origami_twin.execution import ClusterSettings, DaskPool, open_client, run_campaign_jobs
from origami_twin.trial import compare_trial

REPO = Path(__file__).resolve().parents[1]
ROWS = 8
TRIALS = ("cup_down_01", "cup_up_01")  # shipped SYNTHETIC bags (see bags/README.md)


def _same_metric(documented: float | None, value: float) -> bool:
    """A metric of the campaign's JSON (NaN written as null) equals this process's value."""
    return math.isnan(value) if documented is None else documented == value


@pytest.mark.slow
@pytest.mark.timeout(900)  # real processes on a shared 2-core machine
def test_a_sweep_and_a_campaign_through_scheduler_survive_a_killed_worker(
        procs: DaskProcesses, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sweep = write_monte_carlo(tmp_path, runs=ROWS, duration_s=0.2)
    gate = RowGate(tmp_path, limit=2)
    address = procs.start_scheduler()
    procs.start_worker("w1", preload=gate.preload)
    procs.start_worker("w2", preload=gate.preload)
    procs.wait_workers(2)
    out = tmp_path / "sweep"
    parts = out / "parts"
    cli = procs.start("sweep", [sys.executable, "-m", "origami_twin.cli.sweep", sweep, "--out",
                                out, "--scheduler", address, "--chunk", "1", "--no-plots",
                                "--no-progress"])
    wait_for(lambda: gate.waiting() == {"w1", "w2"}, 240, "a sweep task of each worker",
             procs.logs)
    procs.kill("w2")  # mid-task: its row is not recorded and must run again elsewhere
    procs.start_worker("w3", preload=gate.preload)  # joins mid-sweep: warmed before it works
    gate.open_to(ROWS)
    assert cli.wait(timeout=600) == 0, procs.logs()
    table = pq.read_table(out / "runs.parquet")
    ids = table.column("run_id").to_pylist()
    reference = reference_rows(sweep)
    assert sorted(ids) == sorted(reference.column("run_id").to_pylist())
    assert len(set(ids)) == len(ids) == ROWS
    assert len(list(parts.glob("part-*.parquet"))) == ROWS  # no task's rows recorded twice
    assert same_rows(table, reference)
    assert "dask cluster: scheduler tcp://127.0.0.1" in procs.log("sweep")

    bags = tmp_path / "bags"
    bags.mkdir()
    for name in TRIALS:
        (bags / name).symlink_to(REPO / "bags" / name)
    document = tmp_path / "campaign.json"
    capsys.readouterr()
    assert campaign.main([str(bags), "--scheduler", address, "--json", str(document),
                          "--no-progress"]) == 0, procs.logs()  # the CLI, in this process
    assert "dask cluster: scheduler tcp://127.0.0.1" in capsys.readouterr().err
    trials = json.loads(document.read_text())["trials"]
    assert [t["name"] for t in trials] == sorted(TRIALS)  # each trial once, in bag order
    settings = SessionSettings(metrics=MetricSettings(deployment_threshold_rad=math.radians(5)))
    for trial in trials:
        mine = compare_trial(bags / trial["name"], settings=settings,
                             options=SimOptions(integrator="adaptive", step=1e-4))
        for field in ("metrics", "release_state"):
            theirs, ours = trial[field], getattr(mine, field)
            assert theirs.keys() == ours.keys()
            different = [k for k, v in ours.items() if not _same_metric(theirs[k], v)]
            assert not different, (trial["name"], field, different)
        assert trial["error"] == mine.error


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
        items = list(range(-40, 40))  # several chunks per worker: the order is the items'
        assert DaskPool(client).map(abs, items) == [abs(i) for i in items]


def test_a_script_without_the_main_guard_is_told_what_it_needs(tmp_path: Path) -> None:
    # Local workers are spawned processes that import the script again: unguarded, the
    # script's own cluster start fails in each of them, and the error says why.
    script = tmp_path / "unguarded.py"
    script.write_text("from origami_twin.execution import ClusterSettings, open_client\n"
                      "with open_client(ClusterSettings(n_workers=1, progress=False)):\n"
                      "    pass\n")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode != 0
    last = done.stderr.strip().splitlines()[-1]
    assert "ExecutionError: cannot start the local Dask cluster" in last
    assert 'if __name__ == "__main__":' in last
