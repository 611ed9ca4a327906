"""Contract topics in rosbag2 bags: the writer, and the reader of samples (over ``bagio``).

Bags are written as mcap with metadata version 9 (what ``ros2 bag`` on Jazzy writes), with the
contract's QoS recorded as the offered profile of each topic, so that plain rosbags, ``ros2 bag``
and ``vicon_replay`` read them with the same types and counts.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path
from types import TracebackType
from typing import Any

from rosbags.interfaces import Connection
from rosbags.rosbag2 import StoragePlugin, Writer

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


class ContractBagWriter:
    """Writes samples (or already serialized CDR bytes) to a new rosbag2 bag.

    Use as a context manager; the bag's ``metadata.yaml`` is written on exit, also when the
    block raises, so that everything written so far stays readable.

    Args:
        path: Bag directory to create (must not exist).
        subject: Vicon subject name used for the panel-pose topics.
        custom_data: String pairs for ``metadata.yaml``'s ``custom_data`` (e.g. provenance).
    """

    def __init__(
        self,
        path: str | Path,
        subject: str = contract.SUBJECT,
        custom_data: dict[str, str] | None = None,
    ) -> None:
        self.path = Path(path)
        self.subject = subject
        self._writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        for key, value in (custom_data or {}).items():  # metadata.yaml custom_data (strings)
            self._writer.set_custom_data(str(key), str(value))
        self._connections: dict[str, Connection] = {}
        self.counts: dict[str, int] = {}

    def __enter__(self) -> ContractBagWriter:
        self._writer.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        """Finish the bag (idempotent)."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None  # type: ignore[assignment]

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
            self._connections[topic] = self._writer.add_connection(
                topic,
                msgtype,
                typestore=typestore(),
                offered_qos_profiles=[qos.to_rosbags()],
            )
            self.counts[topic] = 0
        return self._connections[topic]

    def write_raw(self, topic: str, msgtype: str, stamp_ns: int, data: bytes) -> None:
        """Write CDR bytes received on ``topic`` with receive/log time ``stamp_ns``."""
        self._writer.write(self.connection(topic, msgtype), int(stamp_ns), data)
        self.counts[topic] += 1

    def write(
        self, sample: Sample, topic: str | None = None, log_time_ns: int | None = None
    ) -> None:
        """Write one sample on its contract topic (or ``topic``), logged at its stamp by default."""
        name = topic or default_topic(sample, self.subject)
        stamp = sample.stamp_ns if log_time_ns is None else log_time_ns
        self.write_raw(name, msgtype_of(sample), stamp, serialize(sample))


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
            yield message.topic, message.stamp_ns, _sample(
                deserialize(message.data, msgtype), message.topic, msgtype
            )


def _sample(msg: Any, topic: str, msgtype: str) -> Sample:
    panel = topic.rsplit("/", 1)[-1] if msgtype == "geometry_msgs/msg/TransformStamped" else None
    return from_message(msg, msgtype, panel=panel)
