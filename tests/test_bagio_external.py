"""Every third-party rosbag2 bag either streams exactly what its storage holds or is refused.

Storage counts are taken independently of rosbags and of ``metadata.yaml``: stdlib ``sqlite3``
for ``.db3`` files and a minimal MCAP record walker for ``.mcap`` files (see SOURCES.md for what
each bag holds and which are malformed on purpose).
"""

from __future__ import annotations

import sqlite3
import struct
import sys
from collections import Counter
from pathlib import Path

import lz4.frame
import pytest
from conftest import external_data
from origami_msgs_py.bagio import Bag, BagError, Kind, UnsupportedSerializationError

if sys.version_info >= (3, 14):  # pragma: no cover
    from compression import zstd
else:
    from backports import zstd

ROSBAG2 = external_data() / "rosbag2"
SUFFIXES = (".db3", ".mcap", ".zstd")


def bag_units() -> list[Path]:
    """Every bag: folders with ``metadata.yaml``, folders of bare storage files, bare files."""
    if not ROSBAG2.is_dir():
        return []
    files = [p for p in ROSBAG2.rglob("*") if p.is_file() and p.suffix in SUFFIXES]
    units = {p.parent for p in ROSBAG2.rglob("metadata.yaml")}
    for path in files:
        if not (path.parent / "metadata.yaml").exists():
            units |= {path, path.parent}
    return sorted(units)


UNITS = bag_units() or [ROSBAG2]  # absent folder: one case, skipped by external_data_dir


def _id(path: Path) -> str:
    return str(path.relative_to(ROSBAG2)) if path != ROSBAG2 else "absent"


def sqlite_counts(path: Path) -> Counter[str]:
    """Messages per topic name in a ``.db3`` file (plain sqlite3)."""
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        rows = db.execute(
            "SELECT topics.name, COUNT(messages.id) FROM topics "
            "JOIN messages ON messages.topic_id = topics.id GROUP BY topics.name"
        ).fetchall()
    return Counter(dict(rows))


def mcap_counts(data: bytes) -> Counter[str]:
    """Messages per topic in an MCAP file: walk records, decompress chunks, count opcode 0x05."""
    channels: dict[int, str] = {}
    counts: Counter[int] = Counter()

    def walk(buf: bytes, pos: int, end: int) -> None:
        while pos + 9 <= end:
            opcode, length = buf[pos], struct.unpack_from("<Q", buf, pos + 1)[0]
            body = pos + 9
            if opcode == 0x04:  # channel: id u16, schema u16, topic string
                (cid,) = struct.unpack_from("<H", buf, body)
                (size,) = struct.unpack_from("<I", buf, body + 4)
                channels[cid] = buf[body + 8 : body + 8 + size].decode()
            elif opcode == 0x05:  # message: channel id first
                counts[struct.unpack_from("<H", buf, body)[0]] += 1
            elif opcode == 0x06:  # chunk: times, sizes, crc, compression, records
                (uncompressed,) = struct.unpack_from("<Q", buf, body + 16)
                (size,) = struct.unpack_from("<I", buf, body + 28)
                compression = buf[body + 32 : body + 32 + size].decode()
                start = body + 32 + size + 8
                (records_size,) = struct.unpack_from("<Q", buf, body + 32 + size)
                raw = buf[start : start + records_size]
                if compression == "zstd":
                    raw = zstd.decompress(raw)
                elif compression == "lz4":
                    raw = lz4.frame.decompress(raw)
                assert len(raw) == uncompressed
                walk(raw, 0, len(raw))
            elif opcode == 0x02:  # footer
                return
            pos = body + length

    walk(data, 8, len(data))
    return Counter({channels[cid]: n for cid, n in counts.items()})


def storage_counts(unit: Path) -> Counter[str]:
    """Messages per topic that a bag's storage files hold, counted without rosbags."""
    if unit.is_file():
        files = [unit]
    else:
        metadata = unit / "metadata.yaml"
        if metadata.exists():
            import yaml

            listed = yaml.safe_load(metadata.read_text())["rosbag2_bagfile_information"]
            files = [unit / Path(p).name for p in listed["relative_file_paths"]]
        else:
            files = sorted(p for p in unit.iterdir() if p.suffix in SUFFIXES)
    total: Counter[str] = Counter()
    for path in files:
        raw = path.read_bytes()
        if path.suffix == ".zstd":
            raw = zstd.decompress(raw)
            if Path(path.stem).suffix == ".db3":
                target = Path("/tmp") / f"vicon_replay_test_{path.stem}"
                target.write_bytes(raw)
                total += sqlite_counts(target)
                target.unlink()
            else:
                total += mcap_counts(raw)
        elif path.suffix == ".db3":
            total += sqlite_counts(path)
        else:
            total += mcap_counts(raw)
    return total


