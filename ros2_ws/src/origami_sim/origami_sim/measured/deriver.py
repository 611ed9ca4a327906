"""Measured hinge states from measured panel poses, with the simulator's hinge frames.

One definition, not two: the hinge frames (A0/A1 of each fold, from the model file) and the
kinematics (1-2-3 Euler angles, displacements, fold angles) are
:func:`origami_sim.model.hinge_states.hinge_states_from_panel_poses`; this module only loads
the model, turns contract poses (translation m, quaternion x, y, z, w in ``world``) into the
``(R, p)`` pairs that function takes, and wraps its result in the contract's
:class:`~origami_msgs_py.samples.HingeStates`.

The panel poses must be the panels' body frames as the model defines them (what the contract's
``/vicon/<subject>/<panel>`` topics carry).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from origami_msgs_py.contract import HINGE_STATES
from origami_msgs_py.samples import HingeStates, Pose

from origami_sim.compare import quaternion


class HingeDerivationUnavailableError(RuntimeError):
    """The simulator's model package or the model file cannot provide the hinge frames."""


class HingeStateDeriver:
    """Derives the contract's hinge states from one capture frame of panel poses.

    Args:
        model: The simulator's loaded model (``origami_sim.model.prototype.PrototypeModel``).
        variant: Model variant whose fold-4-3 A0 placement defines the deltas.
    """

    def __init__(self, model: Any, variant: str = "4dof") -> None:
        from origami_sim.model.hinge_states import hinge_frames, hinge_states_from_panel_poses

        self.model = model
        self.variant = variant
        self._derive = hinge_states_from_panel_poses
        self._frames = hinge_frames(model, variant)  # constants: computed once, not per frame

    @classmethod
    def from_model_file(cls, path: str | None = None, variant: str = "4dof") -> HingeStateDeriver:
        """Load ``path`` (``None``: the simulator's shipped model) with the simulator's loader."""
        try:
            from origami_sim.model.prototype import load_model
        except ImportError as exc:
            raise HingeDerivationUnavailableError(
                f"origami_sim.model is not available: {exc}"
            ) from exc
        try:
            return cls(load_model(path), variant)
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise HingeDerivationUnavailableError(
                f"cannot load model {path or '(default)'}: {exc}"
            ) from exc

    def derive(self, stamp_ns: int, poses: Mapping[str, Pose]) -> HingeStates:
        """Hinge states (contract order; rad or m) of one frame of panel poses in ``world``.

        Raises:
            ValueError: A pose is missing or not a rigid transform.
        """
        # Plain arithmetic, not scipy's Rotation (50 µs a pose): the replay derives 200-400
        # frames/s in the waits of its publishing loop.
        frames = {
            panel: (quaternion.to_matrix(pose.quaternion), pose.translation)
            for panel, pose in poses.items()
        }
        values = self._derive(self.model, frames, self.variant, self._frames)
        return HingeStates(stamp_ns, np.array([values[name] for name in HINGE_STATES]))
