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
from origami_msgs_py.output_files import OutputError  # noqa: E402
from origami_msgs_py.readiness import ReadinessReporter  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

from origami_sim.compare.comparator_options import (  # noqa: E402
    NODE_NAME,
    PARAMETERS,
    SUMMARY,
    output_paths,
    settings_from,
)
from origami_sim.compare.geometry import scene_geometry  # noqa: E402
from origami_sim.compare.record import ComparisonBag, check_outputs  # noqa: E402
from origami_sim.compare.rerun_log import RerunLog  # noqa: E402
from origami_sim.compare.session import ComparisonSession, Output  # noqa: E402
from origami_sim.compare.summary import (  # noqa: E402
    comparison_document,
    format_markdown,
    format_table,
    write_json,
)

EXIT_OK, EXIT_OUTPUT, EXIT_PARAMETER = 0, 1, 2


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
        values = parameters.declare(self, PARAMETERS)
        self.rrd_path, self.bag_path, self.summary_path = output_paths(values)
        self.subject = values["subject"]
        check_outputs(self.bag_path, [self.rrd_path, self.summary_path], values["overwrite"])
        self.bag = ComparisonBag(
            self.bag_path,
            self.subject,
            overwrite=values["overwrite"],
            flush_period_s=values["flush_period_s"],
        )
        geometry = scene_geometry(values["model"] or None, values["variant"],
                                  warn=self.get_logger().warning)
        self.log = RerunLog(
            self.rrd_path,
            viewer_url=values["viewer_url"] or None,
            geometry=geometry,
            recording_name=values["recording_name"] or self.bag_path.name,
            chunk_rows=values["rerun_chunk_rows"],
        )
        self.session = ComparisonSession(settings_from(values), self.log)
        self.undecodable: dict[str, int] = {}
        self._outputs = {
            spec.name: self.create_publisher(
                rclpy_class(spec.msgtype), spec.name, spec.qos.to_rclpy()
            )
            for spec in contract.COMPARISON_TOPICS
        }
        self._create_subscriptions()
        self._flush_period_s = values["flush_period_s"]
        self._next_flush = time.monotonic() + self._flush_period_s
        self.create_timer(self._flush_period_s, self.flush)  # also when nothing arrives
        self.readiness = ReadinessReporter(self)
        self.finished = False
        self.get_logger().info(
            f"comparing; writing {self.bag_path}, {self.rrd_path} and {self.summary_path}"
        )

    def _create_subscriptions(self) -> None:
        """Every measured and predicted contract topic, raw (the bytes go into the bag)."""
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
            self.bag.flush()
            self.log.flush()
            self._write_summary(self.session.values(), complete=False)
            # Counted from the end: a flush slower than the period (a loaded machine) must not
            # make every received message flush again.
            self._next_flush = time.monotonic() + self._flush_period_s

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

    SIGINT / SIGTERM before the node is made exit at once (nothing created yet); afterwards
    they only raise a flag: the loop then takes every message already delivered (so nothing that reached
    the process is dropped), finishes the bag, the .rrd and the summary, and exits 0. A second
    signal is ignored while the outputs are being closed.
    """
    argv = sys.argv[1:] if args is None else args
    if parameters.wants_help(argv):
        print(parameters.help_text(NODE_NAME, SUMMARY, PARAMETERS), end="")
        return EXIT_OK
    signals = EARLY_STOP or StopSignals(NODE_NAME, second="ignore").install()
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:  # rcl's parse errors of --ros-args come as a private RCLError
        print(f"{NODE_NAME}: error: {exc}", file=sys.stderr)
        return EXIT_PARAMETER
    stop = threading.Event()
    signals.running(stop.set)  # from here a signal never cuts the outputs short
    try:
        node = ComparatorNode()
    except (OSError, ValueError, OutputError) as exc:  # a ParameterError, an output, a model
        print(f"{NODE_NAME}: error: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return EXIT_PARAMETER if isinstance(exc, parameters.ParameterError) else EXIT_OUTPUT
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
        print(f"{NODE_NAME}: error: {failure}", file=sys.stderr, flush=True)
        return 1
    print(f"stopped; {drained} queued messages taken after the signal", flush=True)
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
