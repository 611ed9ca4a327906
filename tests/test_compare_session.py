"""The ROS-free comparison session on a SYNTHETIC trial (made here, seed below), end to end:
samples in, residuals / pose errors / metrics out, and the same values in the .rrd.

``synthetic_trial`` is shared with the comparator and Rerun tests (import it from here).
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py import contract
from origami_msgs_py.convert import Sample
from origami_msgs_py.samples import (
    Energy,
    HingeStates,
    MarkerFrame,
    Metrics,
    PanelPose,
    Pose,
    Twist,
)
from origami_sim.compare.geometry import scene_geometry
from origami_sim.compare.rerun_log import RerunLog
from origami_sim.compare.rrd_read import read_rrd
from origami_sim.compare.session import ComparisonSession
from scipy.spatial.transform import Rotation

SEED = 20261213
T0_NS = 1_700_000_000_000_000_000
DT_NS = 10_000_000
RELEASE_S = 0.3
RERUN = Path(sys.executable).parent / "rerun"


def _theta1(t: np.ndarray) -> np.ndarray:
    s = np.clip(t - RELEASE_S, 0.0, None)
    return -math.radians(177.0) * np.exp(-s / 0.1) * np.cos(2 * math.pi * 1.2 * s)


def synthetic_trial(
    duration_s: float = 1.5, shift_s: float = 0.05, offset_m: float = 0.002, seed: int = SEED
) -> list[tuple[str, Sample]]:
    """A SYNTHETIC contract trial, in publish order: measured and predicted streams at 100 Hz.

    Measured: panel poses, markers (one occluded every 7th frame), hinge states, release.
    Predicted (from the release on): hinge states delayed by ``shift_s``, panel poses offset by
    ``offset_m`` along x, constraint violations, root twist and energy. Deterministic in ``seed``.
    """
    rng = np.random.default_rng(seed)
    n = int(duration_s * 100) + 1
    t = np.arange(n) * 0.01
    out: list[tuple[str, Sample]] = []
    release_k = round(RELEASE_S * 100)
    for k in range(n):
        stamp = T0_NS + k * DT_NS
        measured = np.r_[
            _theta1(t[k : k + 1]), 0.01 * np.sin(t[k]), 1e-3 * t[k], -2e-3, 0.1, 0.2, 0.3
        ]
        measured = measured + rng.normal(scale=1e-5, size=7)
        for i, panel in enumerate(contract.PANELS):
            q = Rotation.from_euler("xyz", [0.1 * i, 0.2 * t[k], -0.3 * t[k]]).as_quat()
            pose = Pose([0.1 * i, 0.05 * t[k], 1.0], q)
            out.append((contract.panel_pose_topic(panel).name, PanelPose(stamp, panel, pose)))
        labels = tuple(f"origami:{p}_{j}" for p in contract.PANELS for j in range(3))
        positions = rng.normal(scale=0.1, size=(len(labels), 3))
        if k % 7 == 0:
            positions[2] = np.nan
        out.append((contract.MARKERS.name, MarkerFrame(stamp, labels, positions)))
        out.append((contract.MEASURED_HINGE_STATES.name, HingeStates(stamp, measured)))
        if k == release_k:
            out.append((contract.RELEASE.name, HingeStates(stamp, measured)))
        if k < release_k:
            continue
        predicted = np.r_[
            _theta1(t[k : k + 1] - shift_s), 0.01 * np.sin(t[k]), 1e-3 * t[k], -2e-3, 0.1, 0.2, 0.3
        ]
        out.append((contract.PREDICTED_HINGE_STATES.name, HingeStates(stamp, predicted)))
        for i, panel in enumerate(contract.PANELS):
            q = Rotation.from_euler("xyz", [0.1 * i, 0.2 * t[k], -0.3 * t[k]]).as_quat()
            pose = Pose([0.1 * i + offset_m, 0.05 * t[k], 1.0], q)
            out.append(
                (
                    contract.panel_pose_topic(panel, source="predicted").name,
                    PanelPose(stamp, panel, pose, source="predicted"),
                )
            )
        violation = Twist(stamp, [1e-7 * k, 0.0, 0.0], [0.0, 2e-7 * k, 0.0])
        out.append((contract.PREDICTED_CONSTRAINT_VIOLATION.name, violation))
        out.append(
            (contract.PREDICTED_CONSTRAINT_VIOLATION_RATE.name, Twist(stamp, [1e-5] * 3, [0.0] * 3))
        )
        out.append((contract.PREDICTED_ROOT_TWIST.name, Twist(stamp, [0.0] * 3, [0.1, -0.2, 0.3])))
        out.append((contract.PREDICTED_ENERGY.name, Energy(stamp, 0.01 * t[k], 0.5 - 0.01 * t[k])))
    return out


def run_session(trial, rrd: Path | None = None) -> tuple[ComparisonSession, list]:
    log = RerunLog(rrd, geometry=scene_geometry(None)) if rrd else None
    session = ComparisonSession(log=log)
    outputs = []
    for topic, sample in trial:
        outputs += session.on_sample(topic, sample)
    outputs += session.finish()
    if log:
        log.close()
    return session, outputs


def test_session_outputs_one_residual_per_paired_sample_and_known_metrics() -> None:
    trial = synthetic_trial()
    session, outputs = run_session(trial)
    residuals = [s for t, s in outputs if t == contract.RESIDUALS.name]
    poses = [s for t, s in outputs if t == contract.POSE_ERRORS.name]
    metrics = [s for t, s in outputs if t == contract.METRICS.name]
    n_predicted = sum(t == contract.PREDICTED_HINGE_STATES.name for t, _ in trial)
    assert len(residuals) == session.hinges.counts.exact == n_predicted
    # Pre-release measured samples have no prediction: counted, not paired.
    n_measured = sum(t == contract.MEASURED_HINGE_STATES.name for t, _ in trial)
    assert session.hinges.counts.unpaired_measured == n_measured - n_predicted
    assert len(poses) == n_predicted
    assert all(
        p.names == tuple(f"{q}/{w}" for q in contract.PANELS for w in ("position", "orientation"))
        for p in poses
    )
    np.testing.assert_allclose([p.position[0::2] for p in poses], 0.002, atol=1e-12)
    np.testing.assert_allclose([p.position[1::2] for p in poses], 0.0, atol=1e-7)
    final = metrics[-1]
    assert isinstance(final, Metrics)
    v = final.values
    assert v["deployment_time_error_s"] == pytest.approx(0.05, abs=1e-6)
    assert v["P3/position/rmse_m"] == pytest.approx(0.002, abs=1e-12)
    assert v["fold_1_4/angle/max_abs_error_rad"] < 1e-4  # the noise only
    assert v["constraint_violation/max_linear_m"] == pytest.approx(1e-7 * 150)
    assert v["release_time_s"] == pytest.approx((T0_NS + 30 * DT_NS) * 1e-9)
    assert len(metrics) >= 2  # periodic (every second of bag time) and final


def test_rrd_holds_every_stream_with_the_values_fed_in(tmp_path: Path) -> None:
    trial = synthetic_trial()
    rrd = tmp_path / "synthetic.rrd"
    run_session(trial, rrd)
    result = subprocess.run([RERUN, "rrd", "verify", rrd], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    contents = read_rrd(rrd)
    assert contents.blueprints == 2  # the default, then at close the one framing the deployment
    measured = [s for t, s in trial if t == contract.MEASURED_HINGE_STATES.name]
    for k, name in enumerate(contract.HINGE_STATES):
        times, values = contents.scalars(f"/hinge_states/{name}/measured")
        factor = 180 / math.pi if contract.HINGE_STATE_UNITS[name] == "rad" else 1000.0
        np.testing.assert_array_equal(times, [s.stamp_ns for s in measured])
        np.testing.assert_allclose(values, [s.position[k] * factor for s in measured], rtol=1e-12)
    p2 = [s for t, s in trial if t == contract.panel_pose_topic("P2", source="predicted").name]
    times, translations = contents.series("/world/predicted/P2", "Transform3D:translation")
    np.testing.assert_array_equal(times, [s.stamp_ns for s in p2])
    np.testing.assert_allclose(
        np.array(translations)[:, 0, :],
        [s.pose.translation for s in p2],
        atol=1e-6,  # float32
    )
    frames = [s for t, s in trial if t == contract.MARKERS.name]
    times, points = contents.series("/world/markers", "Points3D:positions")
    assert len(times) == len(frames)
    assert [len(p) for p in points] == [int(f.visible.sum()) for f in frames]
    expected = {
        "/energy/total",
        "/root/rate/x/predicted",
        "/root/rate/x/measured",
        "/root/mrp/1/measured",
        "/constraint_violation/rx",
        "/constraint_violation_rate/x",
        "/pose_errors/P4/orientation",
        "/residuals/fold_4_3/delta3",
        "/events",
    }
    assert expected <= contents.entities
    _, energy = contents.scalars("/energy/total")
    np.testing.assert_allclose(energy, 0.5, rtol=1e-12)


def test_a_panel_that_stops_being_tracked_does_not_hold_the_others_back() -> None:
    trial = synthetic_trial(duration_s=8.0)
    p4 = contract.panel_pose_topic("P4").name
    cut = T0_NS + 100 * DT_NS  # P4 occluded for good after 1 s
    trial = [(t, s) for t, s in trial if not (t == p4 and s.stamp_ns > cut)]
    session = ComparisonSession()
    before_finish = []
    for topic, sample in trial:
        before_finish += [
            s for t, s in session.on_sample(topic, sample) if t == contract.POSE_ERRORS.name
        ]
    # Pose errors kept flowing (for P1..P3) long before the end of the trial.
    late = [s for s in before_finish if s.stamp_ns > cut + 3_000_000_000]
    assert late and all("P4/position" not in s.names and "P1/position" in s.names for s in late)
