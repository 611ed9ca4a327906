"""Physically implausible measured states are refused with the numbers; plausible ones pass.

States come from the rigid Miura motion of the model (``test_registration_core.miura_motion``)
and from the truth of a shipped SYNTHETIC trial (``bags/cup_down_01/truth.yaml``).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_sim.model.prototype import PANELS, load_model
from test_registration_core import miura_motion
from vicon_replay.plausibility import (
    ImplausibleStateError,
    check_frame,
    check_release_state,
    expected_deltas,
    frame_problems,
)

TRUTH = Path(__file__).resolve().parents[1] / "bags" / "cup_down_01" / "truth.yaml"


def _frame(k: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    rotations, origins = miura_motion(math.radians(60.0))
    return {p: (rotations[k, i], origins[k, i]) for i, p in enumerate(PANELS)}


def test_the_model_kinematics_are_plausible_along_the_whole_motion() -> None:
    model = load_model()
    for k in (0, 60, 120, 199):
        assert frame_problems(model, _frame(k)) == []


def test_the_truth_release_state_of_a_shipped_trial_is_plausible() -> None:
    states = yaml.safe_load(TRUTH.read_text())["derived"]["initial_state"]
    model = load_model()
    check_release_state(model, states)
    np.testing.assert_allclose(
        expected_deltas(model, states["fold_4_3/theta1"], "4dof"),
        [states["fold_4_3/delta2"], states["fold_4_3/delta3"]],
        atol=1e-6,
    )


def test_panels_that_are_not_adjacent_are_refused_with_the_distance() -> None:
    frame = _frame(0)
    R, p = frame["P3"]
    frame["P3"] = (R, p + np.array([0.1, 0.05, 0.0]))
    with pytest.raises(ImplausibleStateError, match=r"panels P1 and P3 are not adjacent: their "
                       r"vertices are 111\.8 mm apart \(limit 5 mm\)") as info:
        check_frame(load_model(), frame)
    assert "\n" not in str(info.value)


def test_theta1_far_from_folded_at_release_is_refused() -> None:
    # The silent garbage of issue 13: theta1 at release -1 deg where the stack is folded.
    model = load_model()
    states = {"fold_4_3/theta1": math.radians(-1.0),
              "fold_4_3/delta2": float(expected_deltas(model, math.radians(-1.0), "4dof")[0]),
              "fold_4_3/delta3": float(expected_deltas(model, math.radians(-1.0), "4dof")[1])}
    with pytest.raises(ImplausibleStateError,
                       match=r"theta1 at release = -1\.0 deg is far from folded"):
        check_release_state(model, states)


def test_hinge_offsets_of_centimetres_are_refused() -> None:
    model = load_model()
    theta1 = math.radians(-179.0)
    d2, d3 = expected_deltas(model, theta1, "4dof")
    states = {"fold_4_3/theta1": theta1, "fold_4_3/delta2": float(d2),
              "fold_4_3/delta3": float(d3) - 0.03}
    with pytest.raises(ImplausibleStateError, match=r"delta3 = -42\.1 mm where the model's "
                       r"kinematics give -12\.1 mm at theta1 = -179\.0 deg"):
        check_release_state(model, states)
