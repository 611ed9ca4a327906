"""Per-sample outputs of a state: poses, hinge states and loads, energies, momentum, closure.

:func:`sample_outputs` evaluates a batch of states (rows of ``ys``) into the arrays of
:class:`Samples` (all SI, world frame unless stated).
"""

from typing import NamedTuple

import numpy as np

from origami_sim.dynamics.closure import closure_error_into, cut_pose_into, cut_velocity_into
from origami_sim.dynamics.forces import loads_into
from origami_sim.dynamics.kinematics import kinematics_into, velocities_into
from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import Workspace, make_workspace
from origami_sim.numba_cache import kernel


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


@kernel
def evaluate_into(sys: System, ws: Workspace, y: np.ndarray) -> tuple[float, float, float]:
    """Kinematics, cut joint and loads at state ``y`` into ``ws``; returns ``(KE J, hinge
    potential J, field potential J)``. The spatial momentum about the world origin (world
    coordinates) is left in ``ws.s6[6]``."""
    nv = (y.shape[0] - 1) // 2
    kinematics_into(sys, ws, y[:nv])
    velocities_into(sys, ws, y[nv : 2 * nv])
    if sys.cut_bodies[0] >= 0:
        cut_pose_into(sys, ws)
        cut_velocity_into(sys, ws)
    loads_into(sys, ws)
    nb = sys.parent.shape[0]
    ke = 0.0
    mom = ws.s6[6]
    h = ws.s6[7]
    for k in range(6):
        mom[k] = 0.0
    for i in range(nb):
        Ib = sys.inertia[i]
        v = ws.vb[i]
        for a in range(6):  # h_i = I_i v_i (body coordinates)
            acc = 0.0
            for b in range(6):
                acc += Ib[a, b] * v[b]
            h[a] = acc
        for a in range(6):
            ke += 0.5 * v[a] * h[a]
        R = ws.R[i]
        p = ws.p[i]
        f0 = R[0, 0] * h[3] + R[0, 1] * h[4] + R[0, 2] * h[5]  # world linear momentum
        f1 = R[1, 0] * h[3] + R[1, 1] * h[4] + R[1, 2] * h[5]
        f2 = R[2, 0] * h[3] + R[2, 1] * h[4] + R[2, 2] * h[5]
        mom[0] += R[0, 0] * h[0] + R[0, 1] * h[1] + R[0, 2] * h[2] + p[1] * f2 - p[2] * f1
        mom[1] += R[1, 0] * h[0] + R[1, 1] * h[1] + R[1, 2] * h[2] + p[2] * f0 - p[0] * f2
        mom[2] += R[2, 0] * h[0] + R[2, 1] * h[1] + R[2, 2] * h[2] + p[0] * f1 - p[1] * f0
        mom[3] += f0
        mom[4] += f1
        mom[5] += f2
    return ke, ws.energy[1], ws.energy[2]


@kernel
def samples_into(sys: System, ws: Workspace, ys: np.ndarray, out: Samples) -> None:
    """Evaluate the states ``ys`` (rows) into the preallocated arrays of ``out``."""
    nb = sys.parent.shape[0]
    nh = sys.hinge_kinds.shape[0]
    nv = (ys.shape[1] - 1) // 2
    for k in range(ys.shape[0]):
        y = ys[k]
        ke, vh, vf = evaluate_into(sys, ws, y)
        out.kinetic[k] = ke
        out.hinge_potential[k] = vh
        out.field_potential[k] = vf
        for i in range(nb):
            for a in range(3):
                out.position[k, i, a] = ws.p[i, a]
                for b in range(3):
                    out.rotation[k, i, a, b] = ws.R[i, a, b]
        for h in range(nh):
            for c in range(6):
                out.hinge_q[k, h, c] = ws.hq[h, c]
                out.hinge_qd[k, h, c] = ws.hqd[h, c]
                out.hinge_load[k, h, c] = ws.hload[h, c]
        for c in range(6):
            out.momentum[k, c] = ws.s6[6, c]
        for a in range(3):
            out.root_mrp[k, a] = y[a]
            out.root_rate[k, a] = y[nv + a]
        out.hinge_work[k] = y[2 * nv]
        if sys.cut_bodies[0] >= 0:
            gap, gap_rate = closure_error_into(sys, ws, out.closure_pos[k], out.closure_vel[k])
            out.closure_gap[k] = gap
            out.closure_gap_rate[k] = gap_rate


def sample_outputs(sys: System, ys: np.ndarray) -> Samples:
    """Evaluate the outputs of the states ``ys`` ([N, 2 nv + 1]), compiled."""
    ys = np.ascontiguousarray(np.atleast_2d(ys), dtype=float)
    n, nb, nh = ys.shape[0], sys.n_bodies, int(sys.hinge_kinds.shape[0])
    out = Samples(
        rotation=np.zeros((n, nb, 3, 3)), position=np.zeros((n, nb, 3)),
        hinge_q=np.zeros((n, nh, 6)), hinge_qd=np.zeros((n, nh, 6)),
        hinge_load=np.zeros((n, nh, 6)), root_mrp=np.zeros((n, 3)), root_rate=np.zeros((n, 3)),
        kinetic=np.zeros(n), hinge_potential=np.zeros(n), hinge_work=np.zeros(n),
        field_potential=np.zeros(n), momentum=np.zeros((n, 6)), closure_pos=np.zeros((n, 6)),
        closure_vel=np.zeros((n, 6)), closure_gap=np.zeros(n), closure_gap_rate=np.zeros(n),
    )
    samples_into(sys, make_workspace(sys), ys, out)
    return out
