"""Segment registration on the rigid Miura motion, with known segment transforms (no simulator).

The motion: the model's vertex folded at 177 deg opening to 1 deg short of flat along the rigid
Miura motion (MODEL.md section 2: folds 2-1 and 4-3 equal theta, folds 1-4 and 3-2 equal rho),
the whole structure tumbling and drifting in world. The recorded segment frames are the panel
frames times a random constant transform per panel (the answer), with Vicon-like noise.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from origami_sim.model.assembly import miura_rho
from origami_sim.model.hinge_states import FOLD_PANELS, fold_hinge_state
from origami_sim.model.prototype import PANELS, load_model
from scipy.spatial.transform import Rotation
from vicon_replay.registration import (
    MIRROR,
    Registration,
    RegistrationError,
    SegmentTrack,
    register_segments,
)
from vicon_replay.registration.axes import common_point, sara_direction

RATE_HZ = 100.0


def axis_angle(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    return Rotation.from_rotvec(np.outer(angle, axis)).as_matrix()


def miura_motion(
    alpha: float, n: int = 200, start_deg: float = 177.0, end_deg: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Model panel frames (n, 4, 3, 3) and origins (n, 4, 3), panels in PANELS order."""
    model = load_model(alpha=alpha)
    s = np.clip(np.linspace(-0.3, 1.3, n), 0.0, 1.0)
    theta = np.radians(start_deg + (end_deg - start_deg) * (3 * s**2 - 2 * s**3))
    rho = miura_rho(theta, alpha)
    a = {f: model.hinge_frame(f, "1dof").rot[:, 0] for f in FOLD_PANELS}
    t = np.arange(n) / RATE_HZ
    root = Rotation.from_rotvec(np.outer(t, [0.3, -0.2, 0.5])) * Rotation.from_euler("x", 2.5)
    R4 = root.as_matrix()
    R1 = R4 @ axis_angle(a["fold_1_4"], rho)
    R2 = R1 @ axis_angle(a["fold_2_1"], theta)
    R3 = R4 @ axis_angle(a["fold_4_3"], -theta)
    # The closed loop: P3 from P2 through fold 3-2 is the same frame.
    np.testing.assert_allclose(R2 @ axis_angle(a["fold_3_2"], rho), R3, atol=1e-9)
    vertex = np.array([0.2, -0.4, 1.3]) + np.outer(t, [0.05, 0.02, -0.01])
    rotations = np.stack([R1, R2, R3, R4], axis=1)
    return rotations, np.repeat(vertex[:, None], 4, axis=1)


def recorded(
    rotations: np.ndarray,
    origins: np.ndarray,
    seed: int,
    mirror: bool = False,
    noise_m: float = 0.0,
    noise_rad: float = 0.0,
) -> tuple[dict[str, SegmentTrack], dict[str, tuple[np.ndarray, np.ndarray]]]:
    """Segment tracks S = (M P M) Y with random Y per panel; the true X = (M Y M)^-1."""
    rng = np.random.default_rng(seed)
    M = MIRROR if mirror else np.eye(3)
    n = rotations.shape[0]
    stamps = 1_600_000_000_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    tracks, truth = {}, {}
    for i, panel in enumerate(PANELS):
        R_y = Rotation.random(random_state=rng).as_matrix()
        # The segment origin on the panel: its side of the vertex (the markers' centroid).
        centroid = {"P1": [0.15, 0.08, 0.0], "P2": [-0.02, 0.15, 0.0],
                    "P3": [-0.02, -0.15, 0.0], "P4": [0.15, -0.08, 0.0]}[panel]
        p_y = M @ np.array(centroid) if mirror else np.array(centroid)
        R_f = M @ rotations[:, i] @ M
        p_f = origins[:, i] @ M
        R_s = R_f @ R_y
        p_s = p_f + R_f @ p_y
        wobble = Rotation.from_rotvec(rng.normal(scale=noise_rad, size=(n, 3))).as_matrix()
        tracks[panel] = SegmentTrack(stamps, R_s @ wobble, p_s + rng.normal(scale=noise_m, size=(n, 3)))
        R = M @ R_y @ M
        truth[panel] = (R.T, -R.T @ (M @ p_y))
    return tracks, truth


