"""Test helper process: echoes every contract topic, raw bytes, onto ``/echo<topic>``.

Raw (serialized) subscriptions and publications, so what comes back is exactly what the other
process's converters produced.
"""

from __future__ import annotations

import sys

import rclpy
from origami_msgs_py import contract
from origami_msgs_py.convert import rclpy_class
from origami_msgs_py.readiness import ReadinessReporter
from rclpy.executors import ExternalShutdownException


def main() -> None:
    """Echo all contract topics until interrupted."""
    rclpy.init(args=sys.argv)
    node = rclpy.create_node("contract_echo")
    keep = []
    for spec in contract.all_topics():
        if spec in contract.GRAPH_TOPICS:
            continue
        cls = rclpy_class(spec.msgtype)
        publisher = node.create_publisher(cls, "/echo" + spec.name, spec.qos.to_rclpy())
        keep.append(publisher)
        keep.append(
            node.create_subscription(
                cls, spec.name, publisher.publish, spec.qos.to_rclpy(), raw=True
            )
        )
    keep.append(ReadinessReporter(node))  # its matched counts: the test waits for both sides
    print("echo ready", flush=True)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
