"""One measured path and one bag reader: the same trial (as shipped, without ``metadata.yaml``,
split in two storage files) gives every entry point the same release instant, the same state
at release and the same message counts: the replay node (a process, its summary file), the
simulator node's start (:func:`measured_start`, what it calls on the release it receives), the
campaign's trial reader, and the demo's reading functions."""

from __future__ import annotations

import json
import math
import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.bagio import Bag
from origami_msgs_py.samples import HingeStates
from origami_sim.measured.measurement import STATE_TOLERANCE_NS, measured_start, state_at
from origami_sim.model.prototype import load_model
from origami_twin import demo
from origami_twin.trial import orientation_of, read_measured, release_sample

REPO = Path(__file__).resolve().parents[1]
SHIPPED = REPO / "bags" / "cup_down_01"


def without_metadata(tmp: Path) -> Path:
    """The trial as a recording killed before it was closed: storage only."""
    bag = tmp / "no_metadata"
    bag.mkdir()
    for storage in SHIPPED.glob("*.mcap"):
        shutil.copy(storage, bag / storage.name)
    return bag


def split(tmp: Path) -> Path:
    """The trial in two storage files at its middle, with one metadata.yaml listing both."""
    parts = [tmp / "part_0", tmp / "part_1"]
    with Bag(SHIPPED) as bag:
        start, end = bag.time_range or (0, 0)
        middle = (start + end) // 2
        written = []
        for part, (lo, hi) in zip(parts, ((None, middle), (middle, None)), strict=True):
            with ContractBagWriter(part) as writer:
                for message in bag.messages(None, lo, hi):
                    writer.write_raw(message.topic, bag.topics[message.topic].msgtype,
                                     message.stamp_ns, message.data)
            written.append(sum(writer.counts.values()))
        counts = {t: info.count for t, info in bag.topics.items()}
    target = tmp / "split"
    target.mkdir()
    files = []
    for k, part in enumerate(parts):
        for storage in part.glob("*.mcap"):
            name = f"split_{k}.mcap"
            storage.rename(target / name)
            files.append(name)
    document = yaml.safe_load((SHIPPED / "metadata.yaml").read_text())
    info = document["rosbag2_bagfile_information"]
    info["relative_file_paths"] = files
    info["files"] = [
        {"path": name, "starting_time": info["starting_time"], "duration": info["duration"],
         "message_count": count} for name, count in zip(files, written, strict=True)
    ]
    for entry in info["topics_with_message_count"]:
        entry["message_count"] = counts[entry["topic_metadata"]["name"]]
    (target / "metadata.yaml").write_text(yaml.safe_dump(document))
    return target


def replay_summary(ros_graph: Any, bag: Path, tmp: Path) -> dict[str, Any]:
    summary = tmp / f"{bag.name}_replay.json"
    process = ros_graph.start(
        [sys.executable, "-m", "vicon_replay.nodes.replay_node", "--ros-args", "-p", f"bag:={bag}",
         "-p", "rate:=10.0", "-p", f"summary_file:={summary}"], f"replay_{bag.name}")
    assert process.wait(timeout=300) == 0, ros_graph.log(f"replay_{bag.name}")
    return json.loads(summary.read_text())


@pytest.fixture(scope="module")
def model() -> Any:
    return load_model()


