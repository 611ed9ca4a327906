"""Rebuild an mcap bag that lost its end (a recording killed, a full disk), as ``ros2 bag reindex``.

A recording stopped by SIGKILL or a write error has complete chunks but no summary section,
footer or (up to date) ``metadata.yaml``, and readers refuse it. :func:`scan_mcap` reads such a
file from the start, record by record, and keeps every complete and intact chunk (length inside
the file, decompressed size as declared, CRC when present); it stops at the first record that
is cut short or corrupt and reports the bytes left from there. :func:`reindex_bag` writes the
recovered schemas, channels and messages (CDR bytes unchanged, log times unchanged) into a new
bag beside the old one, then swaps the two: the repaired bag takes the old name and the damaged
one is kept as ``<bag>.damaged`` (nothing is deleted).

Limits: single-file mcap bags (what the suite records); a chunk may declare at most
:data:`MAX_CHUNK_BYTES` uncompressed.
"""

from __future__ import annotations

import os
import struct
import sys
import tempfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.storage_mcap import McapReader, get_qos
from ruamel.yaml import YAML

from origami_msgs_py.bagio.errors import BagFormatError
from origami_msgs_py.output_files import check_replaceable, output_error

if sys.version_info >= (3, 14):  # pragma: no cover
    from compression import zstd
else:
    from backports import zstd

MAGIC = b"\x89MCAP0\r\n"
MAX_CHUNK_BYTES = 1 << 30
"""Largest uncompressed chunk accepted (bytes); the suite writes chunks of at most ~1 MiB."""

OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK, OP_DATA_END = (
    0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x0F,
)  # fmt: skip


@dataclass
class Schema:
    """An mcap schema record: a message type and its definition."""

    name: str
    encoding: str
    data: bytes


@dataclass
class Channel:
    """An mcap channel record: a topic of one schema, with its offered QoS (YAML text)."""

    schema_id: int
    topic: str
    message_encoding: str
    metadata: bytes


@dataclass
class Recovered:
    """What :func:`scan_mcap` read from a file.

    Attributes:
        schemas: Schema records by id.
        channels: Channel records by id.
        messages: ``(channel id, log time ns, data)`` in file order.
        chunks: Complete chunks read.
        end_offset: Offset (bytes) where the intact part of the file ends.
        file_size: Size of the file (bytes).
        problem: Why the scan stopped before the end (empty when it reached a footer).
    """

    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[tuple[int, int, bytes]] = field(default_factory=list)
    chunks: int = 0
    end_offset: int = 0
    file_size: int = 0
    problem: str = ""

    @property
    def lost_bytes(self) -> int:
        """Bytes after the intact part (an incomplete chunk, a cut record)."""
        return self.file_size - self.end_offset


class _CutError(Exception):
    """A record is cut short or corrupt (the scan stops before it)."""


class _Fields:
    """Little-endian fields of one record body (raises :class:`_CutError` past its end)."""

    def __init__(self, data: bytes) -> None:
        self.data, self.at = data, 0

    def take(self, size: int) -> bytes:
        if size < 0 or self.at + size > len(self.data):
            raise _CutError("a field runs past its record")
        chunk = self.data[self.at : self.at + size]
        self.at += size
        return chunk

    def uint(self, size: int) -> int:
        return int.from_bytes(self.take(size), "little")

    def string(self) -> str:
        try:
            return self.take(self.uint(4)).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise _CutError("a string is not UTF-8") from exc

    def rest(self) -> bytes:
        return self.take(len(self.data) - self.at)


def scan_mcap(path: str | Path) -> Recovered:
    """Read the intact records of an mcap file from its start (see the module docstring).

    Raises:
        BagFormatError: the file cannot be opened or is not an mcap file of ROS 2.
    """
    path = Path(path)
    try:
        stream = open(path, "rb")  # noqa: SIM115 (closed below)
    except OSError as exc:
        raise BagFormatError(f"{path}: cannot open ({exc.strerror})") from exc
    with stream:
        found = Recovered(file_size=os.fstat(stream.fileno()).st_size)
        if stream.read(len(MAGIC)) != MAGIC:
            raise BagFormatError(f"{path}: not an mcap file (no magic at the start)")
        found.end_offset = len(MAGIC)
        while found.end_offset < found.file_size:
            try:
                if not _next_record(stream, found):
                    break
            except _CutError as cut:
                found.problem = str(cut)
                break
            found.end_offset = stream.tell()
    if found.lost_bytes and not found.problem:
        found.problem = "bytes after the footer"
    return found


