"""``comparator``: measured vs predicted, live; residuals, metrics, a comparison bag and an .rrd.

Thin rclpy shell around :class:`origami_sim.compare.session.ComparisonSession` (the comparison)
and :class:`origami_sim.compare.record.ComparisonRecord` (its outputs). Every contract
topic of the measured and predicted streams is subscribed raw: the bytes as received go into
the comparison bag, and the contract converters decode them for the comparison. Residuals,
pose errors and metrics are published on the comparison topics (and recorded). On SIGINT or
SIGTERM, at any moment, the pending samples are decided, the bag is finished, the ``.rrd`` is
flushed and finalized and the summary (console table + JSON) is written: everything received
up to then is kept. Every ``flush_period_s`` the bag closes a chunk, the ``.rrd`` is flushed and
``summary.json`` is refreshed (``"complete": false``), so a SIGKILL loses at most that period
(``vicon_bag_check --repair`` finishes the bag). Existing outputs are replaced only with
``overwrite:=true``; a full disk or an unwritable output is one line on stderr and exit 1.

Every output carries the provenance (:mod:`origami_msgs_py.provenance`): ``-p source:=<bag>``
names the replayed trial (with its checksum, synthetic or measured), ``model`` and ``hinge_set``
what predicted it.

Run: ``comparator --ros-args -p use_sim_time:=true -p output_dir:=out`` (follow the replay's
``/clock``), with ``-p viewer_url:=rerun+http://127.0.0.1:9876/proxy`` to stream to a viewer.
"""

from __future__ import annotations

from origami_msgs_py.stop_signals import StopSignals, install_for

EARLY_STOP = install_for("comparator", "origami_sim.nodes.comparator_node", second="ignore")
"""Signals taken over before the heavy imports when this process runs the node; a second
signal is ignored: the outputs are being closed."""

import sys  # noqa: E402 (after the signals are taken over)
import threading  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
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
from origami_msgs_py.output_files import OutputError  # noqa: E402
from origami_msgs_py.readiness import ReadinessReporter  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402

from origami_sim.compare.comparator_options import (  # noqa: E402
    NODE_NAME,
    PARAMETERS,
    SUMMARY,
    input_topics,
    output_paths,
    provenance_from,
    recording_name,
    settings_from,
)
from origami_sim.compare.geometry import scene_geometry  # noqa: E402
from origami_sim.compare.record import ComparisonBag, ComparisonRecord, check_outputs  # noqa: E402
from origami_sim.compare.rerun_log import RerunLog  # noqa: E402
from origami_sim.compare.session import ComparisonSession, Output  # noqa: E402

PROGRAM = NodeProgram(NODE_NAME, SUMMARY, PARAMETERS, refusals=(OSError, ValueError, OutputError),
                      second="ignore")


