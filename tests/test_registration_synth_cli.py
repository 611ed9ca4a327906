"""origami_synth's rig variants: options refused with one line before simulating; the truth
file's segment transforms are the answer (checked on a cheap kinematic motion, SYNTHETIC)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_msgs_py.bagio import Bag
from origami_sim.cli.synth import main
from origami_sim.model.prototype import PANELS
from origami_sim.synthetic.generator import generate_trial
from origami_sim.synthetic.rigs import RigVariant
from origami_sim.synthetic.trials import sample_trial
from scipy.spatial.transform import Rotation
from vicon_replay.registration import SegmentTransform, apply
from vicon_replay.rig import rig_from_dict
from vicon_replay.rig_bag import read_segment_tracks


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--sector-angle", "120"], r"sector angle must be in \(0, 90\] deg, got 120"),
        (["--deployment-duration", "-1"], "--deployment-duration must be > 0"),
    ],
)
def test_bad_rig_options_exit_2_with_the_reason(
    extra: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["--out", str(tmp_path), "--trial", "cup_up_01", *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("origami_synth: error:")
    assert re.search(message, err)
    assert not any(tmp_path.iterdir())


def test_the_variant_names_topics_and_frames_as_the_drivers_do() -> None:
    tracker = RigVariant(subjects="per_panel")
    assert tracker.topic("P3") == "/vicon/panel3/panel3"
    assert RigVariant(subjects="per_panel", message="tf").topic("P3") == "/tf"
    assert RigVariant(subjects="per_panel", message="tf").child_frame("P3") == "panel3/panel3"
    assert RigVariant(message="pose").topic("P2") == "/vrpn_mocap/origami_P2/pose"
    assert RigVariant(subjects="per_panel", message="pose").topic("P2") == "/vrpn_mocap/panel2/pose"
    assert RigVariant().is_default and not tracker.is_default
    with pytest.raises(ValueError, match="message must be one of"):
        RigVariant(message="odometry")


@pytest.mark.parametrize("message", ["transform", "tf", "pose"])
def test_the_true_segment_transforms_carry_the_recorded_segments_onto_the_model_frames(
    message: str, tmp_path: Path
) -> None:
    # The cheap kinematic test motion of test_synthetic_pipeline stands in for the truth model.
    from test_synthetic_pipeline import SwingModel

    variant = RigVariant(subjects="per_panel", segment_frames="centroid", mirror=True,
                         message=message)
    truth = sample_trial("cup_up", 1, 4242)
    path = generate_trial(truth, tmp_path, model=SwingModel(), variant=variant)
    doc = yaml.safe_load((path / "truth.yaml").read_text())
    rig = rig_from_dict({"panels": {
        p: {"type": {"transform": "TransformStamped", "tf": "tf", "pose": "PoseStamped"}[message],
            "topic": doc["rig_variant"]["topics"][p], "child_frame": doc["rig_variant"]["child_frames"][p]}
        for p in PANELS}})
    with Bag(path) as bag:
        assert set(bag.topics) - {"/vicon/markers"} == set(rig.topics())
    tracks = read_segment_tracks(path, rig)
    times = np.arange(truth.n_frames) / truth.frame_rate_hz
    motion = SwingModel().motion(truth, times)
    start = truth.start_stamp_ns
    for i, panel in enumerate(PANELS):
        true = doc["rig_variant"]["segment_transforms"][panel]
        X = SegmentTransform(Rotation.from_quat(true["quaternion_xyzw"]).as_matrix(),
                             np.array(true["translation_m"]))
        track = tracks[panel]
        frame = np.rint((track.stamps_ns - start) / 1e7).astype(int)
        R, p = apply(X, True, track.rotations, track.translations)
        # Per-frame fit noise only (0.05 mm targets, some occluded, the vertex ~0.2 m away).
        gap = np.linalg.norm(p - motion.translations[frame, i], axis=1)
        assert np.median(gap) < 0.2e-3 and np.max(gap) < 2e-3
        angle = Rotation.from_matrix(np.einsum("nji,njk->nik", R, motion.rotations[frame, i]))
        assert np.max(angle.magnitude()) < np.radians(0.3)
