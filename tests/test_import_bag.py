"""An imported C3D is a bag like any recorded one: plain rosbags reads it, vicon_replay replays it.

Input: Vicon.c3d (the Vicon Nexus sample, SOURCES.md 2a), with a box description made from its
frame 1. Bags are written to the test's tmp_path.
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.convert import deserialize, stamp_to_ns, typestore
from rosbags.highlevel import AnyReader
from scipy.spatial.transform import Rotation
from vicon_replay.cli.import_mocap import main as import_main
from vicon_replay.importers import read_recording
from vicon_replay.importers.article import Panel, TestArticle, article_from_frame, save_article
from vicon_replay.importers.to_bag import PROVENANCE_FILE
from vicon_replay.rig import rig_from_dict

VICON = "mocap/pyomeca__ezc3d-testFiles/e40a8f8/Vicon.c3d"
START_S = 1_700_000_000
BOX_TOPIC = "/vicon/boite/box"


def _import(data: Path, tmp_path: Path, *extra: str, markers: list[str] | None = None) -> Path:
    recording = read_recording(data / VICON)
    box = markers or [label for label in recording.labels if label.startswith("boite:")]
    save_article(article_from_frame(recording, 1, {"box": box}), tmp_path / "box.yaml")
    bag = tmp_path / "vicon_bag"
    argv = [str(data / VICON), "-o", str(bag), "--article", str(tmp_path / "box.yaml")]
    assert import_main([*argv, "--start-time", str(START_S), *extra]) == 0
    return bag


def test_imported_c3d_reads_back_with_plain_rosbags(
    external_data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = _import(external_data_dir, tmp_path)
    printed = capsys.readouterr().out
    for line in ("markers:  51", "frames:   580", "at 100 Hz", "missing:  305 of 29580"):
        assert line in printed
    assert "panel box: 580 poses on /vicon/boite/box, refused none" in printed

    metadata = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert metadata["version"] == 9 and metadata["storage_identifier"] == "mcap"
    recording = read_recording(external_data_dir / VICON)
    expected_stamps = START_S * 10**9 + (recording.frames - 1) * 10_000_000

    with AnyReader([bag], default_typestore=typestore()) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        assert types == {
            contract.MARKERS.name: contract.MARKERS.msgtype,
            BOX_TOPIC: "geometry_msgs/msg/TransformStamped",
        }
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts == {contract.MARKERS.name: 580, BOX_TOPIC: 580}
        markers = [c for c in reader.connections if c.topic == contract.MARKERS.name]
        for row, (_, log_time, raw) in enumerate(reader.messages(connections=markers)):
            msg = reader.deserialize(raw, contract.MARKERS.msgtype)
            assert log_time == expected_stamps[row]
            seen = np.flatnonzero(recording.visible[row])
            assert [m.id for m in msg.markers] == list(seen)  # occluded markers left out
            for m in msg.markers:
                assert stamp_to_ns(m.header.stamp) == log_time
                assert m.header.frame_id == contract.WORLD_FRAME and m.type == 2
                assert f"{m.ns}:{m.text}" == recording.labels[m.id]  # labels kept
                p = m.pose.position
                assert [p.x, p.y, p.z] == list(recording.positions[row, m.id])  # metres
        poses = [c for c in reader.connections if c.topic == BOX_TOPIC]
        first = None
        for row, (_, log_time, raw) in enumerate(reader.messages(connections=poses)):
            msg = reader.deserialize(raw, "geometry_msgs/msg/TransformStamped")
            assert log_time == expected_stamps[row] == stamp_to_ns(msg.header.stamp)
            assert msg.child_frame_id == "vicon/boite/box"
            q = msg.transform.rotation
            assert np.linalg.norm([q.x, q.y, q.z, q.w]) == pytest.approx(1.0)
            first = first or msg
    reference = yaml.safe_load((tmp_path / "box.yaml").read_text())["created_from"]
    origin = reference["panel_frames_in_world"]["box"]["origin_m"]
    t = first.transform.translation
    np.testing.assert_allclose([t.x, t.y, t.z], origin, atol=1e-6)  # frame 1 is the reference

    provenance = yaml.safe_load((bag / PROVENANCE_FILE).read_text())
    assert provenance["source"]["sha256"] and provenance["markers"]["missing_samples"] == 305
    assert provenance["article"]["panels"]["box"]["published"] == 580


def test_frames_with_too_few_markers_get_no_pose(external_data_dir: Path, tmp_path: Path) -> None:
    """A 3-marker panel including boite:droite_int, which is missing in 10 frames."""
    three = ["boite:droite_int", "boite:avant_gauche", "boite:arriere_droit"]
    bag = _import(external_data_dir, tmp_path, "--markers", "boite:*", markers=three)
    recording = read_recording(external_data_dir / VICON)
    gaps = int(np.count_nonzero(~recording.visible[:, recording.index("boite:droite_int")]))
    assert gaps == 10
    with AnyReader([bag], default_typestore=typestore()) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts[BOX_TOPIC] == 580 - gaps
    refused = yaml.safe_load((bag / PROVENANCE_FILE).read_text())["article"]["panels"]["box"]
    assert refused["refused"]["too few markers"] == gaps


def test_command_refusals(
    external_data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rotation = external_data_dir / "mocap/pyomeca__ezc3d-testFiles/e40a8f8/C3DRotationExample.c3d"
    assert import_main([str(rotation), "-o", str(tmp_path / "rot")]) == 1
    error = capsys.readouterr().err
    assert "C3DRotationExample.c3d" in error and "no 3-D points" in error
    assert not (tmp_path / "rot").exists()

    truncated = external_data_dir / "mocap/pyomeca__pyomeca/3594512/tests/data/markers.trc"
    assert import_main([str(truncated), "-o", str(tmp_path / "t"), "--strict"]) == 1
    assert "refused (--strict): truncated" in capsys.readouterr().err
    assert import_main([str(truncated), "-o", str(tmp_path / "t"), "--start-time", "0"]) == 0
    assert "defect:   truncated: header declares NumFrames 652, the file holds 93 rows" in (
        capsys.readouterr().out
    )
    assert import_main([str(truncated), "-o", str(tmp_path / "t")]) == 1  # exists
    assert "exists; pass --force" in capsys.readouterr().err  # the one output policy


def test_ctrl_c_keeps_the_frames_written(
    external_data_dir: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A KeyboardInterrupt at the 100th message: exit 130, a readable bag of 99 frames."""
    original = ContractBagWriter.write
    calls = {"n": 0}

    def write(self: ContractBagWriter, sample: object, *args: object, **kwargs: object) -> None:
        calls["n"] += 1
        if calls["n"] == 100:
            raise KeyboardInterrupt
        original(self, sample, *args, **kwargs)

    monkeypatch.setattr(ContractBagWriter, "write", write)
    bag = tmp_path / "partial"
    argv = [str(external_data_dir / VICON), "-o", str(bag), "--markers", "boite:*"]
    assert import_main([*argv, "--start-time", "0"]) == 130
    assert "holds the frames written so far" in capsys.readouterr().err
    with AnyReader([bag], default_typestore=typestore()) as reader:
        assert [c.msgcount for c in reader.connections] == [99]


