"""``vicon_replay`` with ``rig:=`` on a recording from another rig, in its own process
(SYNTHETIC, tests/helpers/rig_trials.py).

The ``/tf``-only mirror-image build (per-panel subjects, centroid segment frames): the replay
registers from the bag's motion (the rig stores none), publishes the model panel frames on the
contract's topics and the release from them, within the Done-when tolerances of the truth. A
topic map that does not match, a recording that cannot be registered and a trial without
release each end with exit 1 and a one-line reason naming what was expected.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers.rig_trials import (
    INSTANT_TOLERANCE_S,
    THETA1_TOLERANCE_RAD,
    assert_segments_match,
    cut_trial,
    make_trial,
)
from origami_msgs_py import contract
from origami_sim.model.prototype import PANELS
from test_replay_node import Receiver, stamps, start_replay
from vicon_replay.rig import load_rig, rig_from_dict
from vicon_replay.rig_bag import register_rig

pytestmark = [pytest.mark.ros, pytest.mark.slow]


@pytest.fixture(scope="module")
def mirror_tf(tmp_path_factory: pytest.TempPathFactory):
    return make_trial("mirror_tf", tmp_path_factory.mktemp("mirror_tf"))


def _error_line(log: str) -> str:
    (line,) = [x for x in log.splitlines() if "vicon_replay: error:" in x]
    return line


def test_the_replay_reads_tf_through_the_rig_and_finds_the_release(
    ros_graph, mirror_tf, tmp_path: Path
) -> None:
    path, doc, rig = mirror_tf
    topics = {contract.RELEASE.name: contract.RELEASE,
              "/vicon/origami/P3": contract.topic_by_name("/vicon/origami/P3")}
    receiver = Receiver(ros_graph, topics)
    summary_file = tmp_path / "summary.json"
    replay = start_replay(ros_graph, path, rig=str(rig), rate=4.0, start_paused=True,
                          summary_file=str(summary_file))
    ros_graph.wait_until_matched(["vicon_replay"])
    assert receiver.call(ros_graph, "resume").success
    assert ros_graph.spin_until(lambda: replay.poll() is not None, timeout=120.0)
    assert replay.wait() == 0, ros_graph.log("replay")
    assert "registered from this bag's motion" in ros_graph.log("replay")
    summary = json.loads(summary_file.read_text())
    assert summary["rig"]["registration"] == "registered from this bag"
    assert summary["rig"]["read_through_rig"] == ["/tf"]
    assert_segments_match(summary["rig"]["segments"], doc)
    derived = doc["derived"]
    release_s = summary["release_stamp_ns"] * 1e-9
    assert release_s == pytest.approx(derived["release_stamp_ns"] * 1e-9, abs=INSTANT_TOLERANCE_S)
    theta1 = summary["release_state"]["fold_4_3/theta1"]
    assert abs(theta1 - derived["initial_state"]["fold_4_3/theta1"]) < THETA1_TOLERANCE_RAD
    for panel in PANELS:
        assert summary["topics"][f"/vicon/origami/{panel}"]["published"] > 100
    (released,) = stamps(receiver.received[contract.RELEASE.name], contract.RELEASE.msgtype)
    assert released == summary["release_stamp_ns"]
    assert len(receiver.received["/vicon/origami/P3"]) == summary["topics"][
        "/vicon/origami/P3"]["published"]


def test_a_topic_map_that_does_not_match_exits_1_naming_the_topics(
    ros_graph, mirror_tf, tmp_path: Path
) -> None:
    path, _, _ = mirror_tf
    wrong = rig_from_dict({"rig": "wrong", "panels": {
        p: {"type": "TransformStamped", "topic": f"/vicon/panel{p[1]}/panel{p[1]}"}
        for p in PANELS}})
    rig = wrong.save(tmp_path / "wrong.yaml")
    replay = start_replay(ros_graph, path, name="wrong", rig=str(rig))
    assert replay.wait(timeout=60.0) == 1
    line = _error_line(ros_graph.log("wrong"))
    assert "does not match rig 'wrong'" in line and "no /vicon/panel1/panel1" in line
    assert "found /tf (tf2_msgs/msg/TFMessage)" in line


def test_a_recording_that_cannot_be_registered_exits_1(
    ros_graph, mirror_tf, tmp_path: Path
) -> None:
    path, doc, rig = mirror_tf
    cut = cut_trial(path, tmp_path / "cut", doc["derived"]["release_stamp_ns"] + 150_000_000)
    replay = start_replay(ros_graph, cut, name="cut", rig=str(rig))
    assert replay.wait(timeout=60.0) == 1
    assert "cannot register from" in _error_line(ros_graph.log("cut"))


def test_a_trial_without_release_exits_1_naming_what_it_read(
    ros_graph, mirror_tf, tmp_path: Path
) -> None:
    path, doc, rig = mirror_tf
    registered, _ = register_rig(path, load_rig(rig), tool="test")
    stored = registered.save(tmp_path / "registered.yaml")
    cut = cut_trial(path, tmp_path / "clamped", doc["derived"]["release_stamp_ns"] - 100_000_000)
    replay = start_replay(ros_graph, cut, name="clamped", rig=str(stored), rate=4.0)
    assert replay.wait(timeout=60.0) == 1
    line = _error_line(ros_graph.log("clamped"))
    assert "no clamp release detected" in line and "/tf child frame 'panel1/panel1'" in line