def _next_record(stream: object, found: Recovered) -> bool:
    """Read one top-level record into ``found``; False at the footer."""
    head = stream.read(9)  # type: ignore[attr-defined]
    if len(head) < 9:
        raise _CutError("a record header is cut short")
    opcode, length = head[0], struct.unpack("<Q", head[1:])[0]
    if length > found.file_size - stream.tell():  # type: ignore[attr-defined]
        raise _CutError(f"a record of {length} bytes runs past the end of the file")
    body = stream.read(length)  # type: ignore[attr-defined]
    if opcode == OP_FOOTER:
        return False
    if opcode == OP_HEADER:
        if _Fields(body).string() != "ros2":
            raise BagFormatError("the mcap profile is not ros2")
    elif opcode == OP_CHUNK:
        records = _chunk_records(body)
        _inner_records(records, found)  # a chunk counts only when all of it reads
        found.chunks += 1
    elif opcode in (OP_SCHEMA, OP_CHANNEL, OP_MESSAGE):
        _record(opcode, body, found)
    return True


def _chunk_records(body: bytes) -> bytes:
    fields = _Fields(body)
    fields.take(16)  # message start and end time: recomputed by the writer
    size, crc = fields.uint(8), fields.uint(4)
    compression = fields.string()
    data = fields.take(fields.uint(8))
    if size > MAX_CHUNK_BYTES:
        raise _CutError(f"a chunk declares {size} bytes, above the limit of {MAX_CHUNK_BYTES}")
    if compression == "zstd":
        decompressor = zstd.ZstdDecompressor()
        try:
            records = decompressor.decompress(data, max_length=size)
        except zstd.ZstdError as exc:
            raise _CutError(f"a zstd chunk does not decompress ({exc})") from exc
        if not decompressor.eof:
            raise _CutError("a zstd chunk is larger than it declares")
    elif compression == "":
        records = data
    else:
        raise _CutError(f"a chunk is compressed with {compression!r}, which is not supported")
    if len(records) != size:
        raise _CutError("a chunk holds fewer bytes than it declares")
    if crc and zlib.crc32(records) != crc:
        raise _CutError("a chunk fails its CRC")
    return records


def _inner_records(records: bytes, found: Recovered) -> None:
    staged = Recovered()
    fields = _Fields(records)
    while fields.at < len(records):
        opcode = fields.uint(1)
        _record(opcode, fields.take(fields.uint(8)), staged)
    found.schemas.update(staged.schemas)
    found.channels.update(staged.channels)
    found.messages += staged.messages


def _record(opcode: int, body: bytes, found: Recovered) -> None:
    fields = _Fields(body)
    if opcode == OP_SCHEMA:
        schema_id = fields.uint(2)
        found.schemas[schema_id] = Schema(
            fields.string(), fields.string(), fields.take(fields.uint(4))
        )
    elif opcode == OP_CHANNEL:
        channel_id, schema_id = fields.uint(2), fields.uint(2)
        topic, encoding = fields.string(), fields.string()
        found.channels[channel_id] = Channel(
            schema_id, topic, encoding, fields.take(fields.uint(4))
        )
    elif opcode == OP_MESSAGE:
        channel_id = fields.uint(2)
        fields.take(4)  # sequence
        log_time = fields.uint(8)
        fields.take(8)  # publish time
        found.messages.append((channel_id, log_time, fields.rest()))


@dataclass(frozen=True)
class RepairReport:
    """What :func:`reindex_bag` did, as one line (:meth:`line`)."""

    bag: Path
    messages: int
    topics: int
    chunks: int
    lost_bytes: int
    problem: str
    unknown_channel_messages: int
    kept: Path | None

    def line(self) -> str:
        """One line: what was recovered, what was lost, where the original is."""
        if self.kept is None:
            return f"{self.bag}: complete, nothing to repair"
        lost = (
            f"lost {self.lost_bytes} bytes at the end ({self.problem})"
            if self.lost_bytes
            else "lost nothing"
        )
        if self.unknown_channel_messages:
            lost += f", {self.unknown_channel_messages} messages of channels without a type"
        return (
            f"{self.bag}: repaired, {self.messages} messages on {self.topics} topics from "
            f"{self.chunks} complete chunks; {lost}; the original is kept as {self.kept}"
        )


