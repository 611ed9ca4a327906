"""The preallocated workspace of the engine: every per-evaluation array in one structure.

Pinocchio's split: the *model* (:class:`origami_sim.dynamics.system.System`: topology, joint
frames, inertias, hinge-law parameters) holds constants only; the *workspace* (this
:class:`Workspace`, Pinocchio's ``Data``) holds every array an evaluation writes, allocated once
by :func:`make_workspace` and reused by every kernel, so the step loop allocates nothing. Each
kernel reads the model and the fields it documents, and writes its own fields.

Names follow Featherstone (spatial_v2, ``FDfb.m``): ``Xup`` = ``iX_lambda(i)``, ``S`` motion
subspaces, ``vb`` = ``v_i``, ``c`` velocity-product accelerations, ``IA``/``pA`` articulated
inertias and bias forces, ``U = IA S``, ``Dinv = (S^T U)^-1``, ``u = tau - S^T pA``. Sizes:
``nb`` bodies, ``nv`` velocities, ``nh`` hinges, ``NC = 5`` closure rows, ``NCOL = 1 + NC``
right-hand sides of the ABA force sweep (column 0: the tree's forward dynamics with its bias;
columns 1..NC: ``M^-1 G^T`` with zero bias), ``ny = 2 nv + 1`` integrator state.
"""

from typing import NamedTuple

import numpy as np

from origami_sim.dynamics.system import System

NC = 5
"""Closure rows of the cut joint (a revolute: 2 rotation + 3 translation rows)."""
NCOL = 1 + NC
"""Columns of the ABA force sweep: the forward dynamics + one per closure row."""
N_STAGES = 7
"""Stage derivatives kept by the integrators (Dormand-Prince 5(4) has seven)."""


class Workspace(NamedTuple):
    """Per-evaluation arrays (SI; body coordinates unless stated). Written by the kernels."""

    # --- forward_kinematics ---
    q6: np.ndarray
    """[nb, 6] full hinge state of each body's joint (rad, m)."""
    qd6: np.ndarray
    """[nb, 6] its rates (rad/s, m/s)."""
    RJ: np.ndarray
    """[nb, 3, 3] joint rotation R1 R2 R3 (A1 axes in A0); also R2, R3 below."""
    R2: np.ndarray
    """[nb, 3, 3] R2(theta2)."""
    R3: np.ndarray
    """[nb, 3, 3] R3(theta3)."""
    R: np.ndarray
    """[nb, 3, 3] body axes in world."""
    p: np.ndarray
    """[nb, 3] body origins in world (m)."""
    Xup: np.ndarray
    """[nb, 6, 6] motion transform body i <- parent (root: <- world)."""
    Xup_E: np.ndarray
    """[nb, 3, 3] its rotation ``E`` (parent coordinates -> body i coordinates)."""
    Xup_r: np.ndarray
    """[nb, 3] its translation ``r``: body i's origin in parent coordinates (m).
    ``Xup_i = [[E, 0], [-E [r×], E]]``; the ABA passes apply it as ``(E, r)`` (spatial_v2's
    ``plux``), never as a dense 6x6."""
    S: np.ndarray
    """[nb, 6, 6] motion subspace in body coordinates (first dof_count[i] columns)."""
    # --- velocity_pass ---
    vb: np.ndarray
    """[nb, 6] body spatial velocities."""
    c: np.ndarray
    """[nb, 6] velocity-product accelerations c_i = X_succ c_J + v_i x v_J."""
    a0: np.ndarray
    """[nb, 6] body accelerations with v_dot = 0 (the velocity products propagated)."""
    # --- cut joint (cut_kinematics) ---
    cut_R: np.ndarray  # noqa: N815
    """[2, 3, 3] world axes of the cut frames F_a, F_b."""
    cut_p: np.ndarray
    """[2, 3] world origins of F_a, F_b (m)."""
    Xcut: np.ndarray
    """[2, 6, 6] FaX_a and FaX_b: body a / body b coordinates -> F_a coordinates."""
    Xcut_E: np.ndarray
    """[2, 3, 3] their rotations ``E`` (body -> F_a coordinates)."""
    Xcut_r: np.ndarray
    """[2, 3] their translations ``r``: F_a's origin in body a / body b coordinates (m)."""
    R_rel: np.ndarray
    """[3, 3] axes of F_b in F_a."""
    p_rel: np.ndarray
    """[3] origin of F_b in F_a (m)."""
    v_rel: np.ndarray
    """[6] spatial velocity of F_b relative to F_a, F_a coordinates."""
    # --- loads ---
    tau: np.ndarray
    """[nv] generalized hinge forces (root part: zero)."""
    f_ext: np.ndarray
    """[nb, 6] external spatial forces per body: cut-joint moment pair, gravity, offload."""
    hq: np.ndarray
    """[nh, 6] every hinge's state (cut hinge: angle only)."""
    hqd: np.ndarray
    """[nh, 6] their rates."""
    hload: np.ndarray
    """[nh, 6] their loads (N m, N)."""
    energy: np.ndarray
    """[4] hinge power W, hinge potential J (NaN when a law has none), field potential J, spare."""
    # --- ABA ---
    IA: np.ndarray
    """[nb, 6, 6] articulated inertias."""
    Ia: np.ndarray
    """[nb, 6, 6] IA - U Dinv U^T (the part passed to the parent)."""
    U: np.ndarray
    """[nb, 6, 6] U = IA S (first dof_count columns)."""
    Dinv: np.ndarray
    """[nb, 6, 6] (S^T U)^-1 (leading dof_count block)."""
    L0: np.ndarray
    """[6, 6] Cholesky factor of the root's articulated inertia IA_0."""
    rhs: np.ndarray
    """[nv, NCOL] generalized forces of the sweep: column 0 tau, columns 1.. G^T."""
    pA: np.ndarray  # noqa: N815
    """[nb, 6, NCOL] articulated bias forces per column."""
    u: np.ndarray
    """[nb, 6, NCOL] u_i = tau_i - S_i^T pA_i per column (first dof_count rows)."""
    acc: np.ndarray
    """[nb, 6, NCOL] body spatial accelerations per column."""
    vd: np.ndarray
    """[nv, NCOL] joint-space accelerations per column: vd[:, 0] tree, vd[:, 1:] = M^-1 G^T."""
    # --- closure ---
    G: np.ndarray
    """[NC, nv] velocity-level closure Jacobian (rows scaled, see closure)."""
    Gfull: np.ndarray
    """[6, nv] F_a-coordinates relative-velocity Jacobian (unscaled)."""
    K: np.ndarray
    """[NC, NC] G M^-1 G^T, then overwritten by its pivoted Cholesky factor."""
    piv: np.ndarray
    """int64[NC + 1] pivot order of K's factor; piv[NC] = its numerical rank."""
    phi: np.ndarray
    """[NC] position-level closure rows."""
    gamma: np.ndarray
    """[NC] acceleration-level right-hand side."""
    lam: np.ndarray
    """[NC] closure multipliers (or projection multipliers)."""
    # --- scratch ---
    s3: np.ndarray
    """[8, 3] 3-vector scratch."""
    s33: np.ndarray
    """[4, 3, 3] 3x3 scratch."""
    s6: np.ndarray
    """[8, 6] 6-vector scratch."""
    s66: np.ndarray
    """[4, 6, 6] 6x6 scratch."""
    sv: np.ndarray
    """[2, nv] velocity-space scratch."""
    sweep: np.ndarray
    """[3, 6, NCOL] the ABA force sweep's per-column 6-vectors (its ``W``, ``P``, ``G``)."""
    # --- integrator ---
    k: np.ndarray
    """[N_STAGES, ny] stage derivatives."""
    y_stage: np.ndarray
    """[ny] stage state."""
    y_new: np.ndarray
    """[ny] candidate state of a step."""
    y_err: np.ndarray
    """[ny] local error estimate of a step."""
    y_dense: np.ndarray
    """[ny] Dormand-Prince: the accepted step's projection (and shadow-set) correction, which
    its dense output blends in."""


