"""Storage files (sqlite3 ``.db3``, ``.mcap``, ROS 1 ``.bag``) read directly with rosbags.

A :class:`StorageFile` reports the topics, types, offered QoS and message counts that the file
itself holds (sqlite3 ``COUNT``, mcap statistics or chunk indexes) and streams its messages in
log-time order as CDR bytes. ROS 1 payloads are converted to CDR on the way out (a byte-level
transcoding by rosbags, not a deserialize/re-serialize of values); message-compressed rosbag2
payloads are decompressed.
"""

from __future__ import annotations

from collections.abc import Collection, Iterator
from contextlib import suppress
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rosbags.interfaces import (
    ConnectionExtRosbag2,
    MessageDefinitionFormat,
    Qos,
)
from rosbags.rosbag1 import Reader as Rosbag1Reader
from rosbags.rosbag2.storage_mcap import McapReader
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from origami_msgs_py.bagio.errors import BagFormatError
from origami_msgs_py.bagio.limits import (
    MAX_MESSAGE_BYTES,
    check_layout,
    decompress_bounded,
    install,
    zstd_limit,
)

install()

STORAGE_IDS: dict[str, str] = {".db3": "sqlite3", ".mcap": "mcap", ".bag": "rosbag1"}
"""Storage plugin by file suffix."""

ROS1_FORMAT = "ros1"


@dataclass(frozen=True)
class StorageTopic:
    """A topic as one storage file (or the sum of a split bag's files) holds it.

    Attributes:
        name: Topic name as recorded.
        msgtype: Interface name as recorded (old bags write ``pkg/Name`` without ``/msg/``).
        serialization_format: ``cdr`` for rosbag2, ``ros1`` for ROS 1 bags.
        offered_qos: Offered QoS profiles recorded in the storage (may be empty).
        count: Messages the storage holds on this topic.
    """

    name: str
    msgtype: str
    serialization_format: str
    offered_qos: tuple[Qos, ...]
    count: int


def storage_id_of(path: Path) -> str | None:
    """Storage plugin of a file from its suffix (``.zstd`` is looked through), else ``None``."""
    suffixes = path.suffixes
    if suffixes and suffixes[-1] == ".zstd":
        suffixes = suffixes[:-1]
    return STORAGE_IDS.get(suffixes[-1]) if suffixes else None


def _wrap(path: Path, exc: Exception) -> BagFormatError:
    """A reader's exception (rosbags, apsw, struct, OS) as a one-line error naming the file."""
    reason = " ".join(str(exc).split()) or "no detail given"
    return BagFormatError(f"{path}: {type(exc).__name__}: {reason}")


class StorageFile:
    """One storage file, opened for reading.

    Args:
        path: The file as found in the bag (named in every error).
        readable: The file to open (a decompressed copy of a ``.zstd`` file, else ``path``).
        storage_id: ``sqlite3``, ``mcap`` or ``rosbag1``.
        message_compression: True when every payload is a zstd frame (compression_mode MESSAGE).
    """

    def __init__(
        self, path: Path, readable: Path, storage_id: str, *, message_compression: bool = False
    ) -> None:
        self.path = path
        self.storage_id = storage_id
        self.message_compression = message_compression
        readers = {"sqlite3": Sqlite3Reader, "mcap": McapReader, "rosbag1": Rosbag1Reader}
        if storage_id not in readers:
            raise BagFormatError(f"{path}: storage plugin {storage_id!r} is not supported")
        check_layout(readable, storage_id)
        self._reader: Any = readers[storage_id](readable)
        self._typestore: Any = None
        try:
            self._reader.open()
            if storage_id == "rosbag1":
                self._typestore = get_typestore(Stores.ROS2_JAZZY)
                for connection in self._reader.connections:
                    if connection.msgdef.format == MessageDefinitionFormat.MSG:
                        self._typestore.register(
                            get_types_from_msg(connection.msgdef.data, connection.msgtype)
                        )
        except Exception as exc:  # rosbags, apsw, struct and OS errors alike: name the file
            with suppress(BagFormatError):
                self.close()
            raise _wrap(path, exc) from exc

    def close(self) -> None:
        """Close the file (idempotent)."""
        if self._reader is not None:
            reader, self._reader = self._reader, None
            try:
                reader.close()
            except Exception as exc:  # closing a half-opened corrupt file
                raise _wrap(self.path, exc) from exc

    @property
    def topics(self) -> list[StorageTopic]:
        """Topics of this file; several connections of one topic are summed."""
        try:
            return self._topics()
        except BagFormatError:
            raise
        except Exception as exc:  # a corrupt connection record (None where text is due...)
            raise _wrap(self.path, exc) from exc

    def _topics(self) -> list[StorageTopic]:
        by_name: dict[str, StorageTopic] = {}
        for connection in self._reader.connections:
            if isinstance(connection.ext, ConnectionExtRosbag2):
                fmt = str(connection.ext.serialization_format or "")
                qos = tuple(connection.ext.offered_qos_profiles or ())
            else:
                fmt, qos = ROS1_FORMAT, ()
            topic = StorageTopic(
                str(connection.topic), str(connection.msgtype), fmt, qos, int(connection.msgcount)
            )
            if (seen := by_name.get(topic.name)) is not None:
                if seen.msgtype != topic.msgtype:
                    raise BagFormatError(
                        f"{self.path}: topic {topic.name} is recorded with two types, "
                        f"{seen.msgtype} and {topic.msgtype}"
                    )
                topic = StorageTopic(
                    seen.name,
                    seen.msgtype,
                    seen.serialization_format,
                    seen.offered_qos or topic.offered_qos,
                    seen.count + topic.count,
                )
            by_name[topic.name] = topic
        return list(by_name.values())

    @property
    def time_range(self) -> tuple[int, int] | None:
        """Log times (ns) of the first and the last message, ``None`` when the file is empty."""
        reader = self._reader
        try:
            if self.storage_id == "rosbag1":
                count, start, end = reader.message_count, reader.start_time, reader.end_time
            else:
                meta = reader.metadata
                count, start, end = meta.message_count, meta.start_time, meta.end_time
            return (int(start), int(end) - 1) if count else None
        except Exception as exc:  # a corrupt index or statistics record
            raise _wrap(self.path, exc) from exc

    def messages(
        self, topics: Collection[str], start_ns: int | None = None, stop_ns: int | None = None
    ) -> Iterator[tuple[int, str, bytes]]:
        """Yield ``(log_time_ns, topic, cdr_bytes)`` of ``topics`` in log-time order.

        ``start_ns`` is inclusive and ``stop_ns`` exclusive (log time, ns).
        """
        connections = [c for c in self._reader.connections if c.topic in topics]
        if not connections:
            return
        try:
            for connection, stamp, data in self._reader.messages(
                connections=connections, start=start_ns, stop=stop_ns
            ):
                yield stamp, connection.topic, self._cdr(bytes(data), connection.msgtype)
        except BagFormatError:
            raise
        except Exception as exc:  # a corrupt chunk, page or record mid-file
            raise _wrap(self.path, exc) from exc

    def _cdr(self, data: bytes, msgtype: str) -> bytes:
        if self.message_compression:
            limit = zstd_limit(len(data), MAX_MESSAGE_BYTES)
            data = decompress_bounded(data, limit, f"{self.path}: a {msgtype} message")
        if self._typestore is not None:
            data = bytes(self._typestore.ros1_to_cdr(data, msgtype))
        return data
