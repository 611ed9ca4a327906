"""Spatial algebra, joints, articulated-body dynamics, loop closure and integrators (SI units).

A small free-floating multibody engine in Featherstone's conventions (spatial motion vectors
``[omega; v]``, force vectors ``[moment; force]``, motion transforms ``BX_A``, spatial inertia,
motion subspace ``S``). Pinocchio's split: the *model* :class:`~.system.System` holds the
constants (topology, frames, inertias, hinge-law parameters); the *workspace*
:class:`~.workspace.Workspace` holds every array an evaluation writes, allocated once, so
the compiled step loop allocates nothing. Every kernel is written once, in place, as
numba-compatible Python (``@kernel``: njit, inlined, no refcounting; cache keyed on content:
:mod:`origami_sim.numba_cache`); :func:`origami_sim.dynamics.backend.interpreted` runs the
very same kernels on numpy (the reference path the speed benchmark compares against).

Modules, bottom-up:

- :mod:`.linalg`, :mod:`.spatial` - small in-place algebra, spatial transforms and cross
  products, MRP attitude (shadow-set switching).
- :mod:`.joints` - the hinge joint: 1-2-3 Euler angles + translation of A1 in A0, any subset
  of the six components free (revolute fold, 4-DOF tape hinge, general 6-DOF joint).
- :mod:`.system` - :class:`System` (the model) and :func:`pack_system`;
  :mod:`.workspace` - :class:`Workspace` and :func:`make_workspace`.
- :mod:`.kinematics` - poses, ``Xup``, ``S``, spatial velocities, velocity products.
- :mod:`.closure` - cut-joint pose, rows (position, velocity, acceleration), closure errors.
- :mod:`.forces` - hinge loads (the :func:`origami_sim.hinges.kernel.hinge_load` plugin) as
  generalized and spatial forces, gravity, offload lines.
- :mod:`.aba` - articulated-body forward dynamics (floating base, FDfb.m), multi-column sweep.
- :mod:`.equations` - closed-loop ``y_dot`` (Baumgarte optional) and the drift-free projection.
- :mod:`.integrators` - compiled step loop: RK4, Dormand-Prince 5(4), output grid, deployment
  event, retries, divergence guards.
- :mod:`.outputs` - per-sample poses, hinge states/loads, energies, momentum, closure errors.
- :mod:`.ensemble_kernels` - many independent runs in one compiled call.
- :mod:`.crba` - independent numpy reference (CRBA, RNEA, dense KKT), tests only.
- :mod:`.testbeds` - synthetic chains and trees of any size (warm-up, benchmark, tests).

Entry points most callers need::

    ws = make_workspace(sys)                                     # workspace
    derivative_into(sys, ws, y, alpha, beta, dy)                 # equations
    project_into(sys, ws, y, tol, max_iter, False) -> converged  # equations (in place)
    integrate(sys, y0, t0, n_out, dt_out, LoopOptions(...))      # integrators
    sample_outputs(sys, ys) -> Samples                           # outputs

(``state_derivative(sys, y, alpha, beta)`` and ``project(sys, y, tol, max_iter)`` are
allocating conveniences for analysis.) State ``y = [q, v, W]``: ``q = [sigma (root MRP), r
(root origin, m), joint coordinates]``, ``v = [root spatial velocity in root coordinates, joint
rates]``, ``W`` = work done by the hinge loads (J). The prototype model and the run API are in
:mod:`origami_sim.model`, :mod:`origami_sim.simulate` and :mod:`origami_sim.ensemble`.
"""

from origami_sim import numba_cache

numba_cache.install()  # before any kernel module is imported: content-keyed numba cache
