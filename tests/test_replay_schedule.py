"""Replay schedule and player loop, driven by a fake clock: timing as behaviour, no wall time."""

from __future__ import annotations

import threading
from collections.abc import Callable, Generator

import numpy as np
import pytest
from origami_msgs_py.bagio import BagMessage
from vicon_replay.player import IDLE_MARGIN_NS, Player
from vicon_replay.replay_summary import ReplayStats
from vicon_replay.schedule import NS_PER_S, PlaybackWindow, Schedule, playback_window

T0 = 1_000 * NS_PER_S
PERIOD = 10_000_000  # 100 Hz


class FakeClock:
    """Virtual monotonic time; actions run when the clock reaches their time (they may wake
    the player, exactly as a service call would)."""

    def __init__(self, start_ns: int = 5 * NS_PER_S) -> None:
        self.now = start_ns
        self.actions: list[tuple[int, Callable[[], None]]] = []

    def at(self, time_ns: int, action: Callable[[], None]) -> None:
        self.actions.append((time_ns, action))
        self.actions.sort(key=lambda a: a[0])

    def now_ns(self) -> int:
        return self.now

    def sleep_until(self, deadline_ns: int | None, wake: threading.Event) -> bool:
        if wake.is_set():
            return False
        if self.actions and (deadline_ns is None or self.actions[0][0] <= deadline_ns):
            time_ns, action = self.actions.pop(0)
            self.now = max(self.now, time_ns)
            action()
            return False
        if deadline_ns is None:
            raise AssertionError("player waits forever: nothing left to wake it")
        self.now = max(self.now, deadline_ns)
        return True


def bag(n: int, period: int = PERIOD, topic: str = "/t") -> list[BagMessage]:
    return [BagMessage(T0 + i * period, topic, i.to_bytes(4, "little")) for i in range(n)]


def source(messages: list[BagMessage]) -> Callable[[int, int | None], Generator[BagMessage]]:
    def open_stream(start: int, stop: int | None) -> Generator[BagMessage]:
        for m in messages:
            if m.stamp_ns >= start and (stop is None or m.stamp_ns < stop):
                yield m

    return open_stream


def make_player(
    messages: list[BagMessage], clock: FakeClock, window: PlaybackWindow | None = None, **kw
) -> tuple[Player, list[tuple[int, BagMessage]]]:
    sent: list[tuple[int, BagMessage]] = []
    player = Player(
        source(messages),
        window or PlaybackWindow(messages[0].stamp_ns, None),
        lambda m: sent.append((clock.now, m)),
        clock=clock,
        **kw,
    )
    return player, sent


def test_deadlines_are_absolute_so_publish_delays_do_not_accumulate() -> None:
    clock = FakeClock()
    rng = np.random.default_rng(7)
    sent: list[int] = []

    def slow_publish(_: BagMessage) -> None:
        sent.append(clock.now)
        clock.now += int(rng.integers(0, 3_000_000))  # each publish costs 0-3 ms

    messages = bag(10_000)
    player = Player(source(messages), PlaybackWindow(T0, None), slow_publish, clock=clock)
    start = clock.now
    player.run()
    lateness = np.array(sent) - (start + np.arange(len(messages)) * PERIOD)
    assert lateness.min() >= 0
    assert lateness.max() < 3_000_000  # bounded by one publish, not growing with the count
    assert abs(np.mean(np.diff(sent)) - PERIOD) < 1_000  # mean period exact to 1 µs over 100 s


@pytest.mark.parametrize("rate", [0.5, 2.0, 10.0])
def test_rate_scales_the_wall_time(rate: float) -> None:
    clock = FakeClock()
    player, sent = make_player(bag(101), clock, rate=rate)
    start = clock.now
    player.run()
    span = sent[-1][0] - start
    assert span == pytest.approx(100 * PERIOD / rate, abs=2)
    assert [m for _, m in sent] == bag(101)


def test_pause_freezes_bag_time_and_resume_does_not_burst() -> None:
    clock = FakeClock()
    player, sent = make_player(bag(100), clock)
    start = clock.now
    clock.at(start + 305_000_000, player.pause)  # between messages 30 and 31
    clock.at(start + 5_305_000_000, player.resume)  # 5 s later
    player.run()
    times = np.array([t for t, _ in sent])
    assert len(sent) == 100
    assert np.min(np.diff(times)) >= PERIOD - 1  # no burst after the resume
    assert times[31] - times[30] == pytest.approx(5 * NS_PER_S + PERIOD, abs=2)
    assert times[-1] - start == pytest.approx(99 * PERIOD + 5 * NS_PER_S, abs=2)


