"""A bag opened for replay: locate its storage, cross-check the metadata, stream messages.

Accepted inputs:

* a rosbag2 directory with ``metadata.yaml`` (versions 1, 3-9; sqlite3 or mcap; split across
  files; zstd FILE or MESSAGE compression);
* a directory of storage files without ``metadata.yaml`` (indexed from the storage, like
  ``ros2 bag reindex``), or a single ``.db3``, ``.mcap`` or ``.db3.zstd`` / ``.mcap.zstd`` file;
* a ROS 1 ``.bag`` file (payloads transcoded to CDR).

The storage is the truth about what a bag holds: topics, types, offered QoS and counts come from
the storage files, and ``metadata.yaml`` is compared with them
(:mod:`~origami_msgs_py.bagio.consistency`). Times are log (receive) times in integer ns.
"""

from __future__ import annotations

import heapq
from collections import Counter
from collections.abc import Collection, Generator
from dataclasses import dataclass
from pathlib import Path, PurePath
from tempfile import TemporaryDirectory
from types import TracebackType
from typing import NamedTuple

from origami_msgs_py.bagio.consistency import ConsistencyReport, check
from origami_msgs_py.bagio.errors import (
    BagError,
    BagFormatError,
    InconsistentBagError,
    UnsupportedSerializationError,
)
from origami_msgs_py.bagio.limits import decompress_file_bounded
from origami_msgs_py.bagio.metadata import METADATA_FILE, BagMetadata, read_metadata
from origami_msgs_py.bagio.storage import ROS1_FORMAT, StorageFile, StorageTopic, storage_id_of

CDR = "cdr"


class BagMessage(NamedTuple):
    """One recorded message: log time (ns), topic as recorded, CDR bytes as stored."""

    stamp_ns: int
    topic: str
    data: bytes


@dataclass(frozen=True)
class TopicInfo:
    """A topic of an opened bag.

    Attributes:
        name: Topic name as recorded.
        msgtype: Normalized interface name (``pkg/msg/Name``; old ``pkg/Name`` gains ``/msg/``).
        recorded_msgtype: The name as stored.
        count: Messages the storage holds.
        offered_qos: Recorded offered QoS (storage's, else metadata's; may be empty).
    """

    name: str
    msgtype: str
    recorded_msgtype: str
    count: int
    offered_qos: tuple[object, ...]


def normalize_msgtype(msgtype: str) -> str:
    """``pkg/Name`` (pre-Dashing bags) becomes ``pkg/msg/Name``; other names are unchanged."""
    parts = msgtype.split("/")
    return f"{parts[0]}/msg/{parts[1]}" if len(parts) == 2 else msgtype


