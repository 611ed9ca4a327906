"""``vicon_replay``: replays a bag's recorded bytes at their recorded timing, with ``/clock``.

Thin rclpy shell around the ROS-free core: :mod:`origami_msgs_py.bagio` reads the bag,
:mod:`vicon_replay.player` keeps the deadlines, :mod:`origami_sim.measured.measurement` turns the
measured panel poses into measured hinge states and the release announcement. The replay loop
runs in the main thread; services, parameters and ``/clock`` are served by an executor thread,
and the measurement by a worker thread, so neither delays a deadline.

Run: ``vicon_replay --ros-args -p bag:=bags/trial.mcap -p rate:=2.0`` or
``python -m vicon_replay.nodes.replay_node --ros-args -p bag:=...``.
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import signal
import sys
import threading
from collections.abc import Generator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import rclpy
from origami_msgs_py import contract
from origami_msgs_py.bagio import Bag, BagError, BagMessage, parse_remaps, select_topics
from origami_msgs_py.convert import deserialize, from_message, rclpy_class, serialize
from origami_msgs_py.samples import HingeStates, PanelPose, Pose
from origami_sim.measured import deriver as hinge_states
from origami_sim.measured.measurement import FrameAssembler, Measurement
from origami_sim.measured.release import Release, relative_coordinates
from rcl_interfaces.msg import ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.duration import Duration
from rclpy.exceptions import ParameterUninitializedException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool, Trigger

from vicon_replay.player import Player
from vicon_replay.qos import QosOverrideError, load_overrides, scaled_depth, topic_qos
from vicon_replay.schedule import NS_PER_S, playback_window

NODE_NAME = "vicon_replay"
POSE_TYPE = "geometry_msgs/msg/TransformStamped"
MEASUREMENT_BACKLOG = 1000
"""Frames (10 s at 100 Hz) that may wait for hinge states and release detection; beyond that
(replaying far faster than they can be computed) frames are dropped from the measurement and
counted, so memory stays bounded."""


def message_class(msgtype: str) -> Any:
    """The rclpy class of ``pkg/msg/Name`` or a service event ``pkg/srv/Name_Event``.

    Raises:
        MessageTypeError (a ValueError): Not an installed, allow-listed interface.
    """
    return rclpy_class(msgtype)


@dataclass
class Route:
    """Where one recorded topic goes: its publisher, or why its messages are skipped."""

    topic: str
    output: str
    publisher: Any = None
    skip_reason: str | None = None
    panel: str | None = None


def _descriptor(description: str, kind: int) -> ParameterDescriptor:
    return ParameterDescriptor(description=description, type=kind)


class ReplayNode(Node):
    """Publishes a bag's messages to absolute deadlines (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self._declare_parameters()
        p = self._param
        if not p("bag"):
            raise BagError("parameter 'bag' is required: --ros-args -p bag:=<bag directory or file>")
        self.bag = Bag(p("bag"))
        self.bag.open()
        for finding in self.bag.consistency.findings:
            self.get_logger().warning(f"{self.bag.path}: {finding}")
        if not self.bag.consistency.consistent:
            self.get_logger().warning(f"{self.bag.path}: {self.bag.consistency.verdict()}")
        self.topics = select_topics(self.bag.topics, p("topics") or (), p("topics_regex"))
        time_range = self.bag.time_range
        selected_count = sum(self.bag.topics[t].count for t in self.topics)
        if time_range is None or selected_count == 0:
            raise BagError(
                f"{self.bag.path}: nothing to replay: the storage holds no message on "
                f"{', '.join(self.topics) or 'any topic'}"
            )
        self.bag_start_ns = time_range[0]
        self.window = playback_window(
            self.bag_start_ns, p("start_offset"), p("duration"), p("until")
        )
        self.subject = p("subject")
        self.routes = self._routes(parse_remaps(p("remap") or ()), p("qos_overrides"))
        with_messages = [r for r in self.routes.values() if self.bag.topics[r.topic].count]
        if all(r.publisher is None for r in with_messages):
            raise BagError(
                f"{self.bag.path}: nothing to replay: "
                + "; ".join(f"{r.topic}: {r.skip_reason}" for r in with_messages)
            )
        self._setup_measurement(p("derive_hinge_states"), p("model"))
        self.player = Player(
            self._open_stream,
            self.window,
            self._publish,
            check=self._check,
            on_jump=self._on_jump,
            rate=p("rate"),
            loop=p("loop"),
            start_paused=p("start_paused"),
        )
        self._warm_up()
        self._create_services()
        self.add_on_set_parameters_callback(self._on_parameters)
        self._clock_publisher = None
        frequency = p("clock_frequency")
        if frequency > 0.0:
            self._clock_publisher = self.create_publisher(
                Clock, contract.CLOCK.name, contract.CLOCK.qos.to_rclpy()
            )
            self.create_timer(1.0 / frequency, self._publish_clock)
        self.get_logger().info(
            f"replaying {self.bag.path} ({selected_count} messages on {len(self.topics)} topics, "
            f"{self.bag.consistency.verdict()}) at rate {p('rate')}"
        )

    # Parameters.

    def _declare_parameters(self) -> None:
        double, string = ParameterType.PARAMETER_DOUBLE, ParameterType.PARAMETER_STRING
        boolean = ParameterType.PARAMETER_BOOL
        integer = ParameterType.PARAMETER_INTEGER
        strings = ParameterType.PARAMETER_STRING_ARRAY
        d = _descriptor
        spec: list[tuple[str, Any, ParameterDescriptor]] = [
            ("bag", "", d("Bag directory, storage file (.mcap, .db3) or ROS 1 .bag", string)),
            ("rate", 1.0, d("Speed factor (1 = recorded timing, > 0); settable at run time", double)),
            ("loop", False, d("Start over at the window's beginning after its end", boolean)),
            ("start_offset", 0.0, d("Start this far into the bag (s of bag time)", double)),
            ("duration", 0.0, d("Play at most this much bag time (s); 0 = to the end", double)),
            ("until", 0.0, d("Stop at this bag time from the bag start (s); 0 = the end", double)),
            ("start_paused", False, d("Wait for ~/resume or ~/step before playing", boolean)),
            ("clock_frequency", 100.0, d("/clock rate (Hz of wall time); 0 = no /clock", double)),
            ("topics", Parameter.Type.STRING_ARRAY, d("Topics to replay; empty = all", strings)),
            ("topics_regex", "", d("Also replay topics matching this regex (re.search)", string)),
            ("remap", Parameter.Type.STRING_ARRAY, d("Topic renames, each 'from:=to'", strings)),
            ("qos_overrides", "", d("YAML file of QoS overrides (ros2 bag play format)", string)),
            ("derive_hinge_states", True, d("Derive measured hinge states from poses", boolean)),
            ("model", "", d("Model file with the hinge frames; empty = simulator default", string)),
            ("subject", contract.SUBJECT, d("Vicon subject of the measured panels", string)),
            ("realtime_priority", 0, d("SCHED_FIFO priority of the replay thread (1-99); 0 = off", integer)),
            ("summary_file", "", d("Also write the end-of-replay summary to this JSON file", string)),
            ("seek_to", 0.0, d("Bag time (s from the bag start) for ~/seek; setting it seeks", double)),
        ]
        runtime = {"rate", "seek_to"}
        for name, default, descriptor in spec:
            descriptor.read_only = name not in runtime
            self.declare_parameter(name, default, descriptor)

    def _param(self, name: str) -> Any:
        try:
            return self.get_parameter(name).value
        except ParameterUninitializedException:  # a list parameter declared without a default
            return None

    def _on_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        for parameter in parameters:
            if parameter.name == "rate":
                if not parameter.value > 0.0:
                    return SetParametersResult(successful=False, reason="rate must be > 0")
                self.player.set_rate(float(parameter.value))
            elif parameter.name == "seek_to":
                self.player.seek(self.bag_start_ns + round(float(parameter.value) * NS_PER_S))
        return SetParametersResult(successful=True)

    # Publishers.

    def _routes(self, remaps: dict[str, str], overrides_path: str) -> dict[str, Route]:
        try:
            overrides = load_overrides(overrides_path) if overrides_path else {}
        except QosOverrideError as exc:
            raise BagError(str(exc)) from exc
        panels = {
            contract.panel_pose_topic(panel, self.subject).name: panel for panel in contract.PANELS
        }
        routes: dict[str, Route] = {}
        for topic in self.topics:
            info = self.bag.topics[topic]
            output = remaps.get(topic, topic)
            panel = panels.get(topic) if info.msgtype == POSE_TYPE else None
            route = Route(topic, output, panel=panel)
            try:
                cls = message_class(info.msgtype)
            except (ImportError, AttributeError, ValueError):
                route.skip_reason = f"no rclpy interface for {info.msgtype}"
                self.get_logger().warning(f"{topic}: {route.skip_reason}: its messages are skipped")
            else:
                override = overrides.get(output, overrides.get(topic))
                recorded = topic_qos(output, info.offered_qos)
                qos = override or scaled_depth(recorded, self._param("rate"))
                route.publisher = self.create_publisher(cls, output, qos.to_rclpy())
            routes[topic] = route
        return routes

    def _setup_measurement(self, derive: bool, model_path: str) -> None:
        """Release detection and, when the bag has panel poses but no hinge states, derivation."""
        self.panel_topics = {r.panel: r for r in self.routes.values() if r.panel is not None}
        self.frames = FrameAssembler(contract.PANELS)
        self._pending_pose: PanelPose | None = None  # vetted by _check, used by _publish
        self._last_pose_stamp: dict[str, int] = {}
        measured = len(self.panel_topics) == len(contract.PANELS)
        if self.panel_topics and not measured:
            missing = [
                contract.panel_pose_topic(p, self.subject).name
                for p in contract.PANELS
                if p not in self.panel_topics
            ]
            self.get_logger().warning(
                f"expected panel topic(s) not replayed: {', '.join(missing)}: no measured hinge "
                "states and no release detection"
            )
        self.release_publisher = None
        if measured:
            self.release_publisher = self.create_publisher(
                message_class(contract.RELEASE.msgtype),
                contract.RELEASE.name,
                contract.RELEASE.qos.to_rclpy(),
            )
        recorded = contract.MEASURED_HINGE_STATES.name in self.bag.topics
        deriver, self.hinge_publisher = None, None
        if derive and not recorded and measured:
            try:
                deriver = hinge_states.HingeStateDeriver.from_model_file(model_path or None)
            except hinge_states.HingeDerivationUnavailableError as exc:
                self.get_logger().warning(f"measured hinge states not derived: {exc}")
            else:
                spec = contract.MEASURED_HINGE_STATES
                self.hinge_publisher = self.create_publisher(
                    message_class(spec.msgtype), spec.name, spec.qos.to_rclpy()
                )
        self.measurement = Measurement(contract.PANELS[-1], deriver)
        self.release: Release | None = None  # once announced
        self._measurements: queue.Queue[Any] = queue.Queue(maxsize=MEASUREMENT_BACKLOG)
        self._measurer = threading.Thread(target=self._measure, name="measure", daemon=True)
        self._measurer.start()

    def _open_stream(self, start_ns: int, stop_ns: int | None) -> Generator[BagMessage]:
        """The selected topics from ``start_ns``; from the very first record at the bag start,
        since storage statistics may date it later than a message stamped earlier."""
        start = None if start_ns <= self.bag_start_ns else start_ns
        return self.bag.messages(self.topics, start, stop_ns)

    def _warm_up(self) -> None:
        """Build rosbags' (de)serializers and import lazily loaded code before the first deadline,
        so that the first messages are not late."""
        if self.panel_topics:
            route = next(iter(self.panel_topics.values()))
            first = next(self.bag.messages([route.topic]), None)
            if first is not None:
                from_message(deserialize(first.data, POSE_TYPE), POSE_TYPE, panel=route.panel)
            identity = Pose(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))
            frame = {p: identity for p in contract.PANELS}
            relative_coordinates(frame, contract.PANELS[-1])
            if self.measurement.deriver is not None:
                self.measurement.deriver.derive(0, frame)
        serialize(HingeStates(0, np.zeros(len(contract.HINGE_STATES))))

    # Replay.

    def _check(self, message: BagMessage) -> str | None:
        """Runs while the message waits for its deadline: no decoding on the critical path."""
        self._pending_pose = None  # a message read before a seek is never published
        route = self.routes[message.topic]
        if route.publisher is None:
            return route.skip_reason
        if route.panel is not None:
            try:
                sample = from_message(
                    deserialize(message.data, POSE_TYPE), POSE_TYPE, panel=route.panel
                )
            except Exception:  # a payload rosbags cannot decode is not a pose we may publish
                return "undecodable pose"
            assert isinstance(sample, PanelPose)
            if not sample.pose.is_valid:
                return "invalid pose (NaN or non-unit quaternion)"
            last = self._last_pose_stamp.get(route.panel)
            if last is not None and sample.stamp_ns <= last:
                # Published as recorded, but kept out of the measurements, which need time order.
                self.player.stats.event("non_monotonic_pose_stamp")
            else:
                self._last_pose_stamp[route.panel] = sample.stamp_ns
                self._pending_pose = sample
        return None

    def _on_jump(self) -> None:
        """After a seek or loop, stamps start over: a new time order and new frames."""
        self._last_pose_stamp.clear()
        self.frames = FrameAssembler(contract.PANELS)

    def _publish(self, message: BagMessage) -> None:
        route = self.routes[message.topic]
        route.publisher.publish(message.data)
        if route.panel is not None and self._pending_pose is not None:
            self._on_pose(self._pending_pose)
            self._pending_pose = None
        elif message.topic == contract.MEASURED_HINGE_STATES.name:
            self._queue_measurement(message.data)

    def _on_pose(self, pose: PanelPose) -> None:
        frame = self.frames.add(pose)
        if frame is not None:
            self._queue_measurement((pose.stamp_ns, frame))

    def _queue_measurement(self, item: Any) -> None:
        try:
            self._measurements.put_nowait(item)
        except queue.Full:
            self.player.stats.skipped(contract.MEASURED_HINGE_STATES.name, "measurement backlog")

    def _measure(self) -> None:
        """Worker thread: hinge states and release detection, off the replay's critical path."""
        msgtype = contract.MEASURED_HINGE_STATES.msgtype
        while (item := self._measurements.get()) is not None:
            if isinstance(item, bytes):  # recorded hinge states
                states = from_message(deserialize(item, msgtype), msgtype)
                assert isinstance(states, HingeStates)
                self.measurement.remember(states)
                continue
            result = self.measurement.on_frame(*item)
            name = contract.MEASURED_HINGE_STATES.name
            if result.hinge_states is not None and self.hinge_publisher is not None:
                self.hinge_publisher.publish(serialize(result.hinge_states))
                self.player.stats.published(name, None)
            elif result.failure is not None:
                self.player.stats.skipped(name, result.failure)
            if result.release is not None and result.release_state is not None:
                self._announce(result.release, result.release_state)

    def finish_measurements(self) -> None:
        """Let the worker handle every queued frame, then stop it."""
        self._measurements.put(None)
        self._measurer.join()

    def _announce(self, release: Release, state: HingeStates) -> None:
        """Latched release message: the instant, and the measured hinge states then."""
        assert self.release_publisher is not None
        self.release_publisher.publish(serialize(state))
        self.release = release
        self.player.stats.event("release")
        self.get_logger().info(
            f"release at bag time {(release.stamp_ns - self.bag_start_ns) / NS_PER_S:.3f} s "
            f"(stamp {release.stamp_ns} ns, confirmed "
            f"{(release.detected_ns - release.stamp_ns) / 1e6:.0f} ms later)"
        )

    def _publish_clock(self) -> None:
        assert self._clock_publisher is not None
        sec, nanosec = divmod(self.player.bag_time_ns(), NS_PER_S)
        message = Clock()
        message.clock.sec, message.clock.nanosec = sec, nanosec
        self._clock_publisher.publish(message)

    # Services.

    def _create_services(self) -> None:
        def trigger(action: Any) -> Any:
            def callback(_request: Any, response: Any) -> Any:
                response.success, response.message = action()
                return response

            return callback

        def pause() -> tuple[bool, str]:
            self.player.pause()
            return True, "paused"

        def resume() -> tuple[bool, str]:
            self.player.resume()
            return True, "playing"

        def toggle() -> tuple[bool, str]:
            return True, "paused" if self.player.toggle_pause() else "playing"

        def step() -> tuple[bool, str]:
            if not self.player.paused:
                return False, "step needs a paused replay (call ~/pause first)"
            message = self.player.step()
            if message is None:
                return False, "no message left to step to"
            offset = (message.stamp_ns - self.bag_start_ns) / NS_PER_S
            return True, f"published {message.topic} at bag time {offset:.6f} s"

        def seek() -> tuple[bool, str]:
            target = float(self._param("seek_to"))
            self.player.seek(self.bag_start_ns + round(target * NS_PER_S))
            return True, f"seeking to {target:.6f} s"

        def status() -> tuple[bool, str]:
            stats, range_ns = self.player.stats, self.bag.time_range
            state = "finished" if self.player.finished.is_set() else (
                "paused" if self.player.paused else "playing"
            )
            now_s = (self.player.bag_time_ns() - self.bag_start_ns) / NS_PER_S
            end_s = 0.0 if range_ns is None else (range_ns[1] - self.bag_start_ns) / NS_PER_S
            return True, (
                f"{state} at bag time {now_s:.3f} s of {end_s:.3f} s, rate "
                f"{self.player.rate}, {stats.total_published} published, "
                f"{stats.total_skipped} skipped"
            )

        services = (
            ("pause", pause), ("resume", resume), ("toggle_pause", toggle), ("step", step),
            ("seek", seek), ("status", status),
        )
        for name, action in services:
            self.create_service(Trigger, f"~/{name}", trigger(action))

        def set_paused(request: Any, response: Any) -> Any:
            (self.player.pause if request.data else self.player.resume)()
            response.success, response.message = True, "paused" if request.data else "playing"
            return response

        self.create_service(SetBool, "~/set_paused", set_paused)

    # End.

    def summary(self) -> str:
        """The end-of-replay summary (also written to ``summary_file`` when set)."""
        text = self.player.stats.format()
        short = self.short_reads()
        text += "".join(
            f"\n  SHORT READ {topic}: {seen} of {stored} stored messages"
            for topic, (seen, stored) in short.items()
        )
        if path := self._param("summary_file"):
            document = {
                "bag": str(self.bag.path),
                "consistency": self.bag.consistency.verdict(),
                "findings": [str(f) for f in self.bag.consistency.findings],
                "stored": {t: self.bag.topics[t].count for t in self.topics},
                "short_reads": {t: {"read": a, "stored": b} for t, (a, b) in short.items()},
                "release_stamp_ns": None if self.release is None else self.release.stamp_ns,
                **self.player.stats.as_dict(),
            }
            Path(path).write_text(json.dumps(document, indent=2) + "\n")
        return text

    def short_reads(self) -> dict[str, tuple[int, int]]:
        """Topics of which a full pass read fewer messages than the storage holds."""
        stats = self.player.stats
        full_pass = (
            self.window.end_ns is None
            and self.window.begin_ns == self.bag_start_ns
            and not stats.events.get("seek")
            and not stats.events.get("loop")
        )
        short: dict[str, tuple[int, int]] = {}
        if full_pass and self.player.completed:
            for topic in self.topics:
                counts = stats.topics.get(topic)
                seen = 0 if counts is None else counts.published + sum(counts.skipped.values())
                if seen != self.bag.topics[topic].count:
                    short[topic] = (seen, self.bag.topics[topic].count)
        return short

    def raise_priority(self) -> None:
        """Run the calling (replay) thread under SCHED_FIFO when ``realtime_priority`` asks.

        Other threads keep normal scheduling, so a loaded machine delays /clock and the
        measurements, not the deadlines. Needs CAP_SYS_NICE; without it a warning is logged."""
        priority = int(self._param("realtime_priority"))
        if priority <= 0:
            return
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        except (OSError, ValueError) as exc:
            self.get_logger().warning(f"realtime_priority {priority} not applied: {exc}")

    def linger(self, timeout_s: float = 3.0) -> None:
        """Give reliable subscribers time to acknowledge the last messages before exit."""
        for route in self.routes.values():
            if route.publisher is not None:
                route.publisher.wait_for_all_acked(Duration(seconds=timeout_s))

    def destroy_node(self) -> None:
        """Close the bag with the node."""
        self.bag.close()
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    """Console entry: ``vicon_replay --ros-args -p bag:=<path> [-p name:=value ...]``.

    SIGINT / SIGTERM end the replay after the message being published, then the summary is
    printed and reliable subscribers get time to acknowledge; a second signal ends at once.
    """
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:  # rcl's parse errors of --ros-args come as a private RCLError
        print(f"vicon_replay: error: {exc}", file=sys.stderr)
        return 1
    # Bound how long another thread (executor, measurements) can hold the GIL while a
    # deadline comes up: 0.2 ms instead of CPython's 5 ms.
    sys.setswitchinterval(2e-4)
    try:
        node = ReplayNode()
    except (BagError, ValueError) as exc:
        print(f"vicon_replay: error: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 1
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=_spin, args=(executor,), daemon=True)
    spinner.start()

    def on_signal(signum: int, _frame: object) -> None:
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_DFL)
        # From another thread: the handler runs in the replay thread, which may hold the lock.
        threading.Thread(target=node.player.stop, daemon=True).start()

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    node.raise_priority()
    code = 0
    try:
        node.player.run()
    except BagError as exc:
        node.get_logger().error(f"replay stopped: {exc}")
        code = 1
    node.finish_measurements()
    summary = node.summary()
    print(summary, flush=True)
    node.get_logger().info(summary)
    node.linger()
    executor.shutdown(timeout_sec=2.0)  # ends the spin before the context goes away
    spinner.join(timeout=5.0)
    node.destroy_node()
    rclpy.try_shutdown()
    return code


def _spin(executor: SingleThreadedExecutor) -> None:
    with contextlib.suppress(ExternalShutdownException):
        executor.spin()


if __name__ == "__main__":
    sys.exit(main())
