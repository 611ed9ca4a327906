"""SIGINT and SIGTERM for the suite's nodes: honoured at every moment, never a traceback.

A node installs :class:`StopSignals` as the first thing its program does (before the heavy
imports: :func:`install_for`), so a Ctrl-C during start-up is neither lost nor a
``KeyboardInterrupt`` traceback. Signals are not handled in the Python handler (which runs only
between bytecodes, so never during a compiled call or a long import) but by a watcher thread
woken through :func:`signal.set_wakeup_fd`:

- while the node is starting (:meth:`StopSignals.running` not called yet), the program exits
  at once, with a line saying so: nothing was published or recorded yet;
- once it runs, the first signal calls the node's stop callback (its clean shutdown path);
- a second signal exits at once (``second="exit"``) or is ignored (``second="ignore"``, for
  a node that must finish writing its outputs).
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from collections.abc import Callable
from pathlib import Path

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopSignals:
    """SIGINT / SIGTERM as a stop request (see the module docstring).

    Args:
        program: Name used in the messages (the node's executable).
        second: What a second signal does: ``"exit"`` at once, or ``"ignore"``.
        exit_code: Exit status when a signal ends the program during start-up.
    """

    def __init__(self, program: str, second: str = "exit", exit_code: int = 0) -> None:
        if second not in ("exit", "ignore"):
            raise ValueError(f"second must be 'exit' or 'ignore', got {second!r}")
        self.program = program
        self.second = second
        self.exit_code = exit_code
        self.signum: int | None = None
        self.requested = threading.Event()
        self._on_stop: Callable[[], None] | None = None
        self._lock = threading.Lock()
        self._installed = False

    @property
    def name(self) -> str:
        """The name of the signal received (``SIGINT``), ``""`` before any."""
        return "" if self.signum is None else signal.Signals(self.signum).name

    def install(self) -> StopSignals:
        """Take SIGINT and SIGTERM over (main thread only; idempotent)."""
        if self._installed:
            return self
        read_fd, write_fd = os.pipe()
        os.set_blocking(write_fd, False)
        for sig in SIGNALS:
            signal.signal(sig, _ignore_in_python)
        signal.set_wakeup_fd(write_fd, warn_on_full_buffer=False)
        threading.Thread(target=self._watch, args=(read_fd,), name="stop-signals",
                         daemon=True).start()
        self._installed = True
        return self

    def running(self, on_stop: Callable[[], None]) -> None:
        """The node runs: from now on a signal calls ``on_stop`` (from the watcher thread).

        A signal that arrived during start-up calls it at once.
        """
        with self._lock:
            self._on_stop = on_stop
            pending = self.requested.is_set()
        if pending:
            on_stop()

    def _watch(self, read_fd: int) -> None:
        while True:
            try:
                data = os.read(read_fd, 64)
            except OSError:
                return
            for signum in data:
                self._handle(signum)

    def _handle(self, signum: int) -> None:
        with self._lock:
            first = self.signum is None
            if first:
                self.signum = signum
                self.requested.set()
            on_stop = self._on_stop
        name = signal.Signals(signum).name
        if not first:
            if self.second == "exit":
                _exit(f"{self.program}: second {name}: exiting at once", 130)
            return
        if on_stop is None:
            _exit(f"{self.program}: stopped by {name} during start-up", self.exit_code)
        on_stop()


def install_for(program: str, module: str, **kwargs: object) -> StopSignals | None:
    """:class:`StopSignals` installed now when this process runs ``program`` (its console
    script, ``ros2 run``, or ``python -m`` of the node ``module``); ``None`` when the module is
    only imported (a test, a tool), whose signal handling is left alone."""
    argv0 = Path(sys.argv[0]).name if sys.argv and sys.argv[0] else ""
    main = sys.modules.get("__main__")
    run_as_module = getattr(getattr(main, "__spec__", None), "name", None) == module
    if argv0 != program and not run_as_module:
        return None
    if threading.current_thread() is not threading.main_thread():
        return None
    return StopSignals(program, **kwargs).install()  # type: ignore[arg-type]


def _ignore_in_python(_signum: int, _frame: object) -> None:
    """The Python-level handler: nothing (the watcher thread acts on the wake-up byte)."""


def _exit(message: str, code: int) -> None:
    print(message, file=sys.stderr, flush=True)
    sys.stdout.flush()
    os._exit(code)
