"""The shipped synthetic bags: labelled, truth recoverable, physically as designed, replayable.

Everything here is measured from the bags themselves (panel poses -> hinge states with the
model's hinge frames), except where a test checks the truth files against the bags.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.bag import read_samples
from origami_msgs_py.samples import PanelPose
from origami_sim.model.hinge_states import hinge_states_from_panel_poses
from origami_sim.model.prototype import load_model
from origami_sim.simulate import SimOptions, simulate
from origami_sim.synthetic import trial_files
from origami_sim.synthetic.generator import (
    DEFAULT_TRIAL,
    DEPLOYED_THRESHOLD_RAD,
    generate_trial,
    ship_command,
)
from origami_sim.synthetic.trials import TrialTruth, sample_trial
from scipy.spatial.transform import Rotation

BAGS = Path(__file__).resolve().parents[1] / "bags"
TRIALS = sorted(p for p in BAGS.iterdir() if (p / trial_files.TRUTH_FILE).is_file())
MODEL = load_model()
REST_S = 0.3
"""The clamped segment lasts at least 0.45 s: the first 0.3 s are the rest reference."""


def _measured(path: Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Bag time (s since the first frame) and hinge states of every frame with all four poses."""
    frames: dict[int, dict[str, tuple[np.ndarray, np.ndarray]]] = {}
    for _, _, sample in read_samples(
        path, [contract.panel_pose_topic(p).name for p in contract.PANELS]
    ):
        assert isinstance(sample, PanelPose)
        R = Rotation.from_quat(sample.pose.quaternion).as_matrix()
        frames.setdefault(sample.stamp_ns, {})[sample.panel] = (R, sample.pose.translation)
    stamps = sorted(s for s, poses in frames.items() if len(poses) == 4)
    states = [hinge_states_from_panel_poses(MODEL, frames[s]) for s in stamps]
    t = (np.array(stamps) - stamps[0]) * 1e-9
    return t, {name: np.array([s[name] for s in states]) for name in contract.HINGE_STATES}


def _onset(t: np.ndarray, fold: np.ndarray) -> tuple[float, int]:
    """Rest fold angle (rad) and the index of the first frame 0.2 deg away from it."""
    rest = float(np.median(fold[t < REST_S]))
    moved = np.abs(fold - rest) > math.radians(0.2)
    return rest, int(np.argmax(moved))


def test_bags_folder_ships_a_few_small_trials_of_each_orientation() -> None:
    names = [p.name for p in TRIALS]
    assert sum(n.startswith("cup_up_") for n in names) >= 2
    assert sum(n.startswith("cup_down_") for n in names) >= 2
    assert DEFAULT_TRIAL in names
    total = sum(f.stat().st_size for f in BAGS.rglob("*") if f.is_file())
    assert total <= 10 * 1024 * 1024


