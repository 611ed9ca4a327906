"""Articulated-body forward dynamics against an independent CRBA mass matrix + KKT solve.

Random 4-body systems (general 6-DOF, 4-DOF tape and revolute joints, random frames and
inertias, spring-damper laws, gravity), random states; tree and closed loop. Also the joint
model (motion subspace, bias) and the MRP maths against finite differences.
"""

import numpy as np
import pytest
from origami_sim.dynamics import aba, closure, crba, kinematics
from origami_sim.dynamics.backend import interpreted
from origami_sim.dynamics.closure import cut_pose_into, cut_velocity_into
from origami_sim.dynamics.equations import derivative_into, state_derivative
from origami_sim.dynamics.forces import loads_into
from origami_sim.dynamics.joints import euler123, hinge_bias, hinge_motion_subspace
from origami_sim.dynamics.spatial import (
    mrp_rate_matrix,
    mrp_shadow,
    mrp_to_rot,
    rot_about,
    rot_to_mrp,
    skew,
    spatial_inertia,
)
from origami_sim.dynamics.system import System, pack_system
from origami_sim.dynamics.testbeds import synthetic_system
from origami_sim.dynamics.workspace import Workspace, make_workspace
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.spring_damper import LinearSpringDamper


def _rot(rng: np.random.Generator) -> np.ndarray:
    a = rng.normal(size=3)
    return rot_about(a / np.linalg.norm(a), rng.uniform(0.0, 3.0))


def random_system(seed: int, closed: bool) -> System:
    """Root + 3 bodies: revolute, revolute, 4-DOF (or 6-DOF) hinge; optional cut joint 2-3."""
    rng = np.random.default_rng(seed)
    nb = 4
    frames = [(_rot(rng), rng.normal(size=3) * 0.1) for _ in range(2 * nb)]
    free = [[], [0], [0], [0, 1, 4, 5] if closed else [0, 1, 2, 3, 4, 5]]
    inertia, mass, com = [], [], []
    for _ in range(nb):
        m = rng.uniform(0.3, 0.4)
        c = rng.normal(size=3) * 0.1
        A = rng.normal(size=(3, 3))
        inertia.append(spatial_inertia(m, c, A @ A.T * 1e-3 + np.eye(3) * 1e-3))
        mass.append(m)
        com.append(c)
    laws = [
        HingeModel(
            [
                LinearSpringDamper(
                    rng.uniform(0, 1, 6), rng.uniform(0, 0.1, 6), rng.normal(size=6) * 0.1
                )
            ]
        ).pack()
        for _ in range(nb - 1 + closed)
    ]
    cut = (2, 3, (_rot(rng), rng.normal(size=3) * 0.1), (_rot(rng), rng.normal(size=3) * 0.1), 0.3)
    return pack_system(
        [-1, 0, 1, 0],
        frames[:nb],
        frames[nb:],
        free,
        inertia,
        mass,
        com,
        laws,
        cut=cut if closed else None,
        gravity=np.array([0.3, -1.0, -9.81]),
        offload_anchor=rng.normal(size=(nb, 3)),
        offload_tension=rng.uniform(1, 3, nb),
    )


def _evaluated(sys: System, q: np.ndarray, v: np.ndarray) -> Workspace:
    """The engine's kinematics and loads at (q, v): the inputs both dynamics paths share."""
    ws = make_workspace(sys)
    kinematics.kinematics_into(sys, ws, q)
    kinematics.velocities_into(sys, ws, v)
    if sys.has_cut:
        cut_pose_into(sys, ws)
        cut_velocity_into(sys, ws)
    loads_into(sys, ws)
    return ws


