"""Measured hinge states derived from panel poses through the simulator's hinge frames."""

from __future__ import annotations

import numpy as np
import pytest
from origami_msgs_py.contract import HINGE_STATES
from origami_msgs_py.samples import Pose
from origami_sim.measured.deriver import HingeDerivationUnavailableError, HingeStateDeriver
from scipy.spatial.transform import Rotation

IDENTITY = Pose(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))


@pytest.fixture(scope="module")
def deriver() -> HingeStateDeriver:
    return HingeStateDeriver.from_model_file()


def _moved(pose: Pose, rotation: Rotation, shift: np.ndarray) -> Pose:
    return Pose(
        rotation.apply(pose.translation) + shift,
        (rotation * Rotation.from_quat(pose.quaternion)).as_quat(),
    )


def test_deployed_sheet_has_zero_hinge_states(deriver: HingeStateDeriver) -> None:
    states = deriver.derive(7, {p: IDENTITY for p in ("P1", "P2", "P3", "P4")})
    assert states.names == HINGE_STATES and states.stamp_ns == 7
    np.testing.assert_allclose(states.position, 0.0, atol=1e-12)


def test_fold_angle_of_a_panel_turned_about_its_fold_axis(deriver: HingeStateDeriver) -> None:
    """Turning P1 by phi about the A0 axis a01 of fold 1-4 (through A0's origin) is a fold angle
    of exactly phi; a common rigid motion of the whole article changes no hinge state."""
    frame = deriver.model.hinge_frame("fold_1_4")
    phi = 0.7
    turn = Rotation.from_rotvec(frame.rot[:, 0] * phi)
    p1 = Pose(frame.origin - turn.apply(frame.origin), turn.as_quat())
    poses = {"P1": p1, "P2": IDENTITY, "P3": IDENTITY, "P4": IDENTITY}
    states = deriver.derive(0, poses)
    assert states.position[HINGE_STATES.index("fold_1_4/angle")] == pytest.approx(phi, abs=1e-12)
    carry = Rotation.from_rotvec([0.3, -1.1, 0.4])
    shift = np.array([2.0, -1.0, 0.5])
    moved = {name: _moved(p, carry, shift) for name, p in poses.items()}
    np.testing.assert_allclose(deriver.derive(0, moved).position, states.position, atol=1e-9)


def test_missing_model_file_is_a_clear_error(tmp_path) -> None:
    with pytest.raises(HingeDerivationUnavailableError, match=r"absent\.yaml"):
        HingeStateDeriver.from_model_file(str(tmp_path / "absent.yaml"))
