"""The node on every third-party bag: it replays what the storage holds, or refuses naming why.

For each bag the node runs in its own process at a high rate (timing is not the point here) and
writes its summary file; per topic, published plus skipped must equal the storage's count (taken
without rosbags, see ``test_bagio_external``), and skipped messages must say why. A refused bag
must exit with status 1 and a reason. None may end silently empty.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from test_bagio_external import ROSBAG2, UNITS, _id, storage_counts

pytestmark = pytest.mark.ros


def replay_units() -> list[Path]:
    """One run per bag: a folder of bare storage files stands for its files, unless refused."""
    units = []
    for unit in UNITS:
        if unit.is_file() and (unit.parent in UNITS) and "rosbag2_cpp" not in str(unit):
            continue  # replayed as part of its folder
        units.append(unit)
    return units


REFUSAL_WORDS = (
    "no 'version' key",
    "wrong_format",
    "missing",
    "several kinds",
    "nothing to replay",
)


@pytest.mark.parametrize("unit", replay_units(), ids=_id)
def test_node_replays_the_stored_counts_or_refuses(ros_graph, tmp_path, unit, external_data_dir):
    summary = tmp_path / "summary.json"
    replay = ros_graph.start(
        [
            sys.executable,
            "-m",
            "vicon_replay.nodes.replay_node",
            "--ros-args",
            "-p",
            f"bag:={unit}",
            "-p",
            "rate:=1000.0",
            "-p",
            "clock_frequency:=0.0",
            "-p",
            f"summary_file:={summary}",
        ],
        "replay",
    )
    code = replay.wait(timeout=60.0)
    log = ros_graph.log("replay")
    if code != 0:
        assert code == 1, log
        assert any(word in log for word in REFUSAL_WORDS), log
        assert not summary.exists()
        return
    report = json.loads(summary.read_text())
    expected = storage_counts(unit)
    assert sum(expected.values()) > 0
    handled = {
        topic: counts["published"] + sum(counts["skipped"].values())
        for topic, counts in report["topics"].items()
    }
    assert handled == dict(expected), log
    assert report["published"] > 0, log  # never "successfully" empty
    assert report["short_reads"] == {}
    for counts in report["topics"].values():
        assert all(reason for reason in counts["skipped"])


def test_units_cover_every_storage_file(external_data_dir) -> None:
    files = {
        p for p in ROSBAG2.rglob("*") if p.is_file() and p.suffix in (".db3", ".mcap", ".zstd")
    }
    covered = set()
    for unit in replay_units():
        covered |= {unit} if unit.is_file() else {p for p in files if p.parent == unit}
    stray = {p for p in files - covered if p.name.startswith("test.db3")}
    assert files - covered - stray == set()