@pytest.mark.parametrize("path", TRIALS, ids=lambda p: p.name)
def test_each_trial_is_labelled_and_its_truth_recoverable(path: Path) -> None:
    label = trial_files.read_label(path)
    assert label["synthetic"] == "true"
    truth_file = trial_files.read_truth(path)
    truth = TrialTruth.from_dict(truth_file["parameters"])
    assert TrialTruth.from_dict(json.loads(label["truth_json"])["parameters"]) == truth
    # The seeds alone regenerate the parameters.
    assert sample_trial(truth.orientation, truth.index, truth.campaign_seed) == truth
    # The README row of the trial states the same truth.
    readme = (BAGS / "README.md").read_text()
    assert "SYNTHETIC" in readme and "origami_synth --full --out" in readme
    row = next(line for line in readme.splitlines() if line.startswith(f"| `{truth.trial_id}` |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert float(cells[2]) == pytest.approx(math.degrees(truth.initial_fold_rad), abs=0.005)
    assert float(cells[3]) == pytest.approx(truth.tape_stiffness_scale, abs=5e-4)
    assert cells[-1] == f"`{truth.trial_seed}`"
    assert re.search(rf"default bag for `make demo`: \*\*`bags/{DEFAULT_TRIAL}`\*\*", readme, re.I)


def _decoded(path: Path) -> list[tuple[str, int, tuple]]:
    out = []
    for topic, log_time, sample in read_samples(path):
        if isinstance(sample, PanelPose):
            values = (sample.stamp_ns, *sample.pose.translation, *sample.pose.quaternion)
        else:
            values = (sample.stamp_ns, sample.labels, *sample.positions.ravel())
        out.append((topic, log_time, values))
    return out


def test_the_generator_is_deterministic_with_the_real_truth_model(tmp_path: Path) -> None:
    # A shortened trial (0.3 s of deployment) keeps the two engine runs cheap.
    truth = sample_trial("cup_up", 1, 777)
    truth = replace(truth, duration_s=truth.release_time_s + 0.3)
    first = _decoded(generate_trial(truth, tmp_path / "a"))
    assert first == _decoded(generate_trial(truth, tmp_path / "b"))
    other = replace(truth, trial_seed=truth.trial_seed + 1)
    assert _decoded(generate_trial(other, tmp_path / "c")) != first


@pytest.mark.slow
def test_the_default_bag_is_what_the_generator_makes_now(tmp_path: Path) -> None:
    shipped = BAGS / DEFAULT_TRIAL
    truth = TrialTruth.from_dict(trial_files.read_truth(shipped)["parameters"])
    ours, theirs = _decoded(generate_trial(truth, tmp_path)), _decoded(shipped)
    stale = (
        f"bags/ are stale: regenerate them with `{ship_command(truth.campaign_seed, 3)} --force`"
    )
    assert len(ours) == len(theirs), stale
    for (ta, la, a), (tb, lb, b) in zip(ours, theirs, strict=True):
        assert (ta, la, a[0]) == (tb, lb, b[0]), stale
        if ta == contract.MARKERS.name:
            assert a[1] == b[1], stale
            a, b = a[1:], b[1:]
        # Bit-exact while the engine is unchanged; 1 um (50x below the marker noise) allows
        # for floating-point reordering in the engine, not for a different physics.
        assert np.allclose(np.array(a[1:]), np.array(b[1:]), rtol=0.0, atol=1e-6), stale


@pytest.fixture(scope="module")
def measured() -> dict[str, tuple[np.ndarray, dict[str, np.ndarray]]]:
    return {p.name: _measured(p) for p in TRIALS}


def test_cup_down_trials_start_more_closed_and_deploy_faster(measured) -> None:
    start: dict[str, list[float]] = {"cup_up": [], "cup_down": []}
    deploy: dict[str, list[float]] = {"cup_up": [], "cup_down": []}
    for name, (t, states) in measured.items():
        orientation = name.rsplit("_", 1)[0]
        fold = np.abs(states["fold_4_3/theta1"])
        rest, onset = _onset(t, fold)
        deployed = int(np.argmax(fold < DEPLOYED_THRESHOLD_RAD))
        assert deployed > onset, f"{name}: fold 4-3 never comes within 5 deg of deployed"
        start[orientation].append(math.degrees(rest))
        deploy[orientation].append(t[deployed] - t[onset])
    assert min(start["cup_down"]) > max(start["cup_up"])
    assert min(start["cup_up"]) >= 176.0 and max(start["cup_down"]) < 180.0
    assert max(deploy["cup_down"]) < min(deploy["cup_up"])
    assert min(deploy["cup_down"]) > 0.2 and max(deploy["cup_up"]) < 2.0


def test_each_trial_rests_clamped_then_deploys_and_settles_on_the_lockout(measured) -> None:
    for name, (t, states) in measured.items():
        truth = TrialTruth.from_dict(trial_files.read_truth(BAGS / name)["parameters"])
        fold = np.abs(states["fold_4_3/theta1"])
        rest, onset = _onset(t, fold)
        assert math.degrees(np.std(fold[t < REST_S])) < 0.1, f"{name}: not static when clamped"
        assert rest == pytest.approx(truth.initial_fold_rad, abs=math.radians(0.05)), name
        assert 0.0 <= t[onset] - truth.release_time_s < 0.1, (
            f"{name}: moves before/long after release"
        )
        final = fold[t > t[-1] - 0.5]
        assert np.max(np.abs(final - truth.stop_angle_rad)) < math.radians(0.3), (
            f"{name}: not settled"
        )


@pytest.mark.slow
def test_replay_through_the_twin_gives_nonzero_bounded_residuals(measured) -> None:
    """The twin's default model from the measured state at release, against the bag."""
    t, states = measured[DEFAULT_TRIAL]
    _, onset = _onset(t, np.abs(states["fold_4_3/theta1"]))
    release = onset - 2  # the last frames at rest
    initial = {name: float(values[release]) for name, values in states.items()}
    twin = simulate(initial, options=SimOptions(duration=float(t[-1] - t[release])))
    # Pair the measured frames with the twin's 100 Hz samples on the common grid.
    k = np.rint((t[release:] - t[release]) * 100.0).astype(int)
    k = k[k < len(twin)]
    predicted = twin.hinge_states()
    settled = t[release : release + len(k)] > t[-1] - 0.5
    for name in ("fold_4_3/theta1", "fold_2_1/angle", "fold_1_4/angle"):
        residual = states[name][release : release + len(k)] - predicted[name][k]
        rms = math.degrees(float(np.sqrt(np.mean(residual**2))))
        assert abs(math.degrees(residual[0])) < 0.5, f"{name}: the runs start apart"
        assert rms > 0.5, f"{name}: RMS residual {rms:.3f} deg: the truth looks like the twin"
        # Bounded: both deploy and settle near the deployed stop.
        assert np.max(np.abs(residual)) < math.pi, name
        assert math.degrees(np.max(np.abs(residual[settled]))) < 3.0, f"{name}: not both settled"