def test_bag_time_for_clock_follows_rate_and_pause() -> None:
    schedule = Schedule(rate=2.0, now_ns=0, bag_ns=T0)
    assert schedule.bag_time(NS_PER_S) == T0 + 2 * NS_PER_S
    schedule.pause(NS_PER_S)
    assert schedule.bag_time(10 * NS_PER_S) == T0 + 2 * NS_PER_S
    assert schedule.deadline(T0 + 3 * NS_PER_S) is None
    schedule.resume(10 * NS_PER_S)
    assert schedule.deadline(T0 + 3 * NS_PER_S) == 10 * NS_PER_S + NS_PER_S // 2
    schedule.set_rate(1.0, 11 * NS_PER_S)
    assert schedule.bag_time(12 * NS_PER_S) == T0 + 5 * NS_PER_S
    with pytest.raises(ValueError, match="rate"):
        schedule.set_rate(0.0, 0)


def test_seek_lands_on_the_first_message_at_or_after_the_target() -> None:
    clock = FakeClock()
    player, sent = make_player(bag(100), clock)
    start = clock.now
    clock.at(start + 105_000_000, lambda: player.seek(T0 + 705_000_000))
    player.run()
    indices = [int.from_bytes(m.data, "little") for _, m in sent]
    assert indices == [*range(11), *range(71, 100)]
    seek_time = start + 105_000_000
    assert sent[11][0] == seek_time + 5_000_000  # message 71 is 5 ms after the seek target
    assert player.stats.events["seek"] == 1


def test_seek_backwards_replays_again_and_reports_the_jump() -> None:
    clock = FakeClock()
    jumps: list[int] = []
    sent: list[BagMessage] = []
    player = Player(
        source(bag(20)),
        PlaybackWindow(T0, None),
        sent.append,
        clock=clock,
        on_jump=lambda: jumps.append(len(sent)),
    )
    clock.at(clock.now + 155_000_000, lambda: player.seek(T0))
    player.run()
    indices = [int.from_bytes(m.data, "little") for m in sent]
    assert indices == [*range(16), *range(20)]
    assert jumps == [16]  # told before the first message after the jump


def test_step_while_paused_publishes_one_message_each() -> None:
    clock = FakeClock()
    start = clock.now
    player, sent = make_player(bag(10), clock, start_paused=True)
    requests = []
    for k in range(3):
        clock.at(start + (k + 1) * NS_PER_S, lambda: requests.append(player.request_step()))
    clock.at(start + 10 * NS_PER_S, player.resume)
    player.run()
    assert [r.message for r in requests] == bag(10)[:3]
    assert [m for _, m in sent] == bag(10)
    assert [t for t, _ in sent[:3]] == [start + k * NS_PER_S for k in (1, 2, 3)]
    # after the resume, message 3 follows the third step's bag time by one period
    assert sent[3][0] - sent[2][0] == 7 * NS_PER_S + PERIOD


def test_step_when_playing_is_refused() -> None:
    clock = FakeClock()
    player, _ = make_player(bag(10), clock)
    requests = []
    clock.at(clock.now + 25_000_000, lambda: requests.append(player.request_step()))
    player.run()
    assert requests[0].done.is_set() and requests[0].message is None


def test_loop_restarts_at_the_window_start() -> None:
    clock = FakeClock()
    window = playback_window(T0, start_offset_s=0.05)
    player, sent = make_player(bag(10), clock, window, loop=True)
    clock.at(clock.now + 130_000_000, player.stop)
    player.run()
    indices = [int.from_bytes(m.data, "little") for _, m in sent]
    assert indices[:10] == [5, 6, 7, 8, 9, 5, 6, 7, 8, 9]
    assert player.stats.events["loop"] >= 2
    assert not player.completed


def test_window_from_offset_duration_and_until() -> None:
    assert playback_window(T0, 1.0, 2.0) == PlaybackWindow(T0 + NS_PER_S, T0 + 3 * NS_PER_S)
    assert playback_window(T0, 1.0, 0.0, 1.5) == PlaybackWindow(T0 + NS_PER_S, T0 + 1_500_000_000)
    assert playback_window(T0, 0.0, 5.0, 2.0).end_ns == T0 + 2 * NS_PER_S  # the earlier end
    with pytest.raises(ValueError, match="until"):
        playback_window(T0, 2.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="start_offset"):
        playback_window(T0, -1.0)
    clock = FakeClock()
    player, sent = make_player(bag(100), clock, playback_window(T0, 0.2, 0.3))
    player.run()
    assert [int.from_bytes(m.data, "little") for _, m in sent] == list(range(20, 50))
    assert player.completed


def test_checked_out_messages_are_counted_and_not_published() -> None:
    clock = FakeClock()
    sent: list[BagMessage] = []
    player = Player(
        source(bag(10)),
        PlaybackWindow(T0, None),
        sent.append,
        check=lambda m: "odd" if int.from_bytes(m.data, "little") % 2 else None,
        clock=clock,
    )
    stats = player.run()
    assert len(sent) == 5
    assert stats.topics["/t"].published == 5
    assert stats.topics["/t"].skipped == {"odd": 5}