EXPECTED_REFUSALS = {
    "54d5bfe/rosbag2_tests/resources/test": "no 'version' key",
    "e02bc77/rosbag2_tests/resources/wrong_rmw_test": "wrong_format",
    "rolling-25304dd/rosbag2_tests/resources/mcap/wrong_rmw_test": "wrong_format",
    "rolling-25304dd/rosbag2_tests/resources/sqlite3/wrong_rmw_test": "wrong_format",
    "target_metadata/file_compression": "missing",
    "target_metadata/message_compression": "missing",
    "target_metadata/multiple_files": "missing",
    "rosbag2_cpp/bags": "several kinds",
}
"""Bags refused on purpose, with a word the error must contain (SOURCES.md, section 1)."""

HIDDEN_BY_ROSBAGS = (
    "sqlite3/talker",
    "mcap/talker",
    "sqlite3/convert_a",
    "sqlite3/convert_b",
    "mcap/convert_a",
    "e02bc77/rosbag2_tests/resources/cdr_test",
    "0fcb2e4/rosbag2_tests/resources/cdr_test",
)
"""Bags on which plain rosbags yields 0 messages without an error (SOURCES.md)."""


def _expected_refusal(unit: Path) -> str | None:
    name = _id(unit)
    return next((word for key, word in EXPECTED_REFUSALS.items() if name.endswith(key)), None)


@pytest.mark.parametrize("unit", UNITS, ids=_id)
def test_bag_streams_what_its_storage_holds_or_is_refused(unit: Path, external_data_dir) -> None:
    refusal = _expected_refusal(unit)
    if refusal is not None:
        with pytest.raises(BagError, match=refusal) as caught:
            Bag(unit).open()
        assert str(unit.name) in str(caught.value)  # the error names the bag
        return
    with Bag(unit) as bag:
        streamed = Counter(m.topic for m in bag.messages())
        stored = {name: info.count for name, info in bag.topics.items() if info.count}
        verdict = bag.consistency.verdict()
    expected = storage_counts(unit)
    assert streamed == expected, verdict
    assert stored == dict(expected)


@pytest.mark.parametrize(
    "unit", [u for u in UNITS if _id(u).endswith(HIDDEN_BY_ROSBAGS)], ids=_id
)
def test_bags_that_rosbags_reads_as_empty_are_reported(unit: Path, external_data_dir) -> None:
    from rosbags.rosbag2 import Reader

    with Reader(unit) as reader:
        assert sum(1 for _ in reader.messages()) == 0  # the hazard: silently empty
    with Bag(unit) as bag:
        assert bag.consistency.hidden_messages
        assert "INCONSISTENT" in bag.consistency.verdict()
        assert sum(1 for _ in bag.messages()) == bag.message_count > 0


def test_strict_mode_refuses_an_inconsistent_bag(external_data_dir) -> None:
    talker = ROSBAG2 / "ros2__rosbag2/rolling-25304dd/rosbag2_py/test/resources/sqlite3/talker"
    with pytest.raises(BagError, match="offered QoS"):
        Bag(talker, strict=True).open()


def test_type_mismatch_is_named(external_data_dir) -> None:
    bag_dir = ROSBAG2 / "ros2__rosbag2/e02bc77/rosbag2_tests/resources/cdr_test"
    with Bag(bag_dir) as bag:
        kinds = {(f.kind, f.topic) for f in bag.consistency.findings}
        assert (Kind.TYPE, "/test_topic") in kinds
        assert bag.topics["/test_topic"].msgtype == "test_msgs/msg/Primitives"  # normalized


def test_wrong_serialization_names_the_topics(external_data_dir) -> None:
    bag_dir = ROSBAG2 / "ros2__rosbag2/rolling-25304dd/rosbag2_tests/resources/sqlite3/wrong_rmw_test"
    with pytest.raises(UnsupportedSerializationError, match="/test_topic"):
        Bag(bag_dir).open()
