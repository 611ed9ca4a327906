"""Keep one run's ROS graph to itself: a claimed ROS_DOMAIN_ID and localhost-only discovery.

Used by the demo, the benchmarks and the tests, so that concurrent runs on one machine never
cross-talk. A domain id is claimed with an exclusive lock file per id, held for as long as the
``with`` block runs, across processes and parallel test runs. :class:`RosGraph` starts child
processes in such a graph and talks to them from an rclpy context in this process.

Start-up: a replay is started paused and resumed by :func:`resume_when_matched` once every node
waited for has reported, on :mod:`origami_msgs_py.readiness`, that both sides of each of its
streams have matched (no fixed sleep: nothing is published before it can be received).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import signal
import stat
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import IO, Any

from origami_msgs_py.readiness import ReadinessMonitor

DOMAIN_POOL: tuple[int, ...] = (*range(1, 101), *range(215, 233))
"""Domain ids whose Fast DDS ports stay clear of the Linux ephemeral-port range."""

def lock_dir() -> Path:
    """The caller's private folder of domain lock files, made safely on first use.

    ``$XDG_RUNTIME_DIR`` (private by design) when set, else ``<tmp>/origami_twin-<uid>``; the
    folder must be a real directory (not a symlink) owned by this user and closed to others,
    else :class:`UnsafeLockDirError` (a planted symlink could truncate a victim's file).
    """
    base = os.environ.get("XDG_RUNTIME_DIR")
    root = Path(base) if base else Path(os.environ.get("TMPDIR", "/tmp")) / f"origami_twin-{os.getuid()}"
    path = root / "ros_domains" if base else root
    for folder in ([root, path] if base else [path]):
        with contextlib.suppress(FileExistsError):
            folder.mkdir(mode=0o700)
    info = os.lstat(path)
    if not stat.S_ISDIR(info.st_mode) or info.st_uid != os.getuid() or info.st_mode & 0o077:
        raise UnsafeLockDirError(
            f"{path}: expected a private directory of this user (mode 700, not a symlink)"
        )
    return path


def _open_lock(path: Path) -> int:
    """Open (create) a lock file without following a symlink; returns the descriptor."""
    return os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)


class NoFreeDomainError(RuntimeError):
    """Every domain id of the pool is held by another run."""


class UnsafeLockDirError(RuntimeError):
    """The lock folder is not a private directory of this user; the text names it."""


class ServiceCallError(RuntimeError):
    """A service was not offered, or did not answer, in time; the text names it."""


def call_trigger(
    node: Any, spin_once: Callable[[float], None], service: str, timeout_s: float = 30.0
) -> Any:
    """Call a ``std_srvs/Trigger`` service from ``node`` and return its response."""
    from std_srvs.srv import Trigger

    client = node.create_client(Trigger, service)
    try:
        deadline = time.monotonic() + timeout_s
        while not client.service_is_ready():
            if time.monotonic() > deadline:
                raise ServiceCallError(f"{service} not offered within {timeout_s:.0f} s")
            spin_once(0.05)
        future = client.call_async(Trigger.Request())
        while not future.done():
            if time.monotonic() > deadline:
                raise ServiceCallError(f"{service} did not answer within {timeout_s:.0f} s")
            spin_once(0.05)
        return future.result()
    finally:
        node.destroy_client(client)


def resume_when_matched(
    monitor: ReadinessMonitor,
    node: Any,
    spin_once: Callable[[float], None],
    nodes: Sequence[str],
    replay: str = "vicon_replay",
    timeout_s: float = 60.0,
    alive: Callable[[], None] = lambda: None,
    note: Callable[[list[str]], None] | None = None,
) -> None:
    """Resume the paused ``replay`` once ``nodes`` (the replay included or not) and every local
    node of ``monitor`` have matched both sides of every stream between them; raises
    :class:`~origami_msgs_py.readiness.NotMatchedError` naming what is missing after
    ``timeout_s`` (``note(missing)`` is told meanwhile, see
    :meth:`~origami_msgs_py.readiness.ReadinessMonitor.wait`)."""
    monitor.wait(spin_once, [replay, *nodes], timeout_s, alive, note)
    response = call_trigger(node, spin_once, f"/{replay}/resume", timeout_s)
    if not response.success:
        raise ServiceCallError(f"/{replay}/resume refused: {response.message}")


@contextlib.contextmanager
def claim_domain(requested: int | None = None) -> Iterator[int]:
    """Hold a free ROS_DOMAIN_ID for the block (or use ``requested`` as it is)."""
    if requested is not None:
        yield requested
        return
    folder = lock_dir()
    start = os.getpid() % len(DOMAIN_POOL)
    for offset in range(len(DOMAIN_POOL)):
        domain = DOMAIN_POOL[(start + offset) % len(DOMAIN_POOL)]
        try:
            handle = _open_lock(folder / f"{domain}.lock")
        except OSError:  # not a regular file of ours (a symlink, say): never touched, skipped
            continue
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(handle)
            continue
        try:
            yield domain
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
            os.close(handle)
        return
    raise NoFreeDomainError("no free ROS_DOMAIN_ID: every id of the pool is in use")


def isolated_env(domain: int, base: dict[str, str] | None = None) -> dict[str, str]:
    """An environment for child processes on ``domain`` with localhost-only discovery."""
    env = dict(os.environ if base is None else base)
    env.update(
        ROS_DOMAIN_ID=str(domain),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
        RMW_IMPLEMENTATION="rmw_fastrtps_cpp",
        PYTHONUNBUFFERED="1",
    )
    env.pop("ROS_LOCALHOST_ONLY", None)  # deprecated in Jazzy; conflicts with the range above
    return env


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
        self.env = isolated_env(domain_id)
        # Console scripts of the running interpreter's venv come first on PATH.
        self.env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{self.env.get('PATH', '')}"
        self.processes: list[tuple[subprocess.Popen[bytes], IO[bytes], Path]] = []
        self._context: Any = None
        self._executor: Any = None
        self._nodes: list[Any] = []
        self._monitor: ReadinessMonitor | None = None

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

    def spin_once(self, seconds: float) -> None:
        """Process this graph's in-process callbacks for at most ``seconds``."""
        _ = self.context
        self._executor.spin_once(timeout_sec=seconds)

    @property
    def monitor(self) -> ReadinessMonitor:
        """The readiness monitor of this graph; it counts every in-process node's endpoints."""
        if self._monitor is None:
            self._monitor = ReadinessMonitor(self.node("graph_readiness_monitor"))
        self._monitor.local_nodes = list(self._nodes)
        return self._monitor

    def wait_until_matched(self, nodes: Sequence[str], timeout: float = 60.0) -> None:
        """Wait until ``nodes`` have reported and every stream between them and this process's
        nodes is matched on both sides (see :mod:`origami_msgs_py.readiness`)."""
        self.monitor.wait(self.spin_once, nodes, timeout, self._alive)

    def resume_when_matched(
        self, nodes: Sequence[str] = (), replay: str = "vicon_replay", timeout: float = 60.0
    ) -> None:
        """:func:`resume_when_matched` from this graph, counting its in-process nodes too."""
        monitor = self.monitor
        resume_when_matched(
            monitor, monitor.node, self.spin_once, nodes, replay, timeout, self._alive
        )

    def _alive(self) -> None:
        """Raise if a started process has failed (a wait for it would only time out)."""
        for process, _, log_path in self.processes:
            if process.poll() not in (None, 0):
                tail = log_path.read_text(errors="replace")[-2000:]
                raise ServiceCallError(
                    f"{process.args[0]} exited with code {process.returncode}; its log ends:\n{tail}"
                )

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
