"""The suite's four nodes behave like ROS tools: ``--help`` prints their parameters and exits 0
without starting anything; a wrongly typed parameter is one line and a non-zero exit; SIGINT at
any moment after start (also during start-up, also with a paused replay) stops them within 2 s."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from origami_sim import panel_markers, prediction_stream
from origami_sim.compare import comparator_options
from vicon_replay import replay_options

REPO = Path(__file__).resolve().parents[1]
BAG = REPO / "bags" / "cup_down_01"
NODES = {
    "vicon_replay": ("vicon_replay.nodes.replay_node", replay_options.PARAMETERS),
    "origami_sim": ("origami_sim.nodes.sim_node", prediction_stream.PARAMETERS),
    "comparator": ("origami_sim.nodes.comparator_node", comparator_options.PARAMETERS),
    "panel_markers": ("origami_sim.nodes.panel_markers_node", panel_markers.PARAMETERS),
}


def command(node: str, *params: str) -> list[str]:
    args = [sys.executable, "-m", NODES[node][0]]
    return [*args, "--ros-args", *[a for p in params for a in ("-p", p)]] if params else args


@pytest.mark.parametrize("node", NODES)
@pytest.mark.parametrize("flag", ["--help", "-h"])
def test_help_prints_the_parameters_and_starts_nothing(node: str, flag: str, tmp_path) -> None:
    # An invalid domain id: creating a node or touching DDS would fail.
    env = {**os.environ, "ROS_DOMAIN_ID": "99999"}
    result = subprocess.run([*command(node), flag], capture_output=True, text=True, env=env,
                            cwd=tmp_path, timeout=60)
    assert result.returncode == 0, result.stderr
    for spec in NODES[node][1]:
        assert f"  {spec.name} " in result.stdout
    assert result.stderr == ""
    assert list(tmp_path.iterdir()) == [], "--help wrote files"


@pytest.mark.ros
@pytest.mark.parametrize(
    ("node", "params", "words"),
    [
        ("vicon_replay", [f"bag:={BAG}", "rate:=2"], ["rate:=2", "a double", "rate:=1.0"]),
        ("vicon_replay", [f"bag:={BAG}", "topics:=/vicon/origami/P1"], ["a string array"]),
        ("vicon_replay", [f"bag:={BAG}", "rate:=-1.0"], ["out of range", "> 0"]),
        ("origami_sim", ["duration:=2"], ["duration:=2", "a double"]),
        ("origami_sim", ["integrator:=euler"], ["integrator:=euler", "'rk4'"]),
        ("comparator", ["max_wait_s:=5"], ["max_wait_s:=5", "a double", "(> 0 s)"]),
        ("comparator", ["rerun_chunk_rows:=0"], ["rerun_chunk_rows:=0", "out of range"]),
        ("panel_markers", ["prediction:=best"], ["prediction:=best", "'calibrated'"]),
    ],
    ids=["replay-int", "replay-array", "replay-range", "sim-int", "sim-choice", "cmp-int",
         "cmp-range", "markers-choice"],
)
def test_a_wrong_parameter_is_one_line_and_a_non_zero_exit(
    ros_graph: Any, tmp_path: Path, node: str, params: list[str], words: list[str]
) -> None:
    process = ros_graph.start(command(node, *params, f"output_dir:={tmp_path / 'out'}")
                              if node == "comparator" else command(node, *params), "bad")
    assert process.wait(timeout=60) == 2
    log = ros_graph.log("bad")
    lines = [line for line in log.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"{node}: error: parameter "), log
    for word in words:
        assert word in lines[0], log


STARTS = {
    "vicon_replay": lambda tmp: command("vicon_replay", f"bag:={BAG}", "start_paused:=true"),
    "origami_sim": lambda tmp: command("origami_sim", "initial_state:=measured"),
    "comparator": lambda tmp: command("comparator", f"output_dir:={tmp / 'out'}"),
    "panel_markers": lambda tmp: command("panel_markers"),
}


@pytest.mark.ros
@pytest.mark.parametrize("node", NODES)
@pytest.mark.parametrize("after_s", [0.5, 1.0, 2.0, 4.0])
def test_sigint_at_any_moment_stops_within_2_s(
    ros_graph: Any, tmp_path: Path, node: str, after_s: float
) -> None:
    process = ros_graph.start(STARTS[node](tmp_path), node)
    started = time.monotonic()
    # The point of the test is the moment relative to the process start, so a timer is right.
    time.sleep(max(after_s - (time.monotonic() - started), 0.0))
    assert process.poll() is None, ros_graph.log(node)
    try:
        code = ros_graph.interrupt(process, signal.SIGINT, timeout=2.0)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{node} still running 2 s after SIGINT at {after_s} s:\n"
                    + ros_graph.log(node))
    log = ros_graph.log(node)
    assert code == 0, log
    assert "Traceback" not in log and "InvalidHandle" not in log, log