def errors(reg: Registration, truth: dict) -> tuple[float, float]:
    """Largest translation (m) and rotation (rad) error of the registered transforms."""
    dt = max(np.linalg.norm(reg.transforms[p].translation - truth[p][1]) for p in PANELS)
    dr = max(
        Rotation.from_matrix(reg.transforms[p].rotation.T @ truth[p][0]).magnitude() for p in PANELS
    )
    return float(dt), float(dr)


@pytest.mark.parametrize("alpha_deg", [60.0, 52.0])
@pytest.mark.parametrize("mirror", [False, True])
def test_noise_free_motion_gives_the_exact_transforms(alpha_deg: float, mirror: bool) -> None:
    alpha = math.radians(alpha_deg)
    tracks, truth = recorded(*miura_motion(alpha), seed=1, mirror=mirror)
    reg = register_segments(tracks, load_model())
    dt, dr = errors(reg, truth)
    assert dt < 1e-9 and dr < 1e-9
    assert reg.mirrored is mirror
    assert reg.sector_angle_rad == pytest.approx(alpha, abs=1e-9)
    assert reg.model_sector_angle_rad == pytest.approx(math.radians(60.0))
    assert reg.vertex_rms_m < 1e-9 and reg.miura_residual_rad < 1e-9


@pytest.mark.parametrize("seed", range(3))
def test_vicon_noise_keeps_the_transforms_within_half_a_millimetre_and_a_fifth_of_a_degree(
    seed: int,
) -> None:
    # Per-frame pose noise of a 4-target fit with 0.05 mm target noise: ~0.05 mm, ~0.03 deg.
    tracks, truth = recorded(*miura_motion(math.radians(60.0), n=250), seed=seed,
                             noise_m=5e-5, noise_rad=5e-4)
    reg = register_segments(tracks, load_model())
    dt, dr = errors(reg, truth)
    assert dt < 0.5e-3 and dr < math.radians(0.2), (dt, math.degrees(dr))
    assert reg.vertex_rms_m < 0.5e-3
    assert all(r < math.radians(0.2) for r in reg.axis_residual_rad.values())


def test_the_registered_frames_give_the_true_hinge_states() -> None:
    rotations, origins = miura_motion(math.radians(60.0))
    tracks, _ = recorded(rotations, origins, seed=4, mirror=True)
    model = load_model()
    reg = register_segments(tracks, model)
    for k in (0, 100, 199):
        mapped = {p: reg.model_pose(p, tracks[p].rotations[k], tracks[p].translations[k])
                  for p in PANELS}
        truth = {p: (rotations[k, i], origins[k, i]) for i, p in enumerate(PANELS)}
        for fold in FOLD_PANELS:
            np.testing.assert_allclose(
                fold_hinge_state(model, fold, mapped), fold_hinge_state(model, fold, truth),
                atol=1e-9,
            )


def test_a_trial_that_never_deployed_is_refused_with_the_numbers() -> None:
    tracks, _ = recorded(*miura_motion(math.radians(60.0), end_deg=90.0), seed=2)
    with pytest.raises(RegistrationError, match=r"never deployed: fold 2-1 came no closer than 90\.0 deg"):
        register_segments(tracks, load_model())


def test_a_fold_that_barely_turned_is_refused() -> None:
    tracks, _ = recorded(*miura_motion(math.radians(60.0), start_deg=10.0, end_deg=1.0), seed=2)
    with pytest.raises(RegistrationError, match=r"turned through only .* deg .* >= 30 deg"):
        register_segments(tracks, load_model())


