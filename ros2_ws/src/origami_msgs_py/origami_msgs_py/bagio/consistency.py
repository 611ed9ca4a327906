"""Cross-check of ``metadata.yaml`` against what the storage files hold.

rosbags' ``DirectoryReader`` matches every metadata topic with the storage topic of the same
name, type, serialization format and offered QoS; when one of them differs it opens the bag
without error and yields **no message** for that topic. ``ros2 bag`` plays such bags from the
storage. This module finds every such disagreement (and count mismatches) so that a bag is never
replayed as silently empty: :class:`~origami_msgs_py.bagio.reader.Bag` replays the storage and reports
the findings, or refuses the bag when asked to be strict.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum

from rosbags.interfaces import Qos, QosTime

from origami_msgs_py.bagio.metadata import BagMetadata
from origami_msgs_py.bagio.storage import StorageTopic


class Kind(Enum):
    """What disagrees."""

    NO_METADATA = "no metadata.yaml"
    COUNT = "message count"
    TOTAL_COUNT = "total message count"
    TYPE = "message type"
    SERIALIZATION = "serialization format"
    QOS = "offered QoS"
    ONLY_IN_METADATA = "topic only in metadata"
    ONLY_IN_STORAGE = "topic only in storage"


@dataclass(frozen=True)
class Finding:
    """One disagreement.

    Attributes:
        kind: What disagrees.
        topic: The topic concerned (``None`` for bag-wide findings).
        metadata: The value ``metadata.yaml`` claims (as text).
        storage: The value the storage holds (as text).
        hides_messages: True when plain rosbags yields none of this topic's stored messages
            because of it (a type, format or QoS mismatch on a topic with messages).
    """

    kind: Kind
    topic: str | None
    metadata: str
    storage: str
    hides_messages: bool = False

    def __str__(self) -> str:
        where = f"{self.topic}: " if self.topic else ""
        text = f"{where}{self.kind.value}: metadata {self.metadata}; storage {self.storage}"
        return text + (" (plain rosbags yields 0 messages here)" if self.hides_messages else "")


@dataclass(frozen=True)
class ConsistencyReport:
    """All findings of one bag; empty when metadata and storage agree."""

    findings: tuple[Finding, ...]

    @property
    def consistent(self) -> bool:
        """True when there is nothing to report."""
        return not self.findings

    @property
    def hidden_messages(self) -> bool:
        """True when plain rosbags would silently yield fewer messages than the storage holds."""
        return any(f.hides_messages for f in self.findings)

    def verdict(self) -> str:
        """One line: ``consistent`` or what disagrees."""
        if self.consistent:
            return "consistent: metadata.yaml matches the storage"
        if all(f.kind is Kind.NO_METADATA for f in self.findings):
            return "no metadata.yaml: topics and counts indexed from the storage"
        kinds = sorted({f.kind.value for f in self.findings})
        what = "INCONSISTENT" if self.hidden_messages else "inconsistent"
        return f"{what}: {', '.join(kinds)} differ; replaying what the storage holds"


def check(metadata: BagMetadata | None, storage: Mapping[str, StorageTopic]) -> ConsistencyReport:
    """Compare ``metadata`` (``None`` for a bag without one) with the storage topics."""
    stored_total = sum(t.count for t in storage.values())
    if metadata is None:
        return ConsistencyReport(
            (Finding(Kind.NO_METADATA, None, "absent", f"{stored_total} messages indexed"),)
        )
    findings: list[Finding] = []
    declared = {t.name: t for t in metadata.topics}
    for name, meta in declared.items():
        stored = storage.get(name)
        if stored is None:
            findings.append(Finding(Kind.ONLY_IN_METADATA, name, f"{meta.count} messages", "none"))
            continue
        hides = stored.count > 0
        if meta.msgtype != stored.msgtype:
            findings.append(Finding(Kind.TYPE, name, meta.msgtype, stored.msgtype, hides))
        if meta.serialization_format != stored.serialization_format:
            findings.append(
                Finding(
                    Kind.SERIALIZATION,
                    name,
                    meta.serialization_format,
                    stored.serialization_format,
                    hides,
                )
            )
        if meta.offered_qos != stored.offered_qos:
            claimed, held = _qos_difference(meta.offered_qos, stored.offered_qos)
            findings.append(Finding(Kind.QOS, name, claimed, held, hides))
        if meta.count != stored.count:
            findings.append(Finding(Kind.COUNT, name, str(meta.count), str(stored.count)))
    for name, stored in storage.items():
        if name not in declared:
            findings.append(
                Finding(Kind.ONLY_IN_STORAGE, name, "absent", f"{stored.count} messages")
            )
    if metadata.message_count != stored_total:
        findings.append(
            Finding(Kind.TOTAL_COUNT, None, str(metadata.message_count), str(stored_total))
        )
    return ConsistencyReport(tuple(findings))


def _qos_difference(claimed: tuple[Qos, ...], held: tuple[Qos, ...]) -> tuple[str, str]:
    """Short texts of only what differs between two lists of offered QoS profiles."""
    if len(claimed) != len(held) or not claimed:
        return f"{len(claimed)} profile(s)", f"{len(held)} profile(s)"
    left, right = [], []
    for index, (a, b) in enumerate(zip(claimed, held, strict=True)):
        for field in Qos._fields:
            x, y = getattr(a, field), getattr(b, field)
            if x != y:
                prefix = f"[{index}]." if len(claimed) > 1 else ""
                left.append(f"{prefix}{field}={_policy(x)}")
                right.append(f"{prefix}{field}={_policy(y)}")
    return ", ".join(left), ", ".join(right)


def _policy(value: object) -> str:
    if isinstance(value, QosTime):
        return f"{value.sec}s{value.nsec}ns"
    return value.name.lower() if isinstance(value, Enum) else str(value)
