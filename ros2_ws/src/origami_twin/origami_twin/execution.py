"""The one execution layer for many independent jobs: sweeps, campaign trials, calibration.

Everything that runs many independent simulations goes through ``dask.distributed``:

- **Default**: an embedded :class:`distributed.LocalCluster` of process workers on 127.0.0.1,
  one per core, one thread each (the engine is single-threaded numba); nothing to start by hand.
  ``n_workers=0`` (the CLIs' ``--workers 0``): one thread worker inside this process, no
  process to start (a debugger, a test, a handful of jobs; no parallelism: the engine holds
  the GIL).
- **A cluster by address**: ``scheduler="tcp://host:8786"`` (the CLIs' ``--scheduler``) or the
  ``DASK_SCHEDULER_ADDRESS`` environment variable runs the same jobs on an existing cluster
  (``dask scheduler`` / ``dask worker`` by hand, ``dask-jobqueue`` on Slurm/PBS, a cloud).

On connecting, every worker is probed: a worker that cannot import the engine is reported by
name and address with the import error, and retired so it takes no work (no usable worker at
all is an :class:`ExecutionError`). The :class:`EngineWarmup` plugin then loads the engine's
compiled numba kernels (``python -m origami_sim.dynamics``: a cold compile is minutes, a warm
disk cache about a second) on every worker, present and future, before any job runs there.

Faults: a worker that dies mid-job (killed, out of memory, its node lost) has its jobs rerun
elsewhere by the scheduler; each job's result is taken exactly once, in the order jobs finish,
so no result is lost or duplicated. An exception inside a job is its :class:`JobOutcome`'s
``error`` (after ``retries`` reruns, none by default), never a crash of the whole set.

Use::

    with open_client(ClusterSettings(scheduler=None)) as client:      # local cluster
        for outcome in map_jobs(client, simulate_chunk, chunks, weights=sizes, unit="runs"):
            ...                                                      # as they complete
    outcomes = run_campaign_jobs(trials, compare_one_trial)           # one call, in order
    with open_pool() as pool:                                         # emcee / scipy map
        sampler = emcee.EnsembleSampler(n_walkers, n_dim, log_prob, pool=pool)

Ctrl-C (SIGINT) while jobs run is deferred: it sets a flag that the waiting loop checks at
least every ``INTERRUPT_POLL_S`` and raises there, between Dask calls, as KeyboardInterrupt
(see :func:`_deferred_sigint` for why); what is left is cancelled and the caller's handler runs.

Progress goes to the console as a tqdm bar counting jobs (or their weights, e.g. runs), and
the scheduler's and dashboard's addresses are printed when the cluster is ready.
"""

from __future__ import annotations

import contextlib
import io
import logging
import math
import os
import queue
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

from distributed import Client, Future, LocalCluster
from distributed.diagnostics.plugin import WorkerPlugin
from tqdm import tqdm

T = TypeVar("T")
R = TypeVar("R")

SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
"""Environment variable naming an existing scheduler (``tcp://host:8786``)."""
DEFAULT_RETRIES = 0
"""Reruns of a job whose callable raised. None by default: the engine is deterministic, so a
job's own exception would recur; a job lost with its worker is rerun by the scheduler anyway
(up to ``distributed.scheduler.allowed-failures`` times, 3 by default)."""
WORKER_WAIT_S = 60.0
"""How long to wait for a first worker on an existing scheduler (s)."""
INTERRUPT_POLL_S = 0.2
"""Longest wait for a job to finish before a deferred Ctrl-C is looked at (s)."""


class ExecutionError(RuntimeError):
    """The jobs cannot run: no reachable scheduler, no usable worker; the message says why."""


@dataclass(frozen=True)
class ClusterSettings:
    """Where and how jobs run.

    Attributes:
        scheduler: address of an existing scheduler (``tcp://host:8786``); None: the
            ``DASK_SCHEDULER_ADDRESS`` environment variable, else an embedded local cluster.
        n_workers: local cluster only: worker processes (default: one per core); 0: one
            thread worker in this process.
        progress: show a progress bar on stderr.
        warm_engine: load the engine's compiled kernels on every worker before jobs run.
        log: where status lines go (default: stderr).
    """

    scheduler: str | None = None
    n_workers: int | None = None
    progress: bool = True
    warm_engine: bool = True
    log: Callable[[str], None] | None = None

    def say(self, line: str) -> None:
        """Emit one status line."""
        (self.log or (lambda s: print(s, file=sys.stderr, flush=True)))(line)


