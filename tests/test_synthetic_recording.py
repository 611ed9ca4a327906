"""Synthetic campaign pieces: trial sampling, marker layout, segment fit, recording emulator."""

from __future__ import annotations

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_sim.synthetic.markers import MARKERS_PER_PANEL, layout_from_outlines
from origami_sim.synthetic.recording import (
    Occlusion,
    RecordingDesign,
    RecordingPlan,
    draw_plan,
    frame_stamps_ns,
    record,
)
from origami_sim.synthetic.trials import (
    ORIENTATIONS,
    CampaignDesign,
    TrialTruth,
    sample_campaign,
    sample_trial,
    trial_seed,
)
from scipy.spatial.transform import Rotation

RNG = np.random.default_rng(7)
# A trapezoid in the panel's x-y plane (m), counter-clockwise seen from +z.
TRAPEZOID = np.array([[0.0, 0.0, 0.0], [0.29, 0.0, 0.0], [0.25, 0.2, 0.0], [0.04, 0.2, 0.0]])
OUTLINES = {p: TRAPEZOID for p in contract.PANELS}


def test_trial_sampling_is_deterministic_and_independent_of_campaign_size() -> None:
    small = sample_campaign(11, 3)
    full = sample_campaign(11, 15)
    assert small == sample_campaign(11, 3)
    assert small[:3] == full[:3] and small[3:] == full[15:18]
    assert sample_campaign(12, 3) != small
    assert len({t.trial_seed for t in full}) == 30


def test_trial_seed_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="orientation"):
        trial_seed(1, "sideways", 1)
    with pytest.raises(ValueError, match="index"):
        trial_seed(1, "cup_up", 0)


def test_cup_up_starts_more_open_than_cup_down() -> None:
    trials = sample_campaign(3, 15)
    up = [t.initial_fold_rad for t in trials if t.orientation == "cup_up"]
    down = [t.initial_fold_rad for t in trials if t.orientation == "cup_down"]
    assert max(up) < min(down) < np.pi
    assert np.degrees(np.mean(up)) == pytest.approx(177.0, abs=0.5)
    assert np.degrees(np.mean(down)) == pytest.approx(179.0, abs=0.3)


def test_truth_round_trips_through_plain_values() -> None:
    truth = sample_trial("cup_down", 4, 99)
    assert TrialTruth.from_dict(truth.to_dict()) == truth
    values = truth.to_dict()
    del values["trial_seed"]
    with pytest.raises(ValueError, match="trial_seed"):
        TrialTruth.from_dict(values, source="x.yaml")


def test_every_design_choice_is_documented() -> None:
    design = CampaignDesign()
    documented = set(design.doc)
    assert documented == {f for f in design.__dataclass_fields__ if f != "doc"}
    assert set(design.initial_fold_rad) == set(ORIENTATIONS)
    rec = RecordingDesign()
    assert set(rec.doc) == {f for f in rec.__dataclass_fields__ if f != "doc"}


def test_marker_layout_is_asymmetric_and_on_the_panel_face() -> None:
    layout = layout_from_outlines(OUTLINES, panel_thickness_m=3.2e-3)
    assert len(layout.labels) == MARKERS_PER_PANEL * len(contract.PANELS)
    assert layout.labels[0] == "origami:P1_1"
    # Centre 1.6 mm + 1 mm base + 7 mm radius above the mid-plane, on the +z (winding) side.
    assert np.allclose(layout.positions[:, 2], 9.6e-3)
    for panel in contract.PANELS:
        pts = layout.positions[layout.of_panel(panel)]
        d = np.linalg.norm(pts[:, None] - pts[None], axis=2)
        pair = np.sort(d[np.triu_indices(4, 1)])
        assert np.min(np.diff(pair)) > 1e-3  # all six distances distinct: no symmetric pattern
    with pytest.raises(ValueError, match="P3"):
        layout_from_outlines({"P1": TRAPEZOID, "P2": TRAPEZOID}, 3.2e-3)


def _still_recording(plan: RecordingPlan, n: int = 200, noise: float = 5e-5):
    layout = layout_from_outlines(OUTLINES, 3.2e-3)
    R = np.broadcast_to(Rotation.from_euler("z", 0.3).as_matrix(), (n, 4, 3, 3)).copy()
    origins = np.array([[0.0, 0.0, 1.0], [0.3, 0, 1], [0.3, 0.3, 1], [0, 0.3, 1]])
    p = np.broadcast_to(origins, (n, 4, 3)).copy()
    stamps = frame_stamps_ns(1_581_413_400_123_456_789, n, 100.0)
    design = RecordingDesign(marker_noise_sd_m=noise)
    frames = record(R, p, stamps, layout, plan, np.random.default_rng(5), design)
    return layout, R, p, frames


def test_recording_drops_frames_hides_occluded_markers_and_skips_underdetermined_poses() -> None:
    plan = RecordingPlan(
        occlusions=(
            Occlusion("origami:P2_3", 10, 19),
            Occlusion("origami:P3_1", 50, 59),
            Occlusion("origami:P3_2", 55, 64),
        ),
        dropped_frames=(7, 120),
    )
    layout, _, _, frames = _still_recording(plan)
    indices = [f.index for f in frames]
    assert 7 not in indices and 120 not in indices and len(frames) == 198
    by_index = {f.index: f for f in frames}
    assert by_index[8].markers.stamp_ns - by_index[6].markers.stamp_ns == 20_000_000
    assert np.all(np.diff([f.markers.stamp_ns for f in frames]) % 10_000_000 == 0)
    p2_3 = layout.labels.index("origami:P2_3")
    assert not by_index[15].markers.visible[p2_3] and by_index[20].markers.visible[p2_3]
    # P3 has two of four targets hidden over frames 55..59: no pose there, a pose before/after.
    panels_at = {k: {pose.panel for pose in by_index[k].poses} for k in (54, 57, 60)}
    assert panels_at[57] == {"P1", "P2", "P4"}
    assert panels_at[54] == panels_at[60] == set(contract.PANELS)
    assert all(f.log_time_ns > f.markers.stamp_ns for f in frames)


def test_recording_noise_is_at_the_design_level() -> None:
    _, R, p, frames = _still_recording(RecordingPlan((), ()), n=400, noise=5e-5)
    layout = layout_from_outlines(OUTLINES, 3.2e-3)
    panel_of = [contract.PANELS.index(x) for x in layout.panels]
    truth = np.einsum("mij,mj->mi", R[0, panel_of], layout.positions) + p[0, panel_of]
    err = np.stack([f.markers.positions for f in frames]) - truth
    assert np.std(err) == pytest.approx(5e-5, rel=0.05)
    # The fitted pose places P1's marker centroid with the noise of a mean of 4 markers.
    centroid = layout.positions[:4].mean(axis=0)
    fitted = np.array(
        [
            Rotation.from_quat(f.poses[0].pose.quaternion).apply(centroid)
            + f.poses[0].pose.translation
            for f in frames
        ]
    )
    assert np.std(fitted - (R[0, 0] @ centroid + p[0, 0])) == pytest.approx(2.5e-5, rel=0.1)


def test_drawn_plans_respect_the_design() -> None:
    layout = layout_from_outlines(OUTLINES, 3.2e-3)
    design = RecordingDesign()
    for seed in range(20):
        plan = draw_plan(np.random.default_rng(seed), layout, 300, design)
        assert len(plan.dropped_frames) >= 1 and len(plan.occlusions) >= 2
        assert all(5 <= k < 295 for k in plan.dropped_frames)
        assert all(0 <= o.first <= o.last < 300 for o in plan.occlusions)
