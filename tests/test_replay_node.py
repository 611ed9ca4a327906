"""The vicon_replay node in its own process, received in this one: counts, bytes, order, timing
behaviours (rate, pause, step, seek, loop, offset, /clock), release and bad input.

Test bags are synthetic, made here with ``ContractBagWriter`` (seeded): four panels at 100 Hz
that stay folded and then deploy (fold angles growing as 0.5 * alpha * (t - t_r)^2 after the
release at ``RELEASE_S``).
"""

from __future__ import annotations

import json
import signal
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.bagio import Bag
from origami_msgs_py.convert import deserialize, rclpy_class, serialize, stamp_to_ns, typestore
from origami_msgs_py.samples import PanelPose, Pose
from scipy.spatial.transform import Rotation
from scipy.stats import theilslopes

pytestmark = pytest.mark.ros

T0 = 1_700_000_000_000_000_000
PERIOD = 10_000_000
RELEASE_S = 0.6
NAN_FRAME = 25
STALE_FRAME = 50
PANELS = contract.PANELS
TOPICS = [contract.panel_pose_topic(p).name for p in PANELS]
AXES = {"P1": [1.0, 0.0, 0.0], "P2": [0.0, 1.0, 0.0], "P3": [0.7071, 0.7071, 0.0]}


def deployment_bag(path: Path, frames: int = 100, seed: int = 1) -> Path:
    """Synthetic Vicon bag (see the module docstring); frame NAN_FRAME of P2 is NaN."""
    rng = np.random.default_rng(seed)
    store = typestore()
    msgtype = "geometry_msgs/msg/TransformStamped"
    with ContractBagWriter(path) as writer:
        for k in range(frames):
            t = k * PERIOD / 1e9
            angle = 0.5 * 40.0 * max(t - RELEASE_S, 0.0) ** 2
            stamp = T0 + k * PERIOD
            for panel in PANELS:
                axis = np.array(AXES.get(panel, [0.0, 0.0, 1.0]))
                turn = angle if panel != "P4" else 0.0
                rotation = Rotation.from_rotvec(axis * (0.3 + turn))
                noise = Rotation.from_rotvec(rng.normal(scale=5e-4, size=3))
                pose = Pose(
                    rng.normal(scale=1e-4, size=3) + axis * 0.2, (rotation * noise).as_quat()
                )
                sample = PanelPose(stamp, panel, pose)
                if panel == "P2" and k == NAN_FRAME:
                    message = store.deserialize_cdr(serialize(sample), msgtype)
                    message.transform.translation.x = float("nan")
                    data = bytes(store.serialize_cdr(message, msgtype))
                    writer.write_raw(contract.panel_pose_topic(panel).name, msgtype, stamp, data)
                else:
                    writer.write(sample)
            if k == STALE_FRAME:  # a glitch: P4 again, with the header stamp of frame 10
                stale = PanelPose(T0 + 10 * PERIOD, "P4", Pose([0.0, 0.0, 0.2], [0, 0, 0, 1]))
                writer.write(stale, log_time_ns=stamp + 1)
    return path


def start_replay(ros_graph: Any, bag: Path, name: str = "replay", **params: Any) -> Any:
    args = [sys.executable, "-m", "vicon_replay.nodes.replay_node", "--ros-args"]
    for key, value in {"bag": str(bag), **params}.items():
        text = json.dumps(value) if isinstance(value, list) else str(value)
        args += ["-p", f"{key}:={text.lower() if isinstance(value, bool) else text}"]
    return ros_graph.start(args, name)


