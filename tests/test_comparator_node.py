"""The comparator node in its own process, fed a SYNTHETIC trial (tests/test_compare_session.py,
fixed seed) by a publisher in the test: what it records, publishes and writes, and that SIGINT or
SIGTERM mid-run leaves a valid bag, a valid .rrd and a summary."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import read_samples
from origami_msgs_py.convert import rclpy_class, serialize
from origami_sim.compare.rrd_read import read_rrd
from rosbags.highlevel import AnyReader
from test_compare_session import synthetic_trial

pytestmark = pytest.mark.ros
VENV_BIN = Path(sys.executable).parent


def start_comparator(ros_graph, out: Path, *extra: str):
    args = [
        VENV_BIN / "comparator",
        "--ros-args",
        "-p",
        f"output_dir:={out}",
        "-p",
        "flush_period_s:=0.2",
    ]
    for item in extra:
        args += ["-p", item]
    return ros_graph.start(args, "comparator")


class TrialPublisher:
    """Publishes a trial's samples as serialized bytes on their contract topics."""

    def __init__(self, ros_graph, trial) -> None:
        self.graph = ros_graph
        self.trial = trial
        node = ros_graph.node("synthetic_trial_publisher")
        topics = {topic for topic, _ in trial}
        self.publishers = {}
        for topic in topics:
            spec = contract.topic_by_name(topic)
            self.publishers[topic] = node.create_publisher(
                rclpy_class(spec.msgtype), topic, spec.qos.to_rclpy()
            )
        self.sent: dict[str, int] = {}

    def wait_for_subscribers(self, timeout: float = 60.0) -> None:
        """Until both sides of every stream with the comparator have matched (the comparator's
        readers too: a writer-side match alone lets the first frames be dropped)."""
        assert all(self.publishers.values())
        self.graph.wait_until_matched(["comparator"], timeout)

    def publish(self, count: int | None = None, frame_period_s: float = 0.002) -> None:
        """Publish the first ``count`` samples (all by default), one 100 Hz frame per period."""
        last_stamp = None
        for topic, sample in self.trial[:count]:
            if sample.stamp_ns != last_stamp:
                time.sleep(frame_period_s)
                last_stamp = sample.stamp_ns
            self.publishers[topic].publish(serialize(sample))
            self.sent[topic] = self.sent.get(topic, 0) + 1
        for publisher in self.publishers.values():
            publisher.wait_for_all_acked()


def bag_counts(path: Path) -> dict[str, int]:
    with AnyReader([path]) as reader:
        return {c.topic: c.msgcount for c in reader.connections}


def test_comparator_records_what_it_received_publishes_residuals_and_summarises(
    ros_graph, tmp_path: Path
) -> None:
    out = tmp_path / "out"
    process = start_comparator(ros_graph, out, "use_sim_time:=false")
    trial = synthetic_trial(duration_s=1.0)
    publisher = TrialPublisher(ros_graph, trial)
    residuals: list[bytes] = []
    listener = ros_graph.node("residual_listener")
    listener.create_subscription(
        rclpy_class(contract.RESIDUALS.msgtype),
        contract.RESIDUALS.name,
        residuals.append,
        contract.RESIDUALS.qos.for_reader().to_rclpy(),
        raw=True,
    )
    publisher.wait_for_subscribers()  # the listener's stream included
    publisher.publish()
    n_predicted = publisher.sent[contract.PREDICTED_HINGE_STATES.name]
    assert ros_graph.spin_until(lambda: len(residuals) >= n_predicted - 1, 20.0)
    assert ros_graph.interrupt(process, signal.SIGINT) == 0, ros_graph.log("comparator")
    counts = bag_counts(out / "comparison_bag")
    for topic, sent in publisher.sent.items():
        assert counts[topic] == sent, topic
    # The last pair is decided at shutdown: recorded, no longer publishable.
    assert counts[contract.RESIDUALS.name] == n_predicted
    assert counts[contract.POSE_ERRORS.name] == n_predicted
    assert counts[contract.METRICS.name] >= 1
    # Raw bytes as received: the recorded measured poses decode to what was published.
    recorded = [
        s
        for _, _, s in read_samples(out / "comparison_bag", [contract.panel_pose_topic("P1").name])
    ]
    sent_p1 = [s for t, s in trial if t == contract.panel_pose_topic("P1").name]
    np.testing.assert_array_equal(
        [r.pose.translation for r in recorded], [s.pose.translation for s in sent_p1]
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["metrics"]["deployment_time_error_s"] == pytest.approx(0.05, abs=1e-6)
    assert summary["recorded"][contract.RESIDUALS.name] == n_predicted
    log = ros_graph.log("comparator")
    assert "Comparison summary" in log and "deployment time (s)" in log
    result = subprocess.run(
        [VENV_BIN / "rerun", "rrd", "verify", out / "comparison.rrd"], capture_output=True
    )
    assert result.returncode == 0, result.stderr
    contents = read_rrd(out / "comparison.rrd")
    times, _ = contents.scalars("/residuals/fold_4_3/theta1")
    assert len(times) == n_predicted
    assert ("/metrics", "TextDocument:text") in contents.static


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_mid_run_leaves_a_valid_bag_rrd_and_summary(
    ros_graph, tmp_path: Path, sig
) -> None:
    out = tmp_path / "out"
    process = start_comparator(ros_graph, out)
    trial = synthetic_trial(duration_s=2.0)
    publisher = TrialPublisher(ros_graph, trial)
    publisher.wait_for_subscribers()
    # Mid-run: the rest of the trial is never sent. Every sent sample was acknowledged by the
    # comparator's readers; it processes what it holds before it exits on the signal.
    publisher.publish(count=len(trial) // 2)
    assert ros_graph.interrupt(process, sig) == 0, ros_graph.log("comparator")
    counts = bag_counts(out / "comparison_bag")
    for topic, sent in publisher.sent.items():
        assert counts[topic] == sent, topic
    # Every stored message decodes (the bag was finished properly).
    assert sum(1 for _ in read_samples(out / "comparison_bag")) == sum(counts.values())
    rrd = out / "comparison.rrd"
    result = subprocess.run([VENV_BIN / "rerun", "rrd", "verify", rrd], capture_output=True)
    assert result.returncode == 0, result.stderr
    times, _ = read_rrd(rrd).scalars("/hinge_states/fold_4_3/theta1/measured")
    assert len(times) == publisher.sent[contract.MEASURED_HINGE_STATES.name]
    assert json.loads((out / "summary.json").read_text())["metrics"]


def test_an_existing_bag_is_refused_with_its_path(ros_graph, tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "comparison_bag").mkdir(parents=True)
    process = start_comparator(ros_graph, out)
    assert process.wait(timeout=30) == 1
    assert "comparison_bag" in ros_graph.log("comparator")