def storage_file_of(bag: Path) -> Path:
    """The one mcap file of a bag directory (``BagFormatError`` when there is not exactly one)."""
    if not bag.is_dir():
        raise BagFormatError(f"{bag}: not a bag directory")
    files = sorted(p for p in bag.iterdir() if p.suffix == ".mcap" and p.is_file())
    if len(files) != 1:
        raise BagFormatError(
            f"{bag}: holds {len(files)} mcap files; only single-file mcap bags can be repaired"
        )
    return files[0]


def is_complete(mcap: Path) -> bool:
    """True when rosbags opens the file (it has its summary and footer)."""
    reader = McapReader(mcap)
    try:
        reader.open()
    except Exception:
        return False
    reader.close()
    return (mcap.parent / "metadata.yaml").is_file()


def reindex_bag(bag: str | Path, force: bool = False) -> RepairReport:
    """Rebuild ``bag`` from the complete chunks of its mcap file (see the module docstring).

    Args:
        bag: The bag directory.
        force: Replace an earlier ``<bag>.damaged`` (else refuse, naming it).

    Raises:
        BagFormatError: the bag is not a single-file ROS 2 mcap bag.
        OutputError: the repaired bag cannot be written (nothing is changed then).
    """
    bag = Path(bag)
    mcap = storage_file_of(bag)
    if is_complete(mcap):
        return RepairReport(bag, 0, 0, 0, 0, "", 0, None)
    found = scan_mcap(mcap)
    kept = bag.with_name(bag.name + ".damaged")
    check_replaceable(kept, force, directory=True)
    hashes = _type_hashes(bag / "metadata.yaml")
    try:
        work = Path(tempfile.mkdtemp(prefix=f".{bag.name}.repair-", dir=bag.parent))
    except OSError as exc:
        raise output_error(bag, exc) from exc
    rebuilt = work / bag.name
    try:
        unknown = _write(rebuilt, found, hashes)
        if kept.exists():
            _remove_tree(kept)
        os.rename(bag, kept)
        os.rename(rebuilt, bag)
        work.rmdir()
    except OSError as exc:
        _remove_tree(work)
        raise output_error(bag, exc) from exc
    except BaseException:
        _remove_tree(work)
        raise
    topics = {found.channels[c].topic for c, _, _ in found.messages if c in found.channels}
    return RepairReport(
        bag,
        len(found.messages) - unknown,
        len(topics),
        found.chunks,
        found.lost_bytes,
        found.problem,
        unknown,
        kept,
    )


def _write(rebuilt: Path, found: Recovered, hashes: dict[str, str]) -> int:
    """Write the recovered content as a new bag; returns the messages left out (a channel
    without its schema, or a type neither the old metadata nor the typestore can hash)."""
    from origami_msgs_py.convert import typestore

    store = typestore()
    writer = Writer(rebuilt, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    connections = {}
    for channel_id, channel in sorted(found.channels.items()):
        schema = found.schemas.get(channel.schema_id)
        if schema is None:
            continue
        digest = hashes.get(schema.name)
        if digest is None and schema.name in store.fielddefs:
            digest = store.hash_rihs01(schema.name)
        if digest is None:
            continue
        connections[channel_id] = writer.add_connection(
            channel.topic,
            schema.name,
            msgdef=schema.data.decode("utf-8", "replace"),
            rihs01=digest,
            serialization_format=channel.message_encoding,
            offered_qos_profiles=get_qos(channel.metadata),
        )
    unknown = 0
    for channel_id, stamp, data in found.messages:
        if channel_id in connections:
            writer.write(connections[channel_id], stamp, data)
        else:
            unknown += 1
    writer.close()
    return unknown


def _type_hashes(metadata: Path) -> dict[str, str]:
    """``type_description_hash`` by type from a (possibly stale) ``metadata.yaml``; {} if none."""
    try:
        info = YAML(typ="safe").load(metadata.read_text("utf-8"))["rosbag2_bagfile_information"]
        return {
            t["topic_metadata"]["type"]: t["topic_metadata"]["type_description_hash"]
            for t in info.get("topics_with_message_count") or []
            if t["topic_metadata"].get("type_description_hash")
        }
    except Exception:
        return {}


def _remove_tree(path: Path) -> None:
    """Remove a directory this module created (files and folders, no symlink followed)."""
    if not path.exists():
        return
    for root, dirs, files in os.walk(path, topdown=False):
        for name in files:
            os.unlink(os.path.join(root, name))
        for name in dirs:
            os.rmdir(os.path.join(root, name))
    os.rmdir(path)


__all__ = [
    "MAX_CHUNK_BYTES",
    "Recovered",
    "RepairReport",
    "is_complete",
    "reindex_bag",
    "scan_mcap",
    "storage_file_of",
]
