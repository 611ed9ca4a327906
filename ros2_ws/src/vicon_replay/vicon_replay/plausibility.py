"""Is a measured state physically possible for the model? (ROS-free, pure functions.)

A wrong topic map, a wrong registration or a wrong model file does not fail loudly by itself:
it produces hinge states, just meaningless ones (fold 4-3 theta1 at release -1 deg where the
stack is folded at 179 deg). These checks refuse such states with the numbers:

- **panels adjacent**: every model panel frame has its origin at the vertex, so the four
  origins of one frame must coincide (:attr:`PlausibilityLimits.max_vertex_gap_m`);
- **hinge offsets**: the fold-4-3 deltas must be what the model's kinematics give at the
  measured theta1, ``delta = (R1(theta1) - I) a0_offset`` (prototype.yaml, variant), within
  :attr:`PlausibilityLimits.max_hinge_offset_error_m` (a few mm; not centimetres);
- **folded at release**: a deployment starts from the folded stack, so ``|theta1|`` at the
  release is at least :attr:`PlausibilityLimits.min_release_fold_rad`.

Units: m and rad inside; messages say mm and deg.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from itertools import combinations

import numpy as np
from origami_sim.model.hinge_states import PoseLike, hinge_states_from_panel_poses
from origami_sim.model.prototype import PANELS, PrototypeModel


class ImplausibleStateError(ValueError):
    """A measured state the model cannot be in; the message gives the numbers."""


@dataclass(frozen=True)
class PlausibilityLimits:
    """Limits of a plausible measured state (SI units).

    Attributes:
        max_vertex_gap_m: Largest distance between two panels' vertices (frame origins).
        max_hinge_offset_error_m: Largest fold-4-3 delta2/delta3 departure from the model's
            kinematics at the measured theta1.
        min_release_fold_rad: Smallest ``|theta1|`` of fold 4-3 at the release.
    """

    max_vertex_gap_m: float = 5.0e-3
    max_hinge_offset_error_m: float = 5.0e-3
    min_release_fold_rad: float = np.radians(150.0)


def expected_deltas(model: PrototypeModel, theta1_rad: float, variant: str) -> np.ndarray:
    """Fold-4-3 ``[delta2, delta3]`` (m) of the model's rigid kinematics at ``theta1``."""
    offset = np.r_[0.0, model.variant(variant).a0_offset]  # in A0: [a01, a02, a03]
    c, s = np.cos(theta1_rad), np.sin(theta1_rad)
    rotated = np.array([0.0, c * offset[1] - s * offset[2], s * offset[1] + c * offset[2]])
    return (rotated - offset)[1:]


def _delta_problems(
    model: PrototypeModel, states: Mapping[str, float], variant: str, limits: PlausibilityLimits
) -> list[str]:
    theta1 = float(states["fold_4_3/theta1"])
    want = expected_deltas(model, theta1, variant)
    problems = []
    for name, expected in zip(("fold_4_3/delta2", "fold_4_3/delta3"), want, strict=True):
        value = float(states[name])
        if abs(value - expected) > limits.max_hinge_offset_error_m:
            problems.append(
                f"{name} = {value * 1e3:.1f} mm where the model's kinematics give "
                f"{expected * 1e3:.1f} mm at theta1 = {np.degrees(theta1):.1f} deg (limit "
                f"{limits.max_hinge_offset_error_m * 1e3:.0f} mm)"
            )
    return problems


def frame_problems(
    model: PrototypeModel,
    poses: Mapping[str, PoseLike],
    variant: str = "4dof",
    limits: PlausibilityLimits | None = None,
) -> list[str]:
    """What is implausible about one frame of MODEL panel poses in world (empty: nothing).

    Args:
        poses: panel -> ``(R, p)`` or 4x4 of the model panel frame in world.
    """
    limits = limits or PlausibilityLimits()
    origins = {}
    for panel in PANELS:
        pose = poses[panel]
        origins[panel] = np.asarray(pose[1] if isinstance(pose, tuple) else pose[:3, 3], float)
    problems = []
    for a, b in combinations(PANELS, 2):
        gap = float(np.linalg.norm(origins[a] - origins[b]))
        if gap > limits.max_vertex_gap_m:
            problems.append(
                f"panels {a} and {b} are not adjacent: their vertices are {gap * 1e3:.1f} mm "
                f"apart (limit {limits.max_vertex_gap_m * 1e3:.0f} mm)"
            )
    states = hinge_states_from_panel_poses(model, poses, variant)
    return problems + _delta_problems(model, states, variant, limits)


def check_frame(
    model: PrototypeModel,
    poses: Mapping[str, PoseLike],
    variant: str = "4dof",
    limits: PlausibilityLimits | None = None,
) -> None:
    """Raise :class:`ImplausibleStateError` (one line, every problem) for an implausible frame."""
    problems = frame_problems(model, poses, variant, limits)
    if problems:
        raise ImplausibleStateError("implausible measured state: " + "; ".join(problems))


def check_release_state(
    model: PrototypeModel,
    states: Mapping[str, float],
    variant: str = "4dof",
    limits: PlausibilityLimits | None = None,
) -> None:
    """Refuse a measured hinge state at the release that the model cannot start from.

    Args:
        states: contract hinge-state name -> value (rad or m), at the release instant.

    Raises:
        ImplausibleStateError: theta1 far from folded, or fold-4-3 offsets off the kinematics.
    """
    limits = limits or PlausibilityLimits()
    theta1 = float(states["fold_4_3/theta1"])
    problems = []
    if abs(theta1) < limits.min_release_fold_rad:
        problems.append(
            f"fold_4_3/theta1 at release = {np.degrees(theta1):.1f} deg is far from folded "
            f"(a deployment starts with |theta1| >= {np.degrees(limits.min_release_fold_rad):.0f} "
            "deg; wrong topic map or registration?)"
        )
    problems += _delta_problems(model, states, variant, limits)
    if problems:
        raise ImplausibleStateError("implausible state at release: " + "; ".join(problems))
