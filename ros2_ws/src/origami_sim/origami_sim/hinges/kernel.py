"""The compiled hinge-load kernel the multibody engine calls inside its step loop.

``hinge_load(kinds, offsets, params, q, qd, out) -> energy`` sums the loads of the packed laws
(see :meth:`origami_sim.hinges.base.HingeModel.pack` and :mod:`origami_sim.hinges.base` for the
state, load and sign conventions). All inputs and outputs are SI.
"""

import numpy as np

from origami_sim.hinges.contact import contact_load
from origami_sim.hinges.kinds import (
    CONTACT_STOP,
    MONOTONE_MOMENT,
    PRIMARY_EQ5,
    SECONDARY_EQ4,
    SPRING_DAMPER,
    TAPE_SPRING,
)
from origami_sim.hinges.monotone_moment import monotone_moment_load
from origami_sim.hinges.primary_moment import eq5_load
from origami_sim.hinges.secondary_loads import eq4_load
from origami_sim.hinges.spring_damper import spring_damper_load
from origami_sim.hinges.tape_spring import tape_spring_load
from origami_sim.numba_cache import kernel


@kernel
def hinge_load(
    kinds: np.ndarray,
    offsets: np.ndarray,
    params: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    out: np.ndarray,
) -> float:
    """Write the summed hinge load into ``out``; return the summed potential (J).

    Args:
        kinds: int64[n] law tags (:mod:`origami_sim.hinges.kinds`).
        offsets: int64[n + 1]; law i reads ``params[offsets[i]:offsets[i + 1]]``.
        params: float64[m] packed law parameters.
        q: float64[6] hinge state [theta1..3 (rad), delta1..3 (m)] of A1 relative to A0, in A0.
        qd: float64[6] its time derivative (rad/s, m/s).
        out: float64[6] overwritten with [M01..M03 (N·m), N01..N03 (N)], the generalized load on
            the outbound body conjugate to ``q``.

    Returns:
        The summed potential energy (J), or NaN if any law in the sum has no potential.
    """
    for i in range(6):
        out[i] = 0.0
    energy = 0.0
    for i in range(kinds.shape[0]):
        p = params[offsets[i] : offsets[i + 1]]
        k = kinds[i]
        if k == SPRING_DAMPER:
            energy += spring_damper_load(p, q, qd, out)
        elif k == PRIMARY_EQ5:
            energy += eq5_load(p, q, qd, out)
        elif k == SECONDARY_EQ4:
            energy += eq4_load(p, q, qd, out)
        elif k == TAPE_SPRING:
            energy += tape_spring_load(p, q, qd, out)
        elif k == CONTACT_STOP:
            energy += contact_load(p, q, qd, out)
        elif k == MONOTONE_MOMENT:
            energy += monotone_moment_load(p, q, qd, out)
        else:
            raise ValueError("hinge_load: unknown hinge-law kind")
    return energy
