"""The rig description: loading with one-line reasons, topic maps, mapping recorded messages."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_msgs_py.convert import new_message, ns_to_stamp, typestore
from origami_sim.model.prototype import PANELS
from scipy.spatial.transform import Rotation
from vicon_replay.registration import Registration, SegmentTransform
from vicon_replay.rig import (
    EXAMPLE_RIG,
    NotRegisteredError,
    RigFileError,
    TopicMapError,
    load_rig,
    rig_from_dict,
)
from vicon_replay.rig_bag import contract_poses

STAMP = 1_600_000_000_123_456_789


def _registration(transforms: dict[str, SegmentTransform], mirrored: bool = False) -> Registration:
    zero = {f: 0.0 for f in ("fold_1_4", "fold_2_1", "fold_3_2")}
    return Registration(
        transforms=transforms, mirrored=mirrored, sector_angle_rad=math.radians(60.0),
        sector_angle_by_panel_rad={"P1": math.radians(60.0), "P2": math.radians(60.0)},
        model_sector_angle_rad=math.radians(60.0), axis_residual_rad=zero, axis_turned_rad=zero,
        axis_conditioning=zero, vertex_rms_m=0.0, vertex_max_m=0.0, vertex_condition=1.0,
        rest_scatter_rad=0.0, miura_residual_rad=0.0, frames=10, rest_frames=5,
        provenance={"bag": "test"},
    )


def _mixed_rig() -> dict:
    return {
        "rig": "mixed",
        "panels": {
            "P1": {"type": "TransformStamped", "topic": "/vicon/panel1/panel1"},
            "P2": {"type": "geometry_msgs/msg/PoseStamped", "topic": "/vrpn_mocap/panel2/pose"},
            "P3": {"type": "tf", "topic": "/tf", "child_frame": "panel3/panel3"},
            "P4": {"type": "tf", "child_frame": "panel4/panel4"},
        },
    }


def _point(v: np.ndarray):
    return new_message("geometry_msgs/msg/Point", x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _quat(q: np.ndarray):
    return new_message("geometry_msgs/msg/Quaternion", **dict(zip("xyzw", map(float, q), strict=True)))


def _transform(child: str, p: np.ndarray, q: np.ndarray):
    return new_message(
        "geometry_msgs/msg/TransformStamped",
        header=new_message("std_msgs/msg/Header", stamp=ns_to_stamp(STAMP), frame_id="world"),
        child_frame_id=child,
        transform=new_message(
            "geometry_msgs/msg/Transform",
            translation=new_message("geometry_msgs/msg/Vector3", x=float(p[0]), y=float(p[1]),
                                    z=float(p[2])),
            rotation=_quat(q),
        ),
    )


def test_the_example_rig_loads_and_documents_every_key() -> None:
    rig = load_rig(EXAMPLE_RIG)
    assert set(rig.panels) == set(PANELS)
    assert rig.panels["P1"].topic == "/vicon/panel1/panel1"
    assert rig.registration is None and rig.needs_registration
    text = EXAMPLE_RIG.read_text()
    for key in ("model:", "file:", "variant:", "sector_angle_deg:", "orientation:", "panels:",
                "child_frame", "markers", "reference_point_m", "registration:"):
        assert key in text
    assert rig.load_model().alpha == pytest.approx(math.radians(60.0))


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d.pop("panels"), r"panels: expected a mapping of \['P1', 'P2', 'P3', 'P4'\]"),
        (lambda d: d["panels"].pop("P3"), r"missing \['P3'\]"),
        (lambda d: d["panels"]["P1"].update(type="Odometry"), r"panels.P1.type: expected one of"),
        (lambda d: d["panels"]["P3"].pop("child_frame"), "a tf source needs the child frame id"),
        (lambda d: d["panels"]["P1"].update(topic="vicon/x"), "expected an absolute topic name"),
        (lambda d: d.update(orientation="sideways"), "orientation: expected one of"),
        (lambda d: d.update(model={"sector_angle_deg": 120}), r"expected \(0, 90\], got 120"),
        (lambda d: d.update(model={"file": "nowhere.yaml"}), "model.file: no model file at"),
        (lambda d: d["panels"]["P2"].update(type="tf", topic="/tf", child_frame="panel3/panel3"),
         "map the same /tf child frame"),
        (lambda d: d["panels"]["P1"].update(reference_point_m=[1, 2]), "expected 3 finite numbers"),
        (lambda d: d.update(registration={"layout": "model"}), "not a stored registration"),
    ],
)
def test_a_bad_rig_description_gives_a_one_line_reason(edit, message: str, tmp_path: Path) -> None:
    doc = _mixed_rig()
    edit(doc)
    path = tmp_path / "rig.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(RigFileError, match=message) as info:
        load_rig(path)
    assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_unreadable_files_give_a_one_line_reason(tmp_path: Path) -> None:
    with pytest.raises(RigFileError, match="cannot read rig description"):
        load_rig(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("panels: [\n")
    with pytest.raises(RigFileError, match="not valid YAML"):
        load_rig(bad)


def test_a_recording_without_the_mapped_topics_names_what_it_expected_and_found() -> None:
    rig = rig_from_dict(_mixed_rig())
    with pytest.raises(TopicMapError) as info:
        rig.check_topics({"/vicon/origami/P1": "geometry_msgs/msg/TransformStamped",
                          "/tf": "tf2_msgs/msg/TFMessage"})
    text = str(info.value)
    assert "no /vicon/panel1/panel1" in text and "no /vrpn_mocap/panel2/pose" in text
    assert "found /tf (tf2_msgs/msg/TFMessage), /vicon/origami/P1" in text
    with pytest.raises(TopicMapError, match="is geometry_msgs/msg/PoseStamped, expected"):
        rig.check_topics({"/vicon/panel1/panel1": "geometry_msgs/msg/PoseStamped",
                          "/vrpn_mocap/panel2/pose": "geometry_msgs/msg/PoseStamped",
                          "/tf": "tf2_msgs/msg/TFMessage"})
    with pytest.raises(TopicMapError, match=r"no child frame\(s\) \['panel4/panel4'\]"):
        rig.check_child_frames({"panel3/panel3", "world/other"})


def test_each_message_type_maps_to_the_model_panel_through_the_stored_transform() -> None:
    rng = np.random.default_rng(1)
    transforms = {
        p: SegmentTransform(Rotation.random(random_state=rng).as_matrix(), rng.normal(size=3) * 0.1)
        for p in PANELS
    }
    rig = rig_from_dict(_mixed_rig())
    with pytest.raises(NotRegisteredError, match="run vicon_register"):
        rig.map_pose("P1", np.eye(3), np.zeros(3))
    rig = rig.with_registration(_registration(transforms))
    segment = {p: (Rotation.random(random_state=rng), rng.normal(size=3)) for p in PANELS}

    def expected(panel: str) -> tuple[np.ndarray, np.ndarray]:
        R, p = segment[panel][0].as_matrix(), segment[panel][1]
        return R @ transforms[panel].rotation, p + R @ transforms[panel].translation

    r1, p1 = segment["P1"]
    msg = _transform("vicon/panel1/panel1", p1, r1.as_quat())
    ((panel, stamp, pose),) = rig.map_message("/vicon/panel1/panel1",
                                              "geometry_msgs/msg/TransformStamped", msg)
    R, p = expected("P1")
    assert panel == "P1" and stamp == STAMP
    np.testing.assert_allclose(pose.translation, p, atol=1e-12)
    np.testing.assert_allclose(Rotation.from_quat(pose.quaternion).as_matrix(), R, atol=1e-12)

    r2, p2 = segment["P2"]
    ps = new_message(
        "geometry_msgs/msg/PoseStamped",
        header=new_message("std_msgs/msg/Header", stamp=ns_to_stamp(STAMP), frame_id="world"),
        pose=new_message("geometry_msgs/msg/Pose", position=_point(p2), orientation=_quat(r2.as_quat())),
    )
    ((panel, _, pose),) = rig.map_message("/vrpn_mocap/panel2/pose", "geometry_msgs/msg/PoseStamped", ps)
    assert panel == "P2"
    np.testing.assert_allclose(pose.translation, expected("P2")[1], atol=1e-12)

    tf = new_message("tf2_msgs/msg/TFMessage", transforms=[
        _transform("panel4/panel4", segment["P4"][1], segment["P4"][0].as_quat()),
        _transform("unrelated/frame", np.zeros(3), np.array([0, 0, 0, 1.0])),
        _transform("/panel3/panel3", segment["P3"][1], segment["P3"][0].as_quat()),
    ])
    mapped = rig.map_message("/tf", "tf2_msgs/msg/TFMessage", tf)
    assert sorted(m[0] for m in mapped) == ["P3", "P4"]
    for panel, _, pose in mapped:
        np.testing.assert_allclose(pose.translation, expected(panel)[1], atol=1e-12)
    # A NaN quaternion (a lost track, as motion_capture_tracking sends it) is no pose.
    lost = _transform("vicon/panel1/panel1", p1, np.array([np.nan] * 4))
    assert rig.map_message("/vicon/panel1/panel1", "geometry_msgs/msg/TransformStamped", lost) == []
    assert rig.map_message("/elsewhere", "geometry_msgs/msg/TransformStamped", msg) == []


def test_labelled_markers_give_model_frame_poses_without_registration() -> None:
    positions = np.array([[0.1, 0.02, 0.01], [0.2, 0.1, 0.01], [0.12, 0.15, 0.01], [0.25, 0.05, 0.01]])
    doc = _mixed_rig()
    doc["panels"]["P1"] = {
        "type": "markers", "topic": "/vicon/markers",
        "markers": {f"rig:P1_{i}": v.tolist() for i, v in enumerate(positions, start=1)},
    }
    rig = rig_from_dict(doc)
    R = Rotation.from_euler("xyz", [0.3, -0.2, 1.0]).as_matrix()
    t = np.array([0.4, 0.1, 1.2])
    world = positions @ R.T + t
    markers = [
        new_message(
            "visualization_msgs/msg/Marker",
            header=new_message("std_msgs/msg/Header", stamp=ns_to_stamp(STAMP), frame_id="world"),
            ns="rig", text=f"P1_{i}", pose=new_message("geometry_msgs/msg/Pose", position=_point(w)),
        )
        for i, w in enumerate(world, start=1)
        if i != 2  # one target occluded: three still fix the pose
    ]
    array = new_message("visualization_msgs/msg/MarkerArray", markers=markers)
    ((panel, stamp, pose),) = rig.map_message("/vicon/markers", "visualization_msgs/msg/MarkerArray",
                                              array)
    assert panel == "P1" and stamp == STAMP
    np.testing.assert_allclose(pose.translation, t, atol=1e-9)
    np.testing.assert_allclose(Rotation.from_quat(pose.quaternion).as_matrix(), R, atol=1e-9)


def test_a_registered_rig_round_trips_through_its_file(tmp_path: Path) -> None:
    rng = np.random.default_rng(2)
    transforms = {
        p: SegmentTransform(Rotation.random(random_state=rng).as_matrix(), rng.normal(size=3) * 0.1)
        for p in PANELS
    }
    doc = _mixed_rig()
    doc["panels"]["P2"]["reference_point_m"] = [0.1, 0.0, 0.0]
    rig = rig_from_dict(doc).with_registration(_registration(transforms, mirrored=True))
    again = load_rig(rig.save(tmp_path / "rig.yaml"))
    assert again.registration is not None and again.registration.mirrored
    np.testing.assert_allclose(again.panels["P2"].reference_point_m, [0.1, 0.0, 0.0])
    for p in PANELS:
        np.testing.assert_allclose(again.registration.transforms[p].rotation,
                                   transforms[p].rotation, atol=1e-9)
    R, t = np.eye(3), np.array([1.0, 2.0, 3.0])
    a, b = rig.map_pose("P3", R, t), again.map_pose("P3", R, t)
    np.testing.assert_allclose(a.translation, b.translation, atol=1e-8)


def test_recorded_bytes_become_contract_samples_of_the_model_panels() -> None:
    rig = rig_from_dict(_mixed_rig()).with_registration(
        _registration({p: SegmentTransform(np.eye(3), np.array([0.0, 0.0, 0.1])) for p in PANELS})
    )
    tf = new_message("tf2_msgs/msg/TFMessage", transforms=[
        _transform("panel3/panel3", np.array([1.0, 2.0, 3.0]), np.array([0.0, 0.0, 0.0, 1.0])),
    ])
    data = bytes(typestore().serialize_cdr(tf, "tf2_msgs/msg/TFMessage"))
    (sample,) = contract_poses(rig, "/tf", "tf2_msgs/msg/TFMessage", data, subject="lab")
    assert (sample.panel, sample.subject, sample.stamp_ns) == ("P3", "lab", STAMP)
    np.testing.assert_allclose(sample.pose.translation, [1.0, 2.0, 3.1])
    assert contract_poses(rig, "/tf", "geometry_msgs/msg/TransformStamped", data) == []
