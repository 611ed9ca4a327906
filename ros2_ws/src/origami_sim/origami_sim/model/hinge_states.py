"""Hinge states from panel poses, with the model's own hinge frames (usable standalone).

:func:`hinge_states_from_panel_poses` is what the replay side calls to turn measured (Vicon)
panel poses into the contract's hinge states; the simulator reports its states through the
same frame definitions (:mod:`origami_sim.model.prototype`), so measured and predicted states
are comparable component by component.

A panel pose is the pose of that panel's BODY frame in the world: the pattern frame of the
model file carried by the panel (origin at the vertex, z normal to the panel, x along fold 1-4
in the deployed sheet). A pose may be given as ``(R, p)`` (3x3 axes in world, origin m) or as a
4x4 homogeneous matrix. If the motion-capture panel frames differ from the body frames, map them
first (a fixed per-panel transform from the calibration).
"""

from collections.abc import Mapping

import numpy as np

from origami_sim.dynamics.joints import euler123_from_rot
from origami_sim.model.prototype import CUT_FOLD, HINGES, PANELS, Frame, PrototypeModel

PoseLike = tuple[np.ndarray, np.ndarray] | np.ndarray

CONTRACT_COMPONENTS: dict[str, tuple[str, int]] = {
    "fold_4_3/theta1": ("fold_4_3", 0),
    "fold_4_3/theta2": ("fold_4_3", 1),
    "fold_4_3/delta2": ("fold_4_3", 4),
    "fold_4_3/delta3": ("fold_4_3", 5),
    "fold_2_1/angle": ("fold_2_1", 0),
    "fold_3_2/angle": ("fold_3_2", 0),
    "fold_1_4/angle": ("fold_1_4", 0),
}
"""Contract hinge-state name (``origami_msgs_py.contract.HINGE_STATES`` order) -> (fold, component)."""

FOLD_PANELS = {
    "fold_1_4": ("P4", "P1"),
    "fold_2_1": ("P1", "P2"),
    "fold_4_3": ("P4", "P3"),
    CUT_FOLD: ("P2", "P3"),
}
"""Fold -> (inbound panel carrying A0, outbound panel carrying A1)."""


_IDENTITY = np.eye(3)


def _pose(x: PoseLike, panel: str) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(x, tuple):
        R, p = (np.asarray(a, float) for a in x)
    else:
        T = np.asarray(x, float)
        if T.shape != (4, 4):
            raise ValueError(f"pose of {panel}: need (R, p) or a 4x4 matrix, got shape {T.shape}")
        R, p = T[:3, :3], T[:3, 3]
    if R.shape != (3, 3) or p.shape != (3,) or not (np.isfinite(R).all() and np.isfinite(p).all()):
        raise ValueError(f"pose of {panel}: need finite 3x3 axes and a 3-vector origin")
    if np.abs(R.T @ R - _IDENTITY).max() > 1e-6:
        raise ValueError(f"pose of {panel}: axes are not orthonormal")
    return R, p


def _relative_state(
    frame: Frame, inbound: tuple[np.ndarray, np.ndarray], outbound: tuple[np.ndarray, np.ndarray]
) -> np.ndarray:
    """[theta1..3 rad, delta1..3 m] of A1 (on the outbound panel) relative to A0 (inbound)."""
    (Ra, pa), (Rb, pb) = inbound, outbound
    R0, p0 = Ra @ frame.rot, pa + Ra @ frame.origin  # A0 in world
    R1, p1 = Rb @ frame.rot, pb + Rb @ frame.origin  # A1 in world (same pattern-frame placement)
    q = np.empty(6)
    q[:3] = euler123_from_rot(R0.T @ R1)
    q[3:] = R0.T @ (p1 - p0)
    return q


def hinge_frames(model: PrototypeModel, variant: str = "4dof") -> dict[str, Frame]:
    """Every fold's A0 frame (pattern frame) for ``variant``: what a caller deriving many frames
    computes once (:class:`origami_sim.measured.deriver.HingeStateDeriver` does)."""
    return {fold: model.hinge_frame(fold, variant) for fold in HINGES}


def fold_hinge_state(
    model: PrototypeModel, fold: str, poses: Mapping[str, PoseLike], variant: str = "4dof"
) -> np.ndarray:
    """Full hinge state [theta1..3 rad, delta1..3 m] of A1 relative to A0 for one fold.

    Angles are 1-2-3 Euler angles in (-pi, pi] (theta2 in [-pi/2, pi/2]); delta in A0 (m).
    """
    a, b = FOLD_PANELS[fold]
    return _relative_state(model.hinge_frame(fold, variant), _pose(poses[a], a), _pose(poses[b], b))


def hinge_states_from_panel_poses(
    model: PrototypeModel,
    poses: Mapping[str, PoseLike],
    variant: str = "4dof",
    frames: Mapping[str, Frame] | None = None,
) -> dict[str, float]:
    """Every contract hinge state (rad or m) from the four panel poses in the world frame.

    Args:
        model: the loaded model (its hinge frames and sector angle).
        poses: panel name ("P1".."P4") -> body-frame pose in world (see module docstring).
        variant: whose fold-4-3 A0 placement to use (the delta values depend on it).
        frames: :func:`hinge_frames` of ``model`` and ``variant`` when the caller keeps them.

    Returns:
        ``{name: value}`` in the order of ``origami_msgs_py.contract.HINGE_STATES``.
    """
    missing = [p for p in PANELS if p not in poses]
    if missing:
        raise ValueError(f"hinge states need the poses of all four panels; missing {missing}")
    frames = frames or hinge_frames(model, variant)
    checked = {panel: _pose(poses[panel], panel) for panel in PANELS}  # each panel once
    full = {
        f: _relative_state(frames[f], checked[FOLD_PANELS[f][0]], checked[FOLD_PANELS[f][1]])
        for f in HINGES
    }
    return {name: float(full[f][k]) for name, (f, k) in CONTRACT_COMPONENTS.items()}
