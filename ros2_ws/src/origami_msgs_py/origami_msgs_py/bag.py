"""Contract topics in rosbag2 bags: the writer, and the reader of samples (over ``bagio``).

Bags are written as mcap with metadata version 9 (what ``ros2 bag`` on Jazzy writes), with the
contract's QoS recorded as the offered profile of each topic, so that plain rosbags, ``ros2 bag``
and ``vicon_replay`` read them with the same types and counts.

Durability (a recording may be killed at any moment): the writer closes an mcap chunk at least
every ``flush_period_s`` of wall time (and at 1 MiB), writes it whole to the file and rewrites
``metadata.yaml`` (atomically) to list exactly what the file holds. A SIGKILL therefore loses
at most the last period; the file then has no footer, and
:func:`origami_msgs_py.bagio.reindex.reindex_bag` (``vicon_bag_check --repair``) rebuilds it from
its complete chunks. A write that fails (disk full, a file-size limit) is cut back to the last
complete chunk and raised as one :class:`~origami_msgs_py.output_files.OutputError`.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterable, Iterator
from pathlib import Path
from types import TracebackType
from typing import Any

import yaml
from rosbags.interfaces import Connection, ConnectionExtRosbag2
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionMode
from rosbags.rosbag2.metadata import dump_qos_v9
from rosbags.rosbag2.storage_mcap import McapWriter

from origami_msgs_py import contract
from origami_msgs_py.bagio import Bag
from origami_msgs_py.convert import (
    Sample,
    deserialize,
    from_message,
    msgtype_of,
    serialize,
    typestore,
)
from origami_msgs_py.output_files import OutputError, output_error, write_text

METADATA_VERSION = 9


class _WholeWrites:
    """An unbuffered file that writes every byte or raises (``os.write`` may write part of a
    buffer, e.g. at a file-size limit, and rosbags ignores the count), and knows where the
    last complete record ended."""

    def __init__(self, fd: int, position: int) -> None:
        self.fd = fd
        self.position = position

    def write(self, data: bytes | memoryview) -> int:
        view = memoryview(data).cast("B")
        while view:
            written = os.write(self.fd, view)
            view = view[written:]
            self.position += written
        return len(data)

    def tell(self) -> int:
        return self.position

    def truncate(self, size: int) -> None:
        os.ftruncate(self.fd, size)
        os.lseek(self.fd, size, os.SEEK_SET)
        self.position = size

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1


class _DurableMcapWriter(McapWriter):
    """rosbags' mcap storage writing whole records straight to the file (no user-space
    buffer: what :meth:`close_chunk` wrote is in the file, which a SIGKILL does not undo)."""

    def __init__(self, path: Path, compression: CompressionMode) -> None:
        super().__init__(path, compression)  # creates the file (O_EXCL) and writes the header
        self.bio.flush()
        position = self.bio.tell()
        fd = os.dup(self.bio.fileno())
        self.bio.close()
        self.bio: Any = _WholeWrites(fd, position)

    def abort(self) -> None:
        self.bio.close()


class _DurableWriter(Writer):
    STORAGE_PLUGINS = {StoragePlugin.MCAP: _DurableMcapWriter}  # noqa: RUF012 (rosbags' API)


class ContractBagWriter:
    """Writes samples (or already serialized CDR bytes) to a new rosbag2 bag.

    Use as a context manager; the bag's footer and ``metadata.yaml`` are written on exit, also
    when the block raises, so that everything written so far stays readable.

    Args:
        path: Bag directory to create (must not exist).
        subject: Vicon subject name used for the panel-pose topics.
        custom_data: String pairs for ``metadata.yaml``'s ``custom_data`` (e.g. provenance).
        flush_period_s: Close a chunk and refresh ``metadata.yaml`` at least this often (s of
            wall time, checked on each write and by :meth:`flush`); None: only at 1 MiB chunks.

    Raises:
        OutputError: the bag cannot be created or written (exists, disk full, permission).
    """

    def __init__(
        self,
        path: str | Path,
        subject: str = contract.SUBJECT,
        custom_data: dict[str, str] | None = None,
        flush_period_s: float | None = None,
    ) -> None:
        self.path = Path(path)
        self.subject = subject
        self.flush_period_s = flush_period_s
        self._writer: _DurableWriter | None = _DurableWriter(
            self.path, version=METADATA_VERSION, storage_plugin=StoragePlugin.MCAP
        )
        for key, value in (custom_data or {}).items():  # metadata.yaml custom_data (strings)
            self._writer.set_custom_data(str(key), str(value))
        self._connections: dict[str, Connection] = {}
        self.counts: dict[str, int] = {}
        """Messages written per topic (after a failure: the messages the file holds)."""
        self._flushed_counts: dict[str, int] = {}
        """Messages per topic in complete chunks of the file."""
        self._last_flush = time.monotonic()
        self.failure: OutputError | None = None
        """The write error that stopped this bag (the file keeps every complete chunk)."""

    def __enter__(self) -> ContractBagWriter:
        if self.path.exists() or self.path.is_symlink():
            raise OutputError(self.path, "exists; a bag is never written over another")
        try:
            assert self._writer is not None
            self._writer.open()
        except OSError as exc:
            raise output_error(self.path, exc) from exc
        self._write_metadata()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    @property
    def _storage(self) -> _DurableMcapWriter:
        assert self._writer is not None and self._writer.storage is not None
        return self._writer.storage  # type: ignore[return-value]

    def close(self) -> None:
        """Finish the bag: last chunk, mcap summary and footer, ``metadata.yaml`` (idempotent).

        Raises:
            OutputError: the end could not be written; the bag keeps every complete chunk
                (``vicon_bag_check --repair`` finishes it).
        """
        writer, self._writer = self._writer, None
        if writer is None or writer.storage is None:
            return
        storage: _DurableMcapWriter = writer.storage  # type: ignore[assignment]
        good = storage.bio.tell()
        if self.failure is not None:  # do not retry what failed; the bag is what the file holds
            self._forget_pending(writer, storage)
        try:
            writer.close()
        except OSError as exc:
            if storage.bio.fd >= 0:  # the summary did not fit: back to the complete chunks
                storage.bio.truncate(good)
                storage.bio.close()
            self.failure = self.failure or output_error(self.path, exc)
            self._write_metadata(writer, best_effort=True)
            raise OutputError(
                self.path,
                f"{self.failure.reason}; the bag keeps its complete chunks, "
                "`vicon_bag_check --repair` finishes it",
            ) from exc

    def _forget_pending(self, writer: Writer, storage: _DurableMcapWriter) -> None:
        """Drop the chunk that failed to write: counts and statistics say what the file holds."""
        storage.chunk.msgs.clear()
        storage.chunk.bio.seek(0)
        storage.chunk.bio.truncate()
        self.counts = dict(self._flushed_counts)
        for connection in writer.connections:
            flushed = self._flushed_counts.get(connection.topic, 0)
            writer.counts[connection.id] = storage.channel_stats[connection.id] = flushed

    def flush(self) -> None:
        """Write the pending chunk whole and refresh ``metadata.yaml``: a SIGKILL from here on
        loses nothing written so far.

        Raises:
            OutputError: the chunk could not be written (the file is cut back to the last
                complete chunk and the bag takes no more messages).
        """
        if self._writer is None or self.failure is not None:
            return
        storage = self._storage
        if storage.chunk.msgs:
            good = storage.bio.tell()
            try:  # no fsync: the kernel keeps a written chunk through a SIGKILL, and an fsync
                storage.close_chunk()  # on a busy disk can stall the recorder for seconds
            except OSError as exc:
                self._fail(good, exc)
        self._flushed_counts = dict(self.counts)
        self._write_metadata()
        # Counted from the end: a flush slower than the period (a loaded machine) must not make
        # every following message flush again.
        self._last_flush = time.monotonic()

    def _fail(self, good: int, exc: OSError) -> None:
        self._storage.bio.truncate(good)
        self.failure = output_error(self.path, exc)
        self._write_metadata(best_effort=True)
        raise self.failure from exc

    def connection(
        self, topic: str, msgtype: str, qos: contract.QosSpec | None = None
    ) -> Connection:
        """The bag connection of ``topic``, added on first use with the contract's QoS."""
        if topic not in self._connections:
            if qos is None:
                try:
                    qos = contract.topic_by_name(topic, self.subject).qos
                except KeyError:
                    qos = contract.STREAM_QOS
            assert self._writer is not None
            self._connections[topic] = self._writer.add_connection(
                topic,
                msgtype,
                typestore=typestore(),
                offered_qos_profiles=[qos.to_rosbags()],
            )
            self.counts[topic] = 0
        return self._connections[topic]

    def write_raw(self, topic: str, msgtype: str, stamp_ns: int, data: bytes) -> None:
        """Write CDR bytes received on ``topic`` with receive/log time ``stamp_ns``.

        Raises:
            OutputError: the bag failed (now or earlier); see :attr:`failure`.
        """
        if self.failure is not None:
            raise self.failure
        assert self._writer is not None, "bag is closed"
        good = self._storage.bio.tell()
        try:
            self._writer.write(self.connection(topic, msgtype), int(stamp_ns), data)
        except OSError as exc:  # a full 1 MiB chunk went to the file and failed
            self._fail(good, exc)
        self.counts[topic] += 1
        if not self._storage.chunk.msgs:  # this message closed a full chunk: all are in the file
            self._flushed_counts = dict(self.counts)
        if (
            self.flush_period_s is not None
            and time.monotonic() - self._last_flush >= self.flush_period_s
        ):
            self.flush()

    def write(
        self, sample: Sample, topic: str | None = None, log_time_ns: int | None = None
    ) -> None:
        """Write one sample on its contract topic (or ``topic``), logged at its stamp by default."""
        name = topic or default_topic(sample, self.subject)
        stamp = sample.stamp_ns if log_time_ns is None else log_time_ns
        self.write_raw(name, msgtype_of(sample), stamp, serialize(sample))

    def _write_metadata(self, writer: Writer | None = None, best_effort: bool = False) -> None:
        """``metadata.yaml`` of what the file holds now (the chunks written so far)."""
        writer = writer or self._writer
        if writer is None:
            return
        counts = self._flushed_counts
        try:
            write_text(
                self.path / "metadata.yaml",
                bag_metadata_yaml(writer, self.path.name + ".mcap", counts),
                overwrite=True,
                sync=False,  # refreshed on every flush
            )
        except OutputError:
            if not best_effort:
                raise


