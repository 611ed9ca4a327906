"""The compiled engine's disk cache is keyed on source content: a second install location of
the same sources (a ``pip install --target``-style copy of the package) loads every kernel
from the cache the source tree filled, and compiles nothing; after the warm-up, simulations
and ensembles compile nothing either; a compile announces itself."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import origami_sim

SOURCE_PACKAGE = Path(origami_sim.__file__).resolve().parent

_LISTEN = """
import sys
from numba.core import event
import origami_sim
from origami_sim import numba_cache
compiles = []

class Count(event.Listener):
    def on_start(self, ev):
        mod = ev.data["dispatcher"].py_func.__module__
        if mod.startswith("origami_sim."):
            compiles.append(mod + "." + ev.data["dispatcher"].py_func.__name__)

    def on_end(self, ev):
        pass

event.register("numba:compile", Count())
from origami_sim.dynamics.__main__ import warm_up
warm_up()
"""
_COUNT_COMPILES = _LISTEN + """
print(origami_sim.__file__)
print(numba_cache.cache_dir())
print(len(compiles), compiles[:5])
"""
_AFTER_WARM_UP = _LISTEN + """
compiles.clear()
import numpy as np
from origami_sim.ensemble import Ensemble
from origami_sim.simulate import SimOptions, Simulation, simulate
for opts in (SimOptions(duration=0.05), SimOptions(duration=0.05, integrator="adaptive"),
             SimOptions(duration=0.05, integrator="adaptive", project_outputs=False)):
    simulate("cup_down", options=opts)
Simulation.from_hinge_states({"fold_4_3/theta1": -3.0}, options=SimOptions(duration=0.02),
                             root_pose=(np.eye(3), np.zeros(3))).run()
ens = Ensemble.from_preset("cup_down", options=SimOptions(duration=0.05, integrator="adaptive"))
ens.run(law_params=np.repeat(ens.system.law_params[None, :], 2, axis=0))
print(len(compiles), compiles[:5])
"""


def _run(pythonpath: str, script: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": pythonpath}
    return subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                          text=True, timeout=1800, check=False)


def test_a_second_install_location_loads_the_cache_without_compiling(tmp_path: Path) -> None:
    src_root = str(SOURCE_PACKAGE.parent)
    first = _run(src_root, _COUNT_COMPILES)  # warms the cache (a no-op when make test warmed it)
    assert first.returncode == 0, first.stderr
    site = tmp_path / "site"
    shutil.copytree(SOURCE_PACKAGE, site / "origami_sim",
                    ignore=shutil.ignore_patterns("__pycache__"))
    second = _run(str(site), _COUNT_COMPILES)
    assert second.returncode == 0, second.stderr
    where, cache, count = second.stdout.strip().splitlines()[-3:]
    assert where.startswith(str(site)), f"imported {where}, not the second install"
    assert cache == first.stdout.strip().splitlines()[-2], "the two installs key different caches"
    assert count.startswith("0 "), f"the second install compiled: {count}"
    assert "compiling" not in second.stderr


def test_after_the_warm_up_a_simulation_compiles_nothing() -> None:
    """``python -m origami_sim.dynamics`` compiles every signature the simulator, the assembly
    of a start and the ensemble call (a kernel called from Python with a plain int has a
    specialisation apart from its callers' literal one), so nothing compiles later."""
    out = _run(str(SOURCE_PACKAGE.parent), _AFTER_WARM_UP)
    assert out.returncode == 0, out.stderr
    count = out.stdout.strip().splitlines()[-1]
    assert count.startswith("0 "), f"compiled after the warm-up: {count}"


def test_a_compile_is_announced_at_once_on_stderr(tmp_path: Path) -> None:
    site = tmp_path / "site"
    shutil.copytree(SOURCE_PACKAGE, site / "origami_sim",
                    ignore=shutil.ignore_patterns("__pycache__"))
    # a module outside the hashed subpackages, not cached: it always compiles
    (site / "origami_sim" / "probe_kernel.py").write_text(
        "from numba import njit\n\n\n@njit(cache=False)\ndef twice(x):\n    return 2 * x\n"
    )
    out = _run(str(site), "from origami_sim import numba_cache\nnumba_cache.install()\n"
                          "from origami_sim.probe_kernel import twice\nprint(twice(2))\n")
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "4"
    notice = [line for line in out.stderr.splitlines() if "compiling" in line]
    assert len(notice) == 1 and "s of CPU" in notice[0], out.stderr


def test_other_compile_options_do_not_load_the_cached_code(monkeypatch) -> None:
    """The cache key covers the kernels' options: code compiled with NRT off must not be
    loaded for kernels declared otherwise (it would run without the reference counting)."""
    from origami_sim import numba_cache

    before = numba_cache.source_digest()
    monkeypatch.setitem(numba_cache.KERNEL_OPTIONS, "_nrt", True)
    assert numba_cache.source_digest() != before
