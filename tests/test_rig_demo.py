"""The demo with ``--rig`` on a recording from another rig (SYNTHETIC, tests/helpers/rig_trials.py).

Every recording variant end to end through the three processes (one subject per panel with
centroid segment frames; the mirror build on ``/tf``; the 55 deg build recorded as
``PoseStamped``), each from a rig description that holds the topics and the model's sector
angle but no registration: the replay registers from the motion, the simulator and the
comparator get the rig's model (written to ``rig_model.yaml``), and the comparison finds the
segment transforms, theta1 at release, the release instant and the measured deployment time
within the Done-when tolerances. A topic map that does not match stops the demo before
anything starts, with exit 1 and the expected and found topics.
"""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from pathlib import Path

import pytest
import yaml
from helpers.rig_trials import (
    INSTANT_TOLERANCE_S,
    THETA1_TOLERANCE_RAD,
    VARIANTS,
    assert_segments_match,
    make_trial,
)
from origami_sim.model.prototype import PANELS, load_model
from origami_twin.demo import REPLAY_SUMMARY, RIG_MODEL, main
from vicon_replay.rig import load_rig, rig_from_dict

pytestmark = [pytest.mark.ros, pytest.mark.slow]


@pytest.fixture(scope="module")
def sector_pose(tmp_path_factory: pytest.TempPathFactory):
    return make_trial("sector_pose", tmp_path_factory.mktemp("sector_pose"))


@pytest.fixture(scope="module", params=sorted(VARIANTS))
def variant_trial(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    if request.param == "sector_pose":
        return request.param, request.getfixturevalue("sector_pose")
    return request.param, make_trial(request.param, tmp_path_factory.mktemp(request.param))


@pytest.mark.timeout(900)  # a cold simulator compiles its kernels first (minutes)
@pytest.mark.skipif(
    importlib.util.find_spec("origami_sim.nodes.sim_node") is None, reason="no simulator node"
)
def test_the_demo_runs_from_the_rig_description(ros_graph, variant_trial, tmp_path: Path) -> None:
    name, (path, doc, rig) = variant_trial
    out = tmp_path / "out"
    demo = ros_graph.start(
        [sys.executable, "-m", "origami_twin.demo", "--out", out, "--bag", path, "--rig", rig,
         "--rate", "4", "--domain-id", str(ros_graph.domain_id)],
        "demo",
    )
    assert demo.wait(timeout=800) == 0, ros_graph.log("demo")
    printed = ros_graph.log("demo")
    assert f"rig '{name}' expects {load_rig(rig).panels['P1'].describe()}" in printed
    (line,) = [text for text in printed.splitlines() if " expects " in text]
    assert all(topic in line.split("; found ")[1] for topic in doc["rig_variant"]["topics"].values())
    angle = VARIANTS[name].sector_angle_deg
    if angle is None:  # the model file's own geometry: no rig model is written
        assert not (out / RIG_MODEL).exists()
    else:
        alpha = yaml.safe_load((out / RIG_MODEL).read_text())["geometry"]
        assert alpha["sector_angle_alpha_deg"] == angle
        assert load_model(out / RIG_MODEL).alpha == pytest.approx(math.radians(angle), abs=1e-9)
    replay = json.loads((out / REPLAY_SUMMARY).read_text())
    assert_segments_match(replay["rig"]["segments"], doc)
    derived = doc["derived"]
    theta1 = replay["release_state"]["fold_4_3/theta1"]
    assert abs(theta1 - derived["initial_state"]["fold_4_3/theta1"]) < THETA1_TOLERANCE_RAD
    metrics = json.loads((out / "summary.json").read_text())["metrics"]
    assert metrics["release_time_s"] == pytest.approx(
        derived["release_stamp_ns"] * 1e-9, abs=INSTANT_TOLERANCE_S
    )
    assert metrics["measured/deployment_time_s"] == pytest.approx(
        derived["deployment_time_interpolated_s"], abs=INSTANT_TOLERANCE_S
    )
    assert metrics["predicted/deployment_time_s"] is not None
    assert "calibrated twins not shown: they read trials in the contract's layout" in printed


def test_a_topic_map_that_does_not_match_stops_the_demo_before_it_starts(
    sector_pose, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, _, _ = sector_pose
    wrong = rig_from_dict({"rig": "wrong", "panels": {
        p: {"type": "tf", "child_frame": f"origami/{p}"} for p in PANELS}})
    rig = wrong.save(tmp_path / "wrong.yaml")
    out = tmp_path / "out"
    assert main(["--out", str(out), "--bag", str(path), "--rig", str(rig)]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("demo: error:") and "\n" not in err
    assert "does not match rig 'wrong': no /tf" in err
    assert "found /vrpn_mocap/origami_P1/pose (geometry_msgs/msg/PoseStamped)" in err
    assert not (out / "logs").exists()  # nothing was started