def bag_metadata_yaml(writer: Writer, storage_file: str, counts: dict[str, int]) -> str:
    """``metadata.yaml`` (version 9, as rosbags writes it) for ``counts`` messages per topic."""
    stamps = [writer.min_timestamp, writer.max_timestamp] if sum(counts.values()) else [0, 0]
    start, duration, total = stamps[0], max(0, stamps[1] - stamps[0]), sum(counts.values())
    document = {
        "rosbag2_bagfile_information": {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "relative_file_paths": [storage_file],
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": total,
            "topics_with_message_count": [
                {
                    "topic_metadata": {
                        "name": c.topic,
                        "type": c.msgtype,
                        "serialization_format": c.ext.serialization_format,
                        "offered_qos_profiles": dump_qos_v9(list(c.ext.offered_qos_profiles)),
                        "type_description_hash": c.digest,
                    },
                    "message_count": counts.get(c.topic, 0),
                }
                for c in writer.connections
                if isinstance(c.ext, ConnectionExtRosbag2)
            ],
            "compression_format": "",
            "compression_mode": "",
            "files": [
                {
                    "path": storage_file,
                    "starting_time": {"nanoseconds_since_epoch": start},
                    "duration": {"nanoseconds": duration},
                    "message_count": total,
                }
            ],
            "custom_data": dict(writer.custom_data) or None,
            "ros_distro": "rosbags",
        }
    }
    # libyaml's emitter: refreshed on every flush, and ruamel's pure-Python one takes 20x as long
    # (0.3 s for a comparison bag's 20 topics on a loaded machine, longer than a flush period)
    return yaml.dump(document, Dumper=yaml.CSafeDumper, default_flow_style=False, sort_keys=True)


