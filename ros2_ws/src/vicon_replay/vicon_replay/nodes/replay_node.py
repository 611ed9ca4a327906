"""``vicon_replay``: replays a bag's recorded bytes at their recorded timing, with ``/clock``.

Thin rclpy shell: parameters (:mod:`vicon_replay.replay_options`), publishers, services and
lifecycle. The replay itself is :class:`vicon_replay.replay_session.ReplaySession` (ROS-free:
the bag, the routes, the player, the measured path). The replay loop runs in the main thread;
services, parameters and ``/clock`` are served by an executor thread, and the measurement by a
worker thread, so neither delays a deadline.

Run: ``vicon_replay --ros-args -p bag:=bags/trial.mcap -p rate:=2.0`` or
``python -m vicon_replay.nodes.replay_node --ros-args -p bag:=...``; ``--help`` lists the
parameters. Exit status: 0 done or stopped by SIGINT/SIGTERM, 1 a bag that cannot be replayed
(also: not through the ``rig`` description, or a full pass of panel poses that measured no
release; the one-line reason says what was expected), 2 a bad parameter.
"""

from __future__ import annotations

from origami_msgs_py.stop_signals import StopSignals, install_for

EARLY_STOP = install_for("vicon_replay", "vicon_replay.nodes.replay_node")
"""Signals taken over before the heavy imports when this process runs the node."""

import contextlib  # noqa: E402 (after the signals are taken over)
import sys  # noqa: E402
import threading  # noqa: E402
from typing import Any  # noqa: E402

from origami_msgs_py import contract, parameters  # noqa: E402
from origami_msgs_py.bagio import BagError  # noqa: E402
from origami_msgs_py.convert import rclpy_class  # noqa: E402
from origami_msgs_py.node_program import NodeProgram  # noqa: E402
from origami_msgs_py.output_files import OutputError  # noqa: E402
from origami_msgs_py.readiness import ReadinessReporter, wait_until_acknowledged  # noqa: E402
from origami_sim.measured.release import Release  # noqa: E402
from rcl_interfaces.msg import SetParametersResult  # noqa: E402
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from vicon_replay.replay_options import NODE_NAME, PARAMETERS, SUMMARY, ReplayOptions  # noqa: E402
from vicon_replay.replay_session import ReplaySession, RigReplayError, Route  # noqa: E402
from vicon_replay.schedule import NS_PER_S  # noqa: E402

EXIT_OK, EXIT_BAG = 0, 1
PROGRAM = NodeProgram(NODE_NAME, SUMMARY, PARAMETERS,
                      refusals=(BagError, OutputError, RigReplayError))


