"""Real Dask processes for tests: a scheduler and workers on 127.0.0.1, killed on close.

Every process runs in its own session (process group), so :meth:`DaskProcesses.close` kills it
and anything it spawned, even when a test fails half-way. Waits are for events (a file, a
worker count), each with a timeout that fails loudly and shows the processes' logs.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

DASK = Path(sys.executable).with_name("dask")


def wait_for(predicate: Callable[[], bool], timeout: float, what: str,
             logs: Callable[[], str] = lambda: "") -> None:
    """Poll ``predicate`` until true; AssertionError naming ``what`` after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}\n{logs()}")
        time.sleep(0.05)


class DaskProcesses:
    """Processes of one test (scheduler, workers, CLIs), each in its own session."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.procs: dict[str, subprocess.Popen] = {}
        self.scheduler_file = folder / "scheduler.json"
        self.address = ""

    def start(self, name: str, argv: Sequence[str | Path]) -> subprocess.Popen:
        """Start a process whose stdout+stderr go to ``<folder>/<name>.log``."""
        log = (self.folder / f"{name}.log").open("wb")
        proc = subprocess.Popen([str(a) for a in argv], stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True, cwd=self.folder)
        log.close()
        self.procs[name] = proc
        return proc

    def log(self, name: str) -> str:
        """The output of one process so far."""
        path = self.folder / f"{name}.log"
        return path.read_text(errors="replace") if path.exists() else ""

    def logs(self) -> str:
        """Every process's output, for failure messages."""
        return "\n".join(f"--- {n} ---\n{self.log(n)[-3000:]}" for n in self.procs)

    def start_scheduler(self, timeout: float = 90.0) -> str:
        """Start ``dask scheduler`` on a free port of 127.0.0.1; return its address."""
        self.start("scheduler", [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                 "--no-dashboard", "--scheduler-file", self.scheduler_file])

        def ready() -> bool:
            try:
                self.address = json.loads(self.scheduler_file.read_text())["address"]
            except (OSError, ValueError, KeyError):
                return False
            return True

        wait_for(ready, timeout, "the scheduler to write its address", self.logs)
        return self.address

    def start_worker(self, name: str, preload: Path | None = None) -> subprocess.Popen:
        """Start one single-threaded ``dask worker`` (no nanny: a kill is a lost worker)."""
        argv = [DASK, "worker", "--scheduler-file", self.scheduler_file, "--nthreads", "1",
                "--no-nanny", "--name", name, "--host", "127.0.0.1", "--no-dashboard",
                "--death-timeout", "120"]
        if preload is not None:
            argv += ["--preload", preload]
        return self.start(name, argv)

    def wait_workers(self, n: int, timeout: float = 120.0) -> None:
        """Wait until ``n`` workers are connected to the scheduler."""
        from distributed import Client

        with Client(self.address, timeout="30s", set_as_default=False) as client:
            try:
                client.wait_for_workers(n, timeout=timeout)
            except TimeoutError as exc:
                raise AssertionError(f"{n} workers did not connect\n{self.logs()}") from exc

    def kill(self, name: str, sig: int = signal.SIGKILL, timeout: float = 30.0) -> int:
        """Send ``sig`` to a process's whole group; wait for it; return its exit code."""
        proc = self.procs[name]
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, sig)
        return proc.wait(timeout=timeout)

    def close(self) -> None:
        """Kill every process group started here (also the ones already ended: orphans)."""
        for proc in self.procs.values():
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(proc.pid, signal.SIGKILL)
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(timeout=30)