class ComparatorNode(Node):
    """Subscribes, compares, publishes and records (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        values = parameters.declare(self, PARAMETERS)
        rrd_path, bag_path, summary_path = output_paths(values)
        self.subject = values["subject"]
        check_outputs(bag_path, [rrd_path, summary_path], values["overwrite"])
        provenance = provenance_from(values)
        name = recording_name(values, bag_path)
        bag = ComparisonBag(bag_path, self.subject, overwrite=values["overwrite"],
                            provenance=provenance)
        log = RerunLog(
            rrd_path,
            viewer_url=values["viewer_url"] or None,
            geometry=scene_geometry(values["model"] or None, values["variant"],
                                    warn=self.get_logger().warning),
            recording_name=name,
            chunk_rows=values["rerun_chunk_rows"],
            provenance=provenance,
            prediction=values["prediction"],
        )
        self.session = ComparisonSession(settings_from(values), log)
        self.record = ComparisonRecord(self.session, bag, log, summary_path, name)
        self._outputs = {
            spec.name: self.create_publisher(
                rclpy_class(spec.msgtype), spec.name, spec.qos.for_writer().to_rclpy()
            )
            for spec in contract.COMPARISON_TOPICS
        }
        self._inputs = [  # every input raw: the bytes go into the bag
            self.create_subscription(rclpy_class(spec.msgtype), spec.name,
                                     self._receiver(spec.name, spec.msgtype),
                                     spec.qos.for_reader().to_rclpy(), raw=True)
            for spec in input_topics(self.subject)
        ]
        self._flush_period_s = values["flush_period_s"]
        self._next_flush = time.monotonic() + self._flush_period_s
        self.create_timer(self._flush_period_s, self.flush)  # also when nothing arrives
        self.readiness = ReadinessReporter(self)
        self.get_logger().info(f"comparing {provenance.source}; writing {bag_path}, {rrd_path} "
                               f"and {summary_path}")

    def _receiver(self, topic: str, msgtype: str) -> Callable[[bytes], None]:
        def receive(data: bytes) -> None:
            self._on_raw(topic, msgtype, bytes(data))

        return receive

    def _on_raw(self, topic: str, msgtype: str, data: bytes) -> None:
        if self.record.finished:
            return
        try:
            sample = from_message(deserialize(data, msgtype), msgtype, panel=_panel(topic, msgtype))
        except (InvalidSampleError, ValueError, TypeError, KeyError, IndexError) as exc:
            undecodable = self.record.undecodable
            undecodable[topic] = undecodable.get(topic, 0) + 1
            self.get_logger().warning(f"{topic}: message not compared ({exc})", once=True)
            sample = None
        self.record.write_raw(topic, msgtype, data, self._clock_ns(),
                              getattr(sample, "stamp_ns", None))
        if sample is not None:
            self._emit(self.session.on_sample(topic, sample), publish=True)
        if time.monotonic() >= self._next_flush:  # a busy executor may starve the timer
            self.flush()

    def _clock_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    def _emit(self, outputs: list[Output], publish: bool) -> None:
        for topic, sample in outputs:
            data = serialize(sample)
            if publish:
                self._outputs[topic].publish(data)
            msgtype = contract.topic_by_name(topic, self.subject).msgtype
            self.record.write_raw(topic, msgtype, data, self._clock_ns(), sample.stamp_ns)

    def taken(self) -> int:
        """Messages taken so far (compared or not decodable)."""
        return sum(self.session.received.values()) + sum(self.record.undecodable.values())

    def drain(
        self, executor: SingleThreadedExecutor, idle_spins: int = 15, limit_s: float = 20.0
    ) -> int:
        """Take the messages already delivered to this process: spin until ``idle_spins``
        consecutive waits of 20 ms brought nothing (counted in spins, not wall time, so a
        starved CPU does not cut the drain short), at most ``limit_s``; returns how many."""
        start = total = self.taken()
        deadline = time.monotonic() + limit_s
        idle = 0
        while idle < idle_spins and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.02)
            now = self.taken()
            idle = 0 if now != total else idle + 1
            total = now
        return total - start

    def flush(self) -> None:
        """Make what was received durable (``OutputError`` when the disk is full: the caller
        stops the run)."""
        self.record.flush()
        # Counted from the end: a flush slower than the period (a loaded machine) must not
        # make every received message flush again.
        self._next_flush = time.monotonic() + self._flush_period_s

    def finish(self, publish: bool, failure: OutputError | None = None) -> str:
        """Decide what is pending, close the outputs; returns the console table (see
        :meth:`ComparisonRecord.finish`)."""
        return self.record.finish(lambda outputs: self._emit(outputs, publish), failure)


def _panel(topic: str, msgtype: str) -> str | None:
    return topic.rsplit("/", 1)[-1] if msgtype.endswith("TransformStamped") else None


def main(args: list[str] | None = None) -> int:
    """Console entry: ``comparator --ros-args -p name:=value ...``.

    SIGINT / SIGTERM before the node is made exit at once (nothing received yet); afterwards
    they only raise a flag: the loop then takes every message already delivered (so nothing
    that reached the process is dropped), finishes the bag, the .rrd and the summary, and
    exits 0. A second signal is ignored while the outputs are being closed.
    """
    return PROGRAM.main(args, EARLY_STOP, _compare)


def _compare(signals: StopSignals) -> int:
    stop = threading.Event()
    node = ComparatorNode()
    # From here a signal never cuts the outputs short. Before, it exits at once: nothing was
    # received yet (a bag begun then is finished by `vicon_bag_check --repair`), and making the
    # node takes up to 2 s (the model, Rerun's blueprint), the whole budget of a prompt stop.
    signals.running(stop.set)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    failure: OutputError | None = None
    drained = 0
    try:
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
        drained = node.drain(executor)
    except OutputError as exc:  # a full disk, raised in a callback: stop, keep what is written
        failure = exc
    finally:
        started = time.monotonic()
        try:
            table = node.finish(publish=rclpy.ok(), failure=failure)
        except OutputError as exc:
            failure = failure or exc
            table = ""
        print(f"{table}\n\n{node.record.paths()}  (closed in "
              f"{time.monotonic() - started:.2f} s)", flush=True)
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
    if failure is not None:
        return PROGRAM.error(failure)
    print(f"stopped; {drained} queued messages taken after the signal", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
