"""Hinge load laws: the plugin interface, the published fits, physics-based and linear laws.

Entry points: :func:`load_hinge_model` (a set name or a coefficient file -> :class:`HingeModel`),
:func:`hinge_sets` (the registry), :func:`origami_sim.hinges.kernel.hinge_load` (the compiled
kernel the engine calls with :meth:`HingeModel.pack`), and
:func:`origami_sim.hinges.energy_budget.energy_budget` (plausibility of a law).
"""

from origami_sim import numba_cache

numba_cache.install()  # before any kernel module is imported: content-keyed numba cache

from origami_sim.hinges.base import HingeLaw, HingeModel  # noqa: E402
from origami_sim.hinges.energy_budget import EnergyBudget, energy_budget  # noqa: E402
from origami_sim.hinges.loader import HingeFileError, load_hinge_file  # noqa: E402
from origami_sim.hinges.registry import (  # noqa: E402
    HingeSetInfo,
    default_hinge_set,
    hinge_sets,
    load_hinge_model,
)

__all__ = [
    "EnergyBudget",
    "HingeFileError",
    "HingeLaw",
    "HingeModel",
    "HingeSetInfo",
    "default_hinge_set",
    "energy_budget",
    "hinge_sets",
    "load_hinge_file",
    "load_hinge_model",
]
