"""Metrics on constructed cases whose answers are known: a shifted copy, a constant offset."""

from __future__ import annotations

import math

import numpy as np
import pytest
from origami_msgs_py.contract import HINGE_STATES
from origami_sim.compare.align import AlignTolerances, StreamAligner, pose_lerp_slerp
from origami_sim.compare.metrics import ComparisonMetrics, MetricSettings
from origami_sim.compare.residuals import hinge_residual, pose_error, wrap_angle
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

DT_NS = 10_000_000  # 100 Hz
RELEASE_NS = 1_700_000_000_000_000_000
A, TAU, OMEGA = math.radians(178.0), 0.12, 2 * math.pi * 1.5  # rad, s, rad/s
THRESHOLD = math.radians(5.0)


def theta1(t: np.ndarray | float) -> np.ndarray:
    """Folded at -178 deg, released at t = 0, deploys with a damped overshoot (rad)."""
    t = np.maximum(np.asarray(t, dtype=float), 0.0)
    return -A * np.exp(-t / TAU) * np.cos(OMEGA * t)


def states(t: np.ndarray) -> np.ndarray:
    """All seven hinge states; the others are smooth functions of time (rad or m)."""
    return np.column_stack(
        [theta1(t), 0.1 * np.sin(t), 1e-3 * t, -0.02 * np.cos(t), 0.3 * t, -0.2 * t, 0.1 * t]
    )


def run(measured: np.ndarray, predicted: np.ndarray, t_ns: np.ndarray) -> dict[str, float]:
    """Feed both streams through an aligner and the metrics, as the comparator does."""
    metrics = ComparisonMetrics(MetricSettings(deployment_threshold_rad=THRESHOLD))
    metrics.set_release(RELEASE_NS)
    aligner = StreamAligner()
    pairs = []
    for t, m, p in zip(t_ns, measured, predicted, strict=True):
        metrics.add_measured(int(t), HINGE_STATES, m)
        metrics.add_predicted(int(t), HINGE_STATES, p)
        pairs += aligner.add_predicted(int(t), p) + aligner.add_measured(int(t), m)
    for pair in pairs + aligner.finish():
        metrics.add_hinge_residual(pair.stamp_ns, hinge_residual(pair.measured, pair.predicted))
    return metrics.values({"hinge_states": aligner.counts})


