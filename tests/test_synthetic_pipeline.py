"""The synthetic-trial pipeline (sampling -> recording -> bag + label + truth) on a cheap motion.

A kinematic test motion stands in for the truth model here so the pipeline's own properties
(determinism, labelling, contract-conform content) are tested in well under a second; the
shipped bags and the real truth model are tested in ``test_synthetic_bags.py``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import read_samples
from origami_msgs_py.samples import MarkerFrame, PanelPose
from origami_sim.synthetic import trial_files
from origami_sim.synthetic.generator import generate_trial, write_readme
from origami_sim.synthetic.trials import CampaignDesign, TrialTruth, sample_trial
from origami_sim.synthetic.truth import TruthMotion
from rosbags.highlevel import AnyReader
from scipy.spatial.transform import Rotation

TRAPEZOID = np.array([[0.0, 0.0, 0.0], [0.29, 0.0, 0.0], [0.25, 0.2, 0.0], [0.04, 0.2, 0.0]])


class SwingModel:
    """Each panel swings about its own x axis from the initial fold to 0 (test motion only)."""

    panel_thickness_m = 3.2e-3

    def panel_outlines(self) -> dict[str, np.ndarray]:
        return {p: TRAPEZOID for p in contract.PANELS}

    def motion(self, truth: TrialTruth, times_s: np.ndarray) -> TruthMotion:
        tau = np.clip((times_s - truth.release_time_s) / 0.8, 0.0, 1.0)
        fold = truth.initial_fold_rad * (1.0 - tau) ** 2
        rot = Rotation.from_euler("x", fold[:, None]).as_matrix()
        rotations = np.repeat(rot[:, None], 4, axis=1)
        translations = np.zeros((times_s.size, 4, 3)) + np.array(truth.rig_position_m)
        translations[:, :, 0] += 0.3 * np.arange(4)
        return TruthMotion(rotations, translations, fold, {"fold_4_3/theta1": -fold[0]})

    def describe(self, truth: TrialTruth) -> dict[str, Any]:
        return {"name": "swing", "description": "test motion", "settings": {"kind": "test"}}


def _decoded(path: Path) -> list[tuple[str, int, Any]]:
    out = []
    for topic, log_time, sample in read_samples(path):
        if isinstance(sample, PanelPose):
            values = (sample.stamp_ns, *sample.pose.translation, *sample.pose.quaternion)
        else:
            assert isinstance(sample, MarkerFrame)
            values = (sample.stamp_ns, sample.labels, sample.positions.tobytes())
        out.append((topic, log_time, values))
    return out


@pytest.fixture(scope="module")
def trial(tmp_path_factory: pytest.TempPathFactory) -> tuple[TrialTruth, Path]:
    truth = sample_trial("cup_up", 2, 4242)
    return truth, generate_trial(truth, tmp_path_factory.mktemp("a"), model=SwingModel())


def test_same_seed_gives_identical_decoded_bag_contents(
    trial: tuple[TrialTruth, Path], tmp_path: Path
) -> None:
    _, path = trial
    again = generate_trial(sample_trial("cup_up", 2, 4242), tmp_path, model=SwingModel())
    assert _decoded(path) == _decoded(again)
    assert (path / "truth.yaml").read_text() == (again / "truth.yaml").read_text()
    other = generate_trial(sample_trial("cup_up", 2, 4243), tmp_path / "b", model=SwingModel())
    assert _decoded(other) != _decoded(path)


def test_bag_holds_exactly_the_measured_contract_topics(trial: tuple[TrialTruth, Path]) -> None:
    truth, path = trial
    with AnyReader([path]) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        assert reader.message_count == sum(trial_files.read_truth(path)["counts"].values())
    assert topics == {s.name: s.msgtype for s in contract.measured_topics()}
    stamps = sorted({s for _, _, (s, *_) in _decoded(path)})
    period = np.diff(stamps)
    assert np.all(period % 10_000_000 == 0) and period.min() == 10_000_000
    plan = trial_files.read_truth(path)["recording"]["plan"]
    assert len(stamps) == truth.n_frames - len(plan["dropped_frames"])
    assert stamps[0] == truth.start_stamp_ns


def test_occluded_markers_are_left_out_never_zero(trial: tuple[TrialTruth, Path]) -> None:
    truth, path = trial
    recording = trial_files.read_truth(path)["recording"]
    occlusions = recording["plan"]["occlusions"]
    frames = [s for _, _, s in read_samples(path, [contract.MARKERS.name])]
    assert occlusions
    for frame in frames:
        k = (frame.stamp_ns - truth.start_stamp_ns) // 10_000_000
        hidden = {label for label, first, last in occlusions if first <= k <= last}
        assert frame.labels == tuple(x for x in recording["marker_labels"] if x not in hidden)
        assert np.all(np.linalg.norm(frame.positions, axis=1) > 0.5)


def test_truth_is_recoverable_from_the_bag_label_and_the_truth_file(
    trial: tuple[TrialTruth, Path],
) -> None:
    truth, path = trial
    label = trial_files.read_label(path)
    assert label["synthetic"] == "true" and "SYNTHETIC" in label["synthetic_notice"]
    assert int(label["trial_seed"]) == truth.trial_seed
    from_label = TrialTruth.from_dict(json.loads(label["truth_json"])["parameters"])
    from_file = TrialTruth.from_dict(trial_files.read_truth(path)["parameters"])
    assert from_label == from_file == truth
    meta = yaml.safe_load((path / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["version"] == 9


def test_readme_states_synthetic_seed_command_and_truth(
    trial: tuple[TrialTruth, Path],
) -> None:
    truth, path = trial
    text = write_readme(path.parent, seed=4242, trials_per_orientation=1).read_text()
    assert "SYNTHETIC" in text and "origami_synth --full --out" in text
    assert f"`{truth.trial_seed}`" in text and f"{np.degrees(truth.initial_fold_rad):.2f}" in text
    for name in CampaignDesign().doc:
        assert f"`{name}`" in text


def test_existing_trials_are_not_overwritten_silently(
    trial: tuple[TrialTruth, Path], tmp_path: Path
) -> None:
    truth, path = trial
    with pytest.raises(FileExistsError, match="--force"):
        generate_trial(truth, path.parent, model=SwingModel())
    foreign = tmp_path / truth.trial_id
    foreign.mkdir()
    with pytest.raises(FileExistsError, match="not a synthetic trial"):
        generate_trial(truth, tmp_path, model=SwingModel(), overwrite=True)


def test_cli_refuses_bad_requests_with_a_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from origami_sim.cli.synth import main

    assert main(["--out", str(tmp_path), "--trial", "cup_up"]) == 2
    assert "cup_up_02" in capsys.readouterr().err  # names the expected form
    (tmp_path / "cup_up_01").mkdir()
    (tmp_path / "cup_up_01" / trial_files.TRUTH_FILE).write_text("parameters: {}\n")
    assert main(["--out", str(tmp_path), "--trial", "cup_up_01"]) == 2
    assert "--force" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--out", str(tmp_path), "--full", "--trials", "2"])
