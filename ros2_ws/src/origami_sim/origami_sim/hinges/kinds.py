"""Integer tags of the hinge-law kinds understood by the compiled kernel.

A hinge model is packed as ``(kinds, offsets, params)``: law ``i`` has kind ``kinds[i]`` and
parameters ``params[offsets[i]:offsets[i + 1]]``. The tags are module-level ints so that
numba folds them into the compiled dispatch as constants.
"""

SPRING_DAMPER = 0
"""Linear spring-damper per hinge-state component (SI stiffness, damping, rest state)."""
PRIMARY_EQ5 = 1
"""Eq. 5 primary moment M01(theta1): piecewise polynomial + inverse terms (Tables A1, A3)."""
SECONDARY_EQ4 = 2
"""Eq. 4 secondary loads: linear + quadratic polynomial in the six hinge states (Table A2)."""
TAPE_SPRING = 3
"""Physics-based tape-spring moment-rotation law (Seffen & Pellegrino)."""
CONTACT_STOP = 4
"""One-sided stiff, damped penalty contact at a stop on one hinge-state component."""
MONOTONE_MOMENT = 5
"""Shape-constrained primary moment: a monotone PCHIP spline M(theta1) through a few knots."""

NAMES: dict[int, str] = {
    SPRING_DAMPER: "spring_damper",
    PRIMARY_EQ5: "eq5_primary_moment",
    SECONDARY_EQ4: "eq4_secondary_loads",
    TAPE_SPRING: "tape_spring",
    CONTACT_STOP: "contact_stop",
    MONOTONE_MOMENT: "monotone_moment",
}
