"""``python -m origami_sim.dynamics``: compile (or load from the on-disk cache) every kernel.

A cold compile of the whole step loop takes a few CPU minutes; later runs load numba's disk
cache (``NUMBA_CACHE_DIR``, keyed on the sources by ``origami_sim/__init__.py``) in about a
second. Run this once after installing or editing the dynamics so that tests and nodes start
fast. Prints the seconds it took.
"""

import sys
import time


def main() -> int:
    """Compile the kernels by running a short simulation of each variant and integrator."""
    t0 = time.perf_counter()
    from origami_sim.hinges.registry import default_hinge_set  # imported here: part of the timing
    from origami_sim.simulate import SimOptions, simulate

    for variant, preset in (("1dof", "idealised"), ("4dof", "cup_down")):
        for integrator in ("rk4", "adaptive"):
            opts = SimOptions(duration=0.01, integrator=integrator, step=1e-3)
            simulate(preset, hinge_set=default_hinge_set(), variant=variant, options=opts)
    print(f"origami_sim.dynamics kernels ready in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
