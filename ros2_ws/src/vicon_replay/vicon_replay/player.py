"""The replay loop: messages out at their absolute deadlines, with pause, step, seek and loop.

ROS-free: the node hands in ``check`` (vet a message while it waits for its deadline) and
``publish`` (send it at the deadline), and calls the thread-safe commands from its service and
parameter callbacks; tests drive it with a fake clock. Waiting is a sleep until shortly before
the deadline, then a short busy spin, so a message leaves within microseconds of its deadline,
without a cumulative drift.

Work that follows from the published messages but is not itself due at a deadline (the
replay's derived hinge states and release detection) runs in the waits, through ``idle``,
in this same thread. A worker thread would compete for the GIL: every time this loop gave
the GIL up (a file read, a sleep) it waited up to a switch interval to get it back, and at
rate 2 with derived hinge states the replay fell 40-100 ms behind its deadlines.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Generator
from dataclasses import dataclass
from typing import Protocol

from origami_msgs_py.bagio import BagMessage

from vicon_replay.replay_summary import ReplayStats
from vicon_replay.schedule import PlaybackWindow, Schedule

Check = Callable[[BagMessage], "str | None"]
"""Vet a message before its deadline: ``None`` to publish it, else the reason to skip it."""

Publish = Callable[[BagMessage], None]
"""Send one vetted message (called at its deadline)."""

Idle = Callable[[], bool]
"""Do one piece of deferred work; ``False`` when there was none (see the module docstring)."""

IDLE_MARGIN_NS = 2_000_000
"""Idle work starts only while a deadline is further away than this (ns): one piece (a
capture frame's hinge states, 0.3-1 ms; the release fit, 3 ms) ends before the spin."""

OpenStream = Callable[[int, "int | None"], Generator[BagMessage, None, None]]
"""Messages from bag time ``start_ns`` (inclusive) to ``stop_ns`` (exclusive), in time order."""


class WallClock(Protocol):
    """A monotonic clock that can wait for a deadline and be woken early."""

    def now_ns(self) -> int:
        """Current time (ns)."""
        ...

    def sleep_until(self, deadline_ns: int | None, wake: threading.Event) -> bool:
        """Wait until ``deadline_ns`` (``None``: until woken); ``False`` when ``wake`` was set
        first."""
        ...


class MonotonicClock:
    """``time.monotonic_ns`` with sleep-then-spin waits.

    Args:
        spin_s: Busy-wait this long before each deadline (s); sleeping covers the rest.
    """

    def __init__(self, spin_s: float = 0.001) -> None:
        self.spin_ns = round(spin_s * 1e9)

    def now_ns(self) -> int:
        """``time.monotonic_ns()``."""
        return time.monotonic_ns()

    def sleep_until(self, deadline_ns: int | None, wake: threading.Event) -> bool:
        """Sleep (wakeable) until ``spin_s`` before the deadline, then spin to it."""
        if deadline_ns is None:
            wake.wait()
            return False
        while True:
            remaining = deadline_ns - time.monotonic_ns()
            if remaining <= 0:
                return True
            if remaining > self.spin_ns:
                if wake.wait((remaining - self.spin_ns) / 1e9):
                    return False
                continue
            while time.monotonic_ns() < deadline_ns:
                pass  # the last spin_s: a sleep would overshoot by the scheduler's slack
            return True


@dataclass
class _Cursor:
    """Where the loop is: the open stream, the message waiting for its deadline, the stamp
    published last, and whether anything was published in this pass of the window."""

    stream: Generator[BagMessage, None, None]
    pending: BagMessage | None = None
    previous_ns: int | None = None
    played: bool = False

    def restart(self, stream: Generator[BagMessage, None, None]) -> None:
        """Continue from a new stream (seek or loop)."""
        self.stream.close()
        self.stream = stream
        self.pending, self.previous_ns = None, None


class StepRequest:
    """A pending ``step``: ``done`` is set once answered; ``message`` is what was published."""

    def __init__(self) -> None:
        self.done = threading.Event()
        self.message: BagMessage | None = None

    def answer(self, message: BagMessage | None) -> None:
        """Record the outcome and wake the requester."""
        self.message = message
        self.done.set()


class Player:
    """Plays a stream of bag messages to their deadlines (see the module docstring).

    Args:
        open_stream: Opens the message stream at a bag time (used again on seek and loop).
        window: Bag-time window to play (start offset, duration / until).
        publish: Sends one message at its deadline (see :data:`Publish`).
        check: Vets each message as soon as it is read (see :data:`Check`); default: all pass.
        on_jump: Called when the bag time jumps (seek, loop), before the next message is read.
        idle: Deferred work, run while waiting for a deadline or paused (see :data:`Idle`).
        rate: Speed factor (> 0).
        loop: Start over at the window's beginning after its end.
        start_paused: Wait for :meth:`resume` (or :meth:`step`) before the first message.
        clock: Wall clock (default :class:`MonotonicClock`).
    """

    def __init__(
        self,
        open_stream: OpenStream,
        window: PlaybackWindow,
        publish: Publish,
        *,
        check: Check | None = None,
        on_jump: Callable[[], None] | None = None,
        idle: Idle | None = None,
        rate: float = 1.0,
        loop: bool = False,
        start_paused: bool = False,
        clock: WallClock | None = None,
    ) -> None:
        self.open_stream = open_stream
        self.window = window
        self.publish = publish
        self.check = check
        self.on_jump = on_jump
        self.idle = idle
        self.loop = loop
        self.clock: WallClock = clock or MonotonicClock()
        self.stats = ReplayStats()
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._commands: list[tuple[str, object]] = []
        self._schedule = Schedule(rate, self.clock.now_ns(), window.begin_ns, paused=start_paused)
        self._horizon_ns: int | None = None  # stamp of the next message to publish
        self._clock_floor_ns: int | None = None  # last /clock value since the last jump
        self.finished = threading.Event()
        self.completed = False
        """True once the window was played to its end (not stopped early)."""

    # Thread-safe commands (service and parameter callbacks call these).

    def _command(self, name: str, arg: object = None) -> None:
        with self._lock:
            self._commands.append((name, arg))
            self._wake.set()

    def pause(self) -> None:
        """Stop the bag time; the next message waits for :meth:`resume`."""
        self._command("pause")

    def resume(self) -> None:
        """Continue from where the bag time stopped."""
        self._command("resume")

    def toggle_pause(self) -> bool:
        """Pause if playing, resume if paused; returns the new paused state."""
        paused = not self.paused
        self._command("pause" if paused else "resume")
        return paused

    def seek(self, bag_ns: int) -> None:
        """Continue at bag time ``bag_ns`` (clamped to the window); keeps the paused state."""
        end = self.window.end_ns
        self._command("seek", max(self.window.begin_ns, bag_ns if end is None else min(bag_ns, end)))

    def set_rate(self, rate: float) -> None:
        """Change the speed factor (> 0) without a jump in bag time."""
        if not rate > 0.0:
            raise ValueError(f"rate must be > 0, got {rate}")
        self._command("rate", rate)

    def request_step(self) -> StepRequest:
        """While paused: publish the next message now (answered through the request)."""
        request = StepRequest()
        self._command("step", request)
        return request

    def step(self, timeout_s: float = 5.0) -> BagMessage | None:
        """:meth:`request_step` and wait; the message published, ``None`` at the end or when
        not paused."""
        request = self.request_step()
        request.done.wait(timeout_s)
        return request.message

    def stop(self) -> None:
        """End :meth:`run` at the next opportunity."""
        self._command("stop")

    @property
    def rate(self) -> float:
        """The current speed factor."""
        with self._lock:
            return self._schedule.rate

    @property
    def paused(self) -> bool:
        """True while the bag time stands still."""
        with self._lock:
            return self._schedule.paused

    def bag_time_ns(self) -> int:
        """The bag time (ns) for ``/clock``: the schedule's, but never past the next message
        still to be published (so a late replay or the end holds the clock at a real stamp),
        and monotonic between jumps (seek, loop)."""
        with self._lock:
            now_ns = self._schedule.bag_time(self.clock.now_ns())
            if self._horizon_ns is not None:
                now_ns = min(now_ns, self._horizon_ns)
            if self._clock_floor_ns is not None:
                now_ns = max(now_ns, self._clock_floor_ns)
            self._clock_floor_ns = now_ns
            return now_ns

    # The loop.

    def run(self) -> ReplayStats:
        """Play until the window ends (and ``loop`` is off) or :meth:`stop`; returns the stats."""
        try:
            self._run()
        finally:
            self.finished.set()
        return self.stats

    def _run(self) -> None:
        cursor = _Cursor(self.open_stream(self.window.begin_ns, self.window.end_ns))
        self._read(cursor)  # the first read (index, chunk) happens before the anchor
        with self._lock:  # anchor now, not at construction: start-up time must not cause a burst
            self._schedule.seek(self.window.begin_ns, self.clock.now_ns())
        steps: list[StepRequest] = []
        try:
            while True:
                paused = self._apply_commands(cursor, steps)
                if paused is None:
                    return
                if steps and not paused:
                    _answer(steps)  # stepping is for a paused replay only
                if cursor.pending is None:
                    if not self._read(cursor) and not self._restart(cursor):
                        return
                    continue  # commands may have arrived while reading
                self._play(cursor, steps, paused)
        finally:
            cursor.stream.close()
            _answer(steps)

    def _apply_commands(self, cursor: _Cursor, steps: list[StepRequest]) -> bool | None:
        """Apply queued commands; returns the paused state, ``None`` to stop."""
        with self._lock:
            commands, self._commands = self._commands, []
            self._wake.clear()
            now = self.clock.now_ns()
            for name, arg in commands:
                if name == "stop":
                    return None
                if name == "pause":
                    self._schedule.pause(now)
                elif name == "resume":
                    self._schedule.resume(now)
                elif name == "rate":
                    self._schedule.set_rate(float(arg), now)  # type: ignore[arg-type]
                elif name == "seek":
                    target = int(arg)  # type: ignore[call-overload]
                    cursor.restart(self.open_stream(target, self.window.end_ns))
                    self._schedule.seek(target, now)
                    self.stats.event("seek")
                    self._jumped()
                elif name == "step":
                    assert isinstance(arg, StepRequest)
                    steps.append(arg)
            return self._schedule.paused

    def _read(self, cursor: _Cursor) -> bool:
        """Read and vet the next message into ``cursor.pending``; ``False`` at the end."""
        message = next(cursor.stream, None)
        if message is None:
            return False
        cursor.pending = None if self._skipped(message) else message
        if cursor.pending is not None:
            with self._lock:
                self._horizon_ns = message.stamp_ns
        return True

    def _restart(self, cursor: _Cursor) -> bool:
        """At the end of the window: start over (loop) or finish; ``False`` when finished."""
        if not (self.loop and cursor.played):
            self.completed = True
            with self._lock:  # /clock stops with the last message
                self._schedule.pause(self.clock.now_ns())
            return False
        cursor.restart(self.open_stream(self.window.begin_ns, self.window.end_ns))
        cursor.played = False  # a pass that publishes nothing ends the loop
        with self._lock:
            self._schedule.seek(self.window.begin_ns, self.clock.now_ns())
        self.stats.event("loop")
        self._jumped()
        return True

    def _play(self, cursor: _Cursor, steps: list[StepRequest], paused: bool) -> None:
        """Publish the pending message: now for a step, else at its deadline (unless woken)."""
        message = cursor.pending
        assert message is not None
        # A stamp older than its predecessor is published at once (its deadline has passed),
        # never reordered, and counted.
        in_order = cursor.previous_ns is None or message.stamp_ns >= cursor.previous_ns
        if steps:
            self._deliver(message, None)
            with self._lock:
                self._schedule.seek(message.stamp_ns, self.clock.now_ns())
            steps.pop(0).answer(message)
        elif paused:
            self._work_while_idle(None)
            self.clock.sleep_until(None, self._wake)
            return
        else:
            with self._lock:
                deadline = self._schedule.deadline(message.stamp_ns)
            self._work_while_idle(deadline)
            if deadline is None or not self.clock.sleep_until(deadline, self._wake):
                return  # woken by a command: it is applied first
            error = self.clock.now_ns() - deadline
            self._deliver(message, error if in_order else None)
        if not in_order:
            self.stats.event("out_of_order")
        cursor.previous_ns = message.stamp_ns
        cursor.played = True
        cursor.pending = None

    def _work_while_idle(self, deadline_ns: int | None) -> None:
        """Run ``idle`` work until none is left, a command arrives, or the deadline (``None``:
        none, paused) comes within :data:`IDLE_MARGIN_NS`."""
        if self.idle is None:
            return
        while not self._wake.is_set() and (
            deadline_ns is None or deadline_ns - self.clock.now_ns() > IDLE_MARGIN_NS
        ):
            if not self.idle():
                return

    def _jumped(self) -> None:
        """Bag time jumped (seek, loop): the clock may go back, the hook is told. The lock is
        held by the caller or not needed (plain attribute writes)."""
        self._horizon_ns = self._clock_floor_ns = None
        if self.on_jump is not None:
            self.on_jump()

    def _skipped(self, message: BagMessage) -> bool:
        reason = None if self.check is None else self.check(message)
        if reason is not None:
            self.stats.skipped(message.topic, reason)
        return reason is not None

    def _deliver(self, message: BagMessage, error_ns: int | None) -> None:
        self.publish(message)
        self.stats.published(message.topic, error_ns)


def _answer(steps: list[StepRequest]) -> None:
    """Answer every open step request with "nothing published"."""
    while steps:
        steps.pop(0).answer(None)
