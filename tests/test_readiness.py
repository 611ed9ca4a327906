"""The start-up rule: a stream is ready only when both of its sides have matched all peers."""

from __future__ import annotations

from origami_msgs_py.readiness import fully_qualified, unmatched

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