def test_ros_args_and_iso_start_time(external_data_dir: Path, tmp_path: Path) -> None:
    path = external_data_dir / "mocap/opensim-org__opensim-core/0435b08/OpenSim/Common/Test"
    argv = [str(path / "exampleFormat.trc"), "-o", str(tmp_path / "b"), "--ros-args", "-p"]
    assert import_main([*argv, "start_time:=2024-01-01T00:00:00Z", "-p", "subject:=lab"]) == 0
    with AnyReader([tmp_path / "b"], default_typestore=typestore()) as reader:
        stamps = [t for _, t, _ in reader.messages()]
        raw = next(iter(reader.messages()))[2]
        msg = reader.deserialize(raw, contract.MARKERS.msgtype)
    assert stamps[0] == 1_704_067_200 * 10**9 and np.diff(stamps).tolist() == [10_000_000] * 4
    assert {m.ns for m in msg.markers} == {"lab"}  # bare labels qualified with --subject


def test_marker_selection_and_gap_report(
    external_data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = [str(external_data_dir / VICON), "-o", str(tmp_path / "b"), "--markers", "boite:*"]
    assert import_main([*argv, "--start-time", "0"]) == 0
    printed = capsys.readouterr().out
    assert "markers:  8" in printed and "kept 8 of 51 markers (boite:*)" in printed
    recording = read_recording(external_data_dir / VICON).select(["boite:*"])
    runs = []  # longest gap per marker, counted independently with groupby
    for column in (~recording.visible).T:
        runs.append(max((len(list(g)) for k, g in itertools.groupby(column) if k), default=0))
    assert recording.longest_gap().tolist() == runs
    worst = recording.labels[int(np.argmax(runs))]
    assert f"longest: {worst} {max(runs)} frames" in printed
    with AnyReader([tmp_path / "b"], default_typestore=typestore()) as reader:
        arrays = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
    assert {m.ns for a in arrays for m in a.markers} == {"boite"}
    assert sum(len(a.markers) for a in arrays) == 8 * 580 - recording.missing_samples
    assert import_main([argv[0], "-o", str(tmp_path / "c"), "--markers", "nobody:*"]) == 1
    assert "no label matches nobody:*" in capsys.readouterr().err


def test_segment_poses_of_a_model_outputs_csv(
    external_data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Movement_trial.csv has no Trajectories but 19 segments: one pose topic per segment."""
    source = external_data_dir / "mocap/cadop__pyCGM/1750a62/SampleData/Test_Files"
    bag = tmp_path / "segments"
    assert (
        import_main([str(source / "Movement_trial.csv"), "-o", str(bag), "--start-time", "0"]) == 0
    )
    printed = capsys.readouterr().out
    assert "segments: 19 (Test:HED, Test:LCL, Test:LFE, Test:LFO ...): 6137 poses" in printed
    with AnyReader([bag], default_typestore=typestore()) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        types = {c.msgtype for c in reader.connections}
        pelvis = [c for c in reader.connections if c.topic == "/vicon/Test/PEL"]
        stamps, children = [], set()
        for _, log_time, raw in reader.messages(connections=pelvis):
            msg = reader.deserialize(raw, pelvis[0].msgtype)
            stamps.append(log_time)
            children.add(msg.child_frame_id)
    assert len(counts) == 19 and set(counts.values()) == {323}
    assert types == {"geometry_msgs/msg/TransformStamped"}
    assert children == {"vicon/Test/PEL"}
    assert stamps == [round(k / 120 * 1e9) for k in range(323)]  # 120 Hz from frame 695
    article = tmp_path / "a.yaml"
    save_article(TestArticle("Test", {"P": Panel("P", ("a", "b", "c"), np.eye(3))}), article)
    argv = [
        str(source / "Movement_trial.csv"),
        "-o",
        str(tmp_path / "x"),
        "--article",
        str(article),
    ]
    assert import_main(argv) == 1
    assert "needs markers" in capsys.readouterr().err


def test_up_axis_rotation(external_data_dir: Path, tmp_path: Path) -> None:
    """exampleFormat.trc states no axes: --z-up alone is refused, --up-axis +Y rotates Y onto Z."""
    source = external_data_dir / "mocap/opensim-org__opensim-core/0435b08/OpenSim/Common/Test"
    source = source / "exampleFormat.trc"
    assert import_main([str(source), "-o", str(tmp_path / "a"), "--z-up"]) == 1
    assert import_main([str(source), "-o", str(tmp_path / "b"), "--up-axis", "+Y"]) == 0
    recording = read_recording(source)
    with AnyReader([tmp_path / "b"], default_typestore=typestore()) as reader:
        raw = next(iter(reader.messages()))[2]
        marker = reader.deserialize(raw, contract.MARKERS.msgtype).markers[0]  # frame 1, marker2
    x, y, z = recording.positions[0, marker.id]
    p = marker.pose.position
    assert [p.x, p.y, p.z] == pytest.approx([x, -z, y])


def test_default_start_time_is_the_file_modification_time(
    external_data_dir: Path, tmp_path: Path
) -> None:
    source = external_data_dir / "mocap/opensim-org__opensim-core/0435b08/OpenSim/Common/Test"
    source = source / "dataWithEformat.trc"
    assert import_main([str(source), "-o", str(tmp_path / "b")]) == 0
    with AnyReader([tmp_path / "b"], default_typestore=typestore()) as reader:
        first = next(iter(reader.messages()))[1]
    assert first == source.stat().st_mtime_ns


def _write_trc(path: Path, labels: list[str], positions_mm: np.ndarray, rate_hz: float) -> None:
    """A tab-delimited TRC (PathFileType 4, mm); NaN samples written as blank cells."""
    frames, markers = positions_mm.shape[:2]
    lines = [
        f"PathFileType\t4\t(X/Y/Z)\t{path.name}",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
        "\tOrigNumFrames",
        f"{rate_hz}\t{rate_hz}\t{frames}\t{markers}\tmm\t{rate_hz}\t1\t{frames}",
        "Frame#\tTime\t" + "\t".join(f"{label}\t\t" for label in labels),
        "\t\t" + "\t".join(f"X{i}\tY{i}\tZ{i}" for i in range(1, markers + 1)),
        "",
    ]
    for row in range(frames):
        cells = ["" if np.isnan(v) else f"{v:.5f}" for v in positions_mm[row].reshape(-1)]
        lines.append(f"{row + 1}\t{row / rate_hz:.5f}\t" + "\t".join(cells))
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("description", ["--article", "--rig"])
def test_synthetic_trc_gives_the_true_panel_poses(tmp_path: Path, description: str) -> None:
    """SYNTHETIC (seed 21, made here): four panels P1..P4 with 4 markers each swing about
    their own axes; markers get 0.2 mm noise and are written to a TRC. The imported bag's
    /vicon/origami/P* poses match the truth to within the noise; P2 loses 2 markers for 3
    frames and gets no pose there. The marker positions come from a test-article description
    or from a rig description's marker panels (the same positions, in the panel frames)."""
    rng = np.random.default_rng(21)
    sigma_mm, frames, rate = 0.2, 50, 100.0
    panels = {}
    for k, panel in enumerate(contract.PANELS):
        corners = np.array(
            [[0.15, 0.1, 0.0], [-0.15, 0.1, 0.0], [-0.1, -0.1, 0.0], [0.12, -0.1, 0.0]]
        )
        panels[panel] = corners * (1.0 + 0.1 * k) + rng.normal(0.0, 0.005, (4, 3))
    truth: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {p: [] for p in contract.PANELS}
    labels = [f"origami:{p}_{m}" for p in contract.PANELS for m in range(1, 5)]
    positions = np.empty((frames, len(labels), 3))
    for row in range(frames):
        for k, panel in enumerate(contract.PANELS):
            angle = 0.8 * np.sin(2 * np.pi * row / frames + k)
            rotation = Rotation.from_rotvec([angle, 0.3 * k, 0.1]).as_matrix()
            origin = np.array([0.5 * k, 0.2, 1.0 + 0.01 * row])
            truth[panel].append((rotation, origin))
            positions[row, 4 * k : 4 * k + 4] = panels[panel] @ rotation.T + origin
    measured_mm = positions * 1e3 + rng.normal(0.0, sigma_mm, positions.shape)
    measured_mm[10:13, 4:6] = np.nan  # P2_1 and P2_2 occluded: 2 markers left
    measured_mm[20, 0] = np.nan  # P1_1 occluded: 3 markers left, still a pose
    trc = tmp_path / "synthetic_origami.trc"
    _write_trc(trc, labels, measured_mm, rate)
    article = TestArticle(
        "origami",
        {p: Panel(p, tuple(labels[4 * k : 4 * k + 4]), panels[p]) for k, p in enumerate(panels)},
    )
    save_article(article, tmp_path / "origami.yaml")
    rig_from_dict({"rig": "synthetic_markers", "panels": {
        p: {"type": "markers", "topic": contract.MARKERS.name,
            "markers": dict(zip(article.panels[p].labels, panels[p].tolist(), strict=True))}
        for p in panels}}).save(tmp_path / "rig.yaml")
    bag = tmp_path / "bag"
    described = tmp_path / ("origami.yaml" if description == "--article" else "rig.yaml")
    argv = [str(trc), "-o", str(bag), description, str(described)]
    assert import_main([*argv, "--start-time", "0"]) == 0

    with AnyReader([bag], default_typestore=typestore()) as reader:
        for panel in contract.PANELS:
            topic = contract.panel_pose_topic(panel).name
            connections = [c for c in reader.connections if c.topic == topic]
            assert len(connections) == 1, topic
            rows = []
            for _, log_time, raw in reader.messages(connections=connections):
                msg = reader.deserialize(raw, connections[0].msgtype)
                row = round(log_time / 1e7)  # 10 ms per frame from t = 0
                rows.append(row)
                rotation, origin = truth[panel][row]
                t, q = msg.transform.translation, msg.transform.rotation
                assert np.linalg.norm([t.x - origin[0], t.y - origin[1], t.z - origin[2]]) < 0.6e-3
                error = (
                    Rotation.from_quat([q.x, q.y, q.z, q.w]) * Rotation.from_matrix(rotation).inv()
                )
                assert error.magnitude() < 5e-3  # rad; 0.2 mm noise over a ~0.1 m lever arm
            expected = [r for r in range(frames) if not (panel == "P2" and 10 <= r < 13)]
            assert rows == expected, panel


@pytest.mark.ros
def test_imported_c3d_replays_through_vicon_replay(
    external_data_dir: Path, tmp_path: Path, ros_graph
) -> None:
    try:
        import vicon_replay.nodes.replay_node  # noqa: F401
    except ImportError as error:
        pytest.skip(f"vicon_replay node not importable yet: {error}")
    from geometry_msgs.msg import TransformStamped
    from visualization_msgs.msg import MarkerArray

    bag = _import(external_data_dir, tmp_path)
    node = ros_graph.node("import_replay_probe")
    received: dict[str, list[bytes]] = {"markers": [], "poses": []}
    qos = contract.MARKERS.qos.for_reader().to_rclpy()  # rides out stalls of a loaded machine
    # Raw CDR subscriptions: a Python callback must keep up with 2 x 400 messages/s.
    node.create_subscription(
        MarkerArray, contract.MARKERS.name, received["markers"].append, qos, raw=True
    )
    node.create_subscription(TransformStamped, BOX_TOPIC, received["poses"].append, qos, raw=True)
    replay = ros_graph.start(
        [
            sys.executable,
            "-m",
            "vicon_replay.nodes.replay_node",
            "--ros-args",
            "-p",
            f"bag:={bag}",
            "-p",
            "rate:=2.0",
            "-p",
            "start_paused:=true",
            "-p",
            "derive_hinge_states:=false",
            "-p",
            "subject:=boite",
        ],
        "replay",
    )
    ros_graph.resume_when_matched(timeout=60.0)  # both sides of both streams matched
    ros_graph.spin_until(lambda: min(map(len, received.values())) == 580, 60.0)
    recording = read_recording(external_data_dir / VICON)
    counts = {topic: len(messages) for topic, messages in received.items()}
    assert counts == {"markers": 580, "poses": 580}, ros_graph.log("replay")
    arrays = [deserialize(raw, contract.MARKERS.msgtype) for raw in received["markers"]]
    assert sum(len(a.markers) for a in arrays) == int(recording.visible.sum())  # 29580 - 305
    stamps = [stamp_to_ns(a.markers[0].header.stamp) for a in arrays]
    assert stamps == sorted(stamps) and stamps[0] == START_S * 10**9  # in order, bag stamps
    assert replay.wait(timeout=20.0) == 0, ros_graph.log("replay")
