"""The bag reader refuses with a reason: regressions of the faults found by fuzzing (issue #16).

Each test builds the minimal input of one fault (a corrupt length field, a truncated zstd
file, an infinite count, a NULL serialization format, an index that hides messages, a
decompression bomb in both zstd modes, a storage path outside the bag) and checks that the
reader raises its own typed error with a one-line reason, before allocating or writing more
than the stated limits.
"""

from __future__ import annotations

import shutil
import sqlite3
import struct
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bagio import Bag, BagFormatError, UnsupportedSerializationError, limits
from origami_msgs_py.convert import serialize, typestore
from origami_msgs_py.samples import PanelPose, Pose
from origami_twin.graph import claim_domain, isolated_env
from rosbags.rosbag2 import StoragePlugin, Writer
from vicon_replay.cli import bag_check

if sys.version_info >= (3, 14):  # pragma: no cover
    from compression import zstd
else:
    from backports import zstd

REPO = Path(__file__).resolve().parents[1]
SHIPPED = REPO / "bags" / "cup_down_01"
T0 = 1_700_000_000_000_000_000
PERIOD = 10_000_000
P1 = contract.panel_pose_topic("P1").name
POSE = "geometry_msgs/msg/TransformStamped"


def _pose_bytes(i: int) -> bytes:
    return serialize(PanelPose(T0 + i * PERIOD, "P1", Pose([0.001 * i, 0.0, 0.5], [0, 0, 0, 1.0])))


def _write(path: Path, n: int = 20, storage: StoragePlugin = StoragePlugin.MCAP) -> Path:
    with Writer(path, version=9, storage_plugin=storage) as writer:
        connection = writer.add_connection(P1, POSE, typestore=typestore())
        for i in range(n):
            writer.write(connection, T0 + i * PERIOD, _pose_bytes(i))
    return path


def _records(data: bytes) -> list[tuple[int, int, int]]:
    """(opcode, offset, length) of the top-level records of an mcap file."""
    out, at = [], 8
    while at < len(data) - 8:
        opcode, length = struct.unpack_from("<BQ", data, at)
        out.append((opcode, at, length))
        if opcode == 0x02:
            break
        at += 9 + length
    return out


def _one_line(exc: BaseException) -> str:
    text = str(exc)
    assert text.strip() and "\n" not in text, repr(text)
    return text


def _metadata(bag: Path) -> dict:
    return yaml.safe_load((bag / "metadata.yaml").read_text())


def _set_metadata(bag: Path, document: dict) -> None:
    (bag / "metadata.yaml").write_text(yaml.safe_dump(document))


def test_corrupt_length_field_is_refused_before_allocation(tmp_path: Path) -> None:
    """Was a MemoryError wrapped from rosbags' read of a 2**62-byte record (storage.py:95)."""
    bag = shutil.copytree(SHIPPED, tmp_path / "bag")
    mcap = bag / "cup_down_01.mcap"
    data = bytearray(mcap.read_bytes())
    _, offset, _ = next(r for r in _records(bytes(data)) if r[0] == 0x06)
    data[offset + 1 : offset + 9] = struct.pack("<Q", 2**62)
    mcap.write_bytes(bytes(data))
    with pytest.raises(BagFormatError, match="claims 4611686018427387904 bytes") as caught:
        Bag(bag).open()
    assert "cup_down_01.mcap" in _one_line(caught.value)


