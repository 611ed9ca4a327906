"""Release detection on synthetic deployments whose release instant is known.

Synthetic data (seeded here): panels P1-P3 fold about hinge lines of the root panel P4; before
release the fold angles stay put, after it they grow as 0.5 * alpha * (t - t_r)^2 (released from
rest with a finite angular acceleration). Vicon-like noise: 0.2 mm on positions, 1 mrad on
orientations.
"""

from __future__ import annotations

import numpy as np
import pytest
from origami_msgs_py.samples import HingeStates, PanelPose, Pose
from origami_sim.measured.measurement import FrameAssembler, Measurement
from origami_sim.measured.release import ReleaseConfig, ReleaseDetector, relative_coordinates
from scipy.spatial.transform import Rotation

RATE_HZ = 100.0
T0_NS = 1_700_000_000_000_000_000
HINGES = {"P1": [1.0, 0.0, 0.0], "P2": [0.0, 1.0, 0.0], "P3": [0.7071, 0.7071, 0.0]}


def frame(
    t: float, release_s: float, alpha: float, rng: np.random.Generator, carry: Rotation
) -> dict[str, Pose]:
    """Panel poses in world at time t: P4 carried by ``carry``, folds opening after release."""
    dt = max(t - release_s, 0.0)
    angle = 0.5 * alpha * dt**2
    root_position = np.array([0.3, -0.2, 1.0]) + 0.05 * np.array([np.sin(t), 0.0, np.cos(t)])
    poses = {"P4": (root_position, carry)}
    for panel, axis in HINGES.items():
        local = Rotation.from_rotvec(np.array(axis) * (2.5 - angle))
        offset = np.cross([0.0, 0.0, 1.0], axis) * 0.15  # hinge line 15 cm from P4's origin
        position = root_position + carry.apply(offset + local.apply([0.1, 0.1, 0.0]))
        poses[panel] = (position, carry * local)
    noisy = {}
    for panel, (position, rotation) in poses.items():
        wobble = Rotation.from_rotvec(rng.normal(scale=1e-3, size=3))
        noisy[panel] = Pose(
            position + rng.normal(scale=2e-4, size=3), (rotation * wobble).as_quat()
        )
    return noisy


def run(release_s: float, alpha: float, seconds: float, seed: int, moving: bool = True):
    rng = np.random.default_rng(seed)
    detector = ReleaseDetector()
    for k in range(int(seconds * RATE_HZ)):
        t = k / RATE_HZ
        carry = Rotation.from_rotvec([0.0, 0.0, 0.3 * t if moving else 0.0])
        poses = frame(t, release_s, alpha, rng, carry)
        found = detector.update(T0_NS + round(t * 1e9), relative_coordinates(poses, "P4"))
        if found is not None:
            return found
    return None


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("alpha", [20.0, 200.0])
def test_release_instant_is_found_within_one_frame(seed: int, alpha: float) -> None:
    release_s = 0.8 + 0.013 * seed  # not on the sample grid
    found = run(release_s, alpha, 3.0, seed)
    assert found is not None
    error_ms = (found.stamp_ns - T0_NS) / 1e6 - release_s * 1e3
    assert abs(error_ms) < 1e3 / RATE_HZ, error_ms
    assert found.detected_ns > found.stamp_ns  # confirmed after the fact, causally


def test_rigidly_carried_clamped_structure_is_not_released() -> None:
    """The whole article swinging and turning in the capture volume is not a deployment."""
    assert run(release_s=1e9, alpha=50.0, seconds=6.0, seed=11, moving=True) is None


def test_noise_alone_never_triggers() -> None:
    rng = np.random.default_rng(3)
    detector = ReleaseDetector()
    for k in range(3000):
        assert detector.update(T0_NS + k * 10_000_000, rng.normal(scale=1e-3, size=18)) is None


def test_nan_samples_are_ignored() -> None:
    detector = ReleaseDetector(ReleaseConfig(reference_s=0.1))
    rng = np.random.default_rng(5)
    for k in range(200):
        sample = rng.normal(scale=1e-4, size=6)
        if k % 7 == 0:
            sample[2] = np.nan
        assert detector.update(T0_NS + k * 10_000_000, sample) is None
    assert detector.release is None


def test_relative_coordinates_are_invariant_to_a_common_rigid_motion() -> None:
    rng = np.random.default_rng(9)
    poses = {
        name: Pose(rng.normal(size=3), Rotation.random(random_state=i).as_quat())
        for i, name in enumerate(["P1", "P2", "P3", "P4"])
    }
    motion = Rotation.random(random_state=42)
    shift = np.array([1.0, -2.0, 0.5])
    moved = {
        name: Pose(
            motion.apply(p.translation) + shift,
            (motion * Rotation.from_quat(p.quaternion)).as_quat(),
        )
        for name, p in poses.items()
    }
    np.testing.assert_allclose(
        relative_coordinates(moved, "P4"), relative_coordinates(poses, "P4"), atol=1e-12
    )


def test_frames_are_complete_only_with_every_panel_at_one_stamp() -> None:
    frames = FrameAssembler(["P1", "P2", "P4"])
    pose = Pose(np.zeros(3), [0.0, 0.0, 0.0, 1.0])
    assert frames.add(PanelPose(1, "P1", pose)) is None
    assert frames.add(PanelPose(1, "P2", pose)) is None
    assert set(frames.add(PanelPose(1, "P4", pose)) or {}) == {"P1", "P2", "P4"}
    # frame 2 lacks P2 (an invalid pose was skipped): no frame, never a mix of stamps
    assert frames.add(PanelPose(2, "P1", pose)) is None
    assert frames.add(PanelPose(2, "P4", pose)) is None
    assert frames.add(PanelPose(3, "P1", pose)) is None


def test_release_state_is_the_hinge_state_nearest_the_instant() -> None:
    rng = np.random.default_rng(4)
    measurement = Measurement()
    release = None
    for k in range(300):
        t = k / RATE_HZ
        stamp = T0_NS + round(t * 1e9)
        measurement.remember(HingeStates(stamp, np.full(7, float(k))))
        carry = Rotation.identity()
        result = measurement.on_frame(stamp, frame(t, 1.0, 100.0, rng, carry))
        if result.release is not None:
            release = result
            break
    assert release is not None and release.release_state is not None
    index = round((release.release.stamp_ns - T0_NS) / 1e7)
    np.testing.assert_array_equal(release.release_state.position, np.full(7, float(index)))
    assert release.release_state.stamp_ns == release.release.stamp_ns
    assert Measurement().state_at(5).names == ()  # nothing measured: stamp only
