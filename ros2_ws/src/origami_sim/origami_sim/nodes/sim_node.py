"""``origami_sim``: the multibody deployment prediction, published on the contract's topics.

Thin rclpy shell: parameters, configuration and output schedule are
:mod:`origami_sim.prediction_stream` (ROS-free), the start from the measured state is
:func:`origami_sim.measured.measurement.measured_start`. The prediction starts either from a
preset of the model file (time zero = the node's clock once the simulation is ready; under
``use_sim_time`` the first ``/clock`` it sees) or from the measured state at release
(``initial_state:=measured``; time zero = the release stamp of the latched
``/measured/release``, the state from that message or, when it carries none, from the
``/measured/hinge_states`` sample at the stamp; the root pose from ``/vicon/<subject>/P4``).

Output sample ``k`` is published only once the node's clock has reached its stamp; after
``duration`` seconds the node prints a summary and exits 0. A diverging run (non-finite state,
runaway rate, failed closure projection) is never published: the node logs the time and the
last good state and exits 1. Bad parameters exit 2. SIGINT / SIGTERM end the node cleanly
after the current tick, or at once during start-up (the kernels' compile), exit 0.

Run: ``origami_sim --ros-args -p initial_state:=cup-down -p hinge_set:=physical`` or
``python -m origami_sim.nodes.sim_node --ros-args -p use_sim_time:=true -p initial_state:=measured``;
``--help`` lists the parameters.
"""

from __future__ import annotations

from origami_msgs_py.stop_signals import StopSignals, install_for

EARLY_STOP = install_for("origami_sim", "origami_sim.nodes.sim_node")
"""Signals taken over before the heavy imports (the engine) when this process runs the node."""

import math  # noqa: E402 (after the signals are taken over)
import sys  # noqa: E402
import threading  # noqa: E402
from collections import deque  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from origami_msgs_py import contract, parameters  # noqa: E402
from origami_msgs_py.convert import from_message, rclpy_class  # noqa: E402
from origami_msgs_py.node_program import NodeProgram  # noqa: E402
from origami_msgs_py.readiness import ReadinessReporter, wait_until_acknowledged  # noqa: E402
from origami_msgs_py.samples import HingeStates, PanelPose  # noqa: E402
from rclpy.clock import Clock, ClockType  # noqa: E402
from rclpy.node import Node  # noqa: E402

from origami_sim.measured.measurement import measured_start  # noqa: E402
from origami_sim.predicted_streams import NonFinitePredictionError  # noqa: E402
from origami_sim.prediction_stream import (  # noqa: E402
    MAX_SAMPLES_PER_STEP,
    NODE_NAME,
    PARAMETERS,
    SUMMARY,
    PredictionStream,
    SimConfig,
)
from origami_sim.simulate import DivergenceError, Simulation  # noqa: E402

HISTORY = 1000
"""Measured hinge-state and P4 pose messages kept to look up the state at the release stamp."""
ROOT_WAIT_S = 1.0
"""How long (wall s) after the release the node waits for a measured P4 pose near its stamp."""
WAIT_LOG_S = 5.0
"""Period (wall s) of the 'still waiting' messages."""
EXIT_OK, EXIT_DIVERGED, EXIT_BAD_CONFIG = 0, 1, 2
PROGRAM = NodeProgram(NODE_NAME, SUMMARY, PARAMETERS, refusals=(ValueError,),
                      refusal_code=EXIT_BAD_CONFIG)


