"""Batch comparison without DDS (``origami_campaign``) on SYNTHETIC self-consistent trials:
each bag is the simulator's own cup-up or cup-down deployment (made here, deterministic: no
noise) after a 0.3 s clamped segment, so the comparison must find the release, zero residuals
and equal deployment times, and group the trials by orientation."""

from __future__ import annotations

import contextlib
import json
import math
from dataclasses import fields
from pathlib import Path

import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.provenance import Provenance
from origami_msgs_py.samples import PanelPose, Pose
from origami_sim.simulate import DivergenceError, SimOptions, Simulation
from origami_twin import campaign
from origami_twin.trial import TrialError, compare_trial

T0_NS = 1_700_000_000_000_000_000
CLAMPED = 30  # frames at rest before the release (0.3 s at 100 Hz)


def self_trial(folder: Path, preset: str, duration_s: float = 1.5) -> Path:
    """A SYNTHETIC measured bag: the simulator's deployment from ``preset`` as Vicon poses."""
    sim = Simulation.from_preset(
        preset, options=SimOptions(duration=duration_s, integrator="adaptive")
    )
    with contextlib.suppress(DivergenceError):  # kept up to a divergence, as the twin does
        sim.run()
    traj = sim.trajectory()
    path = folder / f"synthetic_selfsim_{preset}"
    poses = {p: traj.panel_pose(p) for p in contract.PANELS}
    with ContractBagWriter(path) as writer:
        for k in range(CLAMPED + len(traj)):
            j = max(0, k - CLAMPED)
            for panel, (position, quaternion) in poses.items():
                writer.write(
                    PanelPose(T0_NS + k * 10_000_000, panel, Pose(position[j], quaternion[j]))
                )
    return path


@pytest.fixture(scope="module")
def trials(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("campaign")
    for preset in ("cup_up", "cup_down"):
        self_trial(folder, preset)
    return folder


def test_a_trial_compared_with_its_own_model_has_zero_residuals(trials: Path) -> None:
    result = compare_trial(
        trials / "synthetic_selfsim_cup_down", options=SimOptions(integrator="adaptive")
    )
    m = result.metrics
    assert result.orientation == "cup_down"
    assert m["release_time_s"] == pytest.approx(T0_NS * 1e-9 + 0.3, abs=2e-3)
    assert math.isfinite(m["measured/deployment_time_s"])
    assert m["deployment_time_error_s"] == pytest.approx(0.0, abs=1e-4)
    for name in contract.HINGE_STATES:
        unit = contract.HINGE_STATE_UNITS[name]
        assert m[f"{name}/max_abs_error_{unit}"] < 1e-9, name
    assert m["P2/position/max_abs_error_m"] < 1e-9
    assert m["pairs/hinge_states/unpaired_measured_count"] == pytest.approx(CLAMPED, abs=1)


def test_campaign_prints_one_table_grouped_by_orientation(
    trials: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "campaign.json"
    # --workers 0: the execution layer in this process (no worker process to start in a test)
    assert campaign.main([str(trials), "--json", str(out), "--workers", "0"]) == 0
    text = capsys.readouterr().out
    assert "Campaign: measured vs predicted deployment" in text
    assert "synthetic_selfsim_cup_up" in text and "synthetic_selfsim_cup_down" in text
    header = next(line for line in text.splitlines() if line.startswith("statistic"))
    assert "cup_down" in header and "cup_up" in header
    document = json.loads(out.read_text())
    assert {f.name for f in fields(Provenance)} <= set(document["provenance"])
    by_name = {t["name"]: t for t in document["trials"]}
    up, down = by_name["synthetic_selfsim_cup_up"], by_name["synthetic_selfsim_cup_down"]
    # The published starts: cup-down more closed than cup-up (MODEL.md section 3).
    theta_up, theta_down = (t["release_state"]["fold_4_3/theta1"] for t in (up, down))
    assert abs(theta_down) > abs(theta_up)
    for trial in (up, down):
        assert trial["metrics"]["deployment_time_error_s"] == pytest.approx(0.0, abs=1e-4)


def test_a_bag_without_panel_poses_is_refused_by_name(tmp_path: Path) -> None:
    path = tmp_path / "empty_trial"
    with ContractBagWriter(path) as writer:
        writer.connection(contract.MARKERS.name, contract.MARKERS.msgtype)
    with pytest.raises(TrialError, match="empty_trial"):
        compare_trial(path)