def test_truncated_zstd_file_is_refused(tmp_path: Path) -> None:
    """Was an EOFError escaping the zstd FILE decompression (bag.py:221)."""
    source = _write(tmp_path / "plain") / "plain.mcap"
    packed = zstd.compress(source.read_bytes())
    bag = tmp_path / "cut.mcap.zstd"
    bag.write_bytes(packed[: len(packed) // 2])
    with pytest.raises(BagFormatError, match="cannot decompress") as caught:
        Bag(bag).open()
    _one_line(caught.value)


@pytest.mark.parametrize("key", ["message_count", "starting_time", "duration"])
def test_infinite_number_in_metadata_is_refused(tmp_path: Path, key: str) -> None:
    """Was an OverflowError from int(.inf) (metadata.py:100, 101, 122)."""
    bag = _write(tmp_path / "bag")
    document = _metadata(bag)
    info = document["rosbag2_bagfile_information"]
    if key == "message_count":
        info[key] = float("inf")
    elif key == "starting_time":
        info[key]["nanoseconds_since_epoch"] = float("inf")
    else:
        info["topics_with_message_count"][0]["message_count"] = float("-inf")
    _set_metadata(bag, document)
    with pytest.raises(BagFormatError, match="invalid bag metadata") as caught:
        Bag(bag).open()
    _one_line(caught.value)


def test_null_serialization_format_is_refused_with_a_reason(tmp_path: Path) -> None:
    """Was a TypeError sorting None against text (bag.py:253)."""
    bag = _write(tmp_path / "bag", storage=StoragePlugin.SQLITE3)
    with sqlite3.connect(bag / "bag.db3") as db:  # the column without its NOT NULL constraint
        db.executescript(
            "CREATE TABLE loose AS SELECT * FROM topics; DROP TABLE topics;"
            "ALTER TABLE loose RENAME TO topics; UPDATE topics SET serialization_format = NULL;"
        )
    document = _metadata(bag)
    document["rosbag2_bagfile_information"]["topics_with_message_count"][0]["topic_metadata"][
        "serialization_format"
    ] = None
    _set_metadata(bag, document)
    with pytest.raises(UnsupportedSerializationError, match="CDR only") as caught:
        Bag(bag).open()
    _one_line(caught.value)


def _hide_messages(bag: Path) -> None:
    """Lower the end time of the first chunk index: rosbags then yields fewer messages."""
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    _, offset, _ = next(r for r in _records(bytes(data)) if r[0] == 0x08)
    start = struct.unpack_from("<Q", data, offset + 9)[0]
    data[offset + 17 : offset + 25] = struct.pack("<Q", start)
    mcap.write_bytes(bytes(data))


def test_short_read_is_an_error_not_an_end(tmp_path: Path, capsys) -> None:
    """The index claimed 1,505 messages; the read yielded fewer and ended silently."""
    bag = shutil.copytree(SHIPPED, tmp_path / "bag")
    _hide_messages(bag)
    with Bag(bag) as opened, pytest.raises(BagFormatError, match="short read") as caught:
        for _ in opened.messages():
            pass
    assert "indexed" in _one_line(caught.value)
    assert bag_check.main([str(bag), "--deep"]) == bag_check.EXIT_REFUSED
    assert "short read" in capsys.readouterr().out
    with Bag(bag) as opened:  # a window inside the bag is not a full pass: no count to check
        span = opened.time_range
        assert span is not None
        assert list(opened.messages(start_ns=span[0] + 1, stop_ns=span[0] + 2)) == []


def test_replay_of_a_short_read_exits_non_zero(tmp_path: Path) -> None:
    """Was: vicon_replay played 295 of 1,490 messages and exited 0."""
    bag = shutil.copytree(SHIPPED, tmp_path / "bag")
    _hide_messages(bag)
    with claim_domain() as domain:
        result = subprocess.run(
            [sys.executable, "-m", "vicon_replay.nodes.replay_node", "--ros-args",
             "-p", f"bag:={bag}", "-p", "rate:=20.0", "-p", "derive_hinge_states:=false"],
            env=isolated_env(domain), capture_output=True, text=True, timeout=180,
        )
    assert result.returncode == 1, result.stdout + result.stderr
    assert "short read" in result.stdout + result.stderr


def _zstd_stream(n_bytes: int) -> bytes:
    """zstd of ``n_bytes`` zeros, written as a stream (no content size in the frame header)."""
    compressor = zstd.ZstdCompressor(level=1)
    block = bytes(2**20)
    out = b"".join(compressor.compress(block) for _ in range(n_bytes // len(block)))
    return out + compressor.flush()


def test_zstd_file_bomb_is_refused_within_the_limit(tmp_path: Path) -> None:
    """A few kB that decompress to 64 MiB: refused after writing at most the limit."""
    bomb = tmp_path / "bomb.mcap.zstd"
    bomb.write_bytes(_zstd_stream(64 * 2**20))
    limit = limits.zstd_limit(bomb.stat().st_size, limits.MAX_DECOMPRESSED_FILE_BYTES)
    assert limit < 64 * 2**20
    target = tmp_path / "out"
    with pytest.raises(BagFormatError, match="decompression bomb") as caught:
        limits.decompress_file_bounded(bomb, target)
    _one_line(caught.value)
    assert target.stat().st_size <= limit
    with pytest.raises(BagFormatError, match="limit"):
        Bag(bomb).open()


def test_zstd_file_declaring_a_huge_size_is_refused_before_writing(tmp_path: Path) -> None:
    bomb = tmp_path / "declared.mcap.zstd"
    bomb.write_bytes(zstd.compress(bytes(64 * 2**20)))  # one-shot: the size is in the header
    target = tmp_path / "out"
    with pytest.raises(BagFormatError, match="declares"):
        limits.decompress_file_bounded(bomb, target)
    assert not target.exists()


def test_zstd_message_bomb_is_refused_within_the_limit(tmp_path: Path) -> None:
    """A message-compressed bag whose one payload decompresses to 64 MiB."""
    bag = tmp_path / "bag"
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connection = writer.add_connection(P1, POSE, typestore=typestore())
        writer.write(connection, T0, zstd.compress(_pose_bytes(0)))
        writer.write(connection, T0 + PERIOD, _zstd_stream(64 * 2**20))
    document = _metadata(bag)
    document["rosbag2_bagfile_information"]["compression_mode"] = "MESSAGE"
    document["rosbag2_bagfile_information"]["compression_format"] = "zstd"
    _set_metadata(bag, document)
    with Bag(bag) as opened:
        stream = opened.messages()
        assert next(stream).data == _pose_bytes(0)
        with pytest.raises(BagFormatError, match="decompression bomb") as caught:
            next(stream)
    _one_line(caught.value)


def test_decompression_is_exact_below_the_limit() -> None:
    payload = bytes(range(256)) * 1000
    frames = zstd.compress(payload[:1000]) + zstd.compress(payload[1000:])
    assert limits.decompress_bounded(frames, len(payload), "two frames") == payload
    with pytest.raises(BagFormatError, match="beyond the limit"):
        limits.decompress_bounded(frames, len(payload) - 1, "two frames")
    with pytest.raises(BagFormatError, match="truncated"):
        limits.decompress_bounded(frames[:-3], len(payload), "cut")


@pytest.mark.parametrize("path", ["../outside.mcap", "/tmp/outside.mcap", "sub/../../x.mcap"])
def test_metadata_cannot_name_files_outside_the_bag(tmp_path: Path, path: str) -> None:
    outside = _write(tmp_path / "victim")
    bag = _write(tmp_path / "bags" / "bag")
    shutil.copy(outside / "victim.mcap", tmp_path / "bags" / "outside.mcap")
    document = _metadata(bag)
    document["rosbag2_bagfile_information"]["relative_file_paths"] = [path]
    _set_metadata(bag, document)
    with pytest.raises(BagFormatError, match="not inside the bag") as caught:
        Bag(bag).open()
    _one_line(caught.value)


def test_metadata_cannot_reach_out_through_a_symlink(tmp_path: Path) -> None:
    outside = _write(tmp_path / "victim")
    bag = _write(tmp_path / "bag")
    (bag / "link.mcap").symlink_to(outside / "victim.mcap")
    document = _metadata(bag)
    document["rosbag2_bagfile_information"]["relative_file_paths"] = ["link.mcap"]
    _set_metadata(bag, document)
    with pytest.raises(BagFormatError, match="outside the bag"):
        Bag(bag).open()


def test_oversized_metadata_is_refused_unparsed(tmp_path: Path) -> None:
    bag = _write(tmp_path / "bag")
    with (bag / "metadata.yaml").open("ab") as handle:
        handle.truncate(limits.MAX_METADATA_BYTES + 1)
    with pytest.raises(BagFormatError, match="the limit is"):
        Bag(bag).open()


def test_chunk_claiming_a_huge_size_is_refused(tmp_path: Path) -> None:
    bag = shutil.copytree(SHIPPED, tmp_path / "bag")
    mcap = bag / "cup_down_01.mcap"
    data = bytearray(mcap.read_bytes())
    _, offset, _ = next(r for r in _records(bytes(data)) if r[0] == 0x06)
    data[offset + 25 : offset + 33] = struct.pack("<Q", limits.MAX_CHUNK_BYTES + 1)
    mcap.write_bytes(bytes(data))
    with pytest.raises(BagFormatError, match="decompressed; the limit"):
        Bag(bag).open()
