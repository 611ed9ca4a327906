"""End-of-replay summary: per-topic counts and timing-error statistics (ROS-free).

Timing error is the actual publish time minus the message's deadline (wall clock, ns), kept in a
fixed 1 µs histogram (0 to 100 ms, plus an overflow bin) so memory does not grow with the bag.
"""

from __future__ import annotations

import threading
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

_BIN_NS = 1_000
_BINS = 100_000  # 0 .. 100 ms at 1 µs


@dataclass
class TopicCounts:
    """What happened to one topic's messages."""

    published: int = 0
    skipped: Counter[str] = field(default_factory=Counter)


class ReplayStats:
    """Counts per topic (published, skipped by reason) and timing errors of scheduled publishes.

    Thread-safe: the replay loop and the measurement worker both count."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.topics: dict[str, TopicCounts] = {}
        self.events: Counter[str] = Counter()
        self._histogram = np.zeros(_BINS + 1, dtype=np.int64)
        self.timed = 0
        self.max_error_ns = 0

    def _topic(self, topic: str) -> TopicCounts:
        return self.topics.setdefault(topic, TopicCounts())

    def published(self, topic: str, error_ns: int | None) -> None:
        """A message went out; ``error_ns`` is actual minus deadline, ``None`` for a step."""
        with self._lock:
            self._topic(topic).published += 1
            if error_ns is not None:
                error_ns = max(error_ns, 0)
                self._histogram[min(error_ns // _BIN_NS, _BINS)] += 1
                self.timed += 1
                self.max_error_ns = max(self.max_error_ns, error_ns)

    def skipped(self, topic: str, reason: str, count: int = 1) -> None:
        """``count`` messages of ``topic`` were not published, for ``reason``."""
        with self._lock:
            self._topic(topic).skipped[reason] += count

    def event(self, name: str) -> None:
        """Count a bag-wide event (``loop``, ``seek``, ``out_of_order`` ...)."""
        with self._lock:
            self.events[name] += 1

    def _quantile_bin(self, q: float) -> int:
        return int(np.searchsorted(np.cumsum(self._histogram), q * self.timed, side="left"))

    def error_quantile_ms(self, q: float) -> float:
        """Quantile ``q`` of the timing error (ms, 1 µs resolution); NaN before any publish.

        In the overflow bin this is the histogram's upper end, a lower bound of the quantile
        (see :meth:`quantile_overflowed`)."""
        if self.timed == 0:
            return float("nan")
        return min(self._quantile_bin(q) * _BIN_NS, self.max_error_ns) / 1e6

    def quantile_overflowed(self, q: float) -> bool:
        """Whether quantile ``q`` lies beyond the histogram (>= its upper end)."""
        return self.timed > 0 and self._quantile_bin(q) >= _BINS

    def error_quantile_text(self, q: float) -> str:
        """Quantile ``q`` for people: ``0.120 ms``, or ``>= 100.000 ms`` when it overflowed."""
        value = f"{self.error_quantile_ms(q):.3f} ms"
        return f">= {value}" if self.quantile_overflowed(q) else value

    @property
    def total_published(self) -> int:
        """Messages published on all topics."""
        return sum(t.published for t in self.topics.values())

    @property
    def total_skipped(self) -> int:
        """Messages skipped on all topics, for any reason."""
        return sum(sum(t.skipped.values()) for t in self.topics.values())

    def as_dict(self) -> dict[str, object]:
        """The summary as plain data (for a JSON file): counts per topic, timing in ms."""
        return {
            "published": self.total_published,
            "skipped": self.total_skipped,
            "timing_error_ms": {
                "p50": self.error_quantile_ms(0.5),
                "p99": self.error_quantile_ms(0.99),
                "max": self.max_error_ns / 1e6,
                "scheduled_messages": self.timed,
                "overflowed": {
                    "p50": self.quantile_overflowed(0.5),
                    "p99": self.quantile_overflowed(0.99),
                },
            },
            "events": dict(self.events),
            "topics": {
                name: {"published": c.published, "skipped": dict(c.skipped)}
                for name, c in sorted(self.topics.items())
            },
        }

    def format(self) -> str:
        """The multi-line summary printed and logged at the end of a replay."""
        lines = [
            f"replay summary: {self.total_published} published, {self.total_skipped} skipped",
            f"  timing error (actual - deadline): p50 {self.error_quantile_text(0.5)}, "
            f"p99 {self.error_quantile_text(0.99)}, max {self.max_error_ns / 1e6:.3f} ms "
            f"over {self.timed} scheduled messages",
        ]
        if self.events:
            lines.append("  events: " + ", ".join(f"{k} {v}" for k, v in sorted(self.events.items())))
        width = max((len(t) for t in self.topics), default=0)
        for name in sorted(self.topics):
            counts = self.topics[name]
            skipped = ", ".join(f"{n} {reason}" for reason, n in sorted(counts.skipped.items()))
            lines.append(
                f"  {name:<{width}}  published {counts.published:>7}"
                + (f"  skipped {skipped}" if skipped else "")
            )
        return "\n".join(lines)
