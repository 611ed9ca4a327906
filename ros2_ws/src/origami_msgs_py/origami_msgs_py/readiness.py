"""The start-up handshake: each node reports how many peers each of its endpoints has matched.

Why a report and not the graph view: DDS discovery is asynchronous and each side of a stream
matches on its own. A writer that has matched a reader sends to it, but until the reader has
matched the writer it drops what arrives, and a reliable KEEP_LAST writer may have overwritten
it by the time the reader asks again: the first frames of a replay are then lost for good. What a
third participant sees of the graph (who publishes, who subscribes) says nothing about either
side's matching, and waiting a fixed time only makes the loss rarer. So every node of the suite
publishes, latched on :data:`~origami_msgs_py.contract.READINESS`, the matched count rmw gives
for each of its endpoints (``Publisher.get_subscription_count``, the writer side;
``Subscription.get_publisher_count``, the reader side), and whoever resumes a paused replay
waits until, for every stream between reporting endpoints, both sides have matched all of the
other side (:func:`unmatched`). Endpoints of nodes that do not report (a user's own tools) are
not waited for.

- :class:`ReadinessReporter`: attach once to a node after its endpoints exist; it publishes at
  start and whenever a count changes (checked on a steady-clock timer, so it runs while a
  simulated clock is paused).
- :class:`ReadinessMonitor`: the orchestrator's side (the demo, the test harness, the
  benchmarks); counts its own node's endpoints directly.
- :func:`unmatched`: the pure rule, from the reports alone.
- :func:`wait_until_acknowledged`: the end's counterpart: a node whose streams end waits until
  its readers have acknowledged every sample before it exits (its writers' backlog dies with it).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Collection, Iterable, Mapping
from typing import Any

from origami_msgs_py import contract

Report = Mapping[str, int]
"""``"pub <topic>"`` / ``"sub <topic>"`` -> matched peers of that endpoint."""

PERIOD_S = 0.05
"""How often (steady time, s) a reporter checks its endpoints' counts."""
MONITOR_DEPTH = 100
"""Reader history of the monitor: one latched report per writer must all be kept."""
IGNORED_TOPICS = frozenset({"/rosout", "/parameter_events", contract.READINESS.name})
"""Endpoints every rclpy node has, and the handshake's own topic."""
ACK_TIMEOUT_S = 10.0
"""Longest wait (s) at the end of a node's streams for their readers to acknowledge everything.
A reader that fell behind (starved of CPU, or frozen) learns what it missed at the writer's next
heartbeat (Fast DDS: every 3 s) and then asks for the repairs, and a reliable reader delivers
nothing past a gap until it is filled: with the former 3 s per writer, a replay ended while a
comparator frozen mid-replay and thawed was still catching up, and the comparator recorded 1 of
302 poses (suite under load; reproduced every second run with 0.2 s). Returns as soon as all is
acknowledged, so only a reader that is gone (until DDS drops it) or stuck costs the full wait."""
ACK_NOTICE_S = 1.0
"""After this long (s) without every acknowledgment, :func:`wait_until_acknowledged` says that
it is waiting, and for what."""


class NotMatchedError(TimeoutError):
    """The graph did not match in time; the message lists what was still missing."""


def endpoint_counts(node: Any) -> dict[str, int]:
    """The matched-peer count of each publisher and subscription of an rclpy ``node``."""
    counts: dict[str, int] = {}
    for publisher in node.publishers:
        if publisher.topic_name not in IGNORED_TOPICS:
            counts[f"pub {publisher.topic_name}"] = publisher.get_subscription_count()
    for subscription in node.subscriptions:
        if subscription.topic_name not in IGNORED_TOPICS:
            counts[f"sub {subscription.topic_name}"] = subscription.get_publisher_count()
    return counts


def unmatched(reports: Mapping[str, Report], nodes: Collection[str] = ()) -> list[str]:
    """What is still missing before every stream is matched on both sides (empty: ready).

    A stream is a topic that some reporting node publishes and some reporting node subscribes.
    Each of its publishers must have matched at least as many subscriptions as the reports hold,
    and each subscription at least as many publishers. Every node named in ``nodes`` (fully
    qualified names, e.g. ``/comparator``) must have reported.
    """
    missing = [f"no readiness report from {name} yet" for name in nodes if name not in reports]
    publishers: dict[str, list[tuple[str, int]]] = {}
    subscribers: dict[str, list[tuple[str, int]]] = {}
    for name, report in reports.items():
        for key, count in report.items():
            side, topic = key.split(" ", 1)
            (publishers if side == "pub" else subscribers).setdefault(topic, []).append(
                (name, count)
            )
    for topic in sorted(set(publishers) & set(subscribers)):
        readers, writers = subscribers[topic], publishers[topic]
        missing += [
            f"{name}'s publisher of {topic} has matched {count} of {len(readers)} subscriptions"
            for name, count in writers
            if count < len(readers)
        ]
        missing += [
            f"{name}'s subscription to {topic} has matched {count} of {len(writers)} publishers"
            for name, count in readers
            if count < len(writers)
        ]
    return missing