@dataclass
class JobOutcome:
    """The result of one job: its position in the input, and its value or its error."""

    index: int
    value: Any = None
    error: BaseException | None = None
    """The exception the job raised (after retries), or the scheduler's for a lost job."""

    @property
    def ok(self) -> bool:
        """True when the job returned a value."""
        return self.error is None


def scheduler_address(explicit: str | None = None) -> str | None:
    """The scheduler to use: ``explicit``, else ``$DASK_SCHEDULER_ADDRESS``, else None (local)."""
    return explicit or os.environ.get(SCHEDULER_ENV) or None


def probe_engine() -> str:
    """Run on a worker: import the engine and the twin; return where they come from."""
    import origami_sim.simulate

    import origami_twin

    return f"origami_sim {os.path.dirname(origami_sim.simulate.__file__)}; twin {origami_twin.__file__}"


_WARM = False
"""Whether this process has run the engine's warm-up (its kernels stay loaded)."""


class EngineWarmup(WorkerPlugin):
    """Worker plugin: compile (or load from numba's disk cache) every engine kernel at setup."""

    name = "origami-engine-warmup"

    def setup(self, worker: Any) -> None:
        """Run :mod:`origami_sim.dynamics`' warm-up (short runs of each variant and integrator)
        once per worker process: a later client registering the plugin again costs nothing."""
        global _WARM
        if _WARM:
            return
        from origami_sim.dynamics.__main__ import main as warm

        with contextlib.redirect_stdout(io.StringIO()):
            warm()
        _WARM = True


def _worker_names(client: Client) -> dict[str, str]:
    workers = client.scheduler_info(n_workers=-1)["workers"]
    return {addr: str(info.get("name", addr)) for addr, info in workers.items()}


def prepare_workers(client: Client, settings: ClusterSettings) -> list[str]:
    """Probe every worker, retire those that cannot import the engine, warm the rest.

    Returns the usable workers' addresses; raises :class:`ExecutionError` when none is left.
    """
    names = _worker_names(client)
    probes = client.run(probe_engine, on_error="return")
    bad = {a: r for a, r in probes.items() if isinstance(r, BaseException)}
    for addr, exc in sorted(bad.items()):
        settings.say(
            f"worker {names.get(addr, addr)!r} ({addr}) cannot import the engine: "
            f"{type(exc).__name__}: {exc}; retired from this cluster"
        )
    if bad:
        client.retire_workers(workers=list(bad), close_workers=True)
    good = sorted(set(probes) - set(bad))
    if not good:
        raise ExecutionError(
            f"no worker of {client.scheduler.address} can import the engine (origami_sim, "
            "origami_twin): install the packages in the workers' environment"
        )
    if settings.warm_engine:
        t0 = time.perf_counter()
        client.register_plugin(EngineWarmup())
        settings.say(f"engine kernels warm on {len(good)} workers ({time.perf_counter() - t0:.1f} s)")
    return good


def _dashboard(client: Client) -> str:
    try:
        import bokeh  # noqa: F401  (the dashboard is served only when bokeh is installed)
    except ImportError:
        return "off (install bokeh to serve it)"
    return str(client.dashboard_link)


