"""colcon builds the workspace, and `ros2 run`'s very file starts with ``--ros-args -p``."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.convert import from_message, rclpy_class
from origami_msgs_py.samples import PanelPose, Pose

REPO = Path(__file__).resolve().parents[1]
COLCON = Path(sys.executable).parent / "colcon"
PACKAGES = ("origami_msgs_py", "origami_sim", "vicon_replay", "origami_twin")


@pytest.fixture(scope="module")
def colcon_install(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Build a copy of ``ros2_ws`` with colcon; returns its ``install/`` folder."""
    work = tmp_path_factory.mktemp("colcon")
    shutil.copytree(
        REPO / "ros2_ws" / "src",
        work / "src",
        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"),
    )
    result = subprocess.run(
        [str(COLCON), "build", "--base-paths", "src"],
        cwd=work,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    return work / "install"


def test_every_package_and_executable_is_installed(colcon_install: Path) -> None:
    for package in PACKAGES:
        share = colcon_install / package / "share"
        assert (share / "ament_index" / "resource_index" / "packages" / package).is_file()
        assert (share / package / "package.xml").is_file()
    entry_points = {
        "vicon_replay": [
            "vicon_replay", "vicon_import", "vicon_article", "vicon_bag_check", "vicon_register"
        ],
        "origami_sim": [
            "origami_sim",
            "comparator",
            "origami_batch",
            "origami_report",
            "hinge_fit",
            "origami_synth",
            "panel_markers",
        ],
        "origami_twin": [
            "origami_campaign",
            "origami_demo",
            "origami_resume",
            "origami_sweep",
            "origami_calibrate",
        ],
    }
    for package, executables in entry_points.items():
        for exe in executables:
            path = colcon_install / package / "lib" / package / exe
            assert path.is_file() and os.access(path, os.X_OK), path


def _sourced_env(install: Path, env: dict[str, str]) -> dict[str, str]:
    """What ``source install/setup.bash`` adds for these pure-Python packages."""
    site = [str(p) for p in install.glob("*/lib/python3.*/site-packages")]
    out = dict(env)
    out["PYTHONPATH"] = os.pathsep.join([*site, env.get("PYTHONPATH", "")])
    out["AMENT_PREFIX_PATH"] = os.pathsep.join(str(install / p) for p in PACKAGES)
    return out


@pytest.mark.ros
def test_installed_executable_runs_with_ros_args(
    colcon_install: Path, ros_graph, tmp_path: Path
) -> None:
    pytest.importorskip("vicon_replay.nodes.replay_node", reason="replay node not built yet")
    bag = tmp_path / "bag"
    topic = contract.panel_pose_topic("P1").name
    with ContractBagWriter(bag) as writer:  # a tiny contract bag, made here
        for i in range(20):
            stamp = 1_000_000_000 + i * 10_000_000
            writer.write(PanelPose(stamp, "P1", Pose([0.001 * i, 0.0, 0.0], [0, 0, 0, 1])))
    node = ros_graph.node("colcon_probe")
    received: list[PanelPose] = []
    spec = contract.topic_by_name(topic)
    node.create_subscription(
        rclpy_class(spec.msgtype),
        topic,
        lambda m: received.append(from_message(m, spec.msgtype)),
        spec.qos.to_rclpy(),
    )
    exe = colcon_install / "vicon_replay" / "lib" / "vicon_replay" / "vicon_replay"
    ros_graph.env = _sourced_env(colcon_install, ros_graph.env)
    process = ros_graph.start(
        [
            exe,
            "--ros-args",
            "-p",
            f"bag:={bag}",
            "-p",
            "rate:=2.0",
            "-p",
            "start_paused:=true",
            "-p",
            "derive_hinge_states:=false",
        ],
        "installed_replay",
    )
    # Paused until both sides of our stream have matched: discovery cannot eat messages.
    ros_graph.resume_when_matched(timeout=120.0)
    assert ros_graph.spin_until(lambda: len(received) == 20, timeout=60.0), ros_graph.log(
        "installed_replay"
    )
    np.testing.assert_allclose([r.pose.translation[0] for r in received], 0.001 * np.arange(20))
    assert process.wait(timeout=30) == 0, ros_graph.log("installed_replay")
