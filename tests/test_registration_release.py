"""The release detector from the first frames on, its refusal, and its error on the shipped trials.

Synthetic data: the kinematic deployment of ``test_release.py`` (seeded there), released early
in the recording; and the SYNTHETIC shipped bags (``bags/``, truth.yaml's release instant).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_msgs_py.bag import read_samples
from origami_msgs_py.samples import PanelPose
from origami_sim.measured.measurement import FrameAssembler
from origami_sim.measured.release import ReleaseDetector, relative_coordinates
from scipy.spatial.transform import Rotation
from test_release import RATE_HZ, T0_NS, frame

BAGS = Path(__file__).resolve().parents[1] / "bags"


def detect(release_s: float, seed: int) -> ReleaseDetector:
    rng = np.random.default_rng(seed)
    detector = ReleaseDetector()
    for k in range(int(1.5 * RATE_HZ)):
        t = k / RATE_HZ
        poses = frame(t, release_s, 100.0, rng, Rotation.from_rotvec([0.0, 0.0, 0.3 * t]))
        if detector.update(T0_NS + round(t * 1e9), relative_coordinates(poses, "P4")):
            break
    return detector


@pytest.mark.parametrize("release_s", [0.095, 0.123, 0.161])
def test_a_release_well_before_the_old_0_2_s_hold_is_dated_within_a_frame(release_s: float) -> None:
    detector = detect(release_s, seed=int(release_s * 1e3))
    assert detector.refusal is None and detector.release is not None
    error_ms = (detector.release.stamp_ns - T0_NS) / 1e6 - release_s * 1e3
    assert abs(error_ms) < 1e3 / RATE_HZ, error_ms


def test_a_release_within_the_first_frames_is_refused_naming_the_minimum() -> None:
    detector = detect(0.025, seed=7)
    assert detector.release is None
    assert detector.refusal is not None
    assert "needs at least 8 samples of the clamped rest" in detector.refusal
    assert "\n" not in detector.refusal


def _shipped() -> list[Path]:
    return sorted(p for p in BAGS.iterdir() if (p / "truth.yaml").is_file())


@pytest.mark.parametrize("bag", _shipped(), ids=lambda p: p.name)
def test_release_error_on_the_shipped_synthetic_trials_is_within_2_ms(bag: Path) -> None:
    truth = yaml.safe_load((bag / "truth.yaml").read_text())["derived"]["release_stamp_ns"]
    detector = ReleaseDetector()
    frames = FrameAssembler(["P1", "P2", "P3", "P4"])
    for _, _, sample in read_samples(bag):
        poses = frames.add(sample) if isinstance(sample, PanelPose) else None
        if poses is not None and detector.update(
            sample.stamp_ns, relative_coordinates(poses, "P4")
        ):
            break
    assert detector.release is not None, detector.refusal
    error_ms = (detector.release.stamp_ns - truth) / 1e6
    assert abs(error_ms) < 2.0, error_ms