def default_topic(sample: Sample, subject: str = contract.SUBJECT) -> str:
    """The contract topic a sample is published on when no other is given."""
    from origami_msgs_py.samples import MarkerFrame, PanelPose

    if isinstance(sample, PanelPose):
        return contract.panel_pose_topic(sample.panel, subject, sample.source).name
    if isinstance(sample, MarkerFrame):
        return contract.MARKERS.name
    raise ValueError(f"a {type(sample).__name__} can go on several topics; pass topic= explicitly")


def read_samples(
    path: str | Path, topics: Iterable[str] | None = None
) -> Iterator[tuple[str, int, Sample]]:
    """Yield ``(topic, log_time_ns, sample)`` for contract topics of a bag, in log-time order.

    Reads through the suite's one bag reader (:class:`~origami_msgs_py.bagio.Bag`), so every tool
    sees the same messages from the same bag: split, compressed, or without ``metadata.yaml``
    (a recording killed before it was closed). Raises :class:`~origami_msgs_py.bagio.BagError`.
    """
    with Bag(path) as bag:
        wanted = [t for t in bag.topics if topics is None or t in set(topics)]
        for message in bag.messages(wanted):
            msgtype = bag.topics[message.topic].msgtype
            yield (
                message.topic,
                message.stamp_ns,
                _sample(deserialize(message.data, msgtype), message.topic, msgtype),
            )


def _sample(msg: Any, topic: str, msgtype: str) -> Sample:
    panel = topic.rsplit("/", 1)[-1] if msgtype == "geometry_msgs/msg/TransformStamped" else None
    return from_message(msg, msgtype, panel=panel)