@contextlib.contextmanager
def open_client(settings: ClusterSettings | None = None) -> Iterator[Client]:
    """A ready client: connected, workers probed and warm; cluster and client closed on exit."""
    settings = settings or ClusterSettings()
    address = scheduler_address(settings.scheduler)
    t0 = time.perf_counter()
    cluster: LocalCluster | None = None
    try:
        if address:
            try:
                client = Client(address, timeout="20s", set_as_default=False)
            except (OSError, TimeoutError) as exc:
                raise ExecutionError(f"cannot reach the Dask scheduler at {address}: {exc}") from exc
            try:
                client.wait_for_workers(1, timeout=WORKER_WAIT_S)
            except TimeoutError as exc:
                client.close()
                raise ExecutionError(
                    f"no worker joined the scheduler {address} within {WORKER_WAIT_S:.0f} s"
                ) from exc
        else:
            n = (os.cpu_count() or 1) if settings.n_workers is None else settings.n_workers
            if n < 0:
                raise ExecutionError(f"workers must be >= 0 (0: in this process), got {n}")
            where = {"host": "127.0.0.1", "scheduler_port": 0} if n else {"protocol": "inproc"}
            cluster = LocalCluster(
                n_workers=max(n, 1),
                threads_per_worker=1,
                processes=n > 0,
                **where,
                dashboard_address="127.0.0.1:0",
                silence_logs=logging.CRITICAL,  # a job's error is its outcome, not a log line
            )
            client = Client(cluster, set_as_default=False)
    except ExecutionError:
        raise
    except Exception as exc:
        if cluster is not None:
            cluster.close()
        hint = ""
        if "failed to start" in str(exc):  # what a script without the guard sees (spawn)
            hint = (" (a script that starts workers needs its code under "
                    "`if __name__ == \"__main__\":`: each worker process imports it again)")
        raise ExecutionError(f"cannot start the local Dask cluster: {exc}{hint}") from exc
    try:
        kind = "local cluster" if cluster is not None else "cluster"
        settings.say(
            f"dask {kind}: scheduler {client.scheduler.address}, "
            f"{len(_worker_names(client))} workers, dashboard {_dashboard(client)}"
        )
        prepare_workers(client, settings)
        settings.say(f"cluster ready in {time.perf_counter() - t0:.1f} s")
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def map_jobs(
    client: Client,
    fn: Callable[..., Any],
    items: Sequence[Any],
    *,
    common: Sequence[Any] = (),
    weights: Sequence[int] | None = None,
    unit: str = "jobs",
    description: str = "",
    progress: bool = True,
    retries: int = DEFAULT_RETRIES,
    key_prefix: str | None = None,
) -> Iterator[JobOutcome]:
    """Run ``fn(*common, item)`` for every item on the cluster; yield outcomes as they finish.

    ``common`` arguments are sent to the cluster once (scattered) and shared by every job.
    ``weights`` (default 1 each) count towards the progress bar in ``unit`` (e.g. the runs in a
    chunk). Every item yields exactly one :class:`JobOutcome`, in completion order; closing
    the iterator early cancels what is left.
    """
    shared = [client.scatter(c, broadcast=True, hash=False) for c in common]
    prefix = key_prefix or getattr(fn, "__name__", "job")
    futures = {
        client.submit(fn, *shared, item, key=f"{prefix}-{k}-{time.time_ns()}", retries=retries,
                      pure=False): k
        for k, item in enumerate(items)
    }
    weight = list(weights) if weights is not None else [1] * len(items)
    bar = tqdm(total=sum(weight), unit=unit, desc=description or None, file=sys.stderr,
               disable=None if progress else True, dynamic_ncols=True)  # None: on a terminal
    try:
        for future in _completed(list(futures)):
            k = futures[future]
            try:
                outcome = JobOutcome(k, value=future.result())
            except Exception as exc:  # the job's own error, or the scheduler's (KilledWorker)
                outcome = JobOutcome(k, error=exc)
            future.release()
            bar.update(weight[k])
            yield outcome
    finally:
        bar.close()
        client.cancel(list(futures))


@contextlib.contextmanager
def _deferred_sigint() -> Iterator[threading.Event]:
    """While inside, SIGINT sets the yielded event instead of raising KeyboardInterrupt at once.

    Raised at an arbitrary bytecode, KeyboardInterrupt can land inside the Dask client between a
    lock's acquire and its ``with`` block (``as_completed`` polls under two locks every 0.1 s),
    so the lock is never released; the client's event loop then blocks on it and every later
    call (cancel, close) hangs. A soak under load saw exactly that: an interrupted sweep that
    printed nothing for 240 s. Deferred, the interrupt is raised by :func:`_completed` between
    Dask calls. Off the main thread (where Python delivers no signal) nothing is installed.
    """
    interrupted = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield interrupted
        return
    previous = signal.signal(signal.SIGINT, lambda _signum, _frame: interrupted.set())
    try:
        yield interrupted
    finally:
        signal.signal(signal.SIGINT, previous)


def _completed(futures: Sequence[Future]) -> Iterator[Future]:
    """Each future once, as it finishes (done, erred or cancelled); a Ctrl-C meanwhile is raised
    here as KeyboardInterrupt within ``INTERRUPT_POLL_S``, outside any Dask call."""
    finished: queue.SimpleQueue[Future] = queue.SimpleQueue()
    with _deferred_sigint() as interrupted:
        for future in futures:
            future.add_done_callback(finished.put)  # called on Dask's callback thread
        remaining = len(futures)
        while True:
            if interrupted.is_set():  # also one that came while the caller handled the last
                raise KeyboardInterrupt
            if not remaining:
                return
            try:
                future = finished.get(timeout=INTERRUPT_POLL_S)
            except queue.Empty:
                continue
            remaining -= 1
            yield future


