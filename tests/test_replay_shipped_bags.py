"""The bags shipped in ``bags/`` open consistently and replay every stored message."""

from __future__ import annotations

import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_msgs_py.bagio import Bag
from origami_msgs_py.contract import HINGE_STATE_UNITS, HINGE_STATES
from origami_msgs_py.convert import deserialize, from_message
from origami_msgs_py.samples import PanelPose
from origami_sim.measured.deriver import HingeStateDeriver
from origami_sim.measured.measurement import FrameAssembler, Measurement

BAGS = Path(__file__).resolve().parents[1] / "bags"
POSE_TYPE = "geometry_msgs/msg/TransformStamped"
PANELS = ("P1", "P2", "P3", "P4")


def shipped() -> list[Path]:
    if not BAGS.is_dir():
        return []
    dirs = {p.parent for p in BAGS.rglob("metadata.yaml")}
    files = {p for p in BAGS.rglob("*.mcap") if p.parent not in dirs}
    return sorted(dirs | files)


SHIPPED = shipped()


@pytest.mark.skipif(not SHIPPED, reason=f"no bags shipped in {BAGS} yet")
@pytest.mark.parametrize("bag_path", SHIPPED, ids=lambda p: str(p.relative_to(BAGS)))
def test_shipped_bag_is_consistent_and_streams_every_message(bag_path: Path) -> None:
    with Bag(bag_path) as bag:
        assert bag.consistency.consistent or bag.metadata is None, bag.consistency.findings
        streamed = Counter(m.topic for m in bag.messages())
        assert dict(streamed) == {t: i.count for t, i in bag.topics.items() if i.count}
        assert sum(streamed.values()) > 0


def truth(bag_path: Path) -> dict | None:
    """The truth a synthetic trial was generated with (``truth.yaml``), if any."""
    path = bag_path / "truth.yaml"
    return yaml.safe_load(path.read_text()) if path.exists() else None


def truth_release_ns(bag_path: Path) -> int | None:
    known = truth(bag_path)
    return None if known is None else int(known["derived"]["release_stamp_ns"])


WITH_TRUTH = [p for p in SHIPPED if truth(p) is not None]


@pytest.fixture(scope="module")
def deriver() -> HingeStateDeriver:
    return HingeStateDeriver.from_model_file()


@pytest.mark.skipif(not WITH_TRUTH, reason=f"no synthetic trial with truth.yaml in {BAGS} yet")
@pytest.mark.parametrize("bag_path", WITH_TRUTH, ids=lambda p: str(p.relative_to(BAGS)))
def test_release_instant_and_state_match_the_truth(bag_path: Path, deriver) -> None:
    """Noisy, occluded, frame-dropping synthetic Vicon data of the simulator's own deployments:
    the release is found within one frame, and the hinge states measured then (derived from the
    panel poses with the model's hinge frames) are the truth's initial state within 2 mrad and
    0.5 mm."""
    known = truth(bag_path)
    frames, measurement = FrameAssembler(PANELS), Measurement(deriver)
    result = None
    with Bag(bag_path) as bag:
        assert {t: i.count for t, i in bag.topics.items()} == known["counts"]
        for message in bag.messages([f"/vicon/origami/{p}" for p in PANELS]):
            sample = from_message(deserialize(message.data, POSE_TYPE), POSE_TYPE)
            assert isinstance(sample, PanelPose)
            if not sample.pose.is_valid or (frame := frames.add(sample)) is None:
                continue
            if (result := measurement.on_frame(sample.stamp_ns, frame)).release is not None:
                break
    assert result is not None and result.release is not None
    assert abs(result.release.stamp_ns - truth_release_ns(bag_path)) < 10_000_000  # one frame
    state = result.release_state
    assert state is not None and state.names == HINGE_STATES
    for name, value in zip(state.names, state.position, strict=True):
        error = value - known["derived"]["initial_state"][name]
        if HINGE_STATE_UNITS[name] == "rad":
            assert abs((error + np.pi) % (2 * np.pi) - np.pi) < 2e-3, name
        else:
            assert abs(error) < 5e-4, name


@pytest.mark.ros
@pytest.mark.skipif(not SHIPPED, reason=f"no bags shipped in {BAGS} yet")
def test_default_shipped_bag_replays_in_full(ros_graph, tmp_path) -> None:
    """The first shipped bag through the node: every stored message handled, the release found."""
    bag_path = SHIPPED[0]
    summary = tmp_path / "summary.json"
    replay = ros_graph.start(
        [
            sys.executable,
            "-m",
            "vicon_replay.nodes.replay_node",
            "--ros-args",
            "-p",
            f"bag:={bag_path}",
            "-p",
            "rate:=5.0",
            "-p",
            f"summary_file:={summary}",
        ],
        "replay",
    )
    assert replay.wait(timeout=120.0) == 0, ros_graph.log("replay")
    report = json.loads(summary.read_text())
    assert report["short_reads"] == {}
    with Bag(bag_path) as bag:
        for topic, info in bag.topics.items():
            counts = report["topics"].get(topic, {"published": 0, "skipped": {}})
            assert counts["published"] + sum(counts["skipped"].values()) == info.count, topic
    if (truth := truth_release_ns(bag_path)) is not None:
        assert abs(report["release_stamp_ns"] - truth) < 10_000_000
