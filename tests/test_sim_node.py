"""The ``origami_sim`` node in its own process, a subscriber (and /clock, release publishers) here.

Each test compares what the node publishes with the ROS-free run API
(:mod:`origami_sim.simulate`) for the same options, computed in this process first (which also
warms the compiled-kernel cache the child process loads).
"""

from __future__ import annotations

import signal
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.convert import deserialize, from_message, rclpy_class, serialize
from origami_msgs_py.samples import HingeStates, PanelPose, Pose
from origami_sim.simulate import SimOptions, Simulation, simulate
from scipy.spatial.transform import Rotation

pytestmark = pytest.mark.ros
VENV_BIN = Path(sys.executable).parent
NS = 1_000_000_000
PERIOD_NS = 10_000_000
START_TIMEOUT_S = 120.0
"""Generous: the child loads the compiled kernels (and compiles them on a cold cache)."""


def start_node(ros_graph: Any, *params: str) -> Any:
    args: list[Any] = [VENV_BIN / "origami_sim", "--ros-args"]
    for item in params:
        args += ["-p", item]
    return ros_graph.start(args, "origami_sim")


class Recorder:
    """Raw subscriptions to every predicted topic; keeps (receipt order, topic, sample)."""

    def __init__(self, ros_graph: Any) -> None:
        self.node = ros_graph.node("prediction_recorder")
        self.received: dict[str, list[Any]] = {}
        self.log: list[tuple[str, int]] = []
        specs = [*contract.predicted_panel_topics(), *contract.PREDICTED_TOPICS]
        self.raw: dict[str, list[bytes]] = {}
        for spec in specs:
            self.received[spec.name] = []
            self.raw[spec.name] = []
            self.node.create_subscription(
                rclpy_class(spec.msgtype), spec.name, self._callback(spec), spec.qos.for_reader().to_rclpy(),
                raw=True,
            )

    def _callback(self, spec: contract.TopicSpec) -> Any:
        def store(data: bytes) -> None:
            sample = from_message(deserialize(data, spec.msgtype), spec.msgtype)
            self.received[spec.name].append(sample)
            self.raw[spec.name].append(data)
            self.log.append((spec.name, sample.stamp_ns))
        return store

    def count(self, topic: str) -> int:
        return len(self.received[topic])

    def hinge(self) -> list[HingeStates]:
        return self.received[contract.PREDICTED_HINGE_STATES.name]


def wait_exit(
    ros_graph: Any, process: Any, timeout: float, rec: Recorder | None = None, n: int = 0
) -> int:
    """Wait for the node to exit, then (with ``rec``) for its last ``n`` samples in flight."""
    assert ros_graph.spin_until(lambda: process.poll() is not None, timeout), (
        "the node did not finish:\n" + ros_graph.log("origami_sim")
    )
    if rec is not None:
        ros_graph.spin_until(lambda: all(len(v) >= n for v in rec.received.values()), 10.0)
    return int(process.returncode)


def drive_clock(
    ros_graph: Any, process: Any, clock_pub: Any, now: int, jump_every: int = 0,
    before_each: Any = None, rec: Recorder | None = None, published: list[int] | None = None,
) -> list[int]:
    """Publish /clock from ``now`` in 10 ms steps until the node exits; every ``jump_every``-th
    step once the prediction runs, jump by 5 periods. The values go to ``published``."""
    published = [] if published is None else published
    deadline = time.monotonic() + START_TIMEOUT_S
    step = 0
    while process.poll() is None and time.monotonic() < deadline:
        if before_each is not None:
            before_each()
        clock_pub.publish(_clock_message(now))
        published.append(now)
        ros_graph.spin_once(0.02)
        if rec is not None and rec.hinge() and jump_every:
            step += 1
            now += 5 * PERIOD_NS if step % jump_every == 0 else PERIOD_NS
        else:
            now += PERIOD_NS
    return published


def expected_stamps(t0_ns: int, n: int) -> list[int]:
    return [t0_ns + k * PERIOD_NS for k in range(n)]


ADAPTIVE_ATOL = 1e-8
"""rad, m, and their rates' scale: how far the node's adaptive trajectory may be from the
reference's. The node integrates in clock-paced chunks, each ending on a sample (the adaptive
loop clips its last step there), the reference in one call whose steps cross the samples
(dense output): the same ODE to the same tolerance (rtol 1e-8) on different steps. Measured:
2.3e-10 rad over 0.3 s of cup_down."""


