"""``python -m origami_sim.dynamics``: compile (or load from the on-disk cache) every kernel.

The compiled code depends only on the array types of the packed system, so a synthetic
closed-loop system (:mod:`origami_sim.dynamics.testbeds`) exercises every kernel the
simulator, the ensemble runner and the outputs use, with the signatures they call them with.
The cache is keyed on the sources' content (:mod:`origami_sim.numba_cache`): one warm-up
serves every install location. Prints the seconds it took.
"""

import sys
import time

import numpy as np


def warm_up() -> float:
    """Compile or load every engine kernel; returns the wall seconds it took."""
    t0 = time.perf_counter()
    from origami_sim.dynamics import integrators
    from origami_sim.dynamics.ensemble_kernels import run_ensemble_kernel
    from origami_sim.dynamics.equations import project, state_derivative
    from origami_sim.dynamics.outputs import sample_outputs
    from origami_sim.dynamics.spatial import rot_axis
    from origami_sim.dynamics.testbeds import synthetic_system

    system = synthetic_system(4, closed=True)
    y0 = np.zeros(2 * system.nv + 1)
    for method in (integrators.RK4, integrators.DOPRI5):
        opts = integrators.LoopOptions(method, 1e-3, 1e-8, 1e-10, 0.0, 0.0, True, 1e-12, 6,
                                       float(np.radians(1.0)), False)
        ys = integrators.integrate(system, y0, 0.0, 2, 0.01, opts)[0]
    sample_outputs(system, ys)
    state_derivative(system, y0, 0.0, 0.0)
    project(system, y0, 1e-12, 5)
    # The assembly's start guess calls it from Python (an int64 axis); the closure kernels
    # call it with a literal axis, a specialisation of its own.
    rot_axis(0, 0.0)
    params = np.repeat(system.law_params[None, :], 2, axis=0)
    run_ensemble_kernel(system, np.repeat(y0[None, :], 2, axis=0), params, 2, 0.01, opts, 6,
                        False, 0.01)
    return time.perf_counter() - t0


def main() -> int:
    """Warm up and report."""
    print(f"origami_sim.dynamics kernels ready in {warm_up():.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
