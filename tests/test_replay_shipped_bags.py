"""The bags shipped in ``bags/`` open consistently and replay every stored message."""

from __future__ import annotations

import json
import sys
from collections import Counter
from pathlib import Path

import pytest
from vicon_replay.bagio import Bag

BAGS = Path(__file__).resolve().parents[1] / "bags"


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