class Receiver:
    """Raw subscriptions in the test's own context, each message with its DDS source timestamp
    (the replay's write time, system clock, s): a test process starved by a busy machine takes
    its messages late and in bursts, which its own receive times would read as a wrong rate."""

    def __init__(self, ros_graph: Any, topics: dict[str, Any]) -> None:
        self.node = ros_graph.node("replay_probe")
        self.received: dict[str, list[tuple[float, bytes]]] = {t: [] for t in topics}
        self.subscriptions = []
        for topic, spec in topics.items():

            def keep(data: bytes, info: dict[str, Any], topic: str = topic) -> None:
                self.received[topic].append((info["source_timestamp"] / 1e9, data))

            self.subscriptions.append(
                self.node.create_subscription(
                    rclpy_class(spec.msgtype), topic, keep, spec.qos.for_reader().to_rclpy(), raw=True
                )
            )

    def call(self, ros_graph: Any, service: str, srv_type: Any = None, **fields: Any) -> Any:
        from std_srvs.srv import Trigger

        client = self.node.create_client(srv_type or Trigger, f"/vicon_replay/{service}")
        assert ros_graph.spin_until(client.service_is_ready, timeout=20.0), service
        request = (srv_type or Trigger).Request(**fields)
        future = client.call_async(request)
        assert ros_graph.spin_until(future.done, timeout=20.0), service
        return future.result()

    def set_parameter(self, ros_graph: Any, name: str, value: float) -> None:
        from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
        from rcl_interfaces.srv import SetParameters

        client = self.node.create_client(SetParameters, "/vicon_replay/set_parameters")
        assert ros_graph.spin_until(client.service_is_ready, timeout=20.0)
        value_msg = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
        future = client.call_async(
            SetParameters.Request(parameters=[Parameter(name=name, value=value_msg)])
        )
        assert ros_graph.spin_until(future.done, timeout=20.0)
        assert future.result().results[0].successful


def pose_specs() -> dict[str, Any]:
    return {t: contract.topic_by_name(t) for t in TOPICS}


def playback_rate(sent_s: np.ndarray, bag_ns: np.ndarray) -> float:
    """Bag seconds played per wall second: the inverse Theil-Sen slope of the write time (s)
    against bag time. The median of pairwise slopes ignores a few messages written late (the
    replay preempted on a busy machine) that a first-to-last span would count as a slow replay."""
    slope = theilslopes(np.asarray(sent_s), np.asarray(bag_ns) / 1e9).slope
    return float(1.0 / slope)


def stamps(
    items: list[tuple[float, bytes]], msgtype: str = "geometry_msgs/msg/TransformStamped"
) -> list[int]:
    out = []
    for _, data in items:
        out.append(stamp_to_ns(deserialize(data, msgtype).header.stamp))
    return out


def _last_clock_ns(receiver: Receiver) -> int:
    """The last /clock value received (ns)."""
    data = receiver.received[contract.CLOCK.name][-1][1]
    return stamp_to_ns(deserialize(data, contract.CLOCK.msgtype).clock)


def test_every_message_arrives_byte_equal_in_order_with_clock_and_release(
    ros_graph, tmp_path
) -> None:
    bag = deployment_bag(tmp_path / "bag")
    topics = {
        **pose_specs(),
        contract.MEASURED_HINGE_STATES.name: contract.MEASURED_HINGE_STATES,
        contract.RELEASE.name: contract.RELEASE,
        contract.CLOCK.name: contract.CLOCK,
    }
    receiver = Receiver(ros_graph, topics)
    summary = tmp_path / "summary.json"
    start_replay(ros_graph, bag, rate=2.0, start_paused=True, summary_file=str(summary))
    ros_graph.wait_until_matched(["vicon_replay"])
    assert receiver.call(ros_graph, "resume").success
    assert ros_graph.spin_until(summary.exists, timeout=30.0), ros_graph.log("replay")
    published = {t: c["published"] for t, c in json.loads(summary.read_text())["topics"].items()}
    # What the replay published and is still in flight arrives: wait for it, not a fixed time.
    derived = {contract.MEASURED_HINGE_STATES.name: 99, contract.RELEASE.name: 1}  # see below
    assert ros_graph.spin_until(
        lambda: all(len(receiver.received[t]) >= published[t] for t in TOPICS)
        and all(len(receiver.received[t]) >= n for t, n in derived.items()),
        timeout=10.0,
    ), (published, {t: len(v) for t, v in receiver.received.items()})
    with Bag(bag) as b:
        recorded = {t: [m.data for m in b.messages([t])] for t in TOPICS}
    for topic in TOPICS:
        got = [data for _, data in receiver.received[topic]]
        expected = [
            d
            for d in recorded[topic]
            if not (topic.endswith("P2") and d == recorded[topic][NAN_FRAME])
        ]
        assert got == expected, topic  # every valid message, byte for byte, in recorded order
    assert len(receiver.received[TOPICS[1]]) == 99  # the NaN pose is not published
    report = json.loads(summary.read_text())
    assert report["topics"][TOPICS[1]]["skipped"] == {
        "invalid pose (NaN or non-unit quaternion)": 1
    }
    # one derived hinge state per complete frame (the NaN frame is incomplete)
    hinge = receiver.received[contract.MEASURED_HINGE_STATES.name]
    assert len(hinge) == 99
    # latched release, dated within one frame of the synthetic release instant
    (release,) = receiver.received[contract.RELEASE.name]
    (release_stamp,) = stamps([release], contract.RELEASE.msgtype)
    assert abs((release_stamp - T0) / 1e9 - RELEASE_S) < 0.01
    released = deserialize(release[1], contract.RELEASE.msgtype)
    assert tuple(released.name) == contract.HINGE_STATES  # the measured state at the release
    assert np.all(np.isfinite(released.position)) and len(released.position) == 7
    # /clock: monotonic, follows the bag time the messages carry
    clock = [
        deserialize(d, contract.CLOCK.msgtype).clock
        for _, d in receiver.received[contract.CLOCK.name]
    ]
    clock_ns = np.array([stamp_to_ns(c) for c in clock])
    assert len(clock_ns) > 20 and np.all(np.diff(clock_ns) >= 0)
    assert clock_ns[0] >= T0 - PERIOD and clock_ns[-1] <= T0 + 100 * PERIOD
    # The end holds /clock at the last stamp, published as the replay completes (before its
    # summary): the last value received is that stamp exactly (a timer tick alone was 13.5 ms
    # short at rate 2 in a soak under load).
    last = T0 + 99 * PERIOD
    assert ros_graph.spin_until(lambda: _last_clock_ns(receiver) == last, timeout=10.0), (
        _last_clock_ns(receiver), last)
    clock_times = np.array([t for t, _ in receiver.received[contract.CLOCK.name]])
    moving = np.flatnonzero(np.diff(clock_ns) > 0)  # the stretch while the bag time runs
    stretch = slice(moving[0], moving[-1] + 2)
    ratio = playback_rate(clock_times[stretch], clock_ns[stretch])
    assert ratio == pytest.approx(2.0, rel=0.2), (  # bag time at rate 2
        f"/clock ran at {ratio:.2f}x; the replay's summary: {report['timing_error_ms']}"
    )