def assert_matches(rec: Recorder, traj: Any, n: int) -> None:
    """Every predicted topic holds the trajectory's first n samples (values and order)."""
    hinge = rec.hinge()
    assert len(hinge) == n
    for name_index, name in enumerate(contract.HINGE_STATES):
        got = np.array([h.position[name_index] for h in hinge])
        np.testing.assert_allclose(got, traj.hinge_states()[name][:n], rtol=0,
                                   atol=ADAPTIVE_ATOL, err_msg=name)
        rate = np.array([h.velocity[name_index] for h in hinge])
        np.testing.assert_allclose(rate, traj.hinge_rates()[name][:n], rtol=1e-6,
                                   atol=ADAPTIVE_ATOL, err_msg=name)
        load = np.array([h.effort[name_index] for h in hinge])
        np.testing.assert_allclose(load, traj.hinge_loads()[name][:n], rtol=1e-6,
                                   atol=ADAPTIVE_ATOL, err_msg=name)
    for panel in contract.PANELS:
        topic = contract.panel_pose_topic(panel, source=contract.PREDICTED_SOURCE).name
        poses = rec.received[topic]
        assert len(poses) == n
        position, quaternion = traj.panel_pose(panel)
        np.testing.assert_allclose([p.pose.translation for p in poses], position[:n],
                                   atol=ADAPTIVE_ATOL)
        np.testing.assert_allclose([p.pose.quaternion for p in poses], quaternion[:n],
                                   atol=ADAPTIVE_ATOL)
    # The loop-closure gap is not a value to reproduce but what the projection left after the
    # last step before each sample (|phi| <= projection_tol), and the node's steps are
    # clock-paced: both are bounded, not equal (a soak under load saw 1.09e-12 rad against the
    # reference's 4e-17). 10 x the tolerance allows the round-off of the output's own route to
    # the gap (m, rad) from the projected pose (the reference's largest here: 6.6e-13).
    closure = rec.received[contract.PREDICTED_CONSTRAINT_VIOLATION.name]
    bound = 10.0 * SimOptions().projection_tol
    assert len(closure) == n
    assert np.max(np.abs([np.r_[c.linear, c.angular] for c in closure])) <= bound
    assert np.max(np.abs(traj.samples.closure_pos[:n])) <= bound
    energy = rec.received[contract.PREDICTED_ENERGY.name]
    np.testing.assert_allclose([e.kinetic for e in energy], traj.samples.kinetic[:n],
                               rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose([e.strain for e in energy], traj.hinge_energy[:n],
                               rtol=1e-6, atol=1e-12)
    nv = (traj.states.shape[1] - 1) // 2
    root = rec.received[contract.PREDICTED_ROOT_TWIST.name]
    np.testing.assert_allclose([np.r_[r.angular, r.linear] for r in root],
                               traj.states[:n, nv : nv + 6], atol=ADAPTIVE_ATOL)


def test_publishes_every_predicted_topic_at_100hz_equal_to_simulate(ros_graph: Any) -> None:
    options = SimOptions(duration=0.3, integrator="adaptive", rtol=1e-8)
    traj = simulate("cup_down", hinge_set="physical", options=options)
    n = len(traj)
    assert n == 31
    rec = Recorder(ros_graph)
    clock_pub = rec.node.create_publisher(
        rclpy_class(contract.CLOCK.msgtype), contract.CLOCK.name, contract.CLOCK.qos.to_rclpy()
    )
    process = start_node(ros_graph, "use_sim_time:=true", "initial_state:=cup-down",
                         "hinge_set:=physical", "integrator:=adaptive", "rtol:=1e-8",
                         "duration:=0.3")
    # On sim time the node publishes nothing before /clock moves, and /clock moves only once
    # both sides of every stream have matched: no sample can be lost to discovery.
    ros_graph.wait_until_matched(["origami_sim"], START_TIMEOUT_S)
    drive_clock(ros_graph, process, clock_pub, 100 * NS)
    assert wait_exit(ros_graph, process, 10.0, rec, n) == 0, ros_graph.log("origami_sim")
    for topic, samples in rec.received.items():
        assert len(samples) == n, f"{topic}: {len(samples)} samples, expected {n}"
        stamps = [s.stamp_ns for s in samples]
        assert stamps == expected_stamps(stamps[0], n), f"{topic}: stamps not on the 100 Hz grid"
    assert_matches(rec, traj, n)
    # frames per the contract (the root twist is expressed in the P4 body frame)
    root_msg = deserialize(rec.raw[contract.PREDICTED_ROOT_TWIST.name][0],
                           contract.PREDICTED_ROOT_TWIST.msgtype)
    assert root_msg.header.frame_id == contract.PREDICTED_ROOT_TWIST.frame_id
    hinge_msg = deserialize(rec.raw[contract.PREDICTED_HINGE_STATES.name][0],
                            contract.PREDICTED_HINGE_STATES.msgtype)
    assert list(hinge_msg.name) == list(contract.HINGE_STATES)
    assert "prediction complete: 31 samples" in ros_graph.log("origami_sim")


def _clock_message(ns: int) -> Any:
    from builtin_interfaces.msg import Time
    from rosgraph_msgs.msg import Clock

    return Clock(clock=Time(sec=ns // NS, nanosec=ns % NS))


def test_follows_sim_clock_never_ahead_and_never_drops(ros_graph: Any) -> None:
    options = SimOptions(duration=0.25, integrator="adaptive")
    traj = simulate("idealised", hinge_set="physical", options=options)
    n = len(traj)
    rec = Recorder(ros_graph)
    clock_pub = rec.node.create_publisher(
        rclpy_class(contract.CLOCK.msgtype), contract.CLOCK.name, contract.CLOCK.qos.to_rclpy()
    )
    process = start_node(ros_graph, "use_sim_time:=true", "initial_state:=idealised",
                         "integrator:=adaptive", "duration:=0.25")
    ros_graph.wait_until_matched(["origami_sim"], START_TIMEOUT_S)
    ahead: list[tuple[int, int]] = []
    published: list[int] = []
    seen = 0

    def check_ahead() -> None:
        nonlocal seen
        if published:
            ahead.extend((stamp, max(published)) for _, stamp in rec.log[seen:]
                         if stamp > max(published))
        seen = len(rec.log)

    drive_clock(ros_graph, process, clock_pub, 100 * NS, jump_every=4,
                before_each=check_ahead, rec=rec, published=published)
    assert wait_exit(ros_graph, process, 10.0, rec, n) == 0, ros_graph.log("origami_sim")
    check_ahead()
    assert not ahead, f"samples published ahead of the clock: {ahead[:5]}"
    stamps = [h.stamp_ns for h in rec.hinge()]
    assert stamps[0] in published, "time zero must be a /clock value the node received"
    assert stamps == expected_stamps(stamps[0], n), "samples missing or out of order"
    assert_matches(rec, traj, n)


def test_starts_from_the_measured_release(ros_graph: Any) -> None:
    measured = {
        "fold_4_3/theta1": np.radians(-178.2),
        "fold_4_3/theta2": np.radians(0.5),
        "fold_4_3/delta2": -3.2e-3,
        "fold_4_3/delta3": -12.0e-3,
        "fold_2_1/angle": np.radians(178.2),
        "fold_3_2/angle": np.radians(175.0),
        "fold_1_4/angle": np.radians(175.0),
    }
    p4 = Pose([0.1, -0.2, 1.5], [0.0, 0.0, np.sin(0.2), np.cos(0.2)])
    R = Rotation.from_quat(p4.quaternion).as_matrix()  # as the node converts the pose
    options = SimOptions(duration=0.1, integrator="adaptive")
    sim = Simulation.from_hinge_states(measured, "4dof", "physical", options,
                                       root_pose=(R, p4.translation))
    traj = sim.run()
    n = len(traj)
    release_ns = 50 * NS + 5_000_000
    node = ros_graph.node("measurement")
    release_pub = node.create_publisher(
        rclpy_class(contract.RELEASE.msgtype), contract.RELEASE.name,
        contract.RELEASE.qos.to_rclpy(),
    )
    root_spec = contract.panel_pose_topic("P4")
    root_pub = node.create_publisher(rclpy_class(root_spec.msgtype), root_spec.name,
                                     root_spec.qos.to_rclpy())
    clock_pub = node.create_publisher(
        rclpy_class(contract.CLOCK.msgtype), contract.CLOCK.name, contract.CLOCK.qos.to_rclpy()
    )
    state = HingeStates(release_ns, [measured[name] for name in contract.HINGE_STATES])
    # Latched: published before the node exists, it must still reach it.
    release_pub.publish(serialize(state))
    rec = Recorder(ros_graph)
    process = start_node(ros_graph, "use_sim_time:=true", "initial_state:=measured",
                         "integrator:=adaptive", "duration:=0.1")
    ros_graph.wait_until_matched(["origami_sim"], START_TIMEOUT_S)

    def root_poses() -> None:
        for stamp in (release_ns - PERIOD_NS, release_ns, release_ns + PERIOD_NS):
            root_pub.publish(serialize(PanelPose(stamp, "P4", p4)))

    drive_clock(ros_graph, process, clock_pub, release_ns - 20 * PERIOD_NS,
                before_each=root_poses)
    assert wait_exit(ros_graph, process, 10.0, rec, n) == 0, ros_graph.log("origami_sim")
    stamps = [h.stamp_ns for h in rec.hinge()]
    assert stamps == expected_stamps(release_ns, n), "time zero must be the release stamp"
    assert_matches(rec, traj, n)
    first = rec.received[contract.panel_pose_topic("P4", source="predicted").name][0]
    np.testing.assert_allclose(first.pose.translation, p4.translation, atol=1e-12)
    assert abs(abs(first.pose.quaternion @ p4.quaternion) - 1.0) < 1e-12


def test_diverging_run_stops_with_a_clear_error_and_no_nan(ros_graph: Any) -> None:
    rec = Recorder(ros_graph)
    # Baumgarte gains far beyond what a 1 ms RK4 step can follow: the paper's weak point.
    process = start_node(ros_graph, "initial_state:=cup-down", "integrator:=rk4", "step:=0.001",
                         "constraint_method:=baumgarte", "baumgarte_alpha:=5000.0",
                         "baumgarte_beta:=5000.0", "duration:=1.0")
    code = wait_exit(ros_graph, process, START_TIMEOUT_S)
    log = ros_graph.log("origami_sim")
    assert code == 1, log
    assert "prediction stopped" in log and "diverged at t = " in log
    assert "fold_4_3/theta1=" in log, "the error must name the state"
    assert len(rec.hinge()) < 100
    for samples in rec.received.values():
        for s in samples:
            values = [getattr(s, f) for f in ("position", "linear", "angular", "kinetic")
                      if hasattr(s, f)]
            if isinstance(s, PanelPose):
                values = [s.pose.translation, s.pose.quaternion]
            assert all(np.all(np.isfinite(v)) for v in values)


def test_bad_parameter_exits_2_naming_it(ros_graph: Any) -> None:
    process = start_node(ros_graph, "hinge_set:=no-such-law")
    assert process.wait(timeout=60) == 2
    assert "no-such-law" in ros_graph.log("origami_sim")


def test_sigint_mid_run_is_clean(ros_graph: Any) -> None:
    rec = Recorder(ros_graph)
    process = start_node(ros_graph, "initial_state:=cup-down", "duration:=30.0")
    assert ros_graph.spin_until(lambda: len(rec.hinge()) > 3, START_TIMEOUT_S), (
        ros_graph.log("origami_sim")
    )
    assert ros_graph.interrupt(process, signal.SIGINT) == 0, ros_graph.log("origami_sim")
    assert "Traceback" not in ros_graph.log("origami_sim")


def test_a_non_finite_row_is_refused_not_encoded() -> None:
    from origami_sim.predicted_streams import NonFinitePredictionError, predicted_messages

    traj = simulate("cup_down", options=SimOptions(duration=0.02, integrator="adaptive"))
    encoded = predicted_messages(traj, 1, 123)
    assert {e.topic for e in encoded} == {
        *(s.name for s in contract.predicted_panel_topics()),
        *(s.name for s in contract.PREDICTED_TOPICS),
    }
    traj.samples.kinetic[1] = np.nan
    with pytest.raises(NonFinitePredictionError, match="energy at stamp 123 ns"):
        predicted_messages(traj, 1, 123)
