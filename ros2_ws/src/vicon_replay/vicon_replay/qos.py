"""QoS of each replayed topic (ROS-free): override, else recorded, else the contract's.

Overrides use the file format of ``ros2 bag play --qos-profile-overrides-path``::

    /vicon/origami/P1:
      reliability: best_effort     # or reliable
      durability: transient_local  # or volatile
      history: keep_last
      depth: 10
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from origami_msgs_py import contract
from origami_msgs_py.contract import QosSpec
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosReliability


class QosOverrideError(ValueError):
    """A QoS override file that cannot be used (names the file and the entry)."""


def load_overrides(path: str | Path) -> dict[str, QosSpec]:
    """Parse a QoS override file (see the module docstring)."""
    path = Path(path)
    try:
        document = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise QosOverrideError(f"{path}: cannot read QoS overrides: {exc}") from exc
    if not isinstance(document, dict):
        raise QosOverrideError(f"{path}: expected a mapping of topic name to QoS policies")
    return {str(topic): _override(path, str(topic), entry) for topic, entry in document.items()}


def _override(path: Path, topic: str, entry: Any) -> QosSpec:
    if not isinstance(entry, dict):
        raise QosOverrideError(f"{path}: {topic}: expected a mapping of QoS policies")
    known = {"reliability", "durability", "history", "depth"}
    if unknown := sorted(set(entry) - known):
        raise QosOverrideError(f"{path}: {topic}: unsupported QoS policies {unknown}")
    base = contract_qos(topic)
    choices = {
        "reliability": {"reliable": True, "best_effort": False},
        "durability": {"transient_local": True, "volatile": False},
    }
    values = {"reliability": base.reliable, "durability": base.transient_local}
    for policy, options in choices.items():
        if policy in entry:
            value = str(entry[policy]).lower()
            if value not in options:
                raise QosOverrideError(
                    f"{path}: {topic}: {policy} {value!r} is not one of {sorted(options)}"
                )
            values[policy] = options[value]
    if str(entry.get("history", "keep_last")).lower() != "keep_last":
        raise QosOverrideError(f"{path}: {topic}: only history keep_last is supported")
    depth = int(entry.get("depth", base.depth))
    if depth < 1:
        raise QosOverrideError(f"{path}: {topic}: depth must be >= 1, got {depth}")
    return QosSpec(reliable=values["reliability"], transient_local=values["durability"], depth=depth)


def contract_qos(topic: str) -> QosSpec:
    """The contract's QoS of ``topic``, or the contract's stream QoS for a foreign topic."""
    try:
        return contract.topic_by_name(topic).qos
    except KeyError:
        return contract.STREAM_QOS


def recorded_qos(topic: str, profiles: Sequence[Qos]) -> QosSpec | None:
    """The QoS a bag recorded for ``topic``'s publishers, or ``None`` when it recorded none.

    Reliability and durability follow the first offered profile (unknown or system-default
    policies fall back to the contract's); the depth is the recorded KEEP_LAST depth when
    there is one, else the contract's.
    """
    if not profiles:
        return None
    first = profiles[0]
    base = contract_qos(topic)
    reliable = {
        QosReliability.RELIABLE: True,
        QosReliability.BEST_EFFORT: False,
    }.get(first.reliability, base.reliable)
    transient_local = {
        QosDurability.TRANSIENT_LOCAL: True,
        QosDurability.VOLATILE: False,
    }.get(first.durability, base.transient_local)
    depth = first.depth if first.history == QosHistory.KEEP_LAST and first.depth > 0 else base.depth
    return QosSpec(reliable=reliable, transient_local=transient_local, depth=depth)


def topic_qos(
    topic: str, profiles: Sequence[Qos], overrides: dict[str, QosSpec] | None = None
) -> QosSpec:
    """QoS to publish ``topic`` with: override, else recorded, else the contract's."""
    if overrides and topic in overrides:
        return overrides[topic]
    return recorded_qos(topic, profiles) or contract_qos(topic)


MAX_SCALED_DEPTH = 10_000
"""Upper bound of a rate-scaled history depth (messages), so that very high rates do not make
the middleware hold huge histories."""


def publisher_qos(qos: QosSpec, rate: float) -> QosSpec:
    """The QoS a replayed topic is published with: ``qos`` (recorded or the contract's) with
    the history of a stream's writer (:meth:`QosSpec.for_writer`), its KEEP_LAST depth
    multiplied by ``rate`` when > 1 (up to :data:`MAX_SCALED_DEPTH`).

    A history of ``depth`` messages covers ``depth / rate`` of recorded time; scaling keeps the
    time a slow reliable subscriber may lag behind the same as at the recorded rate."""
    qos = qos.for_writer()
    if rate <= 1.0:
        return qos
    depth = max(qos.depth, min(math.ceil(qos.depth * rate), MAX_SCALED_DEPTH))
    return QosSpec(qos.reliable, qos.transient_local, depth)
