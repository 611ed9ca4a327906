"""``comparator``: measured vs predicted, live; residuals, metrics, a comparison bag and an .rrd.

Thin rclpy shell around :class:`origami_sim.compare.session.ComparisonSession`. Every contract
topic of the measured and predicted streams is subscribed raw: the bytes as received go into
the comparison bag, and the contract converters decode them for the comparison. Residuals,
pose errors and metrics are published on the comparison topics (and recorded). On SIGINT or
SIGTERM, at any moment, the pending samples are decided, the bag is finished, the ``.rrd`` is
flushed and finalized and the summary (console table + JSON) is written: everything received
up to then is kept. Every ``flush_period_s`` the bag closes a chunk, the ``.rrd`` is flushed and
``summary.json`` is refreshed (``"complete": false``), so a SIGKILL loses at most that period
(``vicon_bag_check --repair`` finishes the bag). Existing outputs are replaced only with
``overwrite:=true``; a full disk or an unwritable output is one line on stderr and exit 1.

Run: ``comparator --ros-args -p use_sim_time:=true -p output_dir:=out`` (follow the replay's
``/clock``), with ``-p viewer_url:=rerun+http://127.0.0.1:9876/proxy`` to stream to a viewer.
"""

from __future__ import annotations

import math
import signal
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import rclpy
from origami_msgs_py import contract
from origami_msgs_py.convert import (
    InvalidSampleError,
    deserialize,
    from_message,
    rclpy_class,
    serialize,
)
from origami_msgs_py.output_files import OutputError
from rcl_interfaces.msg import ParameterDescriptor, ParameterType
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from origami_sim.compare.align import AlignTolerances
from origami_sim.compare.geometry import scene_geometry
from origami_sim.compare.metrics import MetricSettings
from origami_sim.compare.record import ComparisonBag, check_outputs
from origami_sim.compare.rerun_log import RerunLog
from origami_sim.compare.session import ComparisonSession, Output, SessionSettings
from origami_sim.compare.summary import (
    comparison_document,
    format_markdown,
    format_table,
    write_json,
)

NODE_NAME = "comparator"
NS_PER_S = 1_000_000_000


def input_topics(subject: str) -> tuple[contract.TopicSpec, ...]:
    """The measured and predicted topics the comparator subscribes to (and records)."""
    return (
        *contract.measured_topics(subject),
        contract.MEASURED_HINGE_STATES,
        contract.RELEASE,
        *contract.predicted_panel_topics(subject),
        *contract.PREDICTED_TOPICS,
    )


READER_DEPTH = 5000
"""Reader history per input topic: a burst (fast replay, a busy CPU) waits here instead of
overwriting unread samples (50 s of a 100 Hz stream). Depth does not affect QoS matching."""


def reader_qos(spec: contract.QosSpec) -> object:
    """The contract's QoS with a deeper history for this reader (see :data:`READER_DEPTH`)."""
    return contract.QosSpec(
        spec.reliable, spec.transient_local, max(spec.depth, READER_DEPTH)
    ).to_rclpy()


