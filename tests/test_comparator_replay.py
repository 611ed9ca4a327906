"""Comparator against real replays, three processes at 5x: ``vicon_replay`` plays a measured
bag, a second ``vicon_replay`` (no /clock) plays a recorded prediction, and the ``comparator``
follows /clock. Both bags are SYNTHETIC, split from one trial of tests/test_compare_session.py
(fixed seed) whose prediction equals the measurement but for 1e-5 of noise; the comparison bag
must hold exactly what was replayed, and the .rrd the same values as the bag."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter, read_samples
from origami_msgs_py.convert import rclpy_class
from origami_sim.compare.rrd_read import read_rrd
from origami_twin.demo import replayed_counts
from rosbags.highlevel import AnyReader
from test_compare_session import synthetic_trial

pytestmark = [pytest.mark.ros, pytest.mark.slow]
VENV_BIN = Path(sys.executable).parent
RATE = 5.0


def write_bags(folder: Path) -> tuple[Path, Path]:
    """The SYNTHETIC trial split as a Vicon recording would be (measured topics, no release:
    the replay detects it) and as a recorded prediction (the predicted topics)."""
    trial = synthetic_trial(duration_s=1.8, shift_s=0.0, offset_m=0.0)
    measured = {spec.name for spec in contract.measured_topics()} | {
        contract.MEASURED_HINGE_STATES.name
    }
    predicted = {
        spec.name for spec in (*contract.predicted_panel_topics(), *contract.PREDICTED_TOPICS)
    }
    paths = []
    for name, topics in (("synthetic_measured", measured), ("synthetic_prediction", predicted)):
        with ContractBagWriter(folder / name) as writer:
            for topic, sample in trial:
                if topic in topics:
                    writer.write(sample, topic=topic)
        paths.append(folder / name)
    return paths[0], paths[1]


def bag_counts(path: Path) -> dict[str, int]:
    with AnyReader([path]) as reader:
        return {c.topic: c.msgcount for c in reader.connections}


def test_three_processes_at_5x_record_everything_replayed_and_compare_to_zero(
    ros_graph, tmp_path: Path
) -> None:
    measured, predicted = write_bags(tmp_path)
    out = tmp_path / "out"
    comparator = ros_graph.start(
        [
            VENV_BIN / "comparator",
            "--ros-args",
            "-p",
            "use_sim_time:=true",
            "-p",
            f"output_dir:={out}",
        ],
        "comparator",
    )
    residuals_seen: list[int] = []
    probe = ros_graph.node("probe")
    probe.create_subscription(
        rclpy_class(contract.RESIDUALS.msgtype),
        contract.RESIDUALS.name,
        lambda _msg: residuals_seen.append(1),
        contract.RESIDUALS.qos.for_reader().to_rclpy(),
        raw=True,
    )
    replays = {}
    for bag, name, extra in (
        (predicted, "replay_predicted", ["-p", "clock_frequency:=0.0"]),
        (measured, "replay_measured", []),
    ):
        command = [VENV_BIN / "vicon_replay", "--ros-args", "-r", f"__node:={name}"]
        command += ["-p", f"bag:={bag}", "-p", f"rate:={RATE}", "-p", "start_paused:=true"]
        command += ["-p", f"summary_file:={tmp_path / name}.json"]
        replays[name] = ros_graph.start([*command, *extra], name)
    # Both replays paused until every stream (theirs and the probe's) is matched on both sides.
    ros_graph.resume_when_matched(["comparator", "replay_measured"], "replay_predicted", 600.0)
    ros_graph.resume_when_matched(["comparator", "replay_predicted"], "replay_measured", 60.0)
    # Spin while they play: the probe's reader keeps the last `depth` residuals only, so a test
    # that blocked in wait() lost every residual beyond 100 published meanwhile.
    assert ros_graph.spin_until(lambda: all(r.poll() is not None for r in replays.values()), 120)
    for name, replay in replays.items():
        assert replay.returncode == 0, ros_graph.log(name)
    replayed = replayed_counts(tmp_path / "replay_measured.json") | replayed_counts(
        tmp_path / "replay_predicted.json"
    )
    # The last residuals are in flight when the replays end: wait for them, not a fixed time.
    expected = replayed[contract.PREDICTED_HINGE_STATES.name]
    assert ros_graph.spin_until(lambda: len(residuals_seen) >= expected, 60.0), (
        f"{len(residuals_seen)} of {expected} residuals seen",
        ros_graph.log("comparator"),
    )
    assert ros_graph.interrupt(comparator, signal.SIGINT) == 0, ros_graph.log("comparator")

    recorded = check_outputs(out, replayed)
    residuals = [
        s.position for _, _, s in read_samples(out / "comparison_bag", [contract.RESIDUALS.name])
    ]
    assert np.max(np.abs(residuals)) < 1e-4  # the measurement noise of the synthetic trial
    assert recorded[contract.RESIDUALS.name] == replayed[contract.PREDICTED_HINGE_STATES.name]


def check_outputs(out: Path, replayed: dict[str, int]) -> dict[str, int]:
    """The comparison bag holds exactly what was replayed, the .rrd verifies and holds every
    stream with the bag's values (display units); returns the bag's counts."""
    recorded = bag_counts(out / "comparison_bag")
    differ = {t: (n, recorded.get(t)) for t, n in replayed.items() if recorded.get(t) != n}
    assert replayed and not differ, f"topic: (replayed, recorded) {differ}"
    assert recorded[contract.RELEASE.name] == 1
    result = subprocess.run(
        [VENV_BIN / "rerun", "rrd", "verify", out / "comparison.rrd"], capture_output=True
    )
    assert result.returncode == 0, result.stderr
    contents = read_rrd(out / "comparison.rrd")
    streams = (
        ("measured", contract.MEASURED_HINGE_STATES),
        ("predicted", contract.PREDICTED_HINGE_STATES),
    )
    for source, topic in streams:
        samples = [s for _, _, s in read_samples(out / "comparison_bag", [topic.name])]
        for k, name in enumerate(contract.HINGE_STATES):
            times, values = contents.scalars(f"/hinge_states/{name}/{source}")
            factor = 180 / np.pi if contract.HINGE_STATE_UNITS[name] == "rad" else 1000.0
            np.testing.assert_array_equal(times, [s.stamp_ns for s in samples])
            np.testing.assert_allclose(
                values, [s.position[k] * factor for s in samples], rtol=1e-12, atol=1e-12
            )
    for panel in contract.PANELS:
        for source, wire in (("measured", "vicon"), ("predicted", "predicted")):
            topic = contract.panel_pose_topic(panel, source=wire).name
            samples = [s for _, _, s in read_samples(out / "comparison_bag", [topic])]
            times, translations = contents.series(
                f"/world/{source}/{panel}", "Transform3D:translation"
            )
            np.testing.assert_array_equal(times, [s.stamp_ns for s in samples])
            np.testing.assert_allclose(
                np.array(translations)[:, 0], [s.pose.translation for s in samples], atol=1e-6
            )  # float32 in the file
    residual_times, _ = contents.scalars("/residuals/fold_4_3/theta1")
    assert len(residual_times) == recorded[contract.RESIDUALS.name]
    for entity in (
        "/energy/total",
        "/constraint_violation/x",
        "/constraint_violation_rate/rz",
        "/root/rate/x/predicted",
        "/root/mrp/1/measured",
        "/pose_errors/P3/position",
        "/events",
    ):
        assert entity in contents.entities, entity
    assert ("/metrics", "TextDocument:text") in contents.static
    return recorded
