"""The bag core on bags made here: every storage, compression and metadata fault it must handle."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.bagio import (
    Bag,
    BagError,
    BagFormatError,
    InconsistentBagError,
    Kind,
    MissingTopicError,
    parse_remaps,
    select_topics,
)
from origami_msgs_py.convert import serialize, typestore
from origami_msgs_py.samples import PanelPose, Pose
from rosbags.rosbag1 import Writer as Ros1Writer
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

T0 = 1_700_000_000_000_000_000
PERIOD = 10_000_000  # 100 Hz
P1 = contract.panel_pose_topic("P1").name
P2 = contract.panel_pose_topic("P2").name


def _pose(i: int, panel: str) -> PanelPose:
    return PanelPose(T0 + i * PERIOD, panel, Pose([0.001 * i, 0.0, 0.5], [0.0, 0.0, 0.0, 1.0]))


def _write(path: Path, n: int, storage: StoragePlugin, mode: CompressionMode | None = None) -> None:
    """n frames of two panel topics, written with plain rosbags."""
    writer = Writer(path, version=9, storage_plugin=storage)
    if mode is not None:
        writer.set_compression(mode, CompressionFormat.ZSTD)
    with writer:
        connections = {
            t: writer.add_connection(
                t, "geometry_msgs/msg/TransformStamped", typestore=typestore(),
                offered_qos_profiles=[contract.STREAM_QOS.to_rosbags()],
            )
            for t in (P1, P2)
        }
        for i in range(n):
            for topic, panel in ((P1, "P1"), (P2, "P2")):
                writer.write(connections[topic], T0 + i * PERIOD, serialize(_pose(i, panel)))


STORAGES = [StoragePlugin.MCAP, StoragePlugin.SQLITE3]
MODES = [None, CompressionMode.FILE, CompressionMode.MESSAGE]


@pytest.mark.parametrize("storage", STORAGES, ids=lambda s: s.name)
@pytest.mark.parametrize("mode", MODES, ids=lambda m: m.name if m else "plain")
def test_every_storage_and_compression_streams_the_recorded_bytes(
    tmp_path: Path, storage: StoragePlugin, mode: CompressionMode | None
) -> None:
    _write(tmp_path / "bag", 50, storage, mode)
    with Bag(tmp_path / "bag") as bag:
        assert bag.consistency.consistent, bag.consistency.findings
        assert {t: i.count for t, i in bag.topics.items()} == {P1: 50, P2: 50}
        messages = list(bag.messages())
    assert [m.stamp_ns for m in messages] == sorted(m.stamp_ns for m in messages)
    for m in messages:  # byte-identical to what was recorded
        panel = "P1" if m.topic == P1 else "P2"
        assert m.data == serialize(_pose((m.stamp_ns - T0) // PERIOD, panel))


def test_split_bag_is_merged_in_time_order(tmp_path: Path) -> None:
    """Two storage files listed in one metadata.yaml, their time spans interleaved."""
    _write(tmp_path / "a", 20, StoragePlugin.MCAP)
    _write(tmp_path / "b", 20, StoragePlugin.MCAP)
    bag_dir = tmp_path / "split"
    bag_dir.mkdir()
    (tmp_path / "a" / "a.mcap").rename(bag_dir / "split_0.mcap")
    (tmp_path / "b" / "b.mcap").rename(bag_dir / "split_1.mcap")
    meta = yaml.safe_load((tmp_path / "a" / "metadata.yaml").read_text())
    info = meta["rosbag2_bagfile_information"]
    info["relative_file_paths"] = ["split_0.mcap", "split_1.mcap"]
    info["message_count"] = 80
    for entry in info["topics_with_message_count"]:
        entry["message_count"] = 40
    (bag_dir / "metadata.yaml").write_text(yaml.safe_dump(meta))
    with Bag(bag_dir) as bag:
        assert bag.consistency.consistent, bag.consistency.findings
        stamps = [m.stamp_ns for m in bag.messages([P1])]
    assert len(stamps) == 40 and stamps == sorted(stamps)


def test_ros1_bag_is_transcoded_to_cdr(tmp_path: Path) -> None:
    store = typestore()
    msgtype = "geometry_msgs/msg/TransformStamped"
    with Ros1Writer(tmp_path / "trial.bag") as writer:
        connection = writer.add_connection(P1, msgtype, typestore=store)
        for i in range(10):
            cdr = serialize(_pose(i, "P1"))
            writer.write(connection, T0 + i * PERIOD, store.cdr_to_ros1(cdr, msgtype))
    with Bag(tmp_path / "trial.bag") as bag:
        assert bag.topics[P1].count == 10
        data = [m.data for m in bag.messages()]
    assert data == [serialize(_pose(i, "P1")) for i in range(10)]


def _contract_bag(path: Path, n: int = 30) -> Path:
    with ContractBagWriter(path) as writer:
        for i in range(n):
            writer.write(_pose(i, "P1"))
            writer.write(_pose(i, "P2"))
    return path


def test_metadata_count_disagreeing_with_storage_is_reported(tmp_path: Path) -> None:
    bag_dir = _contract_bag(tmp_path / "bag")
    meta_path = bag_dir / "metadata.yaml"
    meta = yaml.safe_load(meta_path.read_text())
    meta["rosbag2_bagfile_information"]["topics_with_message_count"][0]["message_count"] = 999
    meta_path.write_text(yaml.safe_dump(meta))
    with Bag(bag_dir) as bag:
        (finding,) = [f for f in bag.consistency.findings if f.kind is Kind.COUNT]
        assert (finding.metadata, finding.storage) == ("999", "30")
        assert sum(1 for _ in bag.messages()) == 60  # the storage is replayed
    with pytest.raises(InconsistentBagError, match="999"):
        Bag(bag_dir, strict=True).open()


def test_truncated_mcap_is_refused_naming_the_file(tmp_path: Path) -> None:
    bag_dir = _contract_bag(tmp_path / "bag")
    (storage,) = bag_dir.glob("*.mcap")
    storage.write_bytes(storage.read_bytes()[: storage.stat().st_size // 2])
    with pytest.raises(BagFormatError, match=re.escape(storage.name)):
        Bag(bag_dir).open()


def test_corrupt_sqlite_is_refused_naming_the_file(tmp_path: Path) -> None:
    _write(tmp_path / "bag", 10, StoragePlugin.SQLITE3)
    (storage,) = (tmp_path / "bag").glob("*.db3")
    storage.write_bytes(b"not a database" * 100)
    with pytest.raises(BagFormatError, match=re.escape(storage.name)):
        Bag(tmp_path / "bag").open()


def test_missing_path_and_bad_yaml_are_named(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="no such bag"):
        Bag(tmp_path / "absent").open()
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "metadata.yaml").write_text("rosbag2_bagfile_information: [unclosed")
    with pytest.raises(BagFormatError, match=r"metadata\.yaml"):
        Bag(tmp_path / "bad").open()


def test_bare_storage_file_and_folder_without_metadata(tmp_path: Path) -> None:
    bag_dir = _contract_bag(tmp_path / "bag")
    (bag_dir / "metadata.yaml").unlink()
    with Bag(bag_dir) as bag:
        assert [f.kind for f in bag.consistency.findings] == [Kind.NO_METADATA]
        assert bag.message_count == 60
    (storage,) = bag_dir.glob("*.mcap")
    with Bag(storage) as bag:
        assert bag.message_count == 60


def test_start_and_stop_bound_the_stream(tmp_path: Path) -> None:
    with Bag(_contract_bag(tmp_path / "bag")) as bag:
        stamps = [m.stamp_ns for m in bag.messages([P1], T0 + 5 * PERIOD, T0 + 10 * PERIOD)]
        assert bag.time_range == (T0, T0 + 29 * PERIOD)
    assert stamps == [T0 + i * PERIOD for i in range(5, 10)]


def test_topic_selection_by_name_and_regex() -> None:
    available = ["/vicon/origami/P1", "/vicon/origami/P2", "/vicon/markers", "/rosout"]
    assert select_topics(available) == available
    assert select_topics(available, ["/rosout"]) == ["/rosout"]
    assert select_topics(available, regex=r"^/vicon/origami/") == available[:2]
    assert select_topics(available, ["/rosout"], r"markers$") == ["/vicon/markers", "/rosout"]
    with pytest.raises(MissingTopicError, match="/vicon/origami/P9"):
        select_topics(available, ["/vicon/origami/P9"])
    with pytest.raises(BagError, match="regular expression"):
        select_topics(available, regex="([")


def test_remap_rules() -> None:
    assert parse_remaps(["/a:=/b", " /c := /d "]) == {"/a": "/b", "/c": "/d"}
    with pytest.raises(BagError, match="from:=to"):
        parse_remaps(["/a=/b"])


def test_nan_samples_are_stored_as_recorded(tmp_path: Path) -> None:
    """The bag core does not judge payloads: a NaN pose is streamed; the node skips it."""
    store = typestore()
    bag_dir = tmp_path / "nan"
    with Writer(bag_dir, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        msgtype = "geometry_msgs/msg/TransformStamped"
        connection = writer.add_connection(P1, msgtype, typestore=store)
        good = serialize(_pose(0, "P1"))
        message = store.deserialize_cdr(good, msgtype)
        message.transform.translation.x = np.nan
        writer.write(connection, T0, bytes(store.serialize_cdr(message, msgtype)))
    with Bag(bag_dir) as bag:
        (only,) = list(bag.messages())
    assert np.isnan(store.deserialize_cdr(only.data, msgtype).transform.translation.x)