class ComparatorNode(Node):
    """Subscribes, compares, publishes and records (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self._declare_parameters()
        p = self._param
        out = Path(p("output_dir"))
        self.rrd_path = Path(p("rrd_path") or out / "comparison.rrd")
        self.bag_path = Path(p("bag_path") or out / "comparison_bag")
        self.summary_path = Path(p("summary_path") or out / "summary.json")
        self.subject = p("subject")
        settings = SessionSettings(
            tolerances=AlignTolerances(
                exact_ns=round(p("exact_tolerance_s") * NS_PER_S),
                interpolation_ns=round(p("interpolation_tolerance_s") * NS_PER_S),
                max_wait_ns=round(p("max_wait_s") * NS_PER_S),
            ),
            metrics=MetricSettings(
                deployment_threshold_rad=math.radians(p("deployment_threshold_deg")),
                deployed_theta1_rad=math.radians(p("deployed_theta1_deg")),
                window_margin_s=p("window_margin_s"),
            ),
            subject=self.subject,
            metrics_period_ns=round(p("metrics_period_s") * NS_PER_S),
        )
        check_outputs(self.bag_path, [self.rrd_path, self.summary_path], p("overwrite"))
        self.bag = ComparisonBag(
            self.bag_path,
            self.subject,
            overwrite=p("overwrite"),
            flush_period_s=p("flush_period_s"),
        )
        geometry = scene_geometry(p("model") or None, p("variant"), warn=self.get_logger().warning)
        self.log = RerunLog(
            self.rrd_path,
            viewer_url=p("viewer_url") or None,
            geometry=geometry,
            recording_name=p("recording_name") or self.bag_path.name,
            chunk_rows=p("rerun_chunk_rows"),
        )
        self.session = ComparisonSession(settings, self.log)
        self.undecodable: dict[str, int] = {}
        self._outputs = {
            spec.name: self.create_publisher(
                rclpy_class(spec.msgtype), spec.name, spec.qos.to_rclpy()
            )
            for spec in contract.COMPARISON_TOPICS
        }
        self._inputs = [
            self.create_subscription(
                rclpy_class(spec.msgtype),
                spec.name,
                self._receiver(spec.name, spec.msgtype),
                reader_qos(spec.qos),
                raw=True,
            )
            for spec in input_topics(self.subject)
        ]
        self._flush_period_s = p("flush_period_s")
        self._next_flush = time.monotonic() + self._flush_period_s
        self.create_timer(self._flush_period_s, self.flush)  # also when nothing arrives
        self.finished = False
        self.get_logger().info(
            f"comparing; writing {self.bag_path}, {self.rrd_path} and {self.summary_path}"
        )

    def _declare_parameters(self) -> None:
        double, string = ParameterType.PARAMETER_DOUBLE, ParameterType.PARAMETER_STRING
        boolean, integer = ParameterType.PARAMETER_BOOL, ParameterType.PARAMETER_INTEGER
        spec: list[tuple[str, Any, int, str]] = [
            ("output_dir", "out", string, "Folder of the outputs (bag, .rrd, summary.json)"),
            ("rrd_path", "", string, "Rerun file; empty = <output_dir>/comparison.rrd"),
            (
                "bag_path",
                "",
                string,
                "Comparison bag directory; empty = <output_dir>/comparison_bag",
            ),
            ("summary_path", "", string, "Metrics JSON; empty = <output_dir>/summary.json"),
            (
                "overwrite",
                False,
                boolean,
                "Replace existing outputs (bag, .rrd, summary); else refuse to start",
            ),
            (
                "viewer_url",
                "",
                string,
                "Stream to a viewer, e.g. rerun+http://127.0.0.1:9876/proxy",
            ),
            ("recording_name", "", string, "Recording name shown in Rerun; empty = the bag's name"),
            ("model", "", string, "Model file for panel meshes and hinge frames; empty = default"),
            ("variant", "4dof", string, "Model variant whose hinge frames are drawn (1dof, 4dof)"),
            ("subject", contract.SUBJECT, string, "Vicon subject of the panel-pose topics"),
            ("exact_tolerance_s", 0.001, double, "Same grid point within this (s of bag time)"),
            (
                "interpolation_tolerance_s",
                0.02,
                double,
                "Interpolate only between predictions this close to the measured stamp (s)",
            ),
            (
                "max_wait_s",
                5.0,
                double,
                "Give up on a measured sample after this much newer data (s)",
            ),
            ("deployment_threshold_deg", 5.0, double, "Deployed when theta1 is this close (deg)"),
            ("deployed_theta1_deg", 0.0, double, "Fold 4-3 theta1 of the deployed state (deg)"),
            ("window_margin_s", 0.5, double, "Error window ends this long after deployment (s)"),
            ("metrics_period_s", 1.0, double, "Publish metrics every this much bag time (s)"),
            ("rerun_chunk_rows", 100, integer, "Rows per entity per columnar Rerun send"),
            (
                "flush_period_s",
                0.5,
                double,
                "Close a bag chunk, flush the .rrd, refresh the summary this often (s wall)",
            ),
        ]
        for name, default, kind, description in spec:
            self.declare_parameter(
                name,
                default,
                ParameterDescriptor(description=description, type=kind, read_only=True),
            )

    def _param(self, name: str) -> Any:
        return self.get_parameter(name).value

    def _receiver(self, topic: str, msgtype: str) -> Callable[[bytes], None]:
        def receive(data: bytes) -> None:
            self._on_raw(topic, msgtype, bytes(data))

        return receive

    def _on_raw(self, topic: str, msgtype: str, data: bytes) -> None:
        if self.finished:
            return
        try:
            sample = from_message(deserialize(data, msgtype), msgtype, panel=_panel(topic, msgtype))
        except (InvalidSampleError, ValueError, TypeError, KeyError, IndexError) as exc:
            self.undecodable[topic] = self.undecodable.get(topic, 0) + 1
            self.get_logger().warning(f"{topic}: message not compared ({exc})", once=True)
            sample = None
        clock_ns = self.get_clock().now().nanoseconds
        self.bag.write_raw(
            topic, msgtype, data, self.bag.log_time(clock_ns, getattr(sample, "stamp_ns", None))
        )
        if sample is not None:
            self._emit(self.session.on_sample(topic, sample), publish=True)
        if time.monotonic() >= self._next_flush:  # a busy executor may starve the timer
            self.flush()

    def _emit(self, outputs: list[Output], publish: bool) -> None:
        for topic, sample in outputs:
            data = serialize(sample)
            if publish:
                self._outputs[topic].publish(data)
            log_time = self.bag.log_time(self.get_clock().now().nanoseconds, sample.stamp_ns)
            self.bag.write_raw(
                topic, contract.topic_by_name(topic, self.subject).msgtype, data, log_time
            )

    def drain(
        self, executor: SingleThreadedExecutor, idle_spins: int = 15, limit_s: float = 20.0
    ) -> int:
        """Take the messages already delivered to this process: spin until ``idle_spins``
        consecutive waits of 20 ms brought nothing (counted in spins, not wall time, so a
        starved CPU does not cut the drain short), at most ``limit_s``; returns how many."""

        def taken() -> int:
            return sum(self.session.received.values()) + sum(self.undecodable.values())

        start = total = taken()
        deadline = time.monotonic() + limit_s
        idle = 0
        while idle < idle_spins and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.02)
            now = taken()
            idle = 0 if now != total else idle + 1
            total = now
        return total - start

    def flush(self) -> None:
        """Make what was received durable: a bag chunk, the .rrd, a refreshed summary
        (``OutputError`` when the disk is full: the caller stops the run)."""
        if not self.finished:
            self._next_flush = time.monotonic() + self._flush_period_s
            self.bag.flush()
            self.log.flush()
            self._write_summary(self.session.values(), complete=False)

    def _write_summary(self, metrics: dict[str, float], complete: bool, error: str = "") -> None:
        files = {"rrd": self.rrd_path, "bag": self.bag_path, "summary": self.summary_path}
        document = comparison_document(
            metrics,
            {k: str(v) for k, v in files.items()},
            self.session.received,
            self.bag.counts,
            self.undecodable,
            complete=complete,
            error=error,
        )
        # ours since check_outputs; the periodic copies are not synced (see write_json)
        write_json(self.summary_path, document, overwrite=True, sync=complete)

    def finish(self, publish: bool, failure: OutputError | None = None) -> str:
        """Decide what is pending, close the bag and the .rrd, write the summary (idempotent).

        Each output is closed even when another fails; ``failure`` (what stopped the run) or
        else the first close that failed is raised after all were tried.
        """
        if self.finished:
            return ""
        self.finished = True
        outputs = self.session.finish()  # decides what is pending: the metrics count it
        if failure is None:  # a failed bag takes no more messages
            self._emit(outputs, publish=publish)
        metrics = self.session.values()
        title = f"Comparison summary: {self.bag_path.name}"
        errors = [failure] if failure else []
        for close in (
            lambda: self.log.metrics_document(format_markdown(metrics, title)),
            self.bag.close,
            self.log.close,
            lambda: self._write_summary(
                metrics, complete=not errors, error=str(errors[0]) if errors else ""
            ),
        ):
            try:
                close()
            except OutputError as exc:
                errors.append(exc)
            except Exception as exc:  # the Rerun bindings raise their own types
                errors.append(OutputError(self.rrd_path, f"cannot finish ({exc})"))
        if errors:
            raise errors[0]
        return format_table(metrics, title)


def _panel(topic: str, msgtype: str) -> str | None:
    return topic.rsplit("/", 1)[-1] if msgtype.endswith("TransformStamped") else None


def main(args: list[str] | None = None) -> int:
    """Console entry: ``comparator --ros-args -p name:=value ...``.

    SIGINT / SIGTERM only raise a flag: the loop then takes every message already delivered
    (so nothing that reached the process is dropped), finishes the bag, the .rrd and the
    summary, and exits 0. Both signals are ignored while the outputs are being closed.
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = ComparatorNode()
    except (OSError, ValueError, OutputError) as exc:
        print(f"comparator: error: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 1
    stop: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        stop.append(signum)

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    failure: OutputError | None = None
    drained = 0
    try:
        while not stop and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
        drained = node.drain(executor)
    except OutputError as exc:  # a full disk, raised in a callback: stop, keep what is written
        failure = exc
    finally:
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)
        started = time.monotonic()
        try:
            table = node.finish(publish=rclpy.ok(), failure=failure)
        except OutputError as exc:
            failure = failure or exc
            table = ""
        print(table, flush=True)
        print(
            f"\ncomparison bag: {node.bag_path}\nrerun file:     {node.rrd_path}\n"
            f"summary:        {node.summary_path}  (closed in {time.monotonic() - started:.2f} s)",
            flush=True,
        )
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
    if failure is not None:
        print(f"comparator: error: {failure}", file=sys.stderr, flush=True)
        return 1
    node.get_logger().info(f"stopped; {drained} queued messages taken after the signal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
