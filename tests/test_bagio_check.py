"""``vicon_bag_check``: the report and exit status users rely on before a replay."""

from __future__ import annotations

from pathlib import Path

import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.samples import PanelPose, Pose
from vicon_replay.cli.bag_check import EXIT_INCONSISTENT, EXIT_OK, EXIT_REFUSED, main


def _bag(path: Path) -> Path:
    with ContractBagWriter(path) as writer:
        for i in range(20):
            writer.write(PanelPose(1_000 + i, "P1", Pose([0, 0, 0], [0, 0, 0, 1])))
    return path


def test_consistent_bag(tmp_path: Path, capsys) -> None:
    assert main([str(_bag(tmp_path / "bag")), "--deep"]) == EXIT_OK
    out = capsys.readouterr().out
    assert contract.panel_pose_topic("P1").name in out and "stored      20" in out
    assert "read      20" in out and "consistent" in out


def test_inconsistent_bag_names_the_disagreement(tmp_path: Path, capsys) -> None:
    bag = _bag(tmp_path / "bag")
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())
    entry = meta["rosbag2_bagfile_information"]["topics_with_message_count"][0]
    entry["topic_metadata"]["type"] = "geometry_msgs/msg/PoseStamped"
    (bag / "metadata.yaml").write_text(yaml.safe_dump(meta))
    assert main([str(bag)]) == EXIT_INCONSISTENT
    out = capsys.readouterr().out
    assert "message type" in out and "plain rosbags yields 0 messages" in out
    assert main([str(bag), "--strict"]) == EXIT_REFUSED


def test_unreadable_bag_and_missing_topic_are_refused(tmp_path: Path, capsys) -> None:
    assert main([str(tmp_path / "absent")]) == EXIT_REFUSED
    assert "no such bag" in capsys.readouterr().out
    assert main([str(_bag(tmp_path / "bag")), "--topics", "/vicon/markers"]) == EXIT_REFUSED
    assert "/vicon/markers" in capsys.readouterr().out
