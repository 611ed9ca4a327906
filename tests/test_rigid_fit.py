"""Least-squares rigid fit: known poses from synthetic markers, refusals, and the real box.

Synthetic data: made here with numpy ``default_rng`` seeds given in each test (no files).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from origami_sim.model.rigid_fit import FitRefusedError, Refusal, fit_rigid, fit_track
from scipy.spatial.transform import Rotation
from vicon_replay.importers import read_recording
from vicon_replay.importers.article import article_from_frame

VICON = "mocap/pyomeca__ezc3d-testFiles/e40a8f8/Vicon.c3d"


def _panel(rng: np.random.Generator, n: int = 6) -> np.ndarray:
    """Synthetic panel markers: a 0.4 m x 0.3 m plate, +-5 mm out of plane, centred (m)."""
    points = rng.uniform([-0.2, -0.15, -0.005], [0.2, 0.15, 0.005], size=(n, 3))
    return points - points.mean(axis=0)


def _pose(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    return Rotation.random(random_state=rng).as_matrix(), rng.uniform(-2.0, 2.0, 3)


def test_exact_markers_give_the_exact_pose() -> None:
    rng = np.random.default_rng(1)
    model = _panel(rng)
    rotation, translation = _pose(rng)
    fit = fit_rigid(model, model @ rotation.T + translation)
    np.testing.assert_allclose(fit.rotation, rotation, atol=1e-12)
    np.testing.assert_allclose(fit.translation, translation, atol=1e-12)
    assert fit.rms_residual_m < 1e-12 and fit.n_markers == 6
    q = fit.pose().quaternion
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), rotation, atol=1e-12)


def test_noisy_markers_recover_the_pose_to_within_the_noise() -> None:
    """Over 400 seeded trials the errors match least-squares theory for isotropic noise sigma.

    Centred model: E|dt|^2 = 3 sigma^2 / N; small rotation error dtheta has covariance
    sigma^2 J^-1 with J = sum(|p|^2 I - p p^T); E[RMS^2] = sigma^2 (3N - 6) / N.
    """
    rng = np.random.default_rng(20261213)
    sigma, trials = 0.5e-3, 400
    model = _panel(rng, 6)
    n = len(model)
    inertia = sum(p @ p * np.eye(3) - np.outer(p, p) for p in model)
    dt2, dtheta2, rms2 = [], [], []
    for _ in range(trials):
        rotation, translation = _pose(rng)
        measured = model @ rotation.T + translation + rng.normal(0.0, sigma, model.shape)
        fit = fit_rigid(model, measured)
        dt2.append(np.sum((fit.translation - translation) ** 2))
        dtheta2.append(np.sum(Rotation.from_matrix(rotation.T @ fit.rotation).as_rotvec() ** 2))
        rms2.append(fit.rms_residual_m**2)
    assert np.mean(dt2) == pytest.approx(3 * sigma**2 / n, rel=0.15)
    assert np.mean(dtheta2) == pytest.approx(sigma**2 * np.trace(np.linalg.inv(inertia)), rel=0.15)
    assert np.mean(rms2) == pytest.approx(sigma**2 * (3 * n - 6) / n, rel=0.1)
    assert np.sqrt(np.max(dt2)) < 5 * sigma  # no trial is off by more than the noise allows


def test_occluded_markers_are_left_out() -> None:
    rng = np.random.default_rng(2)
    model = _panel(rng, 5)
    rotation, translation = _pose(rng)
    measured = model @ rotation.T + translation
    measured[[1, 3]] = np.nan
    fit = fit_rigid(model, measured)
    assert fit.n_markers == 3
    assert np.isnan(fit.residuals_m[1]) and np.isnan(fit.residuals_m[3])
    np.testing.assert_allclose(fit.rotation, rotation, atol=1e-10)


def test_planar_markers_never_give_a_reflection() -> None:
    rng = np.random.default_rng(3)
    model = _panel(rng, 4) * [1.0, 1.0, 0.0]  # exactly planar
    for _ in range(50):
        rotation, translation = _pose(rng)
        measured = model @ rotation.T + translation + rng.normal(0, 1e-3, model.shape)
        assert np.linalg.det(fit_rigid(model, measured).rotation) == pytest.approx(1.0)


def test_two_markers_are_refused() -> None:
    rng = np.random.default_rng(4)
    model = _panel(rng, 4)
    measured = model.copy()
    measured[2:] = np.nan
    with pytest.raises(FitRefusedError, match="2 of 4 markers seen, need 3") as error:
        fit_rigid(model, measured)
    assert error.value.reason is Refusal.TOO_FEW_MARKERS


def test_collinear_markers_are_refused() -> None:
    model = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.25, 0, 0], [0.4, 0.0001, 0]])
    with pytest.raises(FitRefusedError) as error:
        fit_rigid(model, model + 1.0)
    assert error.value.reason is Refusal.COLLINEAR


def test_swapped_markers_exceed_the_residual_bound() -> None:
    rng = np.random.default_rng(5)
    model = _panel(rng, 5)
    measured = model.copy()
    measured[[0, 1]] = measured[[1, 0]]  # two labels swapped by the tracker
    with pytest.raises(FitRefusedError, match="mm >") as error:
        fit_rigid(model, measured, max_rms_m=3e-3)
    assert error.value.reason is Refusal.RESIDUAL


def test_track_counts_each_refusal() -> None:
    rng = np.random.default_rng(6)
    model = _panel(rng, 4)
    frames = np.repeat(model[None], 5, axis=0)
    frames[1, :2] = np.nan  # 2 markers: too few
    frames[3, [0, 1]] = frames[3, [1, 0]]  # swapped: residual
    track = fit_track(model, frames, max_rms_m=3e-3)
    assert track.n_published == 3
    assert track.refusals == [None, Refusal.TOO_FEW_MARKERS, None, Refusal.RESIDUAL, None]
    assert np.isnan(track.rms_residual_m[1]) and track.rms_residual_m[3] > 3e-3


def test_box_subject_fits_to_about_a_millimetre(
    external_data_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The 8-marker box "boite" of Vicon.c3d: describe it from frame 1, fit every other frame."""
    recording = read_recording(external_data_dir / VICON)
    box = [label for label in recording.labels if label.startswith("boite:")]
    assert len(box) == 8
    article = article_from_frame(recording, 1, {"box": box})
    panel = article.panels["box"]
    columns = [recording.index(label) for label in panel.labels]
    track = fit_track(panel.coordinates_m, recording.positions[1:, columns], max_rms_m=3e-3)
    rms_mm = track.rms_residual_m * 1e3
    fitted = rms_mm[np.isfinite(rms_mm)]
    seen = recording.visible[1:, columns].sum(axis=1)
    travel = np.ptp([f.translation for f in track.fits if f is not None], axis=0)
    p50, p95, p99 = np.percentile(fitted, [50, 95, 99])
    with capsys.disabled():
        print(
            f"\nboite rigid-fit RMS residual over {fitted.size} frames (reference frame 1 "
            f"excluded; {int(np.sum(seen < 8))} frames with 5-7 markers): min {fitted.min():.3f}"
            f" / median {p50:.3f} / p95 {p95:.3f} / p99 {p99:.3f} / max {fitted.max():.3f} mm; "
            f"mean {fitted.mean():.3f} mm; box travel {np.round(travel * 1e3).astype(int)} mm"
        )
        counts, edges = np.histogram(fitted, bins=[0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0])
        for count, lo, hi in zip(counts, edges[:-1], edges[1:], strict=True):
            print(f"  {lo:4.2f}-{hi:4.2f} mm: {count:4d} frames")
    assert fitted.size == recording.n_frames - 1  # every frame has >= 3 box markers
    assert track.n_published == fitted.size
    assert p50 < 1.0 and fitted.max() < 2.0  # a rigid object fits to about a millimetre
    assert np.max(travel) > 0.05  # the box moves, so the fit is not trivially the reference