def run_jobs(
    fn: Callable[[T], R],
    items: Sequence[T],
    settings: ClusterSettings | None = None,
    *,
    client: Client | None = None,
    unit: str = "jobs",
    description: str = "",
    retries: int = DEFAULT_RETRIES,
) -> list[JobOutcome]:
    """Run ``fn(item)`` for every item; return the outcomes in input order.

    Uses ``client`` when given (the caller's open cluster), else opens one from ``settings``.
    """
    settings = settings or ClusterSettings()
    with contextlib.ExitStack() as stack:
        if client is None:
            client = stack.enter_context(open_client(settings))
        outcomes = list(map_jobs(client, fn, items, unit=unit, description=description,
                                 progress=settings.progress, retries=retries))
    return sorted(outcomes, key=lambda o: o.index)


def run_campaign_jobs(
    trials: Sequence[T],
    run_trial: Callable[[T], R],
    settings: ClusterSettings | None = None,
    *,
    client: Client | None = None,
) -> list[JobOutcome]:
    """Run one independent per-trial callable per trial through the layer; outcomes in order.

    ``run_trial(trial)`` runs on a worker (both must pickle: a module-level function, or a
    :func:`functools.partial` of one with its settings bound). A trial whose callable raises
    has the exception as ``outcome.error`` (e.g. the campaign's ``TrialError``: skip and name
    it); every other trial still runs.
    """
    return run_jobs(run_trial, trials, settings, client=client, unit="trials",
                    description="trials")


def _map_chunk(fn: Callable[[T], R], items: list[T]) -> list[R]:
    """``[fn(x) for x in items]`` on a worker: one task of :meth:`DaskPool.map`."""
    return [fn(x) for x in items]


class DaskPool:
    """A ``map``-like pool on the cluster: ``emcee``'s ``pool=``, scipy's ``workers=pool.map``.

    ``map(fn, iterable)`` returns the results in input order and raises the first job's
    exception, as :meth:`multiprocessing.pool.Pool.map` does. The items go in consecutive
    chunks, one task each (:func:`chunk_size`: about eight per worker): a calibration's
    30 ms simulations cost 7 ms more each as one task apiece (scheduling, and each job's
    pickled trial, which pickles once per chunk when the chunk's jobs share it).
    """

    def __init__(self, client: Client, retries: int = DEFAULT_RETRIES) -> None:
        self.client = client
        self.retries = retries

    def map(self, fn: Callable[[T], R], iterable: Iterable[T]) -> list[R]:
        """``[fn(x) for x in iterable]``, evaluated on the cluster."""
        items = list(iterable)
        chunks = chunked(items, chunk_size(len(items), worker_count(self.client)))
        # One graph for all chunks: one message to the scheduler, not one per chunk (six
        # 25 ms simulations on 2 workers: 116 ms a call against 126 with a submit each).
        futures = self.client.map(_map_chunk, [fn] * len(chunks), chunks, pure=False,
                                  retries=self.retries)
        try:
            for _ in _completed(futures):  # every one finished (or Ctrl-C): gather is immediate
                pass
            return [r for part in self.client.gather(futures) for r in part]
        finally:
            self.client.cancel(futures)

    __call__ = map


@contextlib.contextmanager
def open_pool(settings: ClusterSettings | None = None) -> Iterator[DaskPool]:
    """A :class:`DaskPool` on a ready cluster (see :func:`open_client`)."""
    with open_client(settings) as client:
        yield DaskPool(client)


def chunk_size(n_items: int, n_workers: int, tasks_per_worker: int = 8, largest: int = 64) -> int:
    """Items per task: about ``tasks_per_worker`` tasks per worker (load balance, resume
    granularity) while keeping each task large enough that its overhead is small."""
    if n_items <= 0:
        return 1
    return max(1, min(largest, math.ceil(n_items / max(1, n_workers * tasks_per_worker))))


def chunked(items: Sequence[T], size: int) -> list[list[T]]:
    """``items`` in consecutive lists of at most ``size``."""
    return [list(items[i : i + size]) for i in range(0, len(items), size)]


def worker_count(client: Client) -> int:
    """Workers currently connected to the client's scheduler."""
    return len(_worker_names(client))
