"""The comparator's outputs survive SIGKILL and a full disk, against a real replay of a shipped
(SYNTHETIC, bags/README.md) bag: ``vicon_bag_check --repair`` makes the killed bag readable with
every message the comparator had taken at its last flush (at most one second before the kill:
the refreshed ``summary.json`` says how many, and when), ``read_rrd`` returns the readable rows
of the killed ``.rrd``, and a file-size limit mid-run is one line, exit 1, and outputs that
read back.

The replay runs at 0.25x (the 3 s bag lasts 12 s) so that a kill at 10 s is mid-replay. The
test waits for events (subscriptions matched, the bag file growing), never for fixed times;
the 2 s and 10 s before the kill are the point of the test.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import read_samples
from origami_sim.compare.rrd_read import read_rrd

pytestmark = [pytest.mark.ros]
REPO = Path(__file__).resolve().parents[1]
SHIPPED_BAG = REPO / "bags" / "cup_up_01"
RATE = 0.25
LOSS_ALLOWED_S = 1.0
P1 = contract.panel_pose_topic("P1").name
PY = [sys.executable, "-m"]


def start_comparator(ros_graph, out: Path, *prefix: str):
    args = [*prefix, *PY, "origami_sim.nodes.comparator_node", "--ros-args"]
    for item in ("use_sim_time:=true", f"output_dir:={out}", "flush_period_s:=0.5"):
        args += ["-p", item]
    return ros_graph.start(args, "comparator")


def start_replay(ros_graph, rate: float):
    command = [*PY, "vicon_replay.nodes.replay_node", "--ros-args", "-r", "__node:=replay"]
    for item in (f"bag:={SHIPPED_BAG}", f"rate:={rate}", "start_paused:=true"):
        command += ["-p", item]
    replay = ros_graph.start(command, "replay")
    ros_graph.resume_when_matched(["comparator"], "replay", 120.0)  # both sides matched
    return replay


@pytest.mark.parametrize("after_s", [2.0, 10.0], ids=["2s", "10s"])
def test_sigkill_leaves_a_repairable_bag_and_a_readable_rrd(
    ros_graph, tmp_path: Path, after_s: float
) -> None:
    out = tmp_path / "out"
    comparator = start_comparator(ros_graph, out)
    start_replay(ros_graph, RATE)
    started = time.monotonic()
    mcap = out / "comparison_bag" / "comparison_bag.mcap"
    assert ros_graph.spin_until(lambda: mcap.exists() and mcap.stat().st_size > 4096, 60.0), (
        "the comparator wrote no chunk: " + ros_graph.log("comparator")
    )
    ros_graph.spin_until(lambda: time.monotonic() >= started + after_s, after_s + 1.0)
    os.killpg(comparator.pid, signal.SIGKILL)
    killed_at = time.time()
    assert comparator.wait(timeout=10) == -signal.SIGKILL
    # The comparator refreshes summary.json right after each bag flush, with the counts it
    # had taken from DDS: its last copy says what the bag must hold, and it must be recent.
    summary_file = out / "summary.json"
    summary = json.loads(summary_file.read_text())
    assert summary["complete"] is False and summary["received"].get(P1, 0) > 0
    assert summary_file.stat().st_mtime >= killed_at - LOSS_ALLOWED_S

    bag = out / "comparison_bag"
    repair = subprocess.run(
        [*PY, "vicon_replay.cli.bag_check", "--repair", bag], capture_output=True, text=True
    )
    assert repair.returncode == 0, repair.stdout + repair.stderr
    assert repair.stdout.splitlines()[0].startswith(f"{bag}: repaired, "), repair.stdout
    counts: dict[str, int] = {}
    for topic, _, _ in read_samples(bag):
        counts[topic] = counts.get(topic, 0) + 1
    for topic, taken in summary["received"].items():
        assert counts.get(topic, 0) >= taken, (topic, counts.get(topic), taken)
    recorded = [s.stamp_ns for _, _, s in read_samples(bag, [P1])]
    source_stamps = [s.stamp_ns for _, _, s in read_samples(SHIPPED_BAG, [P1])]
    assert recorded == source_stamps[: len(recorded)]  # a prefix: nothing missing inside
    assert len(recorded) < len(source_stamps)  # killed mid-replay
    assert (out / "comparison_bag.damaged").is_dir()  # the original is kept

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a truncated file warns; its rows are what counts
        contents = read_rrd(out / "comparison.rrd")
    times, _ = contents.series("/world/measured/P1", "Transform3D:translation")
    assert 0 < len(times) <= len(recorded) and set(times.tolist()) <= set(recorded)


def test_a_full_disk_mid_run_is_one_line_exit_1_and_readable_outputs(
    ros_graph, tmp_path: Path
) -> None:
    out = tmp_path / "out"
    limit = 400_000  # bytes per file: the bag passes it after about a second of markers
    comparator = start_comparator(ros_graph, out, "prlimit", f"--fsize={limit}")
    start_replay(ros_graph, 1.0)
    assert comparator.wait(timeout=90) == 1, ros_graph.log("comparator")
    log = ros_graph.log("comparator")
    errors = [line for line in log.splitlines() if line.startswith("comparator: error:")]
    assert len(errors) == 1 and "file size limit reached" in errors[0], log
    assert "Traceback" not in log
    bag = out / "comparison_bag"
    if subprocess.run([*PY, "vicon_replay.cli.bag_check", bag], capture_output=True).returncode:
        repair = subprocess.run([*PY, "vicon_replay.cli.bag_check", "--repair", bag])
        assert repair.returncode == 0
    recorded = [s.stamp_ns for _, _, s in read_samples(bag, [P1])]
    source_stamps = [s.stamp_ns for _, _, s in read_samples(SHIPPED_BAG, [P1])]
    assert 0 < len(recorded) < len(source_stamps)
    assert recorded == source_stamps[: len(recorded)]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False and "file size limit" in summary["error"]


def test_a_comparator_frozen_mid_replay_still_records_every_message(
    ros_graph, tmp_path: Path
) -> None:
    """A comparator starved of CPU acknowledges nothing; frozen outright (SIGSTOP, its DDS
    threads too) for 250 messages of a stream, more than the contract's depth 100, it still
    records every message once thawed: the replay's writers keep the backlog
    (``contract.BACKLOG_DEPTH``) instead of overwriting what it had not acknowledged (a soak
    under load lost 38 of 301 hinge states that way). The freeze lasts until a probe of this
    test has seen the 250 messages: an event, not a time."""
    from origami_msgs_py.convert import rclpy_class

    out = tmp_path / "out"
    comparator = start_comparator(ros_graph, out)
    spec = contract.topic_by_name(P1)
    seen: list[bytes] = []
    ros_graph.node("freeze_probe").create_subscription(
        rclpy_class(spec.msgtype), P1, seen.append, spec.qos.for_reader().to_rclpy(), raw=True
    )
    replay = start_replay(ros_graph, 1.0)
    os.kill(comparator.pid, signal.SIGSTOP)
    try:
        assert ros_graph.spin_until(lambda: len(seen) >= 250, 120.0), ros_graph.log("replay")
    finally:
        os.kill(comparator.pid, signal.SIGCONT)
    assert replay.wait(timeout=120) == 0, ros_graph.log("replay")  # its end waits for acks
    assert ros_graph.interrupt(comparator, signal.SIGINT) == 0, ros_graph.log("comparator")
    def stamps_by_topic(bag: Path) -> dict[str, list[int]]:
        by_topic: dict[str, list[int]] = {}
        for topic, _, sample in read_samples(bag, [P1, contract.MARKERS.name]):
            by_topic.setdefault(topic, []).append(sample.stamp_ns)
        return by_topic

    expected = stamps_by_topic(SHIPPED_BAG)
    recorded = stamps_by_topic(out / "comparison_bag")
    assert len(expected) == 2
    for topic, stamps in expected.items():
        assert recorded.get(topic) == stamps, (topic, len(recorded.get(topic, [])), len(stamps))