def _to_message(name: str, counts: Mapping[str, int]) -> Any:
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

    return DiagnosticStatus(
        level=DiagnosticStatus.OK,
        name=name,
        message="matched peers per endpoint",
        values=[KeyValue(key=key, value=str(value)) for key, value in sorted(counts.items())],
    )


def _steady_clock() -> Any:
    from rclpy.clock import Clock, ClockType

    return Clock(clock_type=ClockType.STEADY_TIME)


class ReadinessReporter:
    """Publishes ``node``'s matched counts on the readiness topic (see the module docstring)."""

    def __init__(self, node: Any) -> None:
        from diagnostic_msgs.msg import DiagnosticStatus

        self._node = node
        self._name = node.get_fully_qualified_name()
        self._publisher = node.create_publisher(
            DiagnosticStatus, contract.READINESS.name, contract.READINESS.qos.to_rclpy()
        )
        self._last: dict[str, int] | None = None
        self._timer = node.create_timer(PERIOD_S, self.check, clock=_steady_clock())
        self.check()

    def check(self) -> None:
        """Publish the counts if they changed since the last report."""
        counts = endpoint_counts(self._node)
        if counts != self._last:
            self._last = counts
            self._publisher.publish(_to_message(self._name, counts))


class ReadinessMonitor:
    """Collects the reports on ``node``'s graph and tells when every stream has matched.

    ``local_nodes`` are other nodes of this process (a test's receivers) whose endpoints are
    counted directly, like ``node``'s own.
    """

    def __init__(self, node: Any, local_nodes: Iterable[Any] = ()) -> None:
        from diagnostic_msgs.msg import DiagnosticStatus
        from rclpy.qos import QoSProfile

        self.node = node
        self.local_nodes = [node, *local_nodes]
        self.reports: dict[str, dict[str, int]] = {}
        qos = contract.READINESS.qos.to_rclpy()
        qos = QoSProfile(
            history=qos.history,
            depth=MONITOR_DEPTH,
            reliability=qos.reliability,
            durability=qos.durability,
        )
        self._subscription = node.create_subscription(
            DiagnosticStatus, contract.READINESS.name, self._on_report, qos
        )

    def _on_report(self, message: Any) -> None:
        self.reports[message.name] = {kv.key: int(kv.value) for kv in message.values}

    def missing(self, nodes: Iterable[str] = ()) -> list[str]:
        """:func:`unmatched` over the reports and the local nodes' endpoints."""
        reports = dict(self.reports)
        for local in self.local_nodes:
            reports[local.get_fully_qualified_name()] = endpoint_counts(local)
        return unmatched(reports, [fully_qualified(n) for n in nodes])

    def wait(
        self,
        spin_once: Callable[[float], None],
        nodes: Iterable[str] = (),
        timeout_s: float = 60.0,
        alive: Callable[[], None] = lambda: None,
        note: Callable[[list[str]], None] | None = None,
        note_every_s: float = 15.0,
    ) -> None:
        """Spin until :meth:`missing` is empty; :class:`NotMatchedError` after ``timeout_s``.

        ``spin_once(seconds)`` processes callbacks; ``alive()`` may raise when a process that
        is waited for has died (so the wait fails at once with that reason); ``note(missing)``
        is called every ``note_every_s`` while waiting (to say what is still missing).
        """
        nodes = list(nodes)
        start = time.monotonic()
        next_note = start + note_every_s
        while (missing := self.missing(nodes)) and time.monotonic() < start + timeout_s:
            alive()
            if note is not None and time.monotonic() >= next_note:
                next_note += note_every_s
                note(missing)
            spin_once(0.05)
        if missing:
            raise NotMatchedError(
                f"the graph did not match within {timeout_s:.0f} s: " + "; ".join(missing)
            )


def fully_qualified(name: str) -> str:
    """``comparator`` -> ``/comparator``; a name with a leading slash is kept."""
    return name if name.startswith("/") else f"/{name}"


def wait_until_acknowledged(
    publishers: Iterable[Any], log: Any, timeout_s: float = ACK_TIMEOUT_S
) -> list[str]:
    """Wait, with one deadline for all, until every reader of each rclpy publisher has
    acknowledged all its samples (reliable writers; best effort ones return at once).

    ``log`` (an rclpy logger) gets one info line naming the topics when the wait passes
    :data:`ACK_NOTICE_S`, so a user sees why the node has not exited yet, and one warning
    naming those still not acknowledged at the deadline. Returns those topics (empty: every
    reader has everything).
    """
    from rclpy.duration import Duration

    start = time.monotonic()
    pending = list(publishers)
    for wait_s in (min(ACK_NOTICE_S, timeout_s), timeout_s):
        late = []
        for publisher in pending:
            remaining = max(0.0, start + wait_s - time.monotonic())
            if not publisher.wait_for_all_acked(Duration(seconds=remaining)):
                late.append(publisher)
        pending = late
        if not pending or wait_s >= timeout_s:
            break
        log.info(f"waiting up to {timeout_s:.0f} s for the readers of "
                 f"{', '.join(p.topic_name for p in pending)} to acknowledge the last messages")
    late_topics = [p.topic_name for p in pending]
    if late_topics:
        log.warning(f"the readers of {', '.join(late_topics)} did not acknowledge every message "
                    f"within {timeout_s:.0f} s: they may not have received the end")
    return late_topics