def test_rate_two_plays_in_half_the_time(ros_graph, tmp_path) -> None:
    bag = deployment_bag(tmp_path / "bag", frames=101)
    receiver = Receiver(ros_graph, {TOPICS[0]: contract.topic_by_name(TOPICS[0])})
    start_replay(ros_graph, bag, rate=2.0, start_paused=True, topics=[TOPICS[0]])
    ros_graph.wait_until_matched(["vicon_replay"])
    receiver.call(ros_graph, "resume")
    got = receiver.received[TOPICS[0]]
    assert ros_graph.spin_until(lambda: len(got) == 101, timeout=30.0), ros_graph.log("replay")
    rate = playback_rate(np.array([t for t, _ in got]), np.array(stamps(got)))
    assert rate == pytest.approx(2.0, rel=0.1)  # 1 s of bag time in half a second


def test_step_seek_pause_resume_by_services(ros_graph, tmp_path) -> None:
    bag = deployment_bag(tmp_path / "bag")
    topic = TOPICS[3]
    receiver = Receiver(ros_graph, {topic: contract.topic_by_name(topic)})
    start_replay(ros_graph, bag, start_paused=True, topics=[topic])
    ros_graph.wait_until_matched(["vicon_replay"])
    got = receiver.received[topic]
    for _ in range(3):
        assert receiver.call(ros_graph, "step").success
    assert ros_graph.spin_until(lambda: len(got) == 3, timeout=10.0)
    assert ros_graph.spin_until(lambda: False, timeout=0.3) is False and len(got) == 3  # paused
    assert stamps(got) == [T0, T0 + PERIOD, T0 + 2 * PERIOD]
    receiver.set_parameter(ros_graph, "seek_to", 0.705)  # lands on the message at 0.71 s
    assert receiver.call(ros_graph, "step").success
    assert ros_graph.spin_until(lambda: len(got) == 4, timeout=10.0)
    assert stamps(got)[-1] == T0 + 71 * PERIOD
    assert "paused at bag time 0.710 s" in receiver.call(ros_graph, "status").message
    assert receiver.call(ros_graph, "resume").success
    assert ros_graph.spin_until(lambda: len(got) == 4 + 28, timeout=10.0), ros_graph.log("replay")
    assert stamps(got)[4:] == [T0 + k * PERIOD for k in range(72, 100)]