@pytest.mark.ros
@pytest.mark.skipif(not SHIPPED.is_dir(), reason=f"no shipped trial at {SHIPPED}")
@pytest.mark.parametrize("variant", ["shipped", "no_metadata", "split"])
def test_every_entry_point_sees_the_same_trial(ros_graph, tmp_path, model, variant) -> None:
    bag = {"shipped": lambda t: SHIPPED, "no_metadata": without_metadata, "split": split}[
        variant
    ](tmp_path)
    with Bag(bag) as opened:
        stored = {t: info.count for t, info in opened.topics.items() if info.count}
    with Bag(SHIPPED) as opened:
        assert stored == {t: info.count for t, info in opened.topics.items() if info.count}

    # The campaign's trial reader.
    measured = read_measured(bag, model, "4dof")
    read = {}
    for topic, _ in measured.samples:
        read[topic] = read.get(topic, 0) + 1
    derived = read.pop(contract.MEASURED_HINGE_STATES.name)
    assert read == stored
    reference = read_measured(SHIPPED, model, "4dof")
    assert measured.start.stamp_ns == reference.start.stamp_ns
    assert measured.start.states == reference.start.states
    assert orientation_of(bag) == ("cup_down" if variant != "no_metadata" else "unknown")

    # The replay node: the release it announced, the state then, what it published.
    summary = replay_summary(ros_graph, bag, tmp_path)
    assert summary["release_stamp_ns"] == measured.start.stamp_ns
    released = summary["release_state"]
    for name in contract.HINGE_STATES:
        assert math.isclose(released[name], measured.start.states[name], abs_tol=1e-12), name
    published = {t: c["published"] for t, c in summary["topics"].items()}
    skipped = {t: sum(c["skipped"].values()) for t, c in summary["topics"].items()}
    assert {t: published.get(t, 0) + skipped.get(t, 0) for t in stored} == stored
    assert published[contract.MEASURED_HINGE_STATES.name] == derived

    # The simulator node's start from that release (what it computes on /measured/release).
    hinges = [s for t, s in measured.samples if t == contract.MEASURED_HINGE_STATES.name]
    poses = [s for t, s in measured.samples  # what the replay publishes: valid poses only
             if t == contract.panel_pose_topic("P4").name and s.pose.is_valid]
    stateless = HingeStates(measured.start.stamp_ns, [], names=())  # a release without state
    for release in (release_sample(measured), stateless):
        start = measured_start(release, hinges, poses)
        assert start is not None and start.stamp_ns == measured.start.stamp_ns
        assert start.states == pytest.approx(measured.start.states, abs=1e-12)
        assert start.root_pose is measured.start.root_pose
    assert min(abs(p.stamp_ns - measured.start.stamp_ns) for p in poses) <= STATE_TOLERANCE_NS

    # The demo's reading functions.
    assert demo.recorded_topics(bag) == sorted(stored)
    with Bag(SHIPPED) as opened:
        first, last = opened.time_range or (0, 0)
    assert demo.bag_duration_s(bag) == round((last - first) * 1e-9, 3)
    summary_file = tmp_path / f"{bag.name}_replay.json"
    assert demo.replayed_counts(summary_file) == published


def test_the_demo_finds_its_default_bag_from_data(tmp_path: Path) -> None:
    with pytest.raises(demo.DemoError, match=r"no trial bag in .*looked for"):
        demo.default_bag(tmp_path)
    (tmp_path / "notes").mkdir()  # not a bag: passed over
    shutil.copytree(SHIPPED, tmp_path / "zz_folder")  # trial id cup_down_01 (custom_data)
    copy = without_metadata(tmp_path)  # no custom_data: its folder name is its trial id
    assert demo.trials_in(tmp_path) == [tmp_path / "zz_folder", copy]
    assert demo.default_bag(tmp_path) == tmp_path / "zz_folder"


def test_the_state_at_release_is_taken_within_the_documented_tolerance() -> None:
    history = [HingeStates(k * 10_000_000, np.full(7, float(k))) for k in range(10)]
    assert state_at(history, 42_000_000).position[0] == 4.0
    assert state_at(history, 42_000_000).stamp_ns == 42_000_000  # restamped at the release
    assert state_at(history, 90_000_000 + STATE_TOLERANCE_NS) is not None
    assert state_at(history, 90_000_000 + STATE_TOLERANCE_NS + 1) is None
    assert measured_start(HingeStates(500_000_000, [], names=()), history) is None  # waits
    bad = HingeStates(0, np.full(7, np.nan))
    with pytest.raises(ValueError, match="no value for"):
        measured_start(bad)
