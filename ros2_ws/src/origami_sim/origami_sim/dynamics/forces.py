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
from numba import njit

from origami_sim.dynamics.closure import cut_angle, cut_transforms, relative_velocity
from origami_sim.dynamics.kinematics import joint_rates_to, joint_state_to
from origami_sim.dynamics.linalg import cross, dot, mv_to, tmv, tmv_to
from origami_sim.dynamics.system import System
from origami_sim.hinges.kernel import hinge_load


@njit(cache=True)
def _law(sys: System, h: int, q6: np.ndarray, qd6: np.ndarray, out: np.ndarray) -> float:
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


@njit(cache=True)
def hinge_loads(
    sys: System, q: np.ndarray, v: np.ndarray, R: np.ndarray, p: np.ndarray, vb: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, float]:
    """Hinge loads as generalized and cut-joint spatial forces.

    Returns:
        ``(tau[nv], f_cut[nb, 6], hq[nh, 6], hqd[nh, 6], hload[nh, 6], power W, potential J)``:
        generalized forces, the cut-joint spatial forces per body (body coordinates), every
        hinge's state, rate and load (SI), the hinge power and the summed potential (NaN when
        a law has none).
    """
    nb = sys.parent.shape[0]
    nv = v.shape[0]
    nh = sys.hinge_kinds.shape[0]
    tau = np.zeros(nv)
    f_cut = np.zeros((nb, 6))
    hq = np.zeros((nh, 6))
    hqd = np.zeros((nh, 6))
    hload = np.zeros((nh, 6))
    out = np.zeros(6)
    power = 0.0
    energy = 0.0
    for i in range(1, nb):
        h = i - 1
        joint_state_to(sys, q, i, hq[h])
        joint_rates_to(sys, v, i, hqd[h])
        energy += _law(sys, h, hq[h], hqd[h], out)
        hload[h] = out
        power += dot(out, hqd[h])
        s = sys.dof_start[i]
        for k in range(sys.dof_count[i]):
            tau[s + k] = out[sys.dof_comp[i, k]]
    if sys.cut_bodies[0] >= 0:
        h = nb - 1
        Xa, Xb = cut_transforms(sys, R, p)
        hq[h, 0] = cut_angle(sys, R, p)
        hqd[h, 0] = relative_velocity(sys, Xa, Xb, vb)[0]
        energy += _law(sys, h, hq[h], hqd[h], out)
        hload[h] = out
        power += out[0] * hqd[h, 0]
        f = np.zeros(6)
        f[0] = out[0]
        f_cut[sys.cut_bodies[1]] += tmv(Xb, f)
        f_cut[sys.cut_bodies[0]] -= tmv(Xa, f)
    return tau, f_cut, hq, hqd, hload, power, energy


@njit(cache=True)
def field_forces(sys: System, R: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, float]:
    """Gravity and offload-line spatial forces per body (body coordinates) and their potential (J)."""
    nb = sys.parent.shape[0]
    f = np.zeros((nb, 6))
    energy = 0.0
    c = np.empty(3)
    F = np.empty(3)
    d = np.empty(3)
    Fb = np.empty(3)
    for i in range(nb):
        mv_to(R[i], sys.com[i], c)
        np.add(p[i], c, c)
        for k in range(3):
            F[k] = sys.mass[i] * sys.gravity[k]
        energy -= sys.mass[i] * dot(sys.gravity, c)
        T = sys.offload_tension[i]
        if T > 0.0:
            np.subtract(sys.offload_anchor[i], c, d)
            n = np.sqrt(dot(d, d))
            for k in range(3):
                F[k] = F[k] + T * d[k] / n
            energy += T * n
        tmv_to(R[i], F, Fb)
        f[i, :3] = cross(sys.com[i], Fb)
        f[i, 3:] = Fb
    return f, energy