def test_loop_and_offset(ros_graph, tmp_path) -> None:
    bag = deployment_bag(tmp_path / "bag", frames=40)
    topic = TOPICS[0]
    receiver = Receiver(ros_graph, {topic: contract.topic_by_name(topic)})
    replay = start_replay(
        ros_graph, bag, rate=4.0, loop=True, start_offset=0.2, start_paused=True, topics=[topic]
    )
    ros_graph.wait_until_matched(["vicon_replay"])
    receiver.call(ros_graph, "resume")
    got = receiver.received[topic]
    assert ros_graph.spin_until(lambda: len(got) >= 50, timeout=20.0), ros_graph.log("replay")
    seen = stamps(got)
    assert seen[:20] == [T0 + k * PERIOD for k in range(20, 40)]  # starts at the offset
    assert seen[20:40] == seen[:20]  # and starts over there
    assert ros_graph.interrupt(replay, signal.SIGTERM) == 0  # clean stop mid-run
    assert "events: loop" in ros_graph.log("replay")


@pytest.mark.parametrize(
    ("params", "reason"),
    [
        ({"bag": "/nonexistent/bag"}, "no such bag"),
        ({"bag": "''"}, "parameter bag is required"),
        ({"topics": ["/vicon/origami/P9"]}, "expected topic"),
        ({"until": 0.1, "start_offset": 0.5}, "until"),
    ],
    ids=["missing-bag", "no-bag", "missing-topic", "bad-window"],
)
def test_bad_input_is_refused_with_the_reason(ros_graph, tmp_path, params, reason) -> None:
    bag = deployment_bag(tmp_path / "bag", frames=5)
    replay = start_replay(ros_graph, params.pop("bag", bag), name="bad", **params)
    bad_parameter = reason in ("parameter bag is required", "until")
    assert replay.wait(timeout=30.0) == (2 if bad_parameter else 1)  # 2: a bad parameter
    assert reason in ros_graph.log("bad")


def test_remap_and_qos_override(ros_graph, tmp_path) -> None:
    """A renamed topic, published best effort by a QoS override file, still carries the bytes.

    Best effort promises no delivery: a soak under load (run 9 of 9) lost samples of the 30
    the replay published. So the replay must publish all 30 (its summary), and what arrives
    must be the bag's bytes in the bag's order; the every-message guarantee is the reliable
    default's (``test_every_message_arrives_byte_equal_in_order_with_clock_and_release``).
    """
    bag = deployment_bag(tmp_path / "bag", frames=30)
    overrides = tmp_path / "qos.yaml"
    overrides.write_text("/replayed/P1:\n  reliability: best_effort\n  depth: 50\n")
    spec = contract.topic_by_name(TOPICS[0])
    best_effort = contract.QosSpec(reliable=False, transient_local=False, depth=50)
    renamed = contract.TopicSpec("/replayed/P1", spec.msgtype, "", "", None, best_effort, "")
    receiver = Receiver(ros_graph, {"/replayed/P1": renamed})
    summary = tmp_path / "summary.json"
    start_replay(
        ros_graph,
        bag,
        start_paused=True,
        rate=2.0,
        topics=[TOPICS[0]],
        remap=[f"{TOPICS[0]}:=/replayed/P1"],
        qos_overrides=str(overrides),
        summary_file=str(summary),
    )
    ros_graph.wait_until_matched(["vicon_replay"])
    infos = receiver.node.get_publishers_info_by_topic("/replayed/P1")
    assert [i.qos_profile.reliability.name for i in infos] == ["BEST_EFFORT"]
    receiver.call(ros_graph, "resume")
    assert ros_graph.spin_until(summary.exists, timeout=30.0), ros_graph.log("replay")
    topics = json.loads(summary.read_text())["topics"]
    assert topics[TOPICS[0]]["published"] == 30, topics  # keyed by the bag's topic name
    got = receiver.received["/replayed/P1"]
    ros_graph.spin_until(lambda: len(got) == 30, timeout=5.0)  # what is still in flight
    with Bag(bag) as b:
        sent = [m.data for m in b.messages([TOPICS[0]])]
    received = [d for _, d in got]
    assert received, "no best-effort sample arrived"
    positions = [sent.index(d) for d in received]  # every sample one of the bag's, in order
    assert positions == sorted(set(positions)), f"{len(received)} of 30 arrived: {positions}"
