"""The prototype model file: mass properties from parts, presets, closed form, hinge states."""

from pathlib import Path

import numpy as np
import pytest
from origami_sim.dynamics.closure import closure_residual
from origami_sim.dynamics.kinematics import forward_kinematics
from origami_sim.dynamics.spatial import rot_about
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.spring_damper import LinearSpringDamper
from origami_sim.model.assembly import assemble, miura_rho, preset_request
from origami_sim.model.hinge_states import hinge_states_from_panel_poses
from origami_sim.model.prototype import BODIES, DEFAULT_MODEL, ModelFileError, load_model
from origami_sim.simulate import SimOptions, simulate

SPRING = HingeModel([LinearSpringDamper([0.5, 2.0, 2.0, 100.0, 100.0, 100.0])])
"""A smooth conservative test law on fold 4-3 (N·m/rad, N/m), rest at the deployed state."""


def test_mass_properties_are_built_from_parts() -> None:
    m = load_model()
    plates = 4 * 0.0078 + 2 * 0.0046
    assert m.total_mass == pytest.approx(4 * 0.3595 + plates, abs=1e-12)
    # P1 is a bare rhombus (no hinge hardware): closed-form parallelogram inertia
    L, a = m.fold_length, m.alpha
    u0, u1 = np.array([L, 0.0]), L * np.array([np.cos(a), np.sin(a)])
    p1 = m.masses["P1"]
    np.testing.assert_allclose(p1.com[:2], (u0 + u1) / 2, atol=1e-15)
    cov = (np.outer(u0, u0) + np.outer(u1, u1)) / 12.0  # second moments per unit area
    t2 = m.thickness**2 / 12.0
    np.testing.assert_allclose(p1.inertia_com[0, 0], 0.3595 * (cov[1, 1] + t2), rtol=1e-12)
    np.testing.assert_allclose(p1.inertia_com[1, 1], 0.3595 * (cov[0, 0] + t2), rtol=1e-12)
    np.testing.assert_allclose(p1.inertia_com[0, 1], -0.3595 * cov[0, 1], rtol=1e-12)
    # the tape-hinge panels carry two plate + half-tape lumps each
    assert m.masses["P3"].mass == pytest.approx(0.3595 + plates / 2, abs=1e-12)
    assert m.masses["P4"].mass == pytest.approx(0.3595 + plates / 2, abs=1e-12)


@pytest.mark.parametrize("preset", ["idealised", "cup_up", "cup_down"])
@pytest.mark.parametrize("variant", ["1dof", "4dof"])
def test_presets_assemble_onto_the_closure_holding_theta1(preset: str, variant: str) -> None:
    m = load_model()
    _, req, notes = preset_request(m, preset)
    system = m.system(variant)
    init = assemble(m, system, variant, req)
    R, p, _, _ = forward_kinematics(system, init.y0[: system.nv])
    assert np.max(np.abs(closure_residual(system, R, p))) < 1e-13
    assert init.assembled["fold_4_3/theta1"] == req["fold_4_3/theta1"]
    rho = miura_rho(req["fold_4_3/theta1"], m.alpha)
    assert init.assembled["fold_1_4/angle"] == pytest.approx(rho, abs=1e-12)
    if preset == "idealised":
        assert any("bifurcation" in n for n in notes)
        assert np.degrees(req["fold_4_3/theta1"]) == pytest.approx(-179.5)


def test_cup_down_tape_offsets_reproduce_published_deltas() -> None:
    m = load_model()
    _, req, _ = preset_request(m, "cup_down")
    init = assemble(m, m.system("4dof"), "4dof", req)
    assert init.assembled["fold_4_3/delta2"] == pytest.approx(-3.3e-3, abs=1e-5)
    assert init.assembled["fold_4_3/delta3"] == pytest.approx(-12.1e-3, abs=1e-5)
    assert init.assembled["fold_4_3/theta2"] == pytest.approx(0.0, abs=1e-12)


