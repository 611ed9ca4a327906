"""The start-up rule: a stream is ready only when both of its sides have matched all peers."""

from __future__ import annotations

from origami_msgs_py.readiness import fully_qualified, unmatched, wait_until_acknowledged

REPLAY = {"pub /vicon/origami/P1": 2, "pub /clock": 2}
COMPARATOR = {"sub /vicon/origami/P1": 1, "sub /clock": 1, "pub /comparison/residuals": 0}
SIM = {"sub /clock": 1, "pub /predicted/hinge_states": 1}


def test_all_matched_is_ready() -> None:
    reports = {"/vicon_replay": REPLAY, "/comparator": COMPARATOR, "/origami_sim": SIM}
    assert unmatched(reports, ["/vicon_replay", "/comparator"]) == []


def test_a_writer_matched_but_a_reader_not_yet_is_not_ready() -> None:
    """The race the handshake exists for: the replay's writer sees the comparator, but the
    comparator's reader has not matched the writer (it would drop the first frames)."""
    late = {**COMPARATOR, "sub /vicon/origami/P1": 0}
    missing = unmatched({"/vicon_replay": REPLAY, "/comparator": late, "/origami_sim": SIM})
    assert missing == [
        "/comparator's subscription to /vicon/origami/P1 has matched 0 of 1 publishers"
    ]


def test_a_reader_matched_but_a_writer_not_yet_is_not_ready() -> None:
    early = {**REPLAY, "pub /clock": 1}
    missing = unmatched({"/vicon_replay": early, "/comparator": COMPARATOR, "/origami_sim": SIM})
    assert missing == ["/vicon_replay's publisher of /clock has matched 1 of 2 subscriptions"]


def test_a_node_waited_for_must_have_reported() -> None:
    assert unmatched({"/vicon_replay": REPLAY}, ["/vicon_replay", "/comparator"]) == [
        "no readiness report from /comparator yet"
    ]


def test_endpoints_without_a_peer_are_no_stream() -> None:
    """A topic only published (nobody listens) or only subscribed is not waited for."""
    assert unmatched({"/a": {"pub /x": 0}, "/b": {"sub /y": 0}}) == []


def test_names_are_fully_qualified() -> None:
    assert fully_qualified("comparator") == "/comparator"
    assert fully_qualified("/ns/node") == "/ns/node"


class _Writer:
    """A publisher whose readers acknowledge at its ``acked_on``-th wait (0: never)."""

    def __init__(self, topic: str, acked_on: int) -> None:
        self.topic_name, self.acked_on, self.waits_s = topic, acked_on, []

    def wait_for_all_acked(self, timeout) -> bool:  # an rclpy Duration
        self.waits_s.append(timeout.nanoseconds * 1e-9)
        return len(self.waits_s) == self.acked_on


class _Log:
    """An rclpy logger's ``info`` and ``warning``, kept."""

    def __init__(self) -> None:
        self.info_lines: list[str] = []
        self.warnings: list[str] = []

    def info(self, line: str) -> None:
        self.info_lines.append(line)

    def warning(self, line: str) -> None:
        self.warnings.append(line)


def test_acknowledged_writers_end_the_wait_at_once_and_silently() -> None:
    log = _Log()
    writers = [_Writer("/a", 1), _Writer("/b", 1)]
    assert wait_until_acknowledged(writers, log, 5.0) == []
    assert log.info_lines == [] and log.warnings == []
    assert [len(w.waits_s) for w in writers] == [1, 1]


def test_a_late_reader_is_announced_then_waited_for_within_one_deadline() -> None:
    log = _Log()
    late, never, done = _Writer("/late", 2), _Writer("/never", 0), _Writer("/done", 1)
    assert wait_until_acknowledged([late, never, done], log, 2.0) == ["/never"]
    notices = log.info_lines
    assert len(notices) == 1 and "/late" in notices[0] and "/never" in notices[0]
    assert "/done" not in notices[0]
    assert len(log.warnings) == 1 and "/never" in log.warnings[0]
    assert "/late" not in log.warnings[0]
    assert len(done.waits_s) == 1  # acknowledged: not asked again
    # every wait is what is left of the one deadline: none exceeds it, the second round's
    # waits are bounded by the 2 s and shrink from one writer to the next
    assert all(0.0 <= w <= 2.0 for w in late.waits_s + never.waits_s)
    assert never.waits_s[1] <= late.waits_s[1]