def test_a_swapped_topic_map_is_refused() -> None:
    tracks, _ = recorded(*miura_motion(math.radians(60.0)), seed=3)
    swapped = {**tracks, "P1": tracks["P3"], "P3": tracks["P1"]}
    with pytest.raises(RegistrationError, match="panels swapped"):
        register_segments(swapped, load_model())


def test_a_missing_panel_and_too_few_common_frames_are_refused() -> None:
    tracks, _ = recorded(*miura_motion(math.radians(60.0)), seed=3)
    with pytest.raises(RegistrationError, match=r"no poses for panel\(s\) \['P2'\]"):
        register_segments({p: t for p, t in tracks.items() if p != "P2"}, load_model())
    short = {p: SegmentTrack(t.stamps_ns[:5], t.rotations[:5], t.translations[:5])
             for p, t in tracks.items()}
    with pytest.raises(RegistrationError, match="5 frames hold all four panels"):
        register_segments(short, load_model())


def test_an_origin_on_the_fold_line_needs_a_reference_point() -> None:
    rotations, origins = miura_motion(math.radians(60.0))
    tracks, truth = recorded(rotations, origins, seed=5)
    # Move P1's segment origin onto the vertex: which half of the fold line is the edge?
    X = truth["P1"]
    moved = SegmentTrack(tracks["P1"].stamps_ns, tracks["P1"].rotations,
                         tracks["P1"].translations + np.einsum("nij,j->ni", tracks["P1"].rotations, X[1]))
    with pytest.raises(RegistrationError, match="give reference_point_m"):
        register_segments({**tracks, "P1": moved}, load_model())
    point = X[0] @ np.array([0.15, 0.08, 0.0])  # a point on P1, in the moved segment's frame
    reg = register_segments({**tracks, "P1": moved}, load_model(), reference_points={"P1": point})
    assert np.linalg.norm(reg.transforms["P1"].translation) < 1e-9


def test_the_registration_round_trips_through_plain_values() -> None:
    tracks, _ = recorded(*miura_motion(math.radians(55.0)), seed=6, mirror=True)
    reg = register_segments(tracks, load_model())
    again = Registration.from_dict(reg.to_dict())
    assert again.mirrored and again.frames == reg.frames
    for p in PANELS:
        np.testing.assert_allclose(again.transforms[p].rotation, reg.transforms[p].rotation, atol=1e-9)
        np.testing.assert_allclose(again.transforms[p].translation, reg.transforms[p].translation,
                                   atol=1e-9)
    assert any("MIRROR" in line for line in reg.summary_lines())
    with pytest.raises(ValueError, match="not a stored registration"):
        Registration.from_dict({"layout": "model"})


def test_sara_and_score_on_a_pure_hinge() -> None:
    n = 50
    angle = np.linspace(0.0, 2.0, n)
    axis = np.array([0.0, 0.6, 0.8])
    Ra = Rotation.from_rotvec(np.outer(np.linspace(0, 1, n), [1.0, 0.0, 0.0])).as_matrix()
    Rb = Ra @ axis_angle(axis, angle)
    centre = np.array([0.1, 0.2, -0.3])
    pa = np.zeros((n, 3))
    pb = pa + np.einsum("nij,j->ni", Ra, centre) - np.einsum("nij,j->ni", Rb, centre)
    fit = sara_direction(Ra, Rb)
    assert abs(abs(fit.in_a @ axis) - 1.0) < 1e-12
    assert fit.turned_rad == pytest.approx(2.0)
    # A single hinge leaves the point free along its axis: one singular value vanishes.
    point = common_point({"a": Ra, "b": Rb}, {"a": pa, "b": pb}, [("a", "b")])
    assert point.rms_residual_m < 1e-12
    assert point.singular_values[-1] < 1e-9
    assert np.linalg.norm(np.cross(point.points["a"] - centre, axis)) < 1e-9
