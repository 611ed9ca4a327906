"""An interrupted sweep resumes to exactly the rows of an uninterrupted one.

One cluster for the whole test (a ``dask scheduler`` and one ``dask worker`` on 127.0.0.1);
the CLI sessions connect with ``--scheduler``. The worker's sweep tasks wait at a gate the test
opens row by row, so every interruption lands mid-sweep whatever the engine's speed. The first
session is interrupted with SIGINT (it records what it has and exits 130); reusing the folder
without ``--resume`` is refused; the second session resumes and is killed with SIGKILL while a
task is in flight; the third (in this process) resumes to the end. The final table equals the
single-process rows bit for bit, and no row was recorded twice.
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from helpers.dask_procs import DaskProcesses, wait_for
from helpers.sweep_cases import RowGate, reference_rows, same_rows, write_monte_carlo
from origami_twin.cli.sweep import main as sweep_main

ROWS = 6


@pytest.mark.slow
@pytest.mark.timeout(600)  # real processes on a shared 2-core machine
def test_interrupted_sweep_resumes_to_the_uninterrupted_rows(
        procs: DaskProcesses, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sweep = write_monte_carlo(tmp_path, runs=ROWS, duration_s=0.1)
    gate = RowGate(tmp_path, limit=2)
    address = procs.start_scheduler()
    procs.start_worker("w1", preload=gate.preload)
    out = tmp_path / "out"
    parts = out / "parts"
    argv = [sys.executable, "-m", "origami_twin.cli.sweep", sweep, "--out", out, "--scheduler",
            address, "--chunk", "1", "--no-progress", "--no-plots"]

    def recorded() -> int:
        return len(list(parts.glob("part-*.parquet")))

    first = procs.start("first", argv)
    wait_for(lambda: recorded() >= 2 and gate.waiting(), 240, "rows 0-1 and row 2 at the gate",
             procs.logs)
    first.send_signal(signal.SIGINT)
    try:
        code = first.wait(timeout=240)
    except subprocess.TimeoutExpired:
        pytest.fail(f"the interrupted sweep did not exit within 240 s:\n{procs.logs()}")
    assert code == 130, procs.logs()
    partial = pq.read_table(out / "runs.parquet")
    assert partial.column("index").to_pylist() == [0, 1]
    assert "rerun with --resume" in procs.log("first")

    # The folder holds a sweep: no silent overwrite (refused before any cluster is reached).
    assert sweep_main([str(a) for a in argv[3:]]) == 1
    assert "--resume" in capsys.readouterr().err

    gate.open_to(4)
    procs.start("second", [*argv, "--resume"])
    wait_for(lambda: recorded() >= 4, 240, "rows 2-3 of the resumed session", procs.logs)
    procs.kill("second")  # SIGKILL mid-sweep: row 4's task is in flight at the gate
    assert recorded() == 4

    gate.open_to(ROWS)
    assert sweep_main([*(str(a) for a in argv[3:]), "--resume"]) == 0  # the third, here
    log = capsys.readouterr().err
    todo = re.search(r"(\d+) already recorded, (\d+) to run", log)
    assert todo and todo.groups() == ("4", str(ROWS - 4)), log
    assert recorded() == ROWS  # every row recorded once over the three sessions
    table = pq.read_table(out / "runs.parquet")
    assert same_rows(table, reference_rows(sweep))