class Bag:
    """A bag opened for replay (use as a context manager).

    Args:
        path: Bag directory, storage file, or ``metadata.yaml``.
        strict: Refuse (:class:`InconsistentBagError`) a bag whose metadata disagrees with its
            storage instead of replaying the storage and reporting the findings.

    Raises:
        BagError: On open: missing path or files, unreadable or unsupported storage, a
            serialization format other than CDR, or (strict) an inconsistent bag.
    """

    def __init__(self, path: str | Path, *, strict: bool = False) -> None:
        self.path = Path(path)
        if self.path.name == METADATA_FILE:
            self.path = self.path.parent
        self.strict = strict
        self.metadata: BagMetadata | None = None
        self.files: list[StorageFile] = []
        self.topics: dict[str, TopicInfo] = {}
        self.consistency = ConsistencyReport(())
        self.storage_id = ""
        self._tmp: TemporaryDirectory[str] | None = None

    def __enter__(self) -> Bag:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    @property
    def message_count(self) -> int:
        """Messages the storage holds on all topics."""
        return sum(t.count for t in self.topics.values())

    def open(self) -> None:
        """Locate and open the storage, cross-check the metadata (see the class docstring)."""
        try:
            self._open()
        except BagError:
            self.close()
            raise
        except Exception as exc:  # whatever a corrupt file provokes still names the bag
            self.close()
            raise BagFormatError(f"{self.path}: {type(exc).__name__}: {exc}") from exc
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        """Close every storage file and drop decompressed copies (idempotent)."""
        for storage in self.files:
            storage.close()
        self.files = []
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None

    def _open(self) -> None:
        if not self.path.exists():
            raise BagError(f"{self.path}: no such bag (file or directory)")
        paths, message_compression = self._locate()
        for path in paths:
            readable = self._decompressed(path) if path.suffix == ".zstd" else path
            self.files.append(
                StorageFile(
                    path, readable, self.storage_id, message_compression=message_compression
                )
            )
        stored = self._stored_topics()
        self._check_serialization(stored)
        self.consistency = check(self.metadata, stored)
        if self.strict and not self.consistency.consistent and self.metadata is not None:
            raise InconsistentBagError(
                f"{self.path}: {self.consistency.verdict()}: "
                + "; ".join(str(f) for f in self.consistency.findings)
            )
        declared = {t.name: t for t in self.metadata.topics} if self.metadata else {}
        self.topics = {
            name: TopicInfo(
                name=name,
                msgtype=normalize_msgtype(topic.msgtype),
                recorded_msgtype=topic.msgtype,
                count=topic.count,
                offered_qos=topic.offered_qos
                or (declared[name].offered_qos if name in declared else ()),
            )
            for name, topic in stored.items()
        }

    def _locate(self) -> tuple[list[Path], bool]:
        """Storage files of the bag and whether payloads are zstd-compressed one by one."""
        if self.path.is_file():
            storage_id = storage_id_of(self.path)
            if storage_id is None:
                raise BagFormatError(
                    f"{self.path}: not a bag file (expected .db3, .mcap, .bag or .zstd of one)"
                )
            self.storage_id = storage_id
            return [self.path], False
        metadata_path = self.path / METADATA_FILE
        if metadata_path.exists():
            self.metadata = read_metadata(metadata_path)
            self.storage_id = self.metadata.storage_id
            if self.storage_id not in ("sqlite3", "mcap"):
                raise BagFormatError(
                    f"{metadata_path}: storage plugin {self.storage_id!r} is not supported"
                )
            files, missing = [], []
            for relative in self.metadata.relative_file_paths:
                self._check_inside(metadata_path, relative)
                candidates = (self.path / relative, self.path / PurePath(relative).name)
                found = next((c for c in candidates if c.is_file()), None)
                (files if found else missing).append(found or self.path / relative)
            if missing:
                raise BagFormatError(
                    f"{metadata_path}: storage file(s) listed but missing: "
                    + ", ".join(str(m) for m in missing)
                )
            if not files:
                raise BagFormatError(f"{metadata_path}: lists no storage files")
            return files, self.metadata.compression_mode == "message"
        files = sorted(p for p in self.path.iterdir() if p.is_file() and storage_id_of(p))
        if not files:
            raise BagFormatError(
                f"{self.path}: no {METADATA_FILE} and no storage file (.db3, .mcap, .bag)"
            )
        kinds = {storage_id_of(p) for p in files}
        if len(kinds) > 1:
            raise BagFormatError(
                f"{self.path}: no {METADATA_FILE} and storage files of several kinds "
                f"({', '.join(sorted(str(k) for k in kinds))}); open one file at a time"
            )
        self.storage_id = str(kinds.pop())
        return files, False

    def _check_inside(self, metadata_path: Path, relative: str) -> None:
        """Refuse a storage path that leaves the bag directory (absolute, ``..``, symlinked out)."""
        pure = PurePath(relative)
        if not relative or pure.is_absolute() or ".." in pure.parts:
            raise BagFormatError(
                f"{metadata_path}: storage path {relative!r} is not inside the bag "
                "(absolute paths and '..' are refused)"
            )
        if not (self.path / pure).resolve().is_relative_to(self.path.resolve()):
            raise BagFormatError(
                f"{metadata_path}: storage path {relative!r} leads outside the bag (a symlink)"
            )

    def _decompressed(self, path: Path) -> Path:
        """A zstd FILE-compressed storage file, decompressed (streamed, bounded: see
        :mod:`~origami_msgs_py.bagio.limits`) into a private temp directory."""
        if self._tmp is None:
            self._tmp = TemporaryDirectory(prefix="vicon_replay_")
        target = Path(self._tmp.name) / f"{len(self.files)}_{path.stem}"
        decompress_file_bounded(path, target)
        return target

    def _stored_topics(self) -> dict[str, StorageTopic]:
        stored: dict[str, StorageTopic] = {}
        for storage in self.files:
            for topic in storage.topics:
                seen = stored.get(topic.name)
                if seen is None:
                    stored[topic.name] = topic
                    continue
                if seen.msgtype != topic.msgtype:
                    raise BagFormatError(
                        f"{self.path}: topic {topic.name} is {seen.msgtype} in one file and "
                        f"{topic.msgtype} in {storage.path.name}"
                    )
                stored[topic.name] = StorageTopic(
                    seen.name,
                    seen.msgtype,
                    seen.serialization_format,
                    seen.offered_qos or topic.offered_qos,
                    seen.count + topic.count,
                )
        return stored

    def _check_serialization(self, stored: dict[str, StorageTopic]) -> None:
        formats = {(t.name, t.serialization_format, "storage") for t in stored.values()}
        if self.metadata is not None:
            formats |= {(t.name, t.serialization_format, METADATA_FILE) for t in self.metadata.topics}
        bad = sorted((f for f in formats if f[1] not in (CDR, ROS1_FORMAT)), key=str)
        if bad:
            listed = ", ".join(f"{name} is {fmt!r} in {where}" for name, fmt, where in bad)
            raise UnsupportedSerializationError(
                f"{self.path}: serialization format not supported (CDR only): {listed}"
            )

    def messages(
        self,
        topics: Collection[str] | None = None,
        start_ns: int | None = None,
        stop_ns: int | None = None,
    ) -> Generator[BagMessage, None, None]:
        """Stream messages of ``topics`` (default all) in log-time order across split files.

        ``start_ns`` is inclusive, ``stop_ns`` exclusive. Memory stays bounded by one storage
        chunk per file, whatever the bag's length.

        Raises:
            BagFormatError: A corrupt record; or, at the end of a pass over the whole time
                range, a topic that yielded a different number of messages than the storage
                index holds (a short read is never a silent end of the bag).
        """
        if not self.files and not self.topics:
            raise BagError(f"{self.path}: bag is not open")
        wanted = set(self.topics if topics is None else topics)
        span = self.time_range
        whole = span is not None and (start_ns is None or start_ns <= span[0]) and (
            stop_ns is None or stop_ns > span[1]
        )
        streams = [
            (BagMessage(*m) for m in storage.messages(wanted, start_ns, stop_ns))
            for storage in self.files
        ]
        read: Counter[str] = Counter()
        try:
            for message in heapq.merge(*streams, key=lambda m: m.stamp_ns):
                read[message.topic] += 1
                yield message
        except BagError:
            raise
        except Exception as exc:  # a comparison or merge fault from a corrupt record
            raise BagFormatError(f"{self.path}: {type(exc).__name__}: {exc}") from exc
        if whole and (
            short := [t for t in sorted(wanted) if t in self.topics and read[t] != self.topics[t].count]
        ):
            raise BagFormatError(
                f"{self.path}: short read: "
                + ", ".join(f"{t} yielded {read[t]} of {self.topics[t].count} indexed" for t in short)
                + " (corrupt index or chunk)"
            )

    @property
    def time_range(self) -> tuple[int, int] | None:
        """Log times (ns) of the first and the last stored message, ``None`` if there is none."""
        ranges = [r for storage in self.files if (r := storage.time_range) is not None]
        return (min(r[0] for r in ranges), max(r[1] for r in ranges)) if ranges else None