def test_one_dof_deployment_follows_the_miura_closed_form() -> None:
    opts = SimOptions(duration=0.6, step=2e-4, stop_at_deployment=True, deploy_threshold=1e-3)
    traj = simulate("idealised", hinge_set=SPRING, variant="1dof", options=opts)
    assert traj.deployment_time is not None and len(traj) > 10
    h = traj.hinge_states()
    th = h["fold_4_3/theta1"]
    assert np.degrees(th[0]) == pytest.approx(-179.5) and np.degrees(th[-1]) > -10.0
    rho = 2 * np.arctan(np.cos(load_model().alpha) * np.tan(np.abs(th) / 2))
    worst = max(
        np.max(np.abs(h["fold_2_1/angle"] + th)),
        np.max(np.abs(h["fold_1_4/angle"] - rho)),
        np.max(np.abs(h["fold_3_2/angle"] - rho)),
    )
    print(f"\nMiura closed form along the 1-DOF deployment: max error {worst:.2e} rad")
    assert worst <= 1e-9


def test_hinge_states_from_panel_poses_reproduce_the_simulated_states() -> None:
    opts = SimOptions(duration=0.3, step=2e-4)
    traj = simulate("cup_down", hinge_set=SPRING, variant="4dof", options=opts)
    m = load_model()
    sim_states = traj.hinge_states()
    for k in range(0, len(traj), 5):
        poses = {
            b: (traj.samples.rotation[k, i], traj.samples.position[k, i])
            for i, b in enumerate(BODIES)
        }
        measured = hinge_states_from_panel_poses(m, poses, "4dof")
        for name, val in measured.items():
            assert val == pytest.approx(sim_states[name][k], abs=1e-9), name


def test_hinge_states_by_hand_rotation_about_fold_4_3() -> None:
    m = load_model()
    theta = np.radians(-120.0)
    fr = m.hinge_frame("fold_4_3", "4dof")
    axis = fr.rot[:, 0]
    R3 = rot_about(axis, theta)  # P3 rotated about the fold line through the vertex
    eye = (np.eye(3), np.zeros(3))
    poses = {"P4": eye, "P1": eye, "P2": eye, "P3": (R3, np.zeros(3))}
    s = hinge_states_from_panel_poses(m, poses, "4dof")
    assert s["fold_4_3/theta1"] == pytest.approx(theta, abs=1e-12)
    assert s["fold_4_3/theta2"] == pytest.approx(0.0, abs=1e-12)
    off = m.variant("4dof").a0_offset
    c, sn = np.cos(theta), np.sin(theta)
    delta = np.array([[c - 1, -sn], [sn, c - 1]]) @ off
    assert s["fold_4_3/delta2"] == pytest.approx(delta[0], abs=1e-12)
    assert s["fold_4_3/delta3"] == pytest.approx(delta[1], abs=1e-12)
    assert s["fold_2_1/angle"] == 0.0 and s["fold_1_4/angle"] == 0.0
    with pytest.raises(ValueError, match="missing"):
        hinge_states_from_panel_poses(m, {"P4": eye})


def test_bad_model_files_give_clear_errors(tmp_path: Path) -> None:
    text = DEFAULT_MODEL.read_text()
    broken = tmp_path / "broken.yaml"
    broken.write_text(text.replace("fold_edge_length_m", "fold_edge_len"))
    with pytest.raises(ModelFileError, match=r"broken.yaml.*fold_edge_length_m"):
        load_model(broken)
    broken.write_text(text.replace('ray: "+alpha"', 'ray: "+beta"'))
    with pytest.raises(ModelFileError, match="ray must be"):
        load_model(broken).system("1dof")
    with pytest.raises(ModelFileError, match="unknown variant"):
        load_model().system("2dof")
    assert load_model(alpha=np.radians(45)).alpha == pytest.approx(np.pi / 4)