class SimNode(Node):
    """Publishes the predicted deployment on the contract's ``/predicted/*`` topics."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self.config = SimConfig.from_parameters(parameters.declare(self, PARAMETERS))
        self.exit_code: int | None = None
        self.stream: PredictionStream | None = None
        self._lagging = False
        self._last_wait_log = -math.inf
        self._wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.publishers_by_topic = {
            spec.name: self.create_publisher(
                rclpy_class(spec.msgtype), spec.name, spec.qos.for_writer().to_rclpy()
            )
            for spec in (*contract.predicted_panel_topics(self.config.subject),
                         *contract.PREDICTED_TOPICS)
        }
        self.release: HingeStates | None = None
        self._release_wall_s = math.inf
        self.hinge_history: deque[HingeStates] = deque(maxlen=HISTORY)
        self.root_history: deque[PanelPose] = deque(maxlen=HISTORY)
        self.preset: Simulation | None = None
        if self.config.measured:
            self._create_subscriptions()
            self.config.warm_up()
        else:  # assembled (and compiled) now: time zero is fixed once it is ready
            self.preset = self.config.preset_simulation()
        self.timer = self.create_timer(0.5 / self.config.options.output_rate, self._tick,
                                       clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.readiness = ReadinessReporter(self)  # after the compile: reports once it can run
        options = self.config.options
        self.get_logger().info(
            f"hinge set {self.config.hinge_set}, initial state {self.config.initial_state}, "
            f"{options.integrator} / {options.constraint}, {options.output_rate:g} Hz for "
            f"{options.duration:g} s"
        )

    def _create_subscriptions(self) -> None:
        """The measured inputs of ``initial_state:=measured``: the release, the hinge states
        and the root pose, kept for the state at the release stamp (read with the backlog of
        a stream that must not be lost: a starved node must still find that state)."""
        def on_release(sample: HingeStates) -> None:
            self.release = sample
            self._release_wall_s = self._wall_s()

        for spec, store in (
            (contract.RELEASE, on_release),
            (contract.MEASURED_HINGE_STATES, self.hinge_history.append),
            (contract.panel_pose_topic("P4", self.config.subject), self.root_history.append),
        ):
            self.create_subscription(rclpy_class(spec.msgtype), spec.name, _decoded(spec, store),
                                     spec.qos.for_reader().to_rclpy())

    def _wall_s(self) -> float:
        return self._wall.now().nanoseconds / 1e9

    def _wait_log(self, message: str) -> None:
        if self._wall_s() - self._last_wait_log >= WAIT_LOG_S:
            self.get_logger().info(message)
            self._last_wait_log = self._wall_s()

    def _start(self) -> PredictionStream | None:
        """The prediction once its inputs are there (``None`` while waiting)."""
        now_ns = self.get_clock().now().nanoseconds
        if not self.config.measured:
            assert self.preset is not None
            if now_ns == 0:  # use_sim_time and no /clock yet
                self._wait_log("waiting for /clock (use_sim_time is set)")
                return None
            return PredictionStream(self.preset, now_ns, self.config.subject)
        if self.release is None:
            self._wait_log(f"waiting for the release on {contract.RELEASE.name}")
            return None
        start = measured_start(self.release, self.hinge_history, self.root_history)
        if start is None:
            self._wait_log(f"{contract.RELEASE.name} (stamp {self.release.stamp_ns} ns) carries "
                           f"no state; waiting for {contract.MEASURED_HINGE_STATES.name} at it")
            return None
        if start.root_pose is None:
            if self._wall_s() - self._release_wall_s < ROOT_WAIT_S:
                return None  # the pose stream may still be arriving
            self.get_logger().warning("no measured P4 pose at the release: the predicted "
                                      "structure starts with P4 at the world origin")
        if abs(now_ns - start.stamp_ns) > 60e9:
            self.get_logger().warning(
                f"the release stamp is {(now_ns - start.stamp_ns) / 1e9:.1f} s from this node's "
                "clock; set use_sim_time:=true when the release comes from a replayed bag")
        return PredictionStream(self.config.measured_simulation(start), start.stamp_ns,
                                self.config.subject)

    def _tick(self) -> None:
        if self.exit_code is not None:
            return
        try:
            if self.stream is None:
                self.stream = self._start()
                if self.stream is None:
                    return
                self._started(self.stream)
            self._publish_due(self.stream)
        except (DivergenceError, NonFinitePredictionError) as exc:
            self._fail(EXIT_DIVERGED, f"prediction stopped: {exc}")
        except np.linalg.LinAlgError as exc:  # NaN reached a linear solve inside the engine
            assert self.stream is not None
            self._fail(EXIT_DIVERGED, f"prediction stopped: {self.stream.singular_message(exc)}")
        except ValueError as exc:  # the measured state, a hinge file: bad input, named
            self._fail(EXIT_BAD_CONFIG, str(exc))

    def _started(self, stream: PredictionStream) -> None:
        if note := self.config.hinge_set_note(stream.sim.variant):
            self.get_logger().warning(note)
        for note in stream.sim.notes:
            self.get_logger().info(note)
        self.get_logger().info(f"predicting {stream.sim.variant} from "
                               f"{self.config.initial_state}, time zero {stream.t0_ns} ns")

    def _publish_due(self, stream: PredictionStream) -> None:
        for messages in stream.due(self.get_clock().now().nanoseconds):
            if not self.context.ok():  # shut down by a signal mid-tick
                return
            for item in messages:
                self.publishers_by_topic[item.topic].publish(item.data)
        lagging = stream.behind > MAX_SAMPLES_PER_STEP
        if lagging and not self._lagging:
            self.get_logger().warning(
                f"prediction is {stream.behind} samples behind the clock (integration slower "
                "than the clock, or the clock jumped); catching up, every sample is still "
                "published")
        self._lagging = lagging
        if stream.finished:
            self.get_logger().info(stream.summary())
            self.exit_code = EXIT_OK

    def _fail(self, code: int, message: str) -> None:
        self.get_logger().error(message)
        self.exit_code = code

    def linger(self) -> None:
        """Wait until reliable subscribers have acknowledged the last samples, then exit
        (:func:`~origami_msgs_py.readiness.wait_until_acknowledged`: it logs what it waits
        for and warns of readers still short at its deadline)."""
        if self.context.ok():
            wait_until_acknowledged(self.publishers_by_topic.values(), self.get_logger())


def _decoded(spec: contract.TopicSpec, store: Any) -> Any:
    def callback(msg: Any) -> None:
        store(from_message(msg, spec.msgtype))

    return callback


def main(args: list[str] | None = None) -> int:
    """Console entry: ``origami_sim [--ros-args -p name:=value ...]``; returns the exit code.

    SIGINT / SIGTERM during start-up (the model's assembly, the kernels' compile) exit at once;
    afterwards they only set a flag (a Python exception raised inside a compiled integration
    call would corrupt it), and the loop ends after the current tick. A model file or hinge
    set the model refuses is one line and exit 2.
    """
    return PROGRAM.main(args, EARLY_STOP, _predict)


def _predict(signals: StopSignals) -> int:
    stop = threading.Event()
    node = SimNode()
    try:
        signals.running(stop.set)
        while not stop.is_set() and node.exit_code is None:
            rclpy.spin_once(node, timeout_sec=0.1)
        if node.exit_code is not None:
            node.linger()
            return node.exit_code
        samples = 0 if node.stream is None else node.stream.next_index
        node.get_logger().info(f"stopped by {signals.name} after {samples} samples")
        return EXIT_OK
    finally:
        node.destroy_node()


if __name__ == "__main__":
    sys.exit(main())
