"""``panel_markers``: the measured and predicted panels as ``MarkerArray`` meshes for RViz and
Foxglove (which have no display for bare ``TransformStamped`` topics).

Thin rclpy shell around :class:`origami_sim.panel_markers.PanelMeshFrames`: subscribes to the
measured (``/vicon/<subject>/<panel>``) and predicted (``/predicted/<subject>/<panel>``) panel
poses and publishes, per capture frame / prediction sample, one ``TRIANGLE_LIST`` marker per
panel on ``/measured/panel_meshes`` and ``/predicted/panel_meshes`` (the model file's outlines,
the suite palette, lifetime 20 ms). Nothing is drawn for the prediction before it starts.

Run: ``panel_markers --ros-args -p use_sim_time:=true`` beside the replay and the simulator;
in RViz add two MarkerArray displays on those topics (or open the shipped
``origami_twin/config/twin.rviz``). Parameters: :data:`origami_sim.panel_markers.PARAMETERS`
(``--help`` lists them). SIGINT / SIGTERM stop it at any moment.
"""

from __future__ import annotations

from origami_msgs_py.stop_signals import StopSignals, install_for

EARLY_STOP = install_for("panel_markers", "origami_sim.nodes.panel_markers_node")
"""Signals taken over before the heavy imports when this process runs the node."""

import sys  # noqa: E402 (after the signals are taken over)
import threading  # noqa: E402
from typing import Any  # noqa: E402

import rclpy  # noqa: E402
from origami_msgs_py import contract, parameters  # noqa: E402
from origami_msgs_py.convert import (  # noqa: E402
    InvalidSampleError,
    deserialize,
    from_message,
    rclpy_class,
    serialize,
)
from origami_msgs_py.node_program import NodeProgram  # noqa: E402
from origami_msgs_py.samples import PanelMeshes, PanelPose  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402

from origami_sim.model.prototype import load_model  # noqa: E402
from origami_sim.panel_markers import (  # noqa: E402
    NODE_NAME,
    PARAMETERS,
    SUMMARY,
    PanelMeshFrames,
)

PROGRAM = NodeProgram(NODE_NAME, SUMMARY, PARAMETERS, refusals=(OSError, ValueError))


class PanelMarkersNode(Node):
    """Subscribes to the panel poses, publishes the panel meshes (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        values = parameters.declare(self, PARAMETERS)
        subject, prediction = values["subject"], values["prediction"]
        model = load_model(values["model"] or None)
        self.frames = {
            source: PanelMeshFrames(model, source, subject, prediction)
            for source in (contract.MEASURED_SOURCE, contract.PREDICTED_SOURCE)
        }
        self.published = {source: 0 for source in self.frames}
        marker_class = rclpy_class(contract.MEASURED_PANEL_MESHES.msgtype)
        self.mesh_publishers = {
            source: self.create_publisher(
                marker_class, contract.panel_mesh_topic(source).name, spec.qos.to_rclpy()
            )
            for source, spec in (
                (contract.MEASURED_SOURCE, contract.MEASURED_PANEL_MESHES),
                (contract.PREDICTED_SOURCE, contract.PREDICTED_PANEL_MESHES),
            )
        }
        pose_class = rclpy_class("geometry_msgs/msg/TransformStamped")
        self.pose_subscriptions = [
            self.create_subscription(
                pose_class,
                spec.name,
                self._receiver(source, panel),
                spec.qos.to_rclpy(),
                raw=True,
            )
            for source in self.frames
            for panel in contract.PANELS
            for spec in (contract.panel_pose_topic(panel, subject, source),)
        ]

    def _receiver(self, source: str, panel: str) -> Any:
        def receive(data: bytes) -> None:
            msgtype = "geometry_msgs/msg/TransformStamped"
            sample = from_message(deserialize(bytes(data), msgtype), msgtype, panel=panel)
            assert isinstance(sample, PanelPose)
            self._publish(source, self.frames[source].add(sample))

        return receive

    def _publish(self, source: str, frames: list[PanelMeshes]) -> None:
        for frame in frames:
            try:
                data = serialize(frame)
            except InvalidSampleError as exc:
                self.get_logger().warning(f"panel meshes not published ({exc})", once=True)
                continue
            self.mesh_publishers[source].publish(data)
            self.published[source] += 1

    def finish(self) -> None:
        """Publish the frames still being filled."""
        for source, frames in self.frames.items():
            self._publish(source, frames.finish())


def main(args: list[str] | None = None) -> int:
    """Console entry: ``panel_markers --ros-args -p name:=value ...``."""
    return PROGRAM.main(args, EARLY_STOP, _draw)


def _draw(signals: StopSignals) -> int:
    stop = threading.Event()
    node = PanelMarkersNode()
    signals.running(stop.set)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
        node.finish()
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
    return 0


if __name__ == "__main__":
    sys.exit(main())
