"""QoS of replayed topics: overrides, else the bag's recorded profiles, else the contract's."""

from __future__ import annotations

from pathlib import Path

import pytest
from origami_msgs_py import contract
from origami_msgs_py.contract import QosSpec
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from vicon_replay.qos import (
    MAX_SCALED_DEPTH,
    QosOverrideError,
    load_overrides,
    publisher_qos,
    topic_qos,
)

P1 = contract.panel_pose_topic("P1").name
ZERO = QosTime(0, 0)


def recorded(reliability: QosReliability, durability: QosDurability, depth: int) -> Qos:
    return Qos(
        QosHistory.KEEP_LAST,
        depth,
        reliability,
        durability,
        ZERO,
        ZERO,
        QosLiveliness.AUTOMATIC,
        ZERO,
        False,
    )


def test_recorded_profile_wins_over_the_contract() -> None:
    profile = recorded(QosReliability.BEST_EFFORT, QosDurability.TRANSIENT_LOCAL, 5)
    assert topic_qos(P1, [profile]) == QosSpec(reliable=False, transient_local=True, depth=5)


def test_contract_fills_what_the_bag_does_not_say() -> None:
    assert topic_qos(P1, []) == contract.STREAM_QOS
    assert topic_qos(contract.RELEASE.name, []) == contract.LATCHED_QOS
    assert topic_qos("/foreign", []) == contract.STREAM_QOS
    unknown = Qos(
        QosHistory.UNKNOWN,
        0,
        QosReliability.UNKNOWN,
        QosDurability.UNKNOWN,
        ZERO,
        ZERO,
        QosLiveliness.AUTOMATIC,
        ZERO,
        False,
    )
    assert topic_qos(P1, [unknown]) == contract.STREAM_QOS


def test_override_file(tmp_path: Path) -> None:
    path = tmp_path / "qos.yaml"
    path.write_text(f"{P1}:\n  reliability: best_effort\n  depth: 3\n")
    overrides = load_overrides(path)
    profile = recorded(QosReliability.RELIABLE, QosDurability.VOLATILE, 50)
    assert topic_qos(P1, [profile], overrides) == QosSpec(False, False, 3)
    path.write_text(f"{P1}:\n  reliability: sometimes\n")
    with pytest.raises(QosOverrideError, match="sometimes"):
        load_overrides(path)
    path.write_text(f"{P1}:\n  deadline: 3\n")
    with pytest.raises(QosOverrideError, match="deadline"):
        load_overrides(path)


def test_a_stream_writer_keeps_a_backlog_scaled_with_rate_and_a_latched_topic_its_depth() -> None:
    backlog = contract.BACKLOG_DEPTH  # a reliable KEEP_LAST writer drops what is not yet acked
    stream = contract.STREAM_QOS
    assert publisher_qos(stream, 0.5) == QosSpec(stream.reliable, stream.transient_local, backlog)
    assert publisher_qos(stream, 1.5).depth == 1.5 * backlog  # the same lag of recorded time
    assert publisher_qos(stream, 1e6).depth == MAX_SCALED_DEPTH
    assert publisher_qos(contract.LATCHED_QOS, 1.0) == contract.LATCHED_QOS  # no late backlog