class ReplayNode(Node):
    """Publishes a bag's messages to absolute deadlines (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self.options = ReplayOptions.from_parameters(parameters.declare(self, PARAMETERS))
        logger = self.get_logger()
        self.session = ReplaySession(self.options, warn=logger.warning, info=logger.info)
        self.publishers_by_topic = {
            r.topic: self.create_publisher(r.message_class, r.output, r.qos.to_rclpy())
            for r in self.session.publications()
        }
        self.release_publisher = self._contract_publisher(contract.RELEASE, self.session.measured)
        self.hinge_publisher = self._contract_publisher(
            contract.MEASURED_HINGE_STATES, self.session.deriver is not None
        )
        self.player = self.session.start(
            self._publish,
            None if self.hinge_publisher is None else self.hinge_publisher.publish,
            self._announce if self.release_publisher is not None else None,
        )
        self._create_services()
        self.add_on_set_parameters_callback(self._on_parameters)
        self._clock_publisher = None
        if self.options.clock_frequency > 0.0:
            self._clock_publisher = self.create_publisher(
                Clock, contract.CLOCK.name, contract.CLOCK.qos.to_rclpy()
            )
            self.create_timer(1.0 / self.options.clock_frequency, self.publish_clock)
        self.readiness = ReadinessReporter(self)
        bag = self.session.bag
        self.get_logger().info(
            f"replaying {bag.path} ({self.session.selected_count} messages on "
            f"{len(self.session.topics)} topics, {bag.consistency.verdict()}) at rate "
            f"{self.options.rate}"
        )

    def _contract_publisher(self, spec: contract.TopicSpec, wanted: bool) -> Any:
        if not wanted:
            return None
        return self.create_publisher(
            rclpy_class(spec.msgtype), spec.name, spec.qos.for_writer().to_rclpy()
        )

    def _on_parameters(self, changed: list[Parameter]) -> SetParametersResult:
        for parameter in changed:
            spec = next((s for s in PARAMETERS if s.name == parameter.name), None)
            if spec is None or not spec.runtime:
                continue
            try:
                value = spec.check(parameter.value)
            except parameters.ParameterError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
            if spec.name == "rate":
                self.player.set_rate(value)
            elif spec.name == "seek_to":
                self.player.seek(self.session.bag_start_ns + round(value * NS_PER_S))
        return SetParametersResult(successful=True)

    def _publish(self, route: Route, data: bytes) -> None:
        self.publishers_by_topic[route.topic].publish(data)

    def _announce(self, release: Release, state: bytes) -> None:
        """Latched release message: the instant, and the measured hinge states then."""
        self.release_publisher.publish(state)
        self.get_logger().info(
            f"release at bag time {self.session.bag_time_s(release.stamp_ns):.3f} s "
            f"(stamp {release.stamp_ns} ns, confirmed "
            f"{(release.detected_ns - release.stamp_ns) / 1e6:.0f} ms later)"
        )

    def publish_clock(self) -> None:
        """Publish ``/clock`` at the player's bag time (the timer's tick; once more at the end)."""
        if self._clock_publisher is None:
            return
        sec, nanosec = divmod(self.player.bag_time_ns(), NS_PER_S)
        message = Clock()
        message.clock.sec, message.clock.nanosec = sec, nanosec
        self._clock_publisher.publish(message)

    def _create_services(self) -> None:
        player, session = self.player, self.session

        def step() -> tuple[bool, str]:
            if not player.paused:
                return False, "step needs a paused replay (call ~/pause first)"
            message = player.step()
            if message is None:
                return False, "no message left to step to"
            return True, (f"published {message.topic} at bag time "
                          f"{session.bag_time_s(message.stamp_ns):.6f} s")

        def seek() -> tuple[bool, str]:
            target = float(self.get_parameter("seek_to").value)
            player.seek(session.bag_start_ns + round(target * NS_PER_S))
            return True, f"seeking to {target:.6f} s"

        actions = {
            "pause": lambda: (player.pause(), (True, "paused"))[1],
            "resume": lambda: (player.resume(), (True, "playing"))[1],
            "toggle_pause": lambda: (True, "paused" if player.toggle_pause() else "playing"),
            "step": step,
            "seek": seek,
            "status": lambda: (True, session.status()),
        }
        for name, action in actions.items():
            self.create_service(Trigger, f"~/{name}", _trigger(action))

        def set_paused(request: Any, response: Any) -> Any:
            (player.pause if request.data else player.resume)()
            response.success, response.message = True, "paused" if request.data else "playing"
            return response

        self.create_service(SetBool, "~/set_paused", set_paused)

    def linger(self) -> None:
        """Wait until reliable subscribers have acknowledged the last messages, then exit
        (:func:`~origami_msgs_py.readiness.wait_until_acknowledged`: it logs what it waits
        for and warns of readers still short at its deadline)."""
        wait_until_acknowledged(self.publishers_by_topic.values(), self.get_logger())

    def destroy_node(self) -> None:
        """Close the bag with the node."""
        self.session.close()
        super().destroy_node()


def _trigger(action: Any) -> Any:
    def callback(_request: Any, response: Any) -> Any:
        response.success, response.message = action()
        return response

    return callback


def main(args: list[str] | None = None) -> int:
    """Console entry: ``vicon_replay --ros-args -p bag:=<path> [-p name:=value ...]``.

    SIGINT / SIGTERM end the replay after the message being published (during start-up: at
    once), then the summary is printed and reliable subscribers get time to acknowledge; a
    second signal ends at once.
    """
    return PROGRAM.main(args, EARLY_STOP, _replay)


def _replay(signals: StopSignals) -> int:
    # Bound how long another thread (executor, measurements) can hold the GIL while a
    # deadline comes up: 0.2 ms instead of CPython's 5 ms.
    sys.setswitchinterval(2e-4)
    node = ReplayNode()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=_spin, args=(executor,), daemon=True)
    spinner.start()
    signals.running(node.player.stop)
    node.session.raise_priority(node.get_logger().warning)
    code = EXIT_OK
    try:
        node.player.run()
    except BagError as exc:
        node.get_logger().error(f"replay stopped: {exc}")
        code = EXIT_BAG
    # The end holds /clock at the last stamp: say so at once, before the summary, rather than
    # at the timer's next tick (which a subscriber that stops at the summary may never see).
    node.publish_clock()
    node.session.finish_measurements()
    try:
        summary = node.session.summary()
    except OutputError as exc:  # the summary file could not be written: say so, keep the text
        code = PROGRAM.error(exc, EXIT_BAG)
        summary = node.session.summary(write=False)
    print(summary, flush=True)
    node.get_logger().info(summary)
    if (reason := node.session.unmeasured_reason()) is not None:  # a failure through a rig
        print(f"{NODE_NAME}: {'error' if node.session.rig else 'warning'}: {reason}", file=sys.stderr)
        code = EXIT_BAG if node.session.rig is not None else code
    node.linger()
    _close(node, executor, spinner)
    return code


def _close(node: Node, executor: SingleThreadedExecutor, spinner: threading.Thread) -> None:
    """End the spin, then destroy the node: a callback still running when its handles go away
    is what raises ``InvalidHandle`` at exit."""
    executor.shutdown(timeout_sec=5.0)
    spinner.join(timeout=5.0)
    if not spinner.is_alive():
        node.destroy_node()


def _spin(executor: SingleThreadedExecutor) -> None:
    with contextlib.suppress(ExternalShutdownException):
        executor.spin()


if __name__ == "__main__":
    sys.exit(main())
