"""Multibody deployment model, hinge laws, simulator and comparator of the origami twin."""

import hashlib
import os
from pathlib import Path


def _key_numba_cache_on_sources() -> None:
    """Point numba's disk cache at a folder keyed on a digest of this package's sources.

    numba keys a cached function on its own file only, so a compiled caller (the engine's step
    loop) keeps stale code of the functions it inlines from other modules (the hinge kernel).
    Only the compiled packages are hashed, so editing a node or a CLI costs no recompile (a cold
    compile of the engine is minutes of CPU). Must run before numba is imported; an explicit
    ``NUMBA_CACHE_DIR`` is respected.
    """
    root = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted([*root.glob("dynamics/*.py"), *root.glob("hinges/*.py")]):
        digest.update(path.read_bytes())
    cache = Path.home() / ".cache" / "origami_sim" / "numba" / digest.hexdigest()[:16]
    os.environ.setdefault("NUMBA_CACHE_DIR", str(cache))


_key_numba_cache_on_sources()