def _reference(sys: System, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """CRBA + RNEA + dense KKT accelerations (the independent path)."""
    ws = _evaluated(sys, q, v)
    R, p, Xup, S, vb, c, tau, f_ext = ws.R, ws.p, ws.Xup, ws.S, ws.vb, ws.c, ws.tau, ws.f_ext
    M = crba.mass_matrix(sys, Xup, S)
    C = crba.rnea_bias(sys, Xup, S, vb, c, f_ext)
    if not sys.has_cut:
        return crba.kkt_accelerations(M, C, tau, None, None)
    Xa, Xb = closure.cut_transforms(sys, R, p)
    G = closure.closure_jacobian(sys, Xa, Xb, kinematics.body_jacobians(sys, Xup, S))
    a0 = np.zeros((sys.n_bodies, 6))
    for i in range(1, sys.n_bodies):
        a0[i] = Xup[i] @ a0[sys.parent[i]] + c[i]
    gamma = -closure.closure_bias(sys, Xa, Xb, vb, a0)
    return crba.kkt_accelerations(M, C, tau, G, gamma)


@pytest.mark.parametrize("closed", [False, True], ids=["tree", "closed_loop"])
def test_aba_equals_crba_kkt_at_random_states(closed: bool) -> None:
    for seed in range(5):
        sys = random_system(seed, closed)
        rng = np.random.default_rng(100 + seed)
        q = rng.normal(size=sys.nv) * 0.7
        v = rng.normal(size=sys.nv)
        y = np.concatenate([q, v, [0.0]])
        vd = state_derivative(sys, y, 0.0, 0.0)[sys.nv : 2 * sys.nv]
        ref = _reference(sys, q, v)
        err = np.max(np.abs(vd - ref)) / max(1.0, np.max(np.abs(ref)))
        assert err <= 1e-9, f"seed {seed}: ABA vs CRBA/KKT relative error {err:.2e}"


@pytest.mark.parametrize(("n_bodies", "branching"), [(8, 1), (12, 2)], ids=["chain8", "tree12"])
def test_aba_equals_crba_kkt_on_larger_synthetic_closed_loops(n_bodies: int, branching: int) -> None:
    """The engine is general in bodies: chains and trees (testbeds) with a loop through the root."""
    sys = synthetic_system(n_bodies, branching=branching, closed=True, damping=0.05)
    rng = np.random.default_rng(n_bodies)
    q = rng.normal(size=sys.nv) * 0.3
    v = rng.normal(size=sys.nv)
    vd = state_derivative(sys, np.concatenate([q, v, [0.0]]), 0.0, 0.0)[sys.nv : 2 * sys.nv]
    ref = _reference(sys, q, v)
    err = np.max(np.abs(vd - ref)) / max(1.0, np.max(np.abs(ref)))
    assert err <= 1e-9, f"ABA vs CRBA/KKT relative error {err:.2e}"


def test_tree_aba_alone_equals_mass_matrix_solve() -> None:
    sys = random_system(7, closed=False)
    q = np.linspace(-1, 1, sys.nv)
    v = np.cos(np.arange(sys.nv))
    ws = _evaluated(sys, q, v)
    Xup, S, vb, c, f_ext = ws.Xup, ws.S, ws.vb, ws.c, ws.f_ext
    tau = np.sin(np.arange(sys.nv))
    aba.bias_forces_into(sys, ws)
    aba.articulated_inertias_into(sys, ws)
    ws.rhs[:, 0] = tau
    aba.aba_sweep_into(sys, ws, 0, 1)
    vd = ws.vd[:, 0].copy()
    M = crba.mass_matrix(sys, Xup, S)
    C = crba.rnea_bias(sys, Xup, S, vb, c, f_ext)
    np.testing.assert_allclose(M @ vd + C, tau, rtol=0, atol=1e-9 * np.max(np.abs(tau)))
    ke = sum(0.5 * vb[i] @ sys.inertia[i] @ vb[i] for i in range(sys.n_bodies))
    assert abs(ke - 0.5 * v @ M @ v) < 1e-12 * ke


def test_interpreted_twin_equals_compiled() -> None:
    sys = random_system(3, closed=True)
    y = np.concatenate([np.full(sys.nv, 0.3), np.full(sys.nv, -0.2), [0.0]])
    compiled = state_derivative(sys, y, 2.0, 3.0)
    twin = interpreted(derivative_into)
    assert twin is not derivative_into.py_func  # rebuilt on interpreted callees
    dy = np.empty_like(y)
    twin(sys, interpreted(make_workspace)(sys), y, 2.0, 3.0, dy)
    np.testing.assert_allclose(dy, compiled, rtol=1e-12, atol=1e-12)


def test_joint_motion_subspace_and_bias_by_finite_differences() -> None:
    rng = np.random.default_rng(5)
    q6 = rng.normal(size=6) * 0.8
    qd6 = rng.normal(size=6)
    h = 1e-6

    def pose(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return euler123(x[:3]), x[3:].copy()

    R0, _ = pose(q6)
    Rp, pp = pose(q6 + h * qd6)
    Rm, pm = pose(q6 - h * qd6)
    omega_body = R0.T @ (Rp - Rm) / (2 * h)  # [omega×] in A1 coordinates
    omega = np.array([omega_body[2, 1], omega_body[0, 2], omega_body[1, 0]])
    vlin = R0.T @ (pp - pm) / (2 * h)
    vJ = hinge_motion_subspace(q6) @ qd6
    np.testing.assert_allclose(vJ, np.concatenate([omega, vlin]), atol=1e-8)
    dS = (hinge_motion_subspace(q6 + h * qd6) - hinge_motion_subspace(q6 - h * qd6)) / (2 * h)
    np.testing.assert_allclose(hinge_bias(q6, qd6), dS @ qd6, atol=1e-7)


def test_mrp_round_trip_shadow_and_kinematics() -> None:
    rng = np.random.default_rng(9)
    for _ in range(20):
        R = _rot(rng)
        s = rot_to_mrp(R)
        assert np.linalg.norm(s) <= 1.0 + 1e-12
        np.testing.assert_allclose(mrp_to_rot(s), R, atol=1e-12)
        s_long = -s / (s @ s) if s @ s > 1e-6 else s
        np.testing.assert_allclose(mrp_to_rot(s_long), R, atol=1e-12)
        np.testing.assert_allclose(mrp_shadow(s_long), s, atol=1e-12)
    s = np.array([0.2, -0.4, 0.3])
    w = np.array([0.5, 1.0, -2.0])
    h = 1e-6
    sd = mrp_rate_matrix(s) @ w
    dR = (mrp_to_rot(s + h * sd) - mrp_to_rot(s - h * sd)) / (2 * h)
    np.testing.assert_allclose(dR, mrp_to_rot(s) @ skew(w), atol=1e-8)