def make_workspace(sys: System) -> Workspace:
    """Allocate the workspace of ``sys`` (the only allocation of a run besides its outputs).

    Plain Python: kernels never allocate (:func:`origami_sim.numba_cache.kernel`).
    """
    nb = sys.parent.shape[0]
    nv = int(sys.dof_start[nb - 1] + sys.dof_count[nb - 1])
    nh = sys.hinge_kinds.shape[0]
    ny = 2 * nv + 1
    return Workspace(
        q6=np.zeros((nb, 6)),
        qd6=np.zeros((nb, 6)),
        RJ=np.zeros((nb, 3, 3)),
        R2=np.zeros((nb, 3, 3)),
        R3=np.zeros((nb, 3, 3)),
        R=np.zeros((nb, 3, 3)),
        p=np.zeros((nb, 3)),
        Xup=np.zeros((nb, 6, 6)),
        Xup_E=np.zeros((nb, 3, 3)),
        Xup_r=np.zeros((nb, 3)),
        S=np.zeros((nb, 6, 6)),
        vb=np.zeros((nb, 6)),
        c=np.zeros((nb, 6)),
        a0=np.zeros((nb, 6)),
        cut_R=np.zeros((2, 3, 3)),
        cut_p=np.zeros((2, 3)),
        Xcut=np.zeros((2, 6, 6)),
        Xcut_E=np.zeros((2, 3, 3)),
        Xcut_r=np.zeros((2, 3)),
        R_rel=np.zeros((3, 3)),
        p_rel=np.zeros(3),
        v_rel=np.zeros(6),
        tau=np.zeros(nv),
        f_ext=np.zeros((nb, 6)),
        hq=np.zeros((nh, 6)),
        hqd=np.zeros((nh, 6)),
        hload=np.zeros((nh, 6)),
        energy=np.zeros(4),
        IA=np.zeros((nb, 6, 6)),
        Ia=np.zeros((nb, 6, 6)),
        U=np.zeros((nb, 6, 6)),
        Dinv=np.zeros((nb, 6, 6)),
        L0=np.zeros((6, 6)),
        rhs=np.zeros((nv, NCOL)),
        pA=np.zeros((nb, 6, NCOL)),
        u=np.zeros((nb, 6, NCOL)),
        acc=np.zeros((nb, 6, NCOL)),
        vd=np.zeros((nv, NCOL)),
        G=np.zeros((NC, nv)),
        Gfull=np.zeros((6, nv)),
        K=np.zeros((NC, NC)),
        piv=np.zeros(NC + 1, np.int64),
        phi=np.zeros(NC),
        gamma=np.zeros(NC),
        lam=np.zeros(NC),
        s3=np.zeros((8, 3)),
        s33=np.zeros((4, 3, 3)),
        s6=np.zeros((8, 6)),
        s66=np.zeros((4, 6, 6)),
        sv=np.zeros((2, nv)),
        sweep=np.zeros((3, 6, NCOL)),
        k=np.zeros((N_STAGES, ny)),
        y_stage=np.zeros(ny),
        y_new=np.zeros(ny),
        y_err=np.zeros(ny),
        y_dense=np.zeros(ny),
    )
