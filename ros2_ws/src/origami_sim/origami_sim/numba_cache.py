"""numba's on-disk cache for the engine, keyed on source content, and compile notices.

numba's own locators file a cached function under a folder named after the *path* of its
source file, so every install location (editable venv, ``colcon build``, ``--symlink-install``,
a wheel in site-packages) compiles the engine again, minutes of CPU. And a cached caller keeps
stale code of the functions it inlines from other files. :class:`ContentKeyedLocator` files
every compiled function of ``origami_sim.dynamics`` and ``origami_sim.hinges`` under

    <cache root>/<digest>/<subpackage>/

where ``digest`` hashes the content of every ``.py`` file of those two subpackages and the
numba, llvmlite and Python versions, and ``<cache root>`` is ``$NUMBA_CACHE_DIR`` when set,
else ``~/.cache/origami_sim/numba``. Any install of the same sources finds the same entries;
an edit of any kernel file invalidates all of them (no stale inlined code). numba's index key
adds the signature and the CPU (target triple, features).

:func:`install` registers the locator (before any kernel module is imported: it is called by
``origami_sim/dynamics/__init__.py`` and ``origami_sim/hinges/__init__.py``) and a compile
listener: the first compile of an engine function in a process prints one line on stderr
with an estimate, and while it compiles Ctrl-C raises KeyboardInterrupt at once even when a
host (rclpy) has replaced Python's SIGINT handler.
"""

from __future__ import annotations

import hashlib
import os
import signal
import sys
import threading
from pathlib import Path
from typing import Any

PACKAGE_ROOT = Path(__file__).resolve().parent
"""The ``origami_sim`` package directory of this install."""
COMPILED_SUBPACKAGES = ("dynamics", "hinges")
"""Subpackages whose njit functions the locator files (and whose sources it hashes)."""
COLD_COMPILE_ESTIMATE_S = 300
"""CPU seconds of a cold compile of the whole engine (measured: 301 s on the project machine)."""

_installed = False
_notified = False


def source_digest() -> str:
    """Hex digest of the compiled subpackages' sources and the numba/llvmlite/Python versions."""
    import llvmlite
    import numba

    digest = hashlib.sha256()
    digest.update(f"numba {numba.__version__} llvmlite {llvmlite.__version__} "
                  f"python {sys.version_info[:3]}".encode())
    for sub in COMPILED_SUBPACKAGES:
        for path in sorted((PACKAGE_ROOT / sub).glob("*.py")):
            digest.update(f"{sub}/{path.name}".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:20]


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
