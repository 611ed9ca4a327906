"""Applied loads: hinge laws on every joint (tree and cut), gravity and offload lines.

How hinge loads enter the equations of motion: the hinge law of a tree joint returns the
generalized load conjugate to the joint's full hinge state ``q6``; its free components are the
joint's generalized forces (``tau_k = load[comp_k]``), the loads on frozen components are carried
by the joint's constraint and do no work. The power into the bodies is ``load · q6_dot``. For
the cut joint only the moment about its axis (``load[0]``) acts: a spatial force pair
``+/- [M e1; 0]`` on F_b / F_a, whose power is ``M * theta_dot``.

Gravity (``sys.gravity``, world, m/s²) acts at each body's CoM. An offload line pulls each CoM
towards a fixed world anchor with constant tension (counterweight over a pulley, counterweight
inertia neglected): potential ``T |anchor - c|``.
"""

import numpy as np

from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import Workspace
from origami_sim.hinges.contact import contact_penetration
from origami_sim.hinges.kernel import hinge_load
from origami_sim.hinges.kinds import CONTACT_STOP
from origami_sim.numba_cache import kernel


@kernel
def _law(sys: System, h: int, q6: np.ndarray, qd6: np.ndarray, out: np.ndarray) -> float:
    """Hinge ``h``'s packed law at ``(q6, qd6)`` into ``out``; returns its potential (J)."""
    k = sys.hinge_kinds[h]
    o = sys.hinge_offsets[h]
    pp = sys.hinge_params[h]
    return hinge_load(
        sys.law_kinds[k[0] : k[1]],
        sys.law_offsets[o[0] : o[1]],
        sys.law_params[pp[0] : pp[1]],
        q6,
        qd6,
        out,
    )


@kernel
def time_to_contact(sys: System, ws: Workspace) -> float:
    """Time (s) until the first open but closing contact stop engages, to first order.

    From the hinge states and rates of the last load evaluation (``ws.hq``, ``ws.hqd``): the
    smallest ``-p / (dp/dt)`` over the contact-stop laws whose penetration ``p`` is negative and
    rising; inf when none is closing. The damping force of a stop jumps from zero to
    ``c |dx/dt|`` at its onset, and a step straddling that jump is rejected until it is tiny
    (about 45 attempts per impact, measured): the adaptive loop clips its step here instead.
    """
    best = np.inf
    for h in range(sys.hinge_kinds.shape[0]):
        k0 = sys.hinge_kinds[h, 0]
        o0 = sys.hinge_offsets[h, 0]
        p0 = sys.hinge_params[h, 0]
        for j in range(k0, sys.hinge_kinds[h, 1]):
            if sys.law_kinds[j] != CONTACT_STOP:
                continue
            a = p0 + sys.law_offsets[o0 + j - k0]
            p = sys.law_params[a : a + 3]
            pen = contact_penetration(p, ws.hq[h])
            rate = -p[1] * ws.hqd[h, int(p[0])]
            if pen < 0.0 and rate > 0.0:
                best = min(best, -pen / rate)
    return best


@kernel
def loads_into(sys: System, ws: Workspace) -> None:
    """Hinge, gravity and offload loads: ``ws.tau``, ``ws.f_ext``, ``ws.hq/hqd/hload``, ``ws.energy``.

    Needs :func:`~origami_sim.dynamics.kinematics.kinematics_into`,
    :func:`~origami_sim.dynamics.kinematics.velocities_into` and, with a cut joint,
    :func:`~origami_sim.dynamics.closure.cut_kinematics_into`. ``ws.energy`` =
    ``[hinge power W, hinge potential J (NaN if a law has none), field potential J, 0]``.
    """
    nb = sys.parent.shape[0]
    nv = ws.tau.shape[0]
    for k in range(nv):
        ws.tau[k] = 0.0
    for i in range(nb):
        for k in range(6):
            ws.f_ext[i, k] = 0.0
    power = 0.0
    energy = 0.0
    for i in range(1, nb):
        h = i - 1
        hq = ws.hq[h]
        hqd = ws.hqd[h]
        for k in range(6):
            hq[k] = ws.q6[i, k]
            hqd[k] = ws.qd6[i, k]
        out = ws.hload[h]
        energy += _law(sys, h, hq, hqd, out)
        for k in range(6):
            power += out[k] * hqd[k]
        s = sys.dof_start[i]
        for k in range(sys.dof_count[i]):
            ws.tau[s + k] = out[sys.dof_comp[i, k]]
    if sys.cut_bodies[0] >= 0:
        h = nb - 1
        hq = ws.hq[h]
        hqd = ws.hqd[h]
        for k in range(6):
            hq[k] = 0.0
            hqd[k] = 0.0
        hq[0] = np.arctan2(ws.R_rel[2, 1], ws.R_rel[1, 1])  # rotation of F_b about F_a's x axis
        hqd[0] = ws.v_rel[0]
        out = ws.hload[h]
        energy += _law(sys, h, hq, hqd, out)
        M = out[0]
        power += M * hqd[0]
        # +[M e1; 0] (F_a coordinates) on body b, the reaction on body a: f_body = FaX_body^T f
        a = sys.cut_bodies[0]
        b = sys.cut_bodies[1]
        for r in range(6):
            ws.f_ext[b, r] += ws.Xcut[1, 0, r] * M
            ws.f_ext[a, r] -= ws.Xcut[0, 0, r] * M
    ws.energy[0] = power
    ws.energy[1] = energy
    ws.energy[2] = _field_into(sys, ws)


@kernel
def _field_into(sys: System, ws: Workspace) -> float:
    """Adds gravity and offload-line forces (at the CoMs) to ``ws.f_ext``; returns their potential (J)."""
    nb = sys.parent.shape[0]
    energy = 0.0
    c = ws.s3[2]
    F = ws.s3[3]
    Fb = ws.s3[4]
    for i in range(nb):
        R = ws.R[i]
        com = sys.com[i]
        for a in range(3):
            c[a] = ws.p[i, a] + R[a, 0] * com[0] + R[a, 1] * com[1] + R[a, 2] * com[2]
        for a in range(3):
            F[a] = sys.mass[i] * sys.gravity[a]
            energy -= F[a] * c[a]
        T = sys.offload_tension[i]
        if T > 0.0:
            d0 = sys.offload_anchor[i, 0] - c[0]
            d1 = sys.offload_anchor[i, 1] - c[1]
            d2 = sys.offload_anchor[i, 2] - c[2]
            n = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            F[0] += T * d0 / n
            F[1] += T * d1 / n
            F[2] += T * d2 / n
            energy += T * n
        for a in range(3):  # world force in body coordinates, moment com × F about the origin
            Fb[a] = R[0, a] * F[0] + R[1, a] * F[1] + R[2, a] * F[2]
        f = ws.f_ext[i]
        f[0] += com[1] * Fb[2] - com[2] * Fb[1]
        f[1] += com[2] * Fb[0] - com[0] * Fb[2]
        f[2] += com[0] * Fb[1] - com[1] * Fb[0]
        f[3] += Fb[0]
        f[4] += Fb[1]
        f[5] += Fb[2]
    return energy
