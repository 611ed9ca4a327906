"""Shared fixtures: an isolated ROS graph per test, and the location of third-party test data."""

from __future__ import annotations

import contextlib
import fcntl
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import IO, Any

import pytest

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent

# Domain ids whose Fast DDS ports stay inside the Linux ephemeral-port gap.
_DOMAIN_POOL = [*range(1, 101), *range(215, 233)]
_LOCK_DIR = Path(os.environ.get("TMPDIR", "/tmp")) / "origami_twin_ros_domains"


def external_data() -> Path:
    """``../shared/external-data`` beside the checkout, or ``$ORIGAMI_EXTERNAL_DATA``."""
    return Path(os.environ.get("ORIGAMI_EXTERNAL_DATA", REPO.parent / "shared" / "external-data"))


@pytest.fixture
def external_data_dir() -> Path:
    """The third-party data folder; skips the test with a clear message when it is absent."""
    path = external_data()
    if not path.is_dir():
        pytest.skip(f"third-party test data not found at {path} (set ORIGAMI_EXTERNAL_DATA)")
    return path


@contextlib.contextmanager
def _claim_domain() -> Iterator[int]:
    """Hold an exclusive lock on a free ROS_DOMAIN_ID, across processes and parallel runs."""
    _LOCK_DIR.mkdir(parents=True, exist_ok=True)
    start = os.getpid() % len(_DOMAIN_POOL)
    for offset in range(len(_DOMAIN_POOL)):
        domain = _DOMAIN_POOL[(start + offset) % len(_DOMAIN_POOL)]
        handle = (_LOCK_DIR / f"{domain}.lock").open("w")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            continue
        try:
            yield domain
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
            handle.close()
        return
    raise RuntimeError("no free ROS_DOMAIN_ID: too many ROS tests running at once")


class RosGraph:
    """One isolated ROS graph: its own ROS_DOMAIN_ID, discovery limited to localhost.

    * ``env`` is the environment for child processes; ``start()`` runs one in its own process
      group and logs its output to ``<tmp>/<name>.log``; every child is stopped (SIGINT, then
      SIGKILL after a grace period) at teardown, so no test leaves a process behind.
    * ``context`` is an rclpy context in this process on the same domain; ``node()`` makes nodes
      in it and ``spin_until()`` spins them until a condition holds.
    """

    def __init__(self, domain_id: int, tmp_path: Path) -> None:
        self.domain_id = domain_id
        self.tmp_path = tmp_path
        self.env = dict(os.environ)
        self.env.update(
            ROS_DOMAIN_ID=str(domain_id),
            ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
            RMW_IMPLEMENTATION="rmw_fastrtps_cpp",
            PYTHONUNBUFFERED="1",
            PATH=f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}",
        )
        self.env.pop("ROS_LOCALHOST_ONLY", None)
        self.processes: list[tuple[subprocess.Popen[bytes], IO[bytes], Path]] = []
        self._context: Any = None
        self._executor: Any = None
        self._nodes: list[Any] = []

    def start(self, args: Sequence[str], name: str, **kwargs: Any) -> subprocess.Popen[bytes]:
        """Start a child process in this graph; its output goes to ``log(name)``."""
        log_path = self.tmp_path / f"{name}.log"
        log = log_path.open("wb")
        process = subprocess.Popen(
            [str(a) for a in args],
            env=self.env,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            **kwargs,
        )
        self.processes.append((process, log, log_path))
        return process

    def log(self, name: str) -> str:
        """Everything a started process has printed so far."""
        return (self.tmp_path / f"{name}.log").read_text(errors="replace")

    def interrupt(
        self, process: subprocess.Popen[bytes], sig: int = signal.SIGINT, timeout: float = 20.0
    ) -> int:
        """Send ``sig`` to a child's process group and wait for it to exit; returns its code."""
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, sig)
        return process.wait(timeout=timeout)

    @property
    def context(self) -> Any:
        """An rclpy context on this graph's domain (created on first use)."""
        if self._context is None:
            import rclpy
            from rclpy.executors import SingleThreadedExecutor

            os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
            self._context = rclpy.Context()
            rclpy.init(context=self._context, domain_id=self.domain_id)
            self._executor = SingleThreadedExecutor(context=self._context)
        return self._context

    def node(self, name: str) -> Any:
        """A node in this graph's in-process context, added to its executor."""
        from rclpy.node import Node

        node = Node(name, context=self.context)
        self._executor.add_node(node)
        self._nodes.append(node)
        return node

    def spin_until(self, condition: Callable[[], bool], timeout: float) -> bool:
        """Spin this graph's nodes until ``condition()`` is true or ``timeout`` (s) passes."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return True
            self._executor.spin_once(timeout_sec=0.05)
        return condition()

    def close(self) -> None:
        """Stop every child process and shut the in-process context down."""
        for process, log, _ in self.processes:
            if process.poll() is None:
                try:
                    self.interrupt(process, signal.SIGINT, timeout=10.0)
                except subprocess.TimeoutExpired:
                    with contextlib.suppress(ProcessLookupError):
                        os.killpg(process.pid, signal.SIGKILL)
                    process.wait(timeout=10.0)
            log.close()
        if self._context is not None:
            for node in self._nodes:
                node.destroy_node()
            self._executor.shutdown()
            self._context.try_shutdown()


@pytest.fixture
def ros_graph(tmp_path: Path) -> Iterator[RosGraph]:
    """An isolated ROS graph for one test (see :class:`RosGraph`)."""
    with _claim_domain() as domain:
        graph = RosGraph(domain, tmp_path)
        try:
            yield graph
        finally:
            graph.close()


@pytest.fixture(scope="session", autouse=True)
def no_process_left_behind() -> Iterator[None]:
    """Fail the run if any test left a child process running."""
    import psutil

    yield
    leftovers = [
        p for p in psutil.Process().children(recursive=True)
        if p.is_running() and p.status() != psutil.STATUS_ZOMBIE
    ]
    if leftovers:
        for process in leftovers:
            process.kill()
        pytest.fail(f"tests left processes behind: {[p.cmdline() for p in leftovers]}")
