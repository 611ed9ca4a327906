"""Exact instants from threshold crossings, on constructed trajectories with known crossings.

Every trajectory here is analytic, so its crossing instants are known in closed form; the
samples are taken at 100 Hz as the Vicon frames are.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from origami_msgs_py.contract import HINGE_STATES
from origami_sim.compare.crossings import (
    band_entry,
    band_intervals,
    dense_band_entry,
    first_band_entry,
    level_crossings,
)
from origami_sim.compare.metrics import ComparisonMetrics, MetricSettings

PERIOD = 0.01
BAND = math.radians(5.0)


def test_a_swing_through_the_band_between_two_samples_is_found() -> None:
    # theta goes linearly from -5.4 deg to +5.2 deg between two frames: no sample is inside.
    y0, y1 = math.radians(-5.4), math.radians(5.2)
    entry = band_entry(0.0, y0, PERIOD, y1, BAND)
    assert entry == pytest.approx(PERIOD * (0.4 / 10.6), abs=1e-12)
    (interval,) = band_intervals(np.array([0.0, PERIOD]), np.array([y0, y1]), 0.0, BAND)
    assert interval.entry.time == pytest.approx(entry)
    assert interval.exit is not None
    assert interval.exit.time == pytest.approx(PERIOD * (10.4 / 10.6), abs=1e-12)
    assert interval.shorter_than_frame
    assert interval.entry.resolution == pytest.approx(PERIOD)


def test_segments_that_stay_outside_have_no_entry() -> None:
    assert band_entry(0.0, 0.2, PERIOD, 0.1, BAND) is None
    assert band_entry(0.0, -0.2, PERIOD, -0.1, BAND) is None
    assert band_entry(0.0, 0.01, PERIOD, 0.5, BAND) == 0.0  # already inside


def test_a_smooth_approach_is_interpolated_to_well_below_a_frame() -> None:
    # theta(t) = 3 exp(-4 t) rad: enters |theta| <= 5 deg at t* = ln(3 / band) / 4.
    t = np.arange(0.0, 2.0, PERIOD)
    theta = 3.0 * np.exp(-4.0 * t)
    exact = math.log(3.0 / BAND) / 4.0
    entry = first_band_entry(t, theta, 0.0, BAND)
    assert entry is not None
    sample_based = t[np.argmax(np.abs(theta) <= BAND)]
    assert abs(entry.time - exact) < 1e-4 < abs(sample_based - exact)
    assert entry.method == "interpolated"


def test_a_bounce_shorter_than_a_frame_is_flagged() -> None:
    # Samples 6, 4.5, 6 deg: inside only around the middle sample, for 2/3 of a frame.
    t = np.array([0.0, PERIOD, 2 * PERIOD])
    y = np.radians([6.0, 4.5, 6.0])
    (interval,) = band_intervals(t, y, 0.0, BAND)
    assert interval.entry.time == pytest.approx(PERIOD / 1.5)
    assert interval.exit is not None
    assert interval.exit.time == pytest.approx(PERIOD + PERIOD * 0.5 / 1.5)
    assert interval.shorter_than_frame
    long = band_intervals(np.arange(6) * PERIOD, np.radians([6, 4, 3, 3, 4, 6]), 0.0, BAND)
    assert len(long) == 1 and not long[0].shorter_than_frame


def test_a_bounce_between_two_frames_is_found_from_the_dense_output() -> None:
    # A 2 ms dip into the band centred between the frames at 10 and 20 ms: the samples never
    # see it; the dense output does, at the analytic entry instant.
    width = 1.0e-3

    def theta(t: float) -> float:
        return math.radians(6.0 - 2.0 * math.exp(-(((t - 0.015) / width) ** 2)))

    t = np.arange(0.0, 0.05, PERIOD)
    assert band_intervals(t, np.array([theta(x) for x in t]), 0.0, BAND) == []
    entry = dense_band_entry(theta, 0.0, 0.05, 0.0, BAND, PERIOD)
    assert entry is not None
    assert entry.time == pytest.approx(0.015 - width * math.sqrt(math.log(2.0)), abs=1e-9)
    assert entry.method == "dense" and entry.resolution == PERIOD
    assert dense_band_entry(lambda _t: 1.0, 0.0, 0.05, 0.0, BAND, PERIOD) is None
    with pytest.raises(ValueError, match="stop > start"):
        dense_band_entry(theta, 0.05, 0.0, 0.0, BAND, PERIOD)


def test_level_crossings_of_a_sine_are_its_zeros() -> None:
    t = np.arange(0.0, 1.0, PERIOD) + 0.003
    found = level_crossings(t, np.sin(2 * np.pi * 3.0 * t), 0.0)
    zeros = np.arange(1, 6) / 6.0
    assert [c.direction for c in found] == [-1, 1, -1, 1, -1]
    assert np.allclose([c.time for c in found], zeros, atol=2e-4)


def test_nan_samples_are_bridged_not_read_as_zero() -> None:
    t = np.arange(5) * PERIOD
    y = np.array([0.3, np.nan, 0.2, 0.0, 0.0])
    entry = first_band_entry(t, y, 0.0, BAND)
    assert entry is not None and entry.time > 2 * PERIOD


def _metrics_for(theta_deg: list[float]) -> dict[str, float]:
    metrics = ComparisonMetrics(MetricSettings(deployment_threshold_rad=BAND))
    metrics.set_release(0)
    for k, value in enumerate(theta_deg):
        position = np.zeros(len(HINGE_STATES))
        position[0] = math.radians(value)
        metrics.add_measured(round(k * PERIOD * 1e9), HINGE_STATES, position)
    return metrics.values()


def test_the_deployment_metric_finds_a_swing_through_between_samples() -> None:
    # Folded at -178 deg, then a swing from -5.4 deg to +5.2 deg between frames 3 and 4.
    values = _metrics_for([-178.0, -120.0, -40.0, -5.4, 5.2, 9.0, 4.0, 1.0])
    assert values["measured/deployment_time_s"] == pytest.approx(
        3 * PERIOD + PERIOD * 0.4 / 10.6, abs=1e-9
    )
    assert values["measured/deployment_shorter_than_frame_count"] == 1.0
    assert values["measured/frame_period_s"] == pytest.approx(PERIOD)
    steady = _metrics_for([-178.0, -120.0, -40.0, -6.0, -3.0, -1.0, -0.5])
    assert steady["measured/deployment_time_s"] == pytest.approx(3 * PERIOD + PERIOD / 3)
    assert steady["measured/deployment_shorter_than_frame_count"] == 0.0
