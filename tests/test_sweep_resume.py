"""An interrupted sweep resumes to exactly the rows of an uninterrupted one.

The CLI runs on its default embedded local cluster; it is interrupted with SIGINT (it records
what it has and exits 130), resumed and killed with SIGKILL (process group: the CLI and its
workers), then resumed to the end. The final table equals the single-process rows bit for bit
and no row was recorded twice.
"""

from __future__ import annotations

import re
import signal
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from helpers.dask_procs import DaskProcesses, wait_for
from helpers.sweep_cases import reference_rows, same_rows, write_monte_carlo

ROWS = 8


@pytest.mark.slow
@pytest.mark.timeout(900)  # three local-cluster starts: tens of seconds each on a loaded machine
def test_interrupted_sweep_resumes_to_the_uninterrupted_rows(procs: DaskProcesses,
                                                             tmp_path: Path) -> None:
    sweep = write_monte_carlo(tmp_path, runs=ROWS, duration_s=0.2)
    out = tmp_path / "out"
    parts = out / "parts"
    argv = [sys.executable, "-m", "origami_twin.cli.sweep", sweep, "--out", out, "--workers", "1",
            "--chunk", "1", "--no-progress", "--no-plots"]

    def recorded() -> int:
        return len(list(parts.glob("part-*.parquet")))

    first = procs.start("first", argv)
    wait_for(lambda: recorded() >= 2, 180, "two recorded rows", procs.logs)
    first.send_signal(signal.SIGINT)
    assert first.wait(timeout=120) == 130, procs.logs()
    partial = pq.read_table(out / "runs.parquet")
    assert 2 <= partial.num_rows < ROWS
    assert "rerun with --resume" in procs.log("first")

    refused = procs.start("refused", argv)  # the folder holds a sweep: no silent overwrite
    assert refused.wait(timeout=120) == 1
    assert "--resume" in procs.log("refused")

    procs.start("second", [*argv, "--resume"])
    done = partial.num_rows
    wait_for(lambda: recorded() >= done + 1, 180, "a row of the resumed session", procs.logs)
    procs.kill("second")  # SIGKILL of the CLI and its local workers
    killed_at = recorded()
    assert killed_at < ROWS, "the second session finished before it could be killed"

    third = procs.start("third", [*argv, "--resume"])
    assert third.wait(timeout=600) == 0, procs.logs()
    todo = re.search(r"(\d+) already recorded, (\d+) to run", procs.log("third"))
    assert todo and int(todo.group(1)) == killed_at and int(todo.group(2)) == ROWS - killed_at
    assert recorded() == ROWS  # every row recorded once over the three sessions
    table = pq.read_table(out / "runs.parquet")
    assert same_rows(table, reference_rows(sweep))
