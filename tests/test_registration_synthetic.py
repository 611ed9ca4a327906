"""Registration end to end on recordings of other rigs, made by origami_synth with known answers.

Each variant is one SYNTHETIC trial (campaign seed 20200211, cup_down_01, shortened to 1.2 s
after the release to keep the run time modest) recorded with the shipped recording artefacts
(marker noise, occlusions, dropped frames, transport latency) but as another lab would:

- ``tracker``: one subject per panel (``/vicon/panel1/panel1``), segment frames at the markers'
  centroid with world-aligned axes at the first frame, ``TransformStamped``;
- ``mirror_tf``: the mirror-image build, per-panel subjects, centroid frames, ``/tf`` only;
- ``sector_pose``: a 55 deg sector angle (the model file says 60), ``PoseStamped`` (vrpn_mocap).

For each: the registration finds the true segment transforms (truth.yaml) within 0.5 mm and
0.2 deg; the mapped poses give fold 4-3 theta1 at release within 0.3 deg of truth; the release
instant and the measured deployment time are within 2 ms of truth; the conversion to the
contract's layout and ``vicon_register`` work; and the failures end with a one-line reason.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers.rig_trials import KIND, VARIANTS  # the recording variants, one definition
from origami_msgs_py.bag import ContractBagWriter, read_samples
from origami_msgs_py.bagio import Bag
from origami_msgs_py.samples import PanelPose
from origami_sim.compare.crossings import first_band_entry
from origami_sim.measured.release import ReleaseDetector, relative_coordinates
from origami_sim.model.hinge_states import hinge_states_from_panel_poses
from origami_sim.model.prototype import PANELS
from origami_sim.synthetic.generator import generate_trial
from origami_sim.synthetic.trials import CampaignDesign, sample_trial
from scipy.spatial.transform import Rotation
from vicon_replay.cli.register import main as register_main
from vicon_replay.registration import RegistrationError, register_segments
from vicon_replay.rig import Rig, TopicMapError, load_rig, rig_from_dict
from vicon_replay.rig_bag import convert_to_contract, read_segment_tracks

pytestmark = pytest.mark.slow  # three truth simulations of 1.7 s each


@pytest.fixture(scope="module", params=list(VARIANTS))
def trial(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    variant = VARIANTS[request.param]
    design = replace(CampaignDesign(), deployment_duration_s=1.2)
    truth = sample_trial("cup_down", 1, 20200211, design)
    out = tmp_path_factory.mktemp(request.param)
    path = generate_trial(truth, out, variant=variant)
    doc = yaml.safe_load((path / "truth.yaml").read_text())
    rig_doc = {
        "rig": request.param,
        "model": {"sector_angle_deg": variant.sector_angle_deg},
        "panels": {
            p: {"type": KIND[variant.message], "topic": doc["rig_variant"]["topics"][p],
                **({"child_frame": doc["rig_variant"]["child_frames"][p]}
                   if variant.message == "tf" else {})}
            for p in PANELS
        },
    }
    rig_path = out / "rig.yaml"
    rig_path.write_text(yaml.safe_dump(rig_doc))
    return path, doc, load_rig(rig_path)


@pytest.fixture(scope="module")
def registered(trial):
    path, _doc, rig = trial
    tracks = read_segment_tracks(path, rig)
    registration = register_segments(tracks, rig.load_model())
    return tracks, rig.with_registration(registration)


def test_the_segment_transforms_are_found_within_half_a_mm_and_a_fifth_of_a_degree(
    trial, registered
) -> None:
    _, doc, _ = trial
    _, rig = registered
    reg = rig.registration
    assert reg is not None
    assert reg.mirrored is doc["rig_variant"]["mirror"]
    for panel in PANELS:
        true = doc["rig_variant"]["segment_transforms"][panel]
        got = reg.transforms[panel]
        dt = np.linalg.norm(got.translation - np.array(true["translation_m"]))
        dr = (Rotation.from_quat(true["quaternion_xyzw"]).inv()
              * Rotation.from_matrix(got.rotation)).magnitude()
        assert dt < 0.5e-3 and dr < math.radians(0.2), (panel, dt * 1e3, math.degrees(dr))
    alpha = doc["rig_variant"]["sector_angle_deg"] or 60.0
    assert math.degrees(reg.sector_angle_rad) == pytest.approx(alpha, abs=0.1)


def _mapped_frames(tracks, rig: Rig):
    common = tracks["P1"].stamps_ns
    for p in PANELS[1:]:
        common = np.intersect1d(common, tracks[p].stamps_ns)
    frames = []
    for stamp in common:
        poses = {}
        for p in PANELS:
            k = int(np.searchsorted(tracks[p].stamps_ns, stamp))
            poses[p] = rig.map_pose(p, tracks[p].rotations[k], tracks[p].translations[k])
        frames.append((int(stamp), poses))
    return frames


def test_theta1_at_release_the_release_and_the_deployment_time_match_the_truth(
    trial, registered
) -> None:
    _, doc, _ = trial
    tracks, rig = registered
    model = rig.load_model()
    detector = ReleaseDetector()
    stamps, theta1 = [], []
    for stamp, poses in _mapped_frames(tracks, rig):
        if detector.release is None:
            detector.update(stamp, relative_coordinates(poses, "P4"))
        frames = {p: (Rotation.from_quat(x.quaternion).as_matrix(), x.translation)
                  for p, x in poses.items()}
        stamps.append(stamp)
        theta1.append(hinge_states_from_panel_poses(model, frames)["fold_4_3/theta1"])
    derived = doc["derived"]
    assert detector.release is not None, detector.refusal
    release_error_ms = (detector.release.stamp_ns - derived["release_stamp_ns"]) / 1e6
    assert abs(release_error_ms) < 2.0
    t = (np.array(stamps) - stamps[0]) * 1e-9
    theta1 = np.array(theta1)
    at_release = theta1[int(np.argmin(np.abs(np.array(stamps) - detector.release.stamp_ns)))]
    truth_theta1 = derived["initial_state"]["fold_4_3/theta1"]
    assert math.degrees(abs(at_release - truth_theta1)) < 0.3
    release_s = (detector.release.stamp_ns - stamps[0]) * 1e-9
    entry = first_band_entry(t, theta1, 0.0, derived["deployment_threshold_rad"], start=release_s)
    assert entry is not None
    measured = entry.time - release_s
    assert abs(measured - derived["deployment_time_interpolated_s"]) < 2e-3


def test_the_converted_bag_carries_the_model_panel_frames_on_the_contract_topics(
    trial, registered, tmp_path: Path
) -> None:
    path, _, _ = trial
    tracks, rig = registered
    counts = convert_to_contract(path, rig, tmp_path / "contract")
    assert set(counts) == {f"/vicon/origami/{p}" for p in PANELS}
    poses = {p: {} for p in PANELS}
    for topic, _, sample in read_samples(tmp_path / "contract"):
        assert isinstance(sample, PanelPose)
        poses[topic.rsplit("/", 1)[-1]][sample.stamp_ns] = sample.pose
    for p in PANELS:
        assert len(poses[p]) == tracks[p].stamps_ns.size
        k = tracks[p].stamps_ns.size // 2
        expected = rig.map_pose(p, tracks[p].rotations[k], tracks[p].translations[k])
        np.testing.assert_allclose(poses[p][int(tracks[p].stamps_ns[k])].translation,
                                   expected.translation, atol=1e-9)
    with pytest.raises(FileExistsError, match="choose a new directory"):
        convert_to_contract(path, rig, tmp_path / "contract")


def test_vicon_register_stores_the_registration_and_converts(trial, tmp_path: Path, capsys) -> None:
    path, doc, rig = trial
    out = tmp_path / "registered.yaml"
    args = [str(path), "--rig", str(rig.source), "--out", str(out),
            "--write-bag", str(tmp_path / "bag")]
    if doc["rig_variant"]["sector_angle_deg"] is not None:
        # The rig file without the override: the model's 60 deg against a 55 deg build.
        nominal = tmp_path / "nominal.yaml"
        replace(rig, sector_angle_deg=None).save(nominal)
        assert register_main([str(path), "--rig", str(nominal), "--out", str(out)]) == 4
        err = capsys.readouterr().err
        assert "sector angle measured 55.0" in err and "--adopt-sector-angle" in err
        assert not out.exists()
        assert register_main([str(path), "--rig", str(nominal), "--out", str(out),
                              "--adopt-sector-angle"]) == 0
        assert load_rig(out).sector_angle_deg == pytest.approx(55.0, abs=0.1)
        out.unlink()
    assert register_main(args) == 0, capsys.readouterr().err
    printed = capsys.readouterr().out
    assert "vertex: rms" in printed and "registration stored in" in printed
    stored = load_rig(out)
    assert stored.registration is not None
    assert stored.registration.provenance["bag"] == str(path.resolve())
    with Bag(tmp_path / "bag") as bag:
        assert sorted(bag.topics) == [f"/vicon/origami/{p}" for p in PANELS]
    again = tmp_path / "again"
    assert register_main([str(path), "--rig", str(out), "--use-stored", "--write-bag",
                          str(again)]) == 0


def test_a_topic_map_that_does_not_match_names_what_it_expected(trial, tmp_path: Path,
                                                                capsys) -> None:
    path, _, _rig = trial
    wrong = rig_from_dict({"rig": "wrong", "panels": {
        p: {"type": "TransformStamped", "topic": f"/vicon/origami/{p}"} for p in PANELS}})
    with pytest.raises(TopicMapError, match=r"no /vicon/origami/P1.*expected .*; found "):
        read_segment_tracks(path, wrong)
    rig_file = tmp_path / "wrong.yaml"
    wrong.save(rig_file)
    assert register_main([str(path), "--rig", str(rig_file)]) == 2
    err = capsys.readouterr().err.strip()
    assert "does not match rig 'wrong'" in err and "\n" not in err


def test_a_trial_cut_before_it_deployed_cannot_be_registered(trial, tmp_path: Path,
                                                             capsys) -> None:
    path, doc, rig = trial
    stop = doc["derived"]["release_stamp_ns"] + 150_000_000  # 150 ms after the release
    cut = tmp_path / "cut"
    with Bag(path) as bag, ContractBagWriter(cut) as writer:
        for message in bag.messages(stop_ns=stop):
            writer.write_raw(message.topic, bag.topics[message.topic].msgtype, message.stamp_ns,
                             message.data)
    tracks = read_segment_tracks(cut, rig)
    with pytest.raises(RegistrationError, match=r"never deployed|turned through only"):
        register_segments(tracks, rig.load_model())
    assert register_main([str(cut), "--rig", str(rig.source),
                          "--out", str(tmp_path / "r.yaml")]) == 3
    err = capsys.readouterr().err.strip()
    assert err.startswith("vicon_register: error: cannot register:") and "\n" not in err
