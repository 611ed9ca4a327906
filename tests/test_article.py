"""Test-article descriptions: YAML round trip, validation, panel frames from a static frame.

Synthetic recordings are made here (numpy ``default_rng`` seeds in each test).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from origami_sim.model.rigid_fit import fit_rigid
from scipy.spatial.transform import Rotation
from vicon_replay.cli.make_article import main as article_main
from vicon_replay.importers.article import (
    ArticleError,
    Panel,
    TestArticle,
    article_from_frame,
    load_article,
    named_axes,
    principal_axes,
    save_article,
)
from vicon_replay.importers.marker_recording import MarkerRecording

VICON = "mocap/pyomeca__ezc3d-testFiles/e40a8f8/Vicon.c3d"
PLATE = np.array([[0.2, 0.1, 0.0], [-0.2, 0.1, 0.0], [-0.2, -0.1, 0.0], [0.2, -0.1, 0.01]])


def _synthetic_recording(
    rng: np.random.Generator, frames: int = 20
) -> tuple[MarkerRecording, list]:
    """Two plates moving with random poses (seeded); returns the recording and the true poses."""
    poses = [
        (Rotation.random(random_state=rng).as_matrix(), rng.uniform(-1, 1, 3))
        for _ in range(frames)
    ]
    other = PLATE[:, [1, 0, 2]] * 0.5
    positions = np.stack([np.vstack([PLATE @ r.T + t, other @ r.T + t + 0.5]) for r, t in poses])
    labels = [f"art:a{i}" for i in range(4)] + [f"art:b{i}" for i in range(4)]
    recording = MarkerRecording(
        source=Path("synthetic.c3d"),
        format="synthetic",
        labels=tuple(labels),
        rate_hz=100.0,
        frames=np.arange(1, frames + 1),
        positions=positions,
        units="m",
        axes="synthetic",
    )
    return recording, poses


def test_round_trip_and_units(tmp_path: Path) -> None:
    article = TestArticle("origami", {"P1": Panel("P1", ("a", "b", "c"), PLATE[:3], "principal")})
    path = tmp_path / "article.yaml"
    save_article(article, path)
    loaded = load_article(path)
    assert loaded.subject == "origami" and list(loaded.panels) == ["P1"]
    np.testing.assert_allclose(loaded.panels["P1"].coordinates_m, PLATE[:3], atol=1e-7)
    assert loaded.topic("P1") == "/vicon/origami/P1"
    in_mm = TestArticle("origami", {"P1": Panel("P1", ("a", "b", "c"), PLATE[:3] * 1e3)})
    save_article(in_mm, path)
    path.write_text(path.read_text().replace("units: m", "units: mm"))
    np.testing.assert_allclose(load_article(path).panels["P1"].coordinates_m, PLATE[:3])


@pytest.mark.parametrize(
    ("panels", "reason"),
    [
        ({"P1": Panel("P1", ("a", "b"), PLATE[:2])}, "2 markers, a rigid fit needs 3"),
        ({"P1": Panel("P1", ("a", "b", "c"), [[0, 0, 0], [1, 0, 0], [2, 0, 0]])}, "collinear"),
        (
            {
                "P1": Panel("P1", ("a", "b", "c"), PLATE[:3]),
                "P2": Panel("P2", ("c", "d", "e"), PLATE[:3]),
            },
            "marker 'c' is on panels P1 and P2",
        ),
        ({"1st": Panel("1st", ("a", "b", "c"), PLATE[:3])}, "not a valid ROS name"),
        ({"P1": Panel("P1", ("a", "b", "c"), [[0, 0, np.nan], [1, 0, 0], [0, 1, 0]])}, "finite"),
        ({}, "no panels"),
    ],
)
def test_invalid_descriptions_are_refused(panels: dict[str, Panel], reason: str) -> None:
    with pytest.raises(ArticleError, match=reason):
        TestArticle("origami", panels).validate()


def test_malformed_files_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("format: something-else\n")
    with pytest.raises(ArticleError, match=r"bad\.yaml: not a test-article description"):
        load_article(path)
    path.write_text(
        "format: vicon_replay/article\nversion: 1\npanels:\n  P1:\n    markers:\n      a: [1, 2]\n"
    )
    with pytest.raises(ArticleError, match="exactly 3 coordinates"):
        load_article(path)
    with pytest.raises(ArticleError, match="no such file"):
        load_article(tmp_path / "absent.yaml")


def test_principal_axes_are_right_handed_and_follow_the_sign_rules() -> None:
    rng = np.random.default_rng(11)
    rotation = Rotation.random(random_state=rng).as_matrix()
    points = PLATE @ rotation.T + [0.3, 0.2, 1.0]
    axes = principal_axes(points)
    np.testing.assert_allclose(axes.T @ axes, np.eye(3), atol=1e-12)
    assert np.linalg.det(axes) == pytest.approx(1.0)
    centred = points - points.mean(axis=0)
    assert centred[0] @ axes[:, 0] > 0  # first marker on +x
    assert axes[2, 2] > 0  # z towards lab +Z
    # x along the long (0.4 m) side of the plate, z along its normal
    assert abs(axes[:, 0] @ rotation[:, 0]) > 0.99 and abs(axes[:, 2] @ rotation[:, 2]) > 0.99


def test_named_axes() -> None:
    axes = named_axes(np.zeros(3), np.array([0.0, 2.0, 0.0]), np.array([-1.0, 1.0, 0.0]))
    np.testing.assert_allclose(axes, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)
    with pytest.raises(ValueError, match="collinear"):
        named_axes(np.zeros(3), np.array([1.0, 0, 0]), np.array([2.0, 0, 0]))


def test_description_from_a_frame_recovers_the_relative_motion() -> None:
    """Fit of frame j with a description made at frame k moves the panel by R_j R_k^T."""
    rng = np.random.default_rng(12)
    recording, poses = _synthetic_recording(rng)
    panels = {"P1": [f"a{i}" for i in range(4)], "P2": [f"art:b{i}" for i in range(4)]}
    article = article_from_frame(
        recording, 5, panels, subject="art", axes={"P2": ("b0", "b1", "b2")}
    )
    assert article.panels["P1"].labels == ("art:a0", "art:a1", "art:a2", "art:a3")
    assert article.panels["P2"].axes == "b0,b1,b2"
    reference = article.created_from["panel_frames_in_world"]["P1"]
    r0 = np.array(reference["rotation"])
    np.testing.assert_allclose(article.panels["P1"].coordinates_m.mean(axis=0), 0, atol=1e-12)
    for j in (0, 11, 19):
        fit = fit_rigid(article.panels["P1"].coordinates_m, recording.positions[j, :4])
        expected = poses[j][0] @ poses[4][0].T  # frame number 5 is row 4
        np.testing.assert_allclose(fit.rotation @ r0.T, expected, atol=1e-6)
        assert fit.rms_residual_m < 1e-6


def test_unseen_marker_at_the_static_frame_is_an_error() -> None:
    recording, _ = _synthetic_recording(np.random.default_rng(13))
    recording.positions[2, 1] = np.nan
    with pytest.raises(ValueError, match="frame 3: panel P1 markers not seen: art:a1"):
        article_from_frame(recording, 3, {"P1": ["art:a0", "art:a1", "art:a2"]})
    with pytest.raises(KeyError, match="no frame 99"):
        article_from_frame(recording, 99, {"P1": ["art:a0", "art:a1", "art:a2"]})


def test_vicon_article_command(
    external_data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    output = tmp_path / "box.yaml"
    argv = [
        str(external_data_dir / VICON),
        "--frame",
        "1",
        "--panel",
        "box=boite:*",
        "-o",
        str(output),
    ]
    assert article_main(argv) == 0
    printed = capsys.readouterr().out
    assert "panel box: 8 markers, axes principal; check fit over 580 frames: 580 poses" in printed
    article = load_article(output)
    assert article.subject == "boite" and len(article.panels["box"].labels) == 8
    assert article_main(argv) == 1  # exists, no --force
    assert "exists" in capsys.readouterr().err
    bad = [
        str(external_data_dir / VICON),
        "--frame",
        "1",
        "--panel",
        "box=boite:nothing*",
        "-o",
        str(tmp_path / "x.yaml"),
    ]
    assert article_main(bad) == 1
    assert "no marker matches" in capsys.readouterr().err


def test_averaging_a_static_stretch_halves_the_residual_power() -> None:
    """Static plate with isotropic noise sigma, 60 seeded recordings (seed 14).

    Fitting later frames to a description whose shape carries noise sigma_d gives
    E[RMS^2] = (sigma^2 + sigma_d^2)(3N - 6)/N: twice the bare noise power for a description
    from one frame, about once for one averaged over 100 frames.
    """
    rng = np.random.default_rng(14)
    sigma, n = 0.3e-3, len(PLATE)
    expected = sigma**2 * (3 * n - 6) / n
    power: dict[int, list[float]] = {1: [], 100: []}
    for _ in range(60):
        recording = MarkerRecording(
            source=Path("synthetic_static.trc"),
            format="synthetic",
            labels=("a", "b", "c", "d"),
            rate_hz=100.0,
            frames=np.arange(1, 121),
            positions=PLATE[None] + rng.normal(0.0, sigma, (120, n, 3)),
            units="m",
            axes="synthetic",
        )
        for average in power:
            article = article_from_frame(recording, 1, {"P": ["a", "b", "c", "d"]}, average=average)
            model = article.panels["P"].coordinates_m
            fits = [fit_rigid(model, recording.positions[j]) for j in range(100, 120)]
            power[average] += [f.rms_residual_m**2 / expected for f in fits]
    assert np.mean(power[1]) == pytest.approx(2.0, rel=0.2)
    assert np.mean(power[100]) == pytest.approx(1.0, rel=0.1)


def test_averaging_a_moving_stretch_is_refused() -> None:
    recording, _ = _synthetic_recording(np.random.default_rng(15))
    with pytest.raises(ValueError, match=r"panel P1 moves .* mm within the 3 frames"):
        article_from_frame(recording, 1, {"P1": ["art:a0", "art:a1", "art:a2"]}, average=3)
    with pytest.raises(ValueError, match="cannot average 50 frames"):
        article_from_frame(recording, 1, {"P1": ["art:a0", "art:a1", "art:a2"]}, average=50)
    with pytest.raises(ValueError, match="are not all on the panel"):
        article_from_frame(
            recording, 1, {"P1": ["art:a0", "art:a1", "art:a2"]}, axes={"P1": ("a0", "a1", "a3")}
        )
