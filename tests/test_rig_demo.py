"""The demo with ``--rig`` on a recording from another rig (SYNTHETIC, tests/helpers/rig_trials.py).

One variant end to end through the three processes: the 55 deg build recorded as
``PoseStamped`` (vrpn_mocap) with centroid segment frames, whose rig description holds the
measured sector angle but no registration: the replay registers from the motion, the simulator
and the comparator get the rig's model (written to ``rig_model.yaml``), and the comparison
finds the segment transforms, theta1 at release, the release instant and the measured
deployment time within the Done-when tolerances. (The campaign test covers every variant; the
demo shares its reading through the rig with ``vicon_replay``, tested on ``/tf`` in
test_rig_replay.) A topic map that does not match stops the demo before anything starts, with
exit 1 and the expected and found topics.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest
import yaml
from helpers.rig_trials import (
    INSTANT_TOLERANCE_S,
    THETA1_TOLERANCE_RAD,
    assert_segments_match,
    make_trial,
)
from origami_sim.model.prototype import PANELS, load_model
from origami_twin.demo import REPLAY_SUMMARY, RIG_MODEL, main
from vicon_replay.rig import rig_from_dict

pytestmark = [pytest.mark.ros, pytest.mark.slow]


@pytest.fixture(scope="module")
def sector_pose(tmp_path_factory: pytest.TempPathFactory):
    return make_trial("sector_pose", tmp_path_factory.mktemp("sector_pose"))


@pytest.mark.timeout(900)  # a cold simulator compiles its kernels first (minutes)
@pytest.mark.skipif(
    importlib.util.find_spec("origami_sim.nodes.sim_node") is None, reason="no simulator node"
)
def test_the_demo_runs_from_the_rig_description(ros_graph, sector_pose, tmp_path: Path) -> None:
    path, doc, rig = sector_pose
    out = tmp_path / "out"
    demo = ros_graph.start(
        [sys.executable, "-m", "origami_twin.demo", "--out", out, "--bag", path, "--rig", rig,
         "--rate", "4", "--domain-id", str(ros_graph.domain_id)],
        "demo",
    )
    assert demo.wait(timeout=800) == 0, ros_graph.log("demo")
    printed = ros_graph.log("demo")
    assert "rig 'sector_pose' expects /vrpn_mocap/origami_P1/pose (PoseStamped)" in printed
    assert "; found /vrpn_mocap/origami_P1/pose" in printed
    alpha = yaml.safe_load((out / RIG_MODEL).read_text())["geometry"]["sector_angle_alpha_deg"]
    assert alpha == 55.0 and load_model(out / RIG_MODEL).alpha == pytest.approx(0.9599, abs=1e-4)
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
