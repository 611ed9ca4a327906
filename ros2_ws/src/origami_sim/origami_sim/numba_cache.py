"""The engine's compile policy: the kernel decorators, numba's on-disk cache keyed on source
content, and compile notices.

:func:`kernel` is how every compiled function of ``origami_sim.dynamics`` and
``origami_sim.hinges`` is declared: ``njit(cache=True, **KERNEL_OPTIONS)``. ``_nrt=False`` turns off
numba's reference counting: kernels never allocate (the workspace and the outputs are allocated
in Python), so the atomic incref/decref numba emits for every NamedTuple field and array view
read (thousands per evaluation, more than half of its time) are pure cost.
:func:`inline_kernel` (``inline="always"`` besides) declares the thin kernels of the step loop
(stage sums, the step, its finish) and the two step loops that :func:`~.integrators.run_into`
dispatches to: inlined into their caller at numba-IR level, they are not compiled as units of
their own, each of which would relink and re-optimise its whole call tree (numba's
``CPUCodeLibrary.finalize`` links every callee's module in and runs the full module pipeline
over the lot; the step loops as kernels of their own were 21 s of a 107 s cold compile, and
inlining them saved 14 s). Kernels that other kernels share (the derivative, the projection, the
ABA passes) stay units: inlined, each caller would type and optimise its own copy.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

from numba import njit

PACKAGE_ROOT = Path(__file__).resolve().parent
"""The ``origami_sim`` package directory of this install."""
COMPILED_SUBPACKAGES = ("dynamics", "hinges")
"""Subpackages whose njit functions the locator files (and whose sources it hashes)."""
COLD_COMPILE_ESTIMATE_S = 100
"""CPU seconds of a cold compile of the whole engine, with a margin for a loaded machine
(measured, ``python -m origami_sim.dynamics`` on an empty cache: 80-117 s user on a quiet
2-core machine, from one run to the next of the same source; 119 s at load 3.5; 234 s at load
16 before the ABA passes applied ``Xup`` as ``(E, r)``)."""

_installed = False
_notified = False

KERNEL_OPTIONS: dict[str, Any] = {
    "_nrt": False,
    "error_model": "numpy",
}
"""numba options of every engine kernel besides ``cache`` (see the module docstring)."""
# numpy's error model: a division by zero gives inf/NaN (caught by the step's health check
# and retried) instead of a Python exception raised from nopython code, so no division carries
# a zero test and a raise path: a singular step is retried smaller, an ensemble's singular run
# is reported by its status alone. (No measurable speed change: interleaved A/B runs of
# sim_speed agree within this machine's noise.) No fastmath flag: contraction and reassociation
# round differently in each inlining context (the ensemble kernel against the single run's
# loop, a serial fit against its Dask workers), and the suite relies on those agreeing bit for
# bit.


def kernel(fn: Callable[..., Any]) -> Any:
    """Declare an engine kernel: ``njit(cache=True, **KERNEL_OPTIONS)``.

    A kernel must not allocate (no NRT): it writes into arrays its caller passes.
    """
    return njit(cache=True, **KERNEL_OPTIONS)(fn)


def inline_kernel(fn: Callable[..., Any]) -> Any:
    """A thin kernel inlined into its callers: ``njit(cache=True, inline="always", **KERNEL_OPTIONS)``."""
    return njit(cache=True, inline="always", **KERNEL_OPTIONS)(fn)


def source_digest() -> str:
    """Hex digest of the compiled subpackages' sources, the kernels' compile options and the
    numba/llvmlite/Python versions (other options must not load code compiled without them)."""
    import llvmlite
    import numba

    digest = hashlib.sha256()
    digest.update(f"numba {numba.__version__} llvmlite {llvmlite.__version__} "
                  f"python {sys.version_info[:3]} options {_canonical(KERNEL_OPTIONS)}".encode())
    for sub in COMPILED_SUBPACKAGES:
        for path in sorted((PACKAGE_ROOT / sub).glob("*.py")):
            digest.update(f"{sub}/{path.name}".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:20]


def _canonical(options: dict[str, Any]) -> str:
    """The options as text independent of the process: sets (fastmath's flags) sorted, since
    their order follows the string hash seed, which differs from process to process."""
    return json.dumps(options, sort_keys=True, default=sorted)


def cache_root() -> Path:
    """Folder holding the content-keyed caches (``$NUMBA_CACHE_DIR`` or ``~/.cache/origami_sim/numba``)."""
    explicit = os.environ.get("NUMBA_CACHE_DIR")
    return Path(explicit) if explicit else Path.home() / ".cache" / "origami_sim" / "numba"


def cache_dir() -> Path:
    """The folder of this source version's cache."""
    return cache_root() / _digest()


_DIGEST: list[str] = []


def _digest() -> str:
    if not _DIGEST:
        _DIGEST.append(source_digest())
    return _DIGEST[0]


def _subpackage_of(py_file: str) -> str | None:
    """The compiled subpackage holding ``py_file``, or None when it is not one of ours."""
    try:
        rel = Path(py_file).resolve().relative_to(PACKAGE_ROOT)
    except (ValueError, OSError):
        return None
    return rel.parts[0] if len(rel.parts) == 2 and rel.parts[0] in COMPILED_SUBPACKAGES else None


def _make_locator_class() -> type:
    from numba.core.caching import _CacheLocator

    class ContentKeyedLocator(_CacheLocator):
        """numba cache locator: ``<cache root>/<source digest>/<subpackage>``, stamp = digest."""

        def __init__(self, py_func: Any, py_file: str, subpackage: str) -> None:
            self._lineno = py_func.__code__.co_firstlineno
            self._path = str(cache_dir() / subpackage)

        def get_cache_path(self) -> str:
            return self._path

        def get_source_stamp(self) -> str:
            return _digest()

        def get_disambiguator(self) -> str:
            return str(self._lineno)

        @classmethod
        def from_function(cls, py_func: Any, py_file: str) -> ContentKeyedLocator | None:
            sub = _subpackage_of(py_file)
            if sub is None:
                return None
            self = cls(py_func, py_file, sub)
            try:
                self.ensure_cache_path()
            except OSError:
                return None  # unwritable: numba's own locators take over
            return self

    return ContentKeyedLocator


def _make_listener() -> Any:
    from numba.core import event

    class CompileNotice(event.Listener):
        """Announces the first engine compile of the process; Ctrl-C interrupts compiles."""

        def __init__(self) -> None:
            self._depth = 0
            self._saved: Any = None

        def on_start(self, ev: Any) -> None:
            dispatcher = ev.data["dispatcher"]
            module = getattr(dispatcher.py_func, "__module__", "") or ""
            if not module.startswith("origami_sim."):
                return
            global _notified
            if not _notified:
                _notified = True
                print(f"origami_sim: compiling the engine's numba kernels (first run of this "
                      f"engine version): about {COLD_COMPILE_ESTIMATE_S} s of CPU, once; cached in "
                      f"{cache_dir()} (Ctrl-C stops it)", file=sys.stderr, flush=True)
            if self._depth == 0 and threading.current_thread() is threading.main_thread():
                self._saved = signal.getsignal(signal.SIGINT)
                signal.signal(signal.SIGINT, signal.default_int_handler)
            self._depth += 1

        def on_end(self, ev: Any) -> None:
            module = getattr(ev.data["dispatcher"].py_func, "__module__", "") or ""
            if not module.startswith("origami_sim."):
                return
            self._depth -= 1
            if self._depth == 0 and self._saved is not None:
                signal.signal(signal.SIGINT, self._saved)
                self._saved = None

    return CompileNotice()


def install() -> None:
    """Register the content-keyed locator (first in numba's list) and the compile listener."""
    global _installed
    if _installed:
        return
    from numba.core import caching, event

    # numba 0.68 names it CacheImpl (older releases: _CacheImpl)
    impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl
    impl._locator_classes.insert(0, _make_locator_class())
    event.register("numba:compile", _make_listener())
    _installed = True
