"""Measured hinge states from measured panel poses, with the simulator's hinge frames.

One definition, not two: the kinematics (hinge frames A0/A1 from the model file, Euler angles
and displacements, Kapton fold angles) live in :mod:`origami_sim.model`; this module only
loads the model and calls it, and wraps the result in the contract's
:class:`~origami_msgs_py.samples.HingeStates`.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any

import numpy as np
from origami_msgs_py.contract import HINGE_STATES
from origami_msgs_py.samples import HingeStates, Pose


class HingeDerivationUnavailableError(RuntimeError):
    """The simulator's model package (or the model file) cannot provide the hinge frames."""


class HingeStateDeriver:
    """Derives the contract's hinge states from one capture frame of panel poses.

    Args:
        model: The simulator's model object (holds the hinge frames).
        derive: The simulator's pure function ``(model, poses) -> positions``.
    """

    def __init__(self, model: Any, derive: Any) -> None:
        self.model = model
        self._derive = derive

    @classmethod
    def from_model_file(cls, path: str | None) -> HingeStateDeriver:
        """Load the model file (``None``: the simulator's default) via :mod:`origami_sim.model`."""
        try:
            module = importlib.import_module("origami_sim.model")
            derive = module.hinge_states_from_panel_poses
            load = module.load_model
        except (ImportError, AttributeError) as exc:
            raise HingeDerivationUnavailableError(
                f"origami_sim.model provides no hinge_states_from_panel_poses/load_model ({exc})"
            ) from exc
        try:
            model = load(path) if path else load()
        except (OSError, ValueError, KeyError) as exc:
            raise HingeDerivationUnavailableError(f"cannot load model {path or '(default)'}: {exc}") from exc
        return cls(model, derive)

    def derive(self, stamp_ns: int, poses: Mapping[str, Pose]) -> HingeStates:
        """Hinge states (contract order, rad or m) of one frame of panel poses in ``world``."""
        position = np.asarray(self._derive(self.model, poses), dtype=np.float64)
        return HingeStates(stamp_ns, position, names=HINGE_STATES)
