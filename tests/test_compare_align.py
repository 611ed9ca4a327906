"""Pairing measured and predicted samples by stamp: exact, interpolated, refused, counted."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from origami_sim.compare.align import (
    AlignTolerances,
    PairKind,
    StreamAligner,
    pose_lerp_slerp,
)
from scipy.spatial.transform import Rotation

MS = 1_000_000
GRID = [k * 10 * MS for k in range(50)]  # 100 Hz


def _feed(aligner: StreamAligner, measured, predicted, order: str):
    """Feed both streams in a given interleaving; return all pairs, then finish."""
    events = [("m", t, v) for t, v in measured] + [("p", t, v) for t, v in predicted]
    if order == "predicted_first":
        events.sort(key=lambda e: (e[0] != "p", e[1]))
    elif order == "measured_first":
        events.sort(key=lambda e: (e[0] != "m", e[1]))
    else:  # interleaved by stamp, predictions lagging by 3 samples
        events.sort(key=lambda e: e[1] + (30 * MS if e[0] == "p" else 0))
    pairs = []
    for kind, t, v in events:
        add = aligner.add_measured if kind == "m" else aligner.add_predicted
        pairs += add(t, np.atleast_1d(np.asarray(v, dtype=float)))
    return pairs + aligner.finish()


@pytest.mark.parametrize("order", ["predicted_first", "measured_first", "interleaved"])
def test_exact_grid_pairs_every_sample_whatever_the_arrival_order(order: str) -> None:
    measured = [(t, t * 1e-9) for t in GRID]
    predicted = [(t + 200_000, 2 * t * 1e-9) for t in GRID]  # 0.2 ms jitter, inside 1 ms
    aligner = StreamAligner(AlignTolerances(exact_ns=MS))
    pairs = _feed(aligner, measured, predicted, order)
    assert [p.stamp_ns for p in pairs] == GRID
    assert all(p.kind is PairKind.EXACT for p in pairs)
    np.testing.assert_allclose([p.predicted[0] for p in pairs], [2 * t * 1e-9 for t in GRID])
    assert aligner.counts.exact == len(GRID)
    assert aligner.counts.unpaired_measured == aligner.counts.unpaired_predicted == 0


def test_off_grid_predictions_are_interpolated_exactly_for_a_linear_signal() -> None:
    measured = [(t, 0.0) for t in GRID[1:-1]]
    predicted = [(t + 5 * MS, 3.0 + 0.5 * (t + 5 * MS) * 1e-9) for t in GRID]
    aligner = StreamAligner(AlignTolerances(exact_ns=MS, interpolation_ns=10 * MS))
    pairs = _feed(aligner, measured, predicted, "interleaved")
    assert len(pairs) == len(measured)
    assert all(p.kind is PairKind.INTERPOLATED for p in pairs)
    np.testing.assert_allclose(
        [p.predicted[0] for p in pairs], [3.0 + 0.5 * t * 1e-9 for t, _ in measured], rtol=1e-12
    )


def test_never_pairs_across_a_gap_larger_than_the_tolerance_and_counts_it() -> None:
    # Predictions missing for 60 ms around 200 ms: the measured samples there stay unpaired.
    gap = {t for t in GRID if 170 * MS <= t <= 230 * MS}
    predicted = [(t, 1.0) for t in GRID if t not in gap]
    measured = [(t, 1.0) for t in GRID]
    aligner = StreamAligner(AlignTolerances(exact_ns=MS, interpolation_ns=20 * MS))
    pairs = _feed(aligner, measured, predicted, "interleaved")
    paired = {p.stamp_ns for p in pairs}
    # 160 and 240 ms bracket the gap; only stamps within 20 ms of both neighbours could be
    # interpolated, and none of 170..230 ms has predictions within 20 ms on both sides.
    assert paired == set(GRID) - gap
    assert aligner.counts.unpaired_measured == len(gap)


def test_one_dropped_prediction_is_bridged_by_interpolation() -> None:
    predicted = [(t, t * 1e-9) for t in GRID if t != 100 * MS]
    measured = [(t, 0.0) for t in GRID]
    aligner = StreamAligner(AlignTolerances(exact_ns=MS, interpolation_ns=10 * MS))
    pairs = {p.stamp_ns: p for p in _feed(aligner, measured, predicted, "interleaved")}
    assert pairs[100 * MS].kind is PairKind.INTERPOLATED
    assert pairs[100 * MS].predicted[0] == pytest.approx(0.1)
    assert aligner.counts.interpolated == 1 and aligner.counts.exact == len(GRID) - 1


def test_predictions_outside_the_measured_span_are_counted_unpaired() -> None:
    measured = [(t, 0.0) for t in GRID[10:20]]
    predicted = [(t, 0.0) for t in GRID]
    aligner = StreamAligner()
    pairs = _feed(aligner, measured, predicted, "interleaved")
    assert len(pairs) == 10
    assert aligner.counts.unpaired_predicted == len(GRID) - 10


def test_out_of_order_stamps_are_dropped_and_counted() -> None:
    aligner = StreamAligner()
    aligner.add_predicted(10 * MS, np.zeros(1))
    aligner.add_predicted(10 * MS, np.zeros(1))  # repeated stamp
    aligner.add_measured(20 * MS, np.zeros(1))
    aligner.add_measured(15 * MS, np.zeros(1))  # backwards
    aligner.finish()
    assert aligner.counts.out_of_order_predicted == 1
    assert aligner.counts.out_of_order_measured == 1


def test_measured_samples_without_any_prediction_are_given_up_after_max_wait() -> None:
    tol = AlignTolerances(exact_ns=MS, interpolation_ns=10 * MS, max_wait_ns=100 * MS)
    aligner = StreamAligner(tol)
    for t in GRID:
        aligner.add_measured(t, np.zeros(1))
    # Everything older than 100 ms of newer data is decided (unpaired); the rest still waits.
    assert aligner.counts.unpaired_measured == sum(t < GRID[-1] - 100 * MS for t in GRID)
    aligner.finish()
    assert aligner.counts.unpaired_measured == len(GRID)


def test_bad_tolerances_are_refused() -> None:
    with pytest.raises(ValueError, match="exact"):
        AlignTolerances(exact_ns=5 * MS, interpolation_ns=MS)


def test_pose_interpolation_slerps_the_orientation_and_lerps_the_translation() -> None:
    qa = Rotation.from_euler("z", 0.0, degrees=True).as_quat()
    qb = Rotation.from_euler("z", 20.0, degrees=True).as_quat()
    a = np.concatenate([[0.0, 0.0, 0.0], qa])
    b = np.concatenate([[1.0, 2.0, 3.0], -qb])  # the other sign of the same rotation
    for w in (0.25, 0.5):
        mid = pose_lerp_slerp(a, b, w)
        np.testing.assert_allclose(mid[:3], w * np.array([1.0, 2.0, 3.0]))
        angle = Rotation.from_quat(mid[3:]).as_euler("zyx", degrees=True)
        np.testing.assert_allclose(angle, [20.0 * w, 0.0, 0.0], atol=1e-12)


def test_pose_streams_pair_with_slerp_at_the_measured_stamp() -> None:
    yaw = [Rotation.from_euler("z", k, degrees=True).as_quat() for k in range(len(GRID))]
    predicted = [
        (t + 5 * MS, np.concatenate([[0.0, 0.0, 0.0], q])) for t, q in zip(GRID, yaw, strict=True)
    ]
    measured = [(t, np.zeros(7)) for t in GRID[1:]]
    aligner = StreamAligner(
        AlignTolerances(exact_ns=MS, interpolation_ns=10 * MS), interpolate=pose_lerp_slerp
    )
    pairs = _feed(aligner, measured, predicted, "interleaved")
    yaws = [Rotation.from_quat(p.predicted[3:]).as_euler("zyx", degrees=True)[0] for p in pairs]
    np.testing.assert_allclose(yaws, [k - 0.5 for k in range(1, len(GRID))], atol=1e-9)


def test_pairs_are_identical_for_every_interleaving() -> None:
    rng = np.random.default_rng(7)
    measured = [(t, rng.normal()) for t in GRID]
    predicted = [(t + int(rng.integers(-3, 4)) * MS, rng.normal()) for t in GRID[::2]]
    results = []
    for order in ("predicted_first", "measured_first", "interleaved"):
        aligner = StreamAligner(AlignTolerances(exact_ns=2 * MS, interpolation_ns=25 * MS))
        pairs = _feed(aligner, measured, predicted, order)
        results.append([(p.stamp_ns, p.kind, float(p.predicted[0])) for p in pairs])
    for a, b in itertools.pairwise(results):
        assert a == b
