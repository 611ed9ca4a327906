"""Spatial algebra, joints, articulated-body dynamics, loop closure and integrators (SI units).

A small free-floating multibody engine in Featherstone's conventions (spatial motion vectors
``[omega; v]``, force vectors ``[moment; force]``, motion transforms ``BX_A``, spatial inertia,
motion subspace ``S``), written once as numba-compatible Python: every kernel is
``@njit(cache=True)``, and :func:`origami_sim.dynamics.backend.interpreted` runs the very same
kernels on numpy (the reference path the speed benchmark compares against).

Modules, bottom-up:

- :mod:`.spatial` - 3-D/6-D algebra, spatial inertia, MRP attitude (shadow-set switching).
- :mod:`.linalg` - small dense products/solves as loops (no BLAS call per 6x6 product).
- :mod:`.joints` - the hinge joint: 1-2-3 Euler angles + translation of A1 in A0, any subset
  of the six components free (revolute fold, 4-DOF tape hinge, general 6-DOF joint).
- :mod:`.system` - :class:`System`, the packed arrays of a tree + one cut joint, and
  :func:`pack_system`.
- :mod:`.kinematics` - poses, spatial velocities, velocity products, body Jacobians.
- :mod:`.forces` - hinge loads (the :func:`origami_sim.hinges.kernel.hinge_load` plugin) as
  generalized forces, gravity, offload lines.
- :mod:`.aba` - articulated-body forward dynamics (floating base).
- :mod:`.crba` - independent reference: CRBA mass matrix, RNEA bias, dense KKT.
- :mod:`.closure` - cut-joint rows (position, velocity, acceleration) and the closure errors.
- :mod:`.equations` - closed-loop ``y_dot`` (Baumgarte optional) and the drift-free projection.
- :mod:`.integrators` - compiled step loop: RK4, Dormand-Prince 5(4), output grid, deployment
  event, divergence guards.
- :mod:`.outputs` - per-sample poses, hinge states/loads, energies, momentum, closure errors.

Entry points most callers need::

    state_derivative(sys, y, alpha, beta) -> y_dot            # equations
    project(sys, y, tol, max_iter) -> (y, converged)          # equations
    integrate(sys, y0, t0, n_out, dt_out, method, h, rtol, atol, alpha, beta,
              projection, projection_tol, event_index, event_threshold, stop_at_event)
    sample_outputs(sys, ys) -> Samples                        # outputs

State ``y = [q, v, W]``: ``q = [sigma (root MRP), r (root origin, m), joint coordinates]``,
``v = [root spatial velocity in root coordinates, joint rates]``, ``W`` = work done by the hinge
loads (J). The prototype model and the run API are in :mod:`origami_sim.model` and
:mod:`origami_sim.simulate`.
"""

from origami_sim import numba_cache

numba_cache.install()  # before any kernel module is imported: content-keyed numba cache
