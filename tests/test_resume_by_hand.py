"""The README's by-hand recipe: comparator up, replay started paused, ``origami_resume`` resumes
it once both sides of every stream have matched, and nothing replayed is missing from the
comparison bag (the shipped SYNTHETIC trial bags/cup_down_01, at 5x)."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from rosbags.highlevel import AnyReader

pytestmark = [pytest.mark.ros, pytest.mark.slow]
VENV_BIN = Path(sys.executable).parent
BAG = Path(__file__).resolve().parents[1] / "bags" / "cup_down_01"


def test_origami_resume_resumes_when_matched_and_nothing_is_lost(ros_graph, tmp_path) -> None:
    out = tmp_path / "out"
    summary = tmp_path / "replay.json"
    comparator = ros_graph.start(
        [VENV_BIN / "comparator", "--ros-args", "-p", "use_sim_time:=true",
         "-p", f"output_dir:={out}"],
        "comparator",
    )
    replay = ros_graph.start(
        [VENV_BIN / "vicon_replay", "--ros-args", "-p", f"bag:={BAG}", "-p", "rate:=5.0",
         "-p", "start_paused:=true", "-p", f"summary_file:={summary}"],
        "replay",
    )
    resumed = subprocess.run(
        [VENV_BIN / "origami_resume", "--wait-for", "comparator", "--timeout", "120"],
        env=ros_graph.env, capture_output=True, text=True, timeout=180,
    )
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    assert "vicon_replay resumed" in resumed.stdout
    assert replay.wait(timeout=120) == 0, ros_graph.log("replay")
    published = {t: c["published"] for t, c in json.loads(summary.read_text())["topics"].items()}
    assert ros_graph.interrupt(comparator, signal.SIGINT) == 0, ros_graph.log("comparator")
    with AnyReader([out / "comparison_bag"]) as reader:
        recorded = {c.topic: c.msgcount for c in reader.connections}
    differ = {t: (n, recorded.get(t)) for t, n in published.items() if recorded.get(t) != n}
    assert published and not differ, f"topic: (replayed, recorded) {differ}"


def test_origami_resume_names_what_it_waited_for(ros_graph) -> None:
    resumed = subprocess.run(
        [VENV_BIN / "origami_resume", "--wait-for", "comparator", "--timeout", "2"],
        env=ros_graph.env, capture_output=True, text=True, timeout=60,
    )
    assert resumed.returncode == 1
    assert "no readiness report from /vicon_replay yet" in resumed.stderr
    assert "/comparator" in resumed.stderr and len(resumed.stderr.strip().splitlines()) == 1
