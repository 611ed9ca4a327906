"""Fit Eq. 4 secondary loads: linear + quadratic (j <= k) terms in the six table states.

Term selection: ``states`` keeps only the terms whose states are all in that set (the
prototype's reduced model freezes theta3 and delta1), ``drop`` removes named terms.
"""

from collections.abc import Iterable, Mapping

import numpy as np

from origami_sim.fitting.linear_fit import FitError, LinearFit, fit_linear
from origami_sim.hinges.secondary_loads import (
    LINEAR_NAMES,
    QUADRATIC_NAMES,
    QUADRATIC_PAIRS,
    STATE_NAMES,
    TERM_NAMES,
)


def term_states(term: str) -> tuple[int, ...]:
    """Indices (0..5) of the states a term multiplies."""
    if term in LINEAR_NAMES:
        return (LINEAR_NAMES.index(term),)
    return QUADRATIC_PAIRS[QUADRATIC_NAMES.index(term)]


def select_terms(states: Iterable[str] = STATE_NAMES, drop: Iterable[str] = ()) -> tuple[str, ...]:
    """Eq. 4 terms involving only ``states``, minus ``drop``, in packed order."""
    states = tuple(states)
    bad = set(states) - set(STATE_NAMES)
    if bad:
        raise FitError(f"unknown states {sorted(bad)} (one of {STATE_NAMES})")
    drop = set(drop)
    if drop - set(TERM_NAMES):
        raise FitError(f"unknown Eq. 4 terms {sorted(drop - set(TERM_NAMES))}")
    keep = {STATE_NAMES.index(s) for s in states}
    return tuple(t for t in TERM_NAMES if set(term_states(t)) <= keep and t not in drop)


def eq4_design(x: np.ndarray, terms: tuple[str, ...]) -> np.ndarray:
    """(n, len(terms)) design matrix of Eq. 4 terms at (n, 6) table states ``x``."""
    return np.column_stack([np.prod(x[:, list(term_states(t))], axis=1) for t in terms])


def fit_eq4(
    x: np.ndarray,
    loads: Mapping[str, np.ndarray],
    terms: tuple[str, ...],
    *,
    weights: np.ndarray | None = None,
    loss: str = "linear",
    f_scale: float = 1.0,
) -> dict[str, LinearFit]:
    """Fit each load (table units) at table states ``x`` (n, 6) with the same ``terms``."""
    design = eq4_design(np.asarray(x, dtype=float), terms)
    return {
        name: fit_linear(design, np.asarray(y, dtype=float), terms, weights=weights, loss=loss,
                         f_scale=f_scale, label=f"{name} (Eq. 4)")
        for name, y in loads.items()
    }
