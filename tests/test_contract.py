"""The topic contract: converters round-trip, bags read back with plain rosbags, two processes agree."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter, read_samples
from origami_msgs_py.convert import (
    InvalidSampleError,
    deserialize,
    from_message,
    msgtype_of,
    rclpy_class,
    serialize,
    to_message,
    to_rclpy,
)
from origami_msgs_py.samples import (
    Energy,
    HingeStates,
    MarkerFrame,
    Metrics,
    PanelMeshes,
    PanelPose,
    Pose,
    Twist,
)
from rosbags.highlevel import AnyReader

HERE = Path(__file__).parent
RNG = np.random.default_rng(20261213)


def _pose() -> Pose:
    q = RNG.normal(size=4)
    return Pose(RNG.normal(size=3), q / np.linalg.norm(q))


def _panel(topic: str) -> str | None:
    spec = contract.topic_by_name(topic)
    return topic.rsplit("/", 1)[-1] if spec.msgtype.endswith("TransformStamped") else None


def one_of_each() -> list[tuple[str, object]]:
    """A (topic, sample) pair for every contract topic except /clock."""
    stamp = 1_700_000_000_123_456_789
    states = HingeStates(stamp, RNG.normal(size=7), RNG.normal(size=7), RNG.normal(size=7))
    pairs: list[tuple[str, object]] = [
        (contract.panel_pose_topic(p).name, PanelPose(stamp, p, _pose())) for p in contract.PANELS
    ]
    pairs += [
        (
            contract.panel_pose_topic(p, source="predicted").name,
            PanelPose(stamp, p, _pose(), source="predicted"),
        )
        for p in contract.PANELS
    ]
    pairs += [
        (
            contract.MARKERS.name,
            MarkerFrame(stamp, ("origami:P1_a", "origami:P2_b"), RNG.normal(size=(2, 3))),
        ),
        (contract.MEASURED_HINGE_STATES.name, states),
        (contract.RELEASE.name, HingeStates(stamp, RNG.normal(size=7))),
        (contract.PREDICTED_HINGE_STATES.name, states),
        (
            contract.PREDICTED_CONSTRAINT_VIOLATION.name,
            Twist(stamp, RNG.normal(size=3), RNG.normal(size=3)),
        ),
        (
            contract.PREDICTED_CONSTRAINT_VIOLATION_RATE.name,
            Twist(stamp, RNG.normal(size=3), RNG.normal(size=3)),
        ),
        (
            contract.PREDICTED_ROOT_TWIST.name,
            Twist(
                stamp,
                RNG.normal(size=3),
                RNG.normal(size=3),
                frame_id=contract.PREDICTED_ROOT_TWIST.frame_id,
            ),
        ),
        (contract.PREDICTED_ENERGY.name, Energy(stamp, 0.25, 0.125)),
        (contract.RESIDUALS.name, HingeStates(stamp, RNG.normal(size=7))),
        (
            contract.POSE_ERRORS.name,
            HingeStates(stamp, RNG.normal(size=2), names=("P1/position", "P1/orientation")),
        ),
        (contract.METRICS.name, Metrics(stamp, {"deployment_time_s": 0.61, "rmse_rad": 1e-3})),
    ]
    pairs += [
        (
            contract.panel_mesh_topic(source).name,
            PanelMeshes(
                stamp,
                poses={p: _pose() for p in contract.PANELS},
                triangles={p: RNG.normal(size=(2, 3, 3)) for p in contract.PANELS},
                color=(0, 114, 178, 200),
                source=source,
            ),
        )
        for source in (contract.MEASURED_SOURCE, contract.PREDICTED_SOURCE)
    ]
    return pairs


def assert_same(a: object, b: object) -> None:
    """Field-by-field equality of two samples (arrays exactly equal)."""
    assert type(a) is type(b)
    for key, value in vars(a).items():
        other = vars(b)[key]
        if isinstance(value, Pose):
            assert_same(value, other)
        elif isinstance(value, dict):
            assert value.keys() == other.keys()
            for k in value:
                if isinstance(value[k], Pose):
                    assert_same(value[k], other[k])
                elif isinstance(value[k], np.ndarray):
                    np.testing.assert_array_equal(value[k], other[k])
                else:
                    assert value[k] == other[k]
        elif isinstance(value, np.ndarray):
            np.testing.assert_array_equal(value, other)
        else:
            assert value == other, key


def test_every_contract_topic_is_covered() -> None:
    covered = {topic for topic, _ in one_of_each()}
    expected = {spec.name for spec in contract.all_topics()} - {
        spec.name for spec in contract.GRAPH_TOPICS
    }
    assert covered == expected


@pytest.mark.parametrize(
    ("topic", "sample"), one_of_each(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_cdr_round_trip(topic: str, sample: object) -> None:
    spec = contract.topic_by_name(topic)
    assert msgtype_of(sample) == spec.msgtype
    back = from_message(
        deserialize(serialize(sample), spec.msgtype), spec.msgtype, panel=_panel(topic)
    )
    assert_same(sample, back)
    # The rclpy message built from the same bytes converts back to the same sample too.
    assert_same(sample, from_message(to_rclpy(sample), spec.msgtype, panel=_panel(topic)))


def test_invalid_samples_are_never_published() -> None:
    nan_pose = PanelPose(1, "P1", Pose([np.nan, 0, 0], [0, 0, 0, 1]))
    with pytest.raises(InvalidSampleError, match="P1"):
        to_message(nan_pose)
    with pytest.raises(InvalidSampleError):
        to_message(PanelPose(1, "P2", Pose([0, 0, 0], [0, 0, 0, 0])))  # not a rotation
    frame = MarkerFrame(1, ("s:a", "s:b", "s:c"), [[0, 0, 0], [np.nan] * 3, [1, 2, 3]])
    markers = to_message(frame).markers
    assert [m.text for m in markers] == ["a", "c"]  # the occluded one is absent, not zero
    assert [m.id for m in markers] == [0, 2]


def test_bag_reads_back_with_plain_rosbags(tmp_path: Path) -> None:
    pairs = one_of_each() * 3
    with ContractBagWriter(tmp_path / "bag") as writer:
        for topic, sample in pairs:
            writer.write(sample, topic=topic)
    expected_counts: dict[str, int] = {}
    for topic, _ in pairs:
        expected_counts[topic] = expected_counts.get(topic, 0) + 1
    with AnyReader([tmp_path / "bag"]) as reader:  # plain rosbags, its own default typestore
        types = {c.topic: c.msgtype for c in reader.connections}
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert sum(1 for _ in reader.messages()) == len(pairs)
    assert types == {t: contract.topic_by_name(t).msgtype for t in expected_counts}
    assert counts == expected_counts
    back = list(read_samples(tmp_path / "bag"))
    assert len(back) == len(pairs)


@pytest.mark.ros
def test_two_processes_round_trip_every_topic(ros_graph) -> None:
    echo = ros_graph.start([sys.executable, HERE / "helpers" / "echo_node.py"], "echo")
    node = ros_graph.node("contract_probe")
    pairs = one_of_each()
    received: dict[str, object] = {}
    publishers, subscriptions = {}, []
    for topic, _ in pairs:
        spec = contract.topic_by_name(topic)
        cls = rclpy_class(spec.msgtype)
        publishers[topic] = node.create_publisher(cls, topic, spec.qos.to_rclpy())

        def keep(msg: object, topic: str = topic, msgtype: str = spec.msgtype) -> None:
            received[topic] = from_message(msg, msgtype, panel=_panel(topic))

        subscriptions.append(
            node.create_subscription(cls, "/echo" + topic, keep, spec.qos.to_rclpy())
        )

    # Every stream matched on both sides, ours and the echo's (its readiness reports): a
    # reader that has not yet matched a writer drops what arrives, and our own counts alone
    # (both directions, as this waited before) lost a latched mesh message on a fresh clone.
    ros_graph.wait_until_matched(["contract_echo"], timeout=60.0)
    for topic, sample in pairs:
        publishers[topic].publish(to_rclpy(sample))
    assert ros_graph.spin_until(lambda: len(received) == len(pairs), timeout=30.0), (
        sorted(set(dict(pairs)) - set(received)),
        ros_graph.log("echo"),
    )
    for topic, sample in pairs:
        assert_same(sample, received[topic])
    assert echo.poll() is None
