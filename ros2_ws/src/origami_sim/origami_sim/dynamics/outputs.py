"""Per-sample outputs of a state: poses, hinge states and loads, energies, momentum, closure.

:func:`sample_outputs` evaluates a batch of states (rows of ``ys``) into the arrays of
:class:`Samples` (all SI, world frame unless stated).
"""

from typing import NamedTuple

import numpy as np
from numba import njit

from origami_sim.dynamics.closure import closure_error
from origami_sim.dynamics.forces import field_forces, hinge_loads
from origami_sim.dynamics.kinematics import forward_kinematics, velocity_pass
from origami_sim.dynamics.linalg import dot, mv, tmv
from origami_sim.dynamics.spatial import xform_from_pose
from origami_sim.dynamics.system import System


class Samples(NamedTuple):
    """Output arrays for N states (leading axis), SI units."""

    rotation: np.ndarray
    """[N, nb, 3, 3] body axes in world."""
    position: np.ndarray
    """[N, nb, 3] body origins in world (m)."""
    hinge_q: np.ndarray
    """[N, nh, 6] hinge states (rad, m); the cut hinge (last) has only its angle."""
    hinge_qd: np.ndarray
    """[N, nh, 6] hinge-state rates (rad/s, m/s)."""
    hinge_load: np.ndarray
    """[N, nh, 6] hinge loads conjugate to the states (N·m, N)."""
    root_mrp: np.ndarray
    """[N, 3] root (P4) attitude MRP."""
    root_rate: np.ndarray
    """[N, 3] root angular velocity in root-body coordinates (rad/s)."""
    kinetic: np.ndarray
    """[N] kinetic energy (J)."""
    hinge_potential: np.ndarray
    """[N] summed hinge-law potential (J), NaN when some law has none."""
    hinge_work: np.ndarray
    """[N] work done by the hinge loads on the bodies since the start (J)."""
    field_potential: np.ndarray
    """[N] gravity + offload-line potential (J)."""
    momentum: np.ndarray
    """[N, 6] total spatial momentum in world about the world origin: [angular N·m·s, linear N·s]."""
    closure_pos: np.ndarray
    """[N, 6] closure error [translation m, rotation rad] in world."""
    closure_vel: np.ndarray
    """[N, 6] closure error rate [m/s, rad/s] in world."""
    closure_gap: np.ndarray
    """[N] largest gap (m) between the two copies of the cut fold edge's end points."""
    closure_gap_rate: np.ndarray
    """[N] largest relative speed (m/s) of those end points."""


@njit(cache=True)
def _sample_arrays(sys: System, ys: np.ndarray) -> tuple:  # type: ignore[type-arg]
    n = ys.shape[0]
    nb = sys.parent.shape[0]
    nh = sys.hinge_kinds.shape[0]
    nv = (ys.shape[1] - 1) // 2
    rot = np.zeros((n, nb, 3, 3))
    pos = np.zeros((n, nb, 3))
    hq = np.zeros((n, nh, 6))
    hqd = np.zeros((n, nh, 6))
    hl = np.zeros((n, nh, 6))
    mrp = np.zeros((n, 3))
    rate = np.zeros((n, 3))
    ke = np.zeros(n)
    vh = np.zeros(n)
    work = np.zeros(n)
    vf = np.zeros(n)
    mom = np.zeros((n, 6))
    cpos = np.zeros((n, 6))
    cvel = np.zeros((n, 6))
    gap = np.zeros(n)
    gap_rate = np.zeros(n)
    for k in range(n):
        q = ys[k, :nv]
        v = ys[k, nv : 2 * nv]
        R, p, Xup, S = forward_kinematics(sys, q)
        vb, _ = velocity_pass(sys, q, v, Xup, S)
        _, _, hq_k, hqd_k, hl_k, _, vh_k = hinge_loads(sys, q, v, R, p, vb)
        hq[k] = hq_k
        hqd[k] = hqd_k
        hl[k] = hl_k
        vh[k] = vh_k
        vf[k] = field_forces(sys, R, p)[1]
        rot[k] = R
        pos[k] = p
        mrp[k] = q[0:3]
        rate[k] = v[0:3]
        work[k] = ys[k, 2 * nv]
        for i in range(nb):
            Iv = mv(sys.inertia[i], vb[i])
            ke[k] += 0.5 * dot(vb[i], Iv)
            mom[k] += tmv(xform_from_pose(R[i], p[i]), Iv)
        if sys.cut_bodies[0] >= 0:
            cp, cv, g, gr = closure_error(sys, R, p, vb)
            cpos[k] = cp
            cvel[k] = cv
            gap[k] = g
            gap_rate[k] = gr
    return rot, pos, hq, hqd, hl, mrp, rate, ke, vh, work, vf, mom, cpos, cvel, gap, gap_rate


def sample_outputs(sys: System, ys: np.ndarray) -> Samples:
    """Evaluate the outputs of the states ``ys`` ([N, 2 nv + 1]), compiled."""
    return Samples(*_sample_arrays(sys, np.atleast_2d(ys)))
