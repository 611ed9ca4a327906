"""``origami_campaign --rig`` on recordings from other rigs (SYNTHETIC, tests/helpers/rig_trials.py).

For every variant (per-panel Tracker subjects, centroid segment frames, the mirror layout, a
55 deg sector angle, ``/tf``, ``PoseStamped``) the campaign runs from the rig description alone
(no registration stored: it registers from each trial's motion) and finds the segment
transforms within 0.5 mm / 0.2 deg, fold 4-3 theta1 at release within 0.3 deg, and the release
instant and the measured deployment time within 2 ms of the truth. A topic map that does not
match, a recording that cannot be registered and a trial without release each end with exit 1
and a one-line reason naming what was expected.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from helpers.rig_trials import (
    INSTANT_TOLERANCE_S,
    THETA1_TOLERANCE_RAD,
    VARIANTS,
    assert_segments_match,
    cut_trial,
    make_trial,
)
from origami_sim.model.prototype import PANELS
from origami_twin import campaign
from vicon_replay.rig import load_rig, rig_from_dict
from vicon_replay.rig_bag import register_rig

pytestmark = pytest.mark.slow  # three truth simulations of 1.7 s and their predictions


@pytest.fixture(scope="module", params=list(VARIANTS))
def lab(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    folder = tmp_path_factory.mktemp(request.param)
    path, doc, rig = make_trial(request.param, folder)
    return request.param, path, doc, rig


@pytest.fixture(scope="module")
def tracker(tmp_path_factory: pytest.TempPathFactory):
    folder = tmp_path_factory.mktemp("tracker_failures")
    return make_trial("tracker", folder)


def _run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = campaign.main([*args, "--no-progress", "--workers", "0"])  # in this process
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_the_campaign_runs_from_the_rig_description_and_finds_the_truth(
    lab, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    name, path, doc, rig = lab
    out = tmp_path / "campaign.json"
    code, printed, err = _run([str(path.parent), "--rig", str(rig), "--json", str(out)], capsys)
    assert code == 0, err + printed
    assert "registered from this trial" in printed
    (trial,) = json.loads(out.read_text())["trials"]
    assert trial["registration"]["made_from_this_trial"] is True
    assert_segments_match(trial["registration"], doc)
    derived = doc["derived"]
    theta1 = trial["release_state"]["fold_4_3/theta1"]
    assert abs(theta1 - derived["initial_state"]["fold_4_3/theta1"]) < THETA1_TOLERANCE_RAD
    metrics = trial["metrics"]
    assert metrics["release_time_s"] == pytest.approx(
        derived["release_stamp_ns"] * 1e-9, abs=INSTANT_TOLERANCE_S
    )
    assert metrics["measured/deployment_time_s"] == pytest.approx(
        derived["deployment_time_interpolated_s"], abs=INSTANT_TOLERANCE_S
    )
    assert math.isfinite(metrics["predicted/deployment_time_s"])
    assert trial["provenance"]["rig"] == str(rig)
    assert trial["orientation"] == "cup_down", name


def _one_line_reason(printed: str, err: str, bag: str, wanted: str) -> None:
    line = next(x for x in printed.splitlines() if x.startswith(f"not compared: {bag}: "))
    assert wanted in line, line
    errors = [x for x in err.splitlines() if "error:" in x]  # beside the execution layer's lines
    assert len(errors) == 1 and "error: no trial" in errors[0], err


def test_a_topic_map_that_does_not_match_names_the_expected_and_found_topics(
    tracker, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, _, _ = tracker
    wrong = rig_from_dict({"rig": "wrong", "panels": {
        p: {"type": "PoseStamped", "topic": f"/vrpn_mocap/{p}/pose"} for p in PANELS}})
    rig = wrong.save(tmp_path / "wrong.yaml")
    code, printed, err = _run([str(path.parent), "--rig", str(rig)], capsys)
    assert code == 1
    _one_line_reason(printed, err, path.name, "does not match rig 'wrong'")
    assert "expected /vrpn_mocap/P1/pose (geometry_msgs/msg/PoseStamped)" in printed
    found = printed.split("; found ", 1)[1]
    assert "/vicon/panel1/panel1 (geometry_msgs/msg/TransformStamped)" in found


def test_a_recording_that_does_not_determine_the_registration_is_refused(
    tracker, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, doc, rig = tracker
    stop = doc["derived"]["release_stamp_ns"] + 150_000_000  # cut 150 ms after the release
    cut = cut_trial(path, tmp_path / "trials" / "cut_before_deployed", stop)
    code, printed, err = _run([str(cut.parent), "--rig", str(rig)], capsys)
    assert code == 1
    _one_line_reason(printed, err, cut.name, "cannot register rig 'tracker'")


def test_a_trial_without_release_is_refused_with_a_registered_rig(
    tracker, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, doc, rig = tracker
    registered, _ = register_rig(path, load_rig(rig), tool="test")
    stored = registered.save(tmp_path / "registered.yaml")
    stop = doc["derived"]["release_stamp_ns"] - 100_000_000  # still clamped
    cut = cut_trial(path, tmp_path / "trials" / "clamped_only", stop)
    code, printed, err = _run([str(cut.parent), "--rig", str(stored)], capsys)
    assert code == 1
    _one_line_reason(printed, err, cut.name, "no clamp release detected")
    assert "/vicon/panel1/panel1 (TransformStamped)" in printed  # what was read, named


def test_model_and_rig_together_are_refused(
    tracker, capsys: pytest.CaptureFixture[str]
) -> None:
    path, _, rig = tracker
    code, _, err = _run([str(path.parent), "--rig", str(rig), "--model", str(rig)], capsys)
    assert code == 1 and "the rig names its model" in err