def test_out_of_order_stamps_are_published_at_once_and_counted() -> None:
    clock = FakeClock()
    messages = bag(5)
    messages.insert(3, BagMessage(T0 + 5_000_000, "/t", b"late"))
    player, sent = make_player(messages, clock)
    stats = player.run()
    assert [m for _, m in sent] == messages
    assert sent[3][0] == sent[2][0]  # the late one is not held back
    assert stats.events["out_of_order"] == 1
    assert stats.timed == 5


def test_summary_quantiles_and_counts() -> None:
    stats = ReplayStats()
    for error_us in range(1, 101):
        stats.published("/a", error_us * 1_000)
    stats.published("/a", None)  # a step: counted, not timed
    stats.skipped("/b", "invalid pose", 3)
    assert stats.error_quantile_ms(0.5) == pytest.approx(0.050, abs=0.0011)
    assert stats.error_quantile_ms(0.99) == pytest.approx(0.099, abs=0.0011)
    assert stats.max_error_ns == 100_000
    assert (stats.total_published, stats.total_skipped, stats.timed) == (101, 3, 100)
    text = stats.format()
    assert "/b" in text and "3 invalid pose" in text


def test_clock_never_passes_an_unpublished_message_and_is_monotonic() -> None:
    clock = FakeClock()
    readings: list[int] = []
    player: Player

    def slow_publish(message: BagMessage) -> None:
        readings.append(player.bag_time_ns())
        if message.data == (5).to_bytes(4, "little"):
            clock.now += 50 * PERIOD  # a 0.5 s stall after message 5
        readings.append(player.bag_time_ns())

    player = Player(source(bag(10)), PlaybackWindow(T0, None), slow_publish, clock=clock)
    player.run()
    readings.append(player.bag_time_ns())  # after the end: held at the last stamp
    assert readings == sorted(readings)
    assert max(readings) == readings[-1] == T0 + 9 * PERIOD
    assert readings[11] == T0 + 5 * PERIOD  # after a 0.5 s stall: held, not 0.5 s ahead


def test_idle_work_runs_in_the_waits_and_never_makes_a_message_late() -> None:
    """Deferred work (the replay's hinge states) runs between deadlines, in the player's
    thread, only while the next deadline is more than the margin away; a paused replay does
    all of it."""
    clock = FakeClock()
    queued = list(range(500))  # more work than the waits of 20 messages can hold
    done: list[tuple[int, int]] = []

    def idle() -> bool:
        if not queued:
            return False
        done.append((clock.now, queued.pop(0)))
        clock.now += 1_500_000  # each piece costs 1.5 ms
        return True

    messages = bag(20)
    player, sent = make_player(messages, clock, idle=idle)
    start = clock.now
    clock.at(start + 95_000_000, player.pause)  # between messages 9 and 10
    clock.at(start + 5_000_000_000, player.resume)
    player.run()
    times = np.array([t for t, _ in sent])
    deadlines = start + np.arange(10) * PERIOD
    assert list(times[:10]) == list(deadlines)  # exactly on time before the pause
    assert times[10] > start + 5_000_000_000 and set(np.diff(times[10:])) == {PERIOD}  # and after
    in_waits = [t for t, _ in done if t < deadlines[-1]]
    # 10 ms between messages, 2 ms margin, 1.5 ms a piece: six pieces fit in each wait
    assert len(in_waits) == 9 * 6
    for t in in_waits:
        following = deadlines[np.searchsorted(deadlines, t, side="right")]
        assert following - t > IDLE_MARGIN_NS
    assert not queued  # paused: the rest ran before the player slept


def test_rate_change_mid_replay_has_no_jump() -> None:
    clock = FakeClock()
    player, sent = make_player(bag(100), clock)
    start = clock.now
    clock.at(start + 495_000_000, lambda: player.set_rate(2.0))  # between messages 49 and 50
    player.run()
    times = np.array([t for t, _ in sent])
    assert np.all(np.diff(times[:50]) == PERIOD)
    assert times[50] - start == 495_000_000 + 2_500_000  # 5 ms of bag time left at rate 2
    assert np.all(np.diff(times[50:]) == PERIOD // 2)
    with pytest.raises(ValueError, match="rate"):
        player.set_rate(-1.0)


def test_an_overflowed_quantile_is_printed_as_a_bound() -> None:
    """Beyond the 100 ms histogram the quantile is only known to be >= 100 ms: said so."""
    stats = ReplayStats()
    for _ in range(3):
        stats.published("/a", 1_000)  # 1 ms
    for _ in range(7):
        stats.published("/a", 250_000_000)  # 250 ms: overflow bin
    assert stats.quantile_overflowed(0.5) and not stats.quantile_overflowed(0.2)
    assert "p50 >= 100.000 ms" in stats.format()
    assert stats.as_dict()["timing_error_ms"]["overflowed"] == {"p50": True, "p99": True}
    assert stats.error_quantile_text(0.2) == "0.001 ms"
