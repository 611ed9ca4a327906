"""Replay schedule: recorded log times to absolute wall-clock deadlines (ROS-free).

Bag time is the recorded log time (int ns since epoch); wall time is a monotonic clock (int ns).
While playing, a message recorded at bag time ``b`` is due at::

    deadline(b) = anchor_wall + (b - anchor_bag) / rate

The anchor pair is set when playback starts and moved only by pause/resume, seek, a rate change
or a loop, never per message, so deadlines do not accumulate drift. While paused, bag time stands
still and no message is due.
"""

from __future__ import annotations

from dataclasses import dataclass

NS_PER_S = 1_000_000_000


@dataclass(frozen=True)
class PlaybackWindow:
    """The part of a bag to play, in bag time (ns).

    Attributes:
        begin_ns: First bag time played (bag start plus the start offset).
        end_ns: Exclusive end (from ``duration`` / ``until``), ``None`` to play to the end.
    """

    begin_ns: int
    end_ns: int | None


def playback_window(
    bag_start_ns: int, start_offset_s: float = 0.0, duration_s: float = 0.0, until_s: float = 0.0
) -> PlaybackWindow:
    """The window from the node's parameters.

    Args:
        bag_start_ns: Log time of the bag's first message (ns).
        start_offset_s: Skip this much bag time from the start (s, >= 0).
        duration_s: Play at most this much bag time from the offset (s); 0 = to the end.
        until_s: Stop at this bag time measured from the bag start (s); 0 = to the end.
            With both, the earlier end wins.

    Raises:
        ValueError: A negative value, or an ``until`` not after the start offset.
    """
    for name, value in (("start_offset", start_offset_s), ("duration", duration_s), ("until", until_s)):
        if value < 0.0:
            raise ValueError(f"{name} must be >= 0 s, got {value}")
    begin = bag_start_ns + round(start_offset_s * NS_PER_S)
    ends = []
    if duration_s > 0.0:
        ends.append(begin + round(duration_s * NS_PER_S))
    if until_s > 0.0:
        if until_s <= start_offset_s:
            raise ValueError(f"until ({until_s} s) must be after start_offset ({start_offset_s} s)")
        ends.append(bag_start_ns + round(until_s * NS_PER_S))
    return PlaybackWindow(begin, min(ends) if ends else None)


class Schedule:
    """Deadlines of bag times at a rate factor, with pause, resume, seek and rate changes.

    Args:
        rate: Playback speed factor (> 0; 2 plays twice as fast).
        now_ns: Current wall time (ns).
        bag_ns: Bag time that plays at ``now_ns``.
        paused: Start paused (bag time stays at ``bag_ns`` until :meth:`resume`).
    """

    def __init__(self, rate: float, now_ns: int, bag_ns: int, *, paused: bool = False) -> None:
        self._check_rate(rate)
        self.rate = rate
        self.paused = paused
        self._anchor_wall = now_ns
        self._anchor_bag = bag_ns

    @staticmethod
    def _check_rate(rate: float) -> None:
        if not rate > 0.0:
            raise ValueError(f"rate must be > 0, got {rate}")

    def bag_time(self, now_ns: int) -> int:
        """Bag time (ns) at wall time ``now_ns``; frozen while paused."""
        if self.paused:
            return self._anchor_bag
        return self._anchor_bag + round((now_ns - self._anchor_wall) * self.rate)

    def deadline(self, bag_ns: int) -> int | None:
        """Wall time (ns) at which bag time ``bag_ns`` is due; ``None`` while paused."""
        if self.paused:
            return None
        return self._anchor_wall + round((bag_ns - self._anchor_bag) / self.rate)

    def pause(self, now_ns: int) -> None:
        """Freeze bag time at its value now (no-op when already paused)."""
        if not self.paused:
            self._anchor_bag = self.bag_time(now_ns)
            self.paused = True

    def resume(self, now_ns: int) -> None:
        """Continue from the frozen bag time, so nothing that was due during the pause bursts."""
        if self.paused:
            self._anchor_wall = now_ns
            self.paused = False

    def seek(self, bag_ns: int, now_ns: int) -> None:
        """Jump to bag time ``bag_ns`` (it plays at ``now_ns``; stays paused if paused)."""
        self._anchor_bag = bag_ns
        self._anchor_wall = now_ns

    def set_rate(self, rate: float, now_ns: int) -> None:
        """Change the speed factor without a jump in bag time."""
        self._check_rate(rate)
        self._anchor_bag = self.bag_time(now_ns)
        self._anchor_wall = now_ns
        self.rate = rate