def grid(duration_s: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
    k = np.arange(int(duration_s * 100) + 1)
    return RELEASE_NS + k * DT_NS, k * 0.01


@pytest.mark.parametrize("shift_s", [0.07, 0.0735])
def test_a_copy_shifted_by_a_known_time_deploys_that_much_later(shift_s: float) -> None:
    t_ns, t = grid()
    values = run(states(t), states(t - shift_s), t_ns)
    # Analytic first entry into the threshold band of the continuous trajectory.
    crossing = brentq(lambda s: abs(theta1(s)) - THRESHOLD, 0.05, 0.25 * 2 * math.pi / OMEGA)
    assert values["measured/deployment_time_s"] == pytest.approx(crossing, abs=2e-4)
    assert values["deployment_time_error_s"] == pytest.approx(shift_s, abs=2e-4)
    # Same overshoot, a peak later by the shift (to the 10 ms sampling of the peak).
    assert values["predicted/overshoot_rad"] == pytest.approx(
        values["measured/overshoot_rad"], rel=1e-3
    )
    assert values["predicted/peak_time_s"] - values["measured/peak_time_s"] == pytest.approx(
        shift_s, abs=0.0051
    )
    # Overshoot of the damped cosine: its first maximum past zero.
    first_peak = brentq(
        lambda s: -np.tan(OMEGA * s) * OMEGA * TAU - 1.0,
        math.pi / (2 * OMEGA) + 1e-9,
        math.pi / OMEGA,
    )
    assert values["measured/overshoot_rad"] == pytest.approx(float(theta1(first_peak)), rel=2e-3)


def test_the_shift_by_a_whole_number_of_frames_is_recovered_to_rounding() -> None:
    t_ns, t = grid()
    values = run(states(t), states(t - 0.2), t_ns)
    assert values["deployment_time_error_s"] == pytest.approx(0.2, abs=1e-9)
    assert values["predicted/peak_time_s"] - values["measured/peak_time_s"] == pytest.approx(
        0.2, abs=1e-9
    )


def test_a_known_constant_offset_gives_rmse_max_and_bias_equal_to_it() -> None:
    t_ns, t = grid()
    offset = np.array([0.0, 0.02, -0.01, 1e-3, -2e-3, 0.05, -0.03])  # rad or m per state
    measured = states(t)
    values = run(measured, measured + offset, t_ns)
    for name, c in zip(HINGE_STATES, offset, strict=True):
        unit = "m" if "delta" in name else "rad"
        assert values[f"{name}/rmse_{unit}"] == pytest.approx(abs(c), abs=1e-12)
        assert values[f"{name}/max_abs_error_{unit}"] == pytest.approx(abs(c), abs=1e-12)
        assert values[f"{name}/mean_error_{unit}"] == pytest.approx(-c, abs=1e-12)
    assert values["deployment_time_error_s"] == pytest.approx(0.0, abs=1e-12)
    assert values["pairs/hinge_states/exact_count"] == len(t)


def test_the_error_window_ends_a_margin_after_the_later_deployment() -> None:
    t_ns, t = grid(3.0)
    values = run(states(t), states(t) + 0.01, t_ns)
    deployed = values["measured/deployment_time_s"]
    expected = math.floor((deployed + 0.5) / 0.01) + 1  # samples from release to window end
    assert values["fold_4_3/theta2/samples_count"] == expected


def test_a_stream_that_never_deploys_has_nan_deployment_time() -> None:
    t_ns, t = grid(1.0)
    folded = np.tile(states(np.zeros(1)), (len(t), 1))
    values = run(states(t), folded, t_ns)
    assert math.isnan(values["predicted/deployment_time_s"])
    assert math.isnan(values["deployment_time_error_s"])
    assert values["predicted/overshoot_rad"] == 0.0
    # The window stays open while the prediction has not deployed: every pair counts.
    assert values["fold_4_3/theta1/samples_count"] == len(t)


def test_theta1_hovering_at_180_deg_does_not_count_as_a_full_turn() -> None:
    metrics = ComparisonMetrics()
    for k, angle in enumerate(np.radians([-179.9, 179.9, -179.8, 179.95, -170.0])):
        metrics.add_measured(k * DT_NS, HINGE_STATES, np.r_[angle, np.zeros(6)])
    values = metrics.values()
    assert math.isnan(values["measured/deployment_time_s"])
    assert values["measured/overshoot_rad"] == 0.0
    assert values["measured/peak_theta1_rad"] == pytest.approx(math.radians(-170.0))


def test_angle_residuals_wrap_and_lengths_do_not() -> None:
    m = np.array([math.radians(-179.0), 0.0, 1.0, 2.0, 0.0, 0.0, 0.0])
    p = np.array([math.radians(179.9), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    r = hinge_residual(m, p)
    assert r[0] == pytest.approx(math.radians(1.1))
    assert (r[2], r[3]) == (1.0, 2.0)
    assert wrap_angle(math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)


def test_constant_pose_offset_gives_that_distance_and_angle() -> None:
    metrics = ComparisonMetrics(panels=("P1",))
    metrics.set_release(0)
    offset, angle = np.array([0.003, -0.004, 0.0]), math.radians(2.5)
    extra = Rotation.from_rotvec(angle * np.array([1.0, 1.0, 0.0]) / math.sqrt(2))
    aligner = StreamAligner(AlignTolerances(), interpolate=pose_lerp_slerp)
    pairs = []
    for k in range(100):
        r = Rotation.from_euler("xyz", [0.3 * k * 0.01, 1.0, -2 * k * 0.01])
        m = np.r_[0.1 * k, 0.2, 0.3, r.as_quat()]
        p = np.r_[m[:3] + offset, (r * extra).as_quat()]
        pairs += aligner.add_measured(k * DT_NS, m) + aligner.add_predicted(k * DT_NS, p)
    for pair in pairs + aligner.finish():
        metrics.add_pose_error(pair.stamp_ns, "P1", *pose_error(pair.measured, pair.predicted))
    values = metrics.values()
    assert values["P1/position/rmse_m"] == pytest.approx(0.005, abs=1e-12)
    assert values["P1/orientation/max_abs_error_rad"] == pytest.approx(angle, abs=1e-9)
    assert values["P1/orientation/samples_count"] == 100


def test_constraint_violations_report_the_largest_norm() -> None:
    metrics = ComparisonMetrics()
    metrics.add_constraint_violation(np.array([3e-6, 4e-6, 0.0]), np.array([0.0, 1e-5, 0.0]))
    metrics.add_constraint_violation(np.array([1e-6, 0.0, 0.0]), np.array([0.0, 2e-5, 0.0]))
    metrics.add_constraint_violation(np.ones(3), np.ones(3), rate=True)
    values = metrics.values()
    assert values["constraint_violation/max_linear_m"] == pytest.approx(5e-6)
    assert values["constraint_violation/max_angular_rad"] == pytest.approx(2e-5)
    assert values["constraint_violation_rate/max_linear_m_per_s"] == pytest.approx(math.sqrt(3))


def test_bad_settings_are_refused() -> None:
    with pytest.raises(ValueError, match="threshold"):
        MetricSettings(deployment_threshold_rad=0.0)
