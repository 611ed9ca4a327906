"""Independent-engine cross-check: the four-panel unit in MuJoCo against this engine.

The same model in both engines: the 1-DOF variant of the prototype (all four folds revolute),
the same masses, centres of mass and inertias, the loop closed at fold 3-2 (this engine: a cut
joint with drift-free projection; MuJoCo: two ``connect`` equality constraints at the two ends
of the fold edge, which together leave exactly the revolute about the fold), a linear torsion
spring at fold 4-3 (``k`` N·m/rad towards 0, no damping: both engines express it exactly: ours a
``LinearSpringDamper`` law, MuJoCo's joint ``stiffness``/``springref``), free-floating, no
gravity, no contact. Both integrate with RK4 at the same step from the same assembled
start (fold 4-3 at START_DEG on the Miura motion).

Expected agreement: MuJoCo's equality constraints are soft (a spring-damper in constraint
space with time constant ``solref[0]`` >= 2 steps and impedance ``solimp``), so its loop is
open by a small violation proportional to the constraint force, while this engine keeps the
loop closed to 1e-12. The fold angles therefore differ by a small amount that grows with the
constraint force near the deployed state; over the deployment (start to the first
|theta_4-3| <= 1 deg) we expect agreement within 2 deg (0.035 rad) and say so as the tolerance
of the test. Past the flat state the vertex is a bifurcation and the two trajectories may part.

Used by ``benchmarks/sim_speed.py`` (timing and agreement in the same run) and by
``tests/test_engine_mujoco.py``. ``mujoco`` is a benchmark/test-only extra (requirements.txt);
it is imported here only.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from origami_sim.dynamics import integrators
from origami_sim.dynamics.closure import cut_pose_into
from origami_sim.dynamics.kinematics import kinematics_into
from origami_sim.dynamics.outputs import sample_outputs
from origami_sim.dynamics.spatial import rot_to_quat
from origami_sim.dynamics.workspace import make_workspace
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.spring_damper import LinearSpringDamper
from origami_sim.model.prototype import BODIES, HINGES
from origami_sim.simulate import SimOptions, Simulation

SPRING_N_M_PER_RAD = 0.5
"""Linear torsion spring at fold 4-3 (N·m/rad), rest at 0 (flat)."""
STEP_S = 5e-3
"""RK4 step of both engines (s)."""
ANGLE_TOL_RAD = 0.035
"""Expected agreement of the fold angles over the deployment (rad), see the module docstring."""
FOLDS = ("fold_1_4", "fold_2_1", "fold_4_3", "fold_3_2")


START_DEG = -150.0
"""Fold 4-3 at the start (deg), on the Miura motion: far enough from the flat-folded
bifurcation (MODEL.md) that MuJoCo's soft loop does not take the fold-in-half branch, which
it does from the measured 1-deg-open starts."""


def engine_simulation(duration: float, step: float = STEP_S) -> Simulation:
    """This engine's run: 1-DOF variant, fold 4-3 at START_DEG, the spring at fold 4-3, RK4."""
    law = HingeModel([LinearSpringDamper([SPRING_N_M_PER_RAD, 0, 0, 0, 0, 0])])
    opts = SimOptions(duration=duration, step=step, integrator="rk4")
    return Simulation.from_hinge_states({"fold_4_3/theta1": float(np.radians(START_DEG))},
                                        variant="1dof", hinge_set=law, options=opts)


def _quat_wxyz(R: np.ndarray) -> str:
    x, y, z, w = rot_to_quat(R)
    return f"{w:.17g} {x:.17g} {y:.17g} {z:.17g}"


def _vec(v: np.ndarray) -> str:
    return " ".join(f"{x:.17g}" for x in v)


def mujoco_xml(sim: Simulation, step: float = STEP_S) -> str:
    """MJCF of ``sim``'s system, its bodies posed at the initial state (joint ``ref`` = start)."""
    system = sim.system
    nv = system.nv
    ws = make_workspace(system)
    q0 = np.ascontiguousarray(sim.y[:nv])
    kinematics_into(system, ws, q0)
    R, p = ws.R, ws.p
    children: dict[int, list[int]] = {i: [] for i in range(system.n_bodies)}
    for i in range(1, system.n_bodies):
        children[int(system.parent[i])].append(i)

    def inertial(i: int) -> str:
        m = system.mass[i]
        c = system.com[i]
        cx = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
        Ic = system.inertia[i][:3, :3] - m * cx @ cx.T  # about the CoM (parallel axes)
        full = " ".join(f"{Ic[r, c]:.17g}" for r, c in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)))
        return f'<inertial pos="{_vec(c)}" mass="{m:.17g}" fullinertia="{full}"/>'

    def body(i: int, depth: int) -> str:
        pad = "  " * depth
        name = BODIES[i]
        if i == 0:
            head = f'{pad}<body name="{name}" pos="{_vec(p[0])}" quat="{_quat_wxyz(R[0])}">\n'
            joint = f'{pad}  <freejoint name="root"/>\n'
        else:
            j = int(system.parent[i])
            Rrel = R[j].T @ R[i]
            prel = R[j].T @ (p[i] - p[j])
            axis_world = R[j] @ system.pred_rot[i][:, 0]  # A0's x axis: the fold axis
            origin_world = p[j] + R[j] @ system.pred_pos[i]
            axis = R[i].T @ axis_world
            pos = R[i].T @ (origin_world - p[i])
            s = int(system.dof_start[i])
            fold = HINGES[i - 1]
            spring = ""
            if fold == "fold_4_3":
                spring = f' stiffness="{SPRING_N_M_PER_RAD:.17g}" springref="0"'
            head = f'{pad}<body name="{name}" pos="{_vec(prel)}" quat="{_quat_wxyz(Rrel)}">\n'
            joint = (f'{pad}  <joint name="{fold}" type="hinge" axis="{_vec(axis)}" '
                     f'pos="{_vec(pos)}" ref="{q0[s]:.17g}" damping="0"{spring}/>\n')
        inner = "".join(body(k, depth + 1) for k in children[i])
        return f"{head}{joint}{pad}  {inertial(i)}\n{inner}{pad}</body>\n"

    a, b = (int(x) for x in system.cut_bodies)
    L = system.cut_length
    anchors = [system.cut_pos[0], system.cut_pos[0] + L * system.cut_rot[0][:, 0]]
    eq = "".join(
        f'    <connect body1="{BODIES[a]}" body2="{BODIES[b]}" anchor="{_vec(x)}" '
        f'solref="{2 * step:.17g} 1" solimp="0.95 0.99 0.001"/>\n'
        for x in anchors
    )
    return (
        '<mujoco model="origami four-panel unit (1-DOF variant), synthetic cross-check">\n'
        '  <compiler angle="radian"/>\n'  # joint ref in rad (MJCF's default unit is degrees)
        f'  <option timestep="{step:.17g}" integrator="RK4" gravity="0 0 0">\n'
        '    <flag contact="disable"/>\n  </option>\n'
        f"  <worldbody>\n{body(0, 2)}  </worldbody>\n"
        f"  <equality>\n{eq}  </equality>\n</mujoco>\n"
    )


@dataclass
class CrossCheck:
    """Outcome of :func:`cross_check` (SI)."""

    t: np.ndarray
    """Output grid (s), 100 Hz."""
    engine: np.ndarray
    """[N, 4] fold angles (rad) of this engine, FOLDS order."""
    mujoco: np.ndarray
    """[N, 4] fold angles (rad) of MuJoCo."""
    n_deploy: int
    """Samples of the deployment phase (start to the first |theta_4-3| <= 1 deg in this engine)."""
    max_diff_rad: float
    """Largest fold-angle difference over the deployment phase."""
    engine_wall_per_sim_s: float
    """Wall seconds per simulated second of this engine's compiled step loop."""
    mujoco_wall_per_sim_s: float
    """Wall seconds per simulated second of ``mj_step`` (RK4, same step)."""
    mujoco_closure_m: float
    """MuJoCo's largest connect-constraint violation (m) over the deployment."""


def _engine_run(duration: float, repeats: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Fold angles [N, 4] of this engine, the output times, best wall per simulated second.

    The compiled step loop alone is timed (as ``mj_step`` alone is): the outputs (poses, hinge
    states) are evaluated afterwards from its 100 Hz states.
    """
    sim = engine_simulation(duration)
    n_out = round(duration / 0.01)
    opts = integrators.LoopOptions(integrators.RK4, STEP_S, 0.0, 0.0, 0.0, 0.0, True,
                                   sim.options.projection_tol, sim.event_index,
                                   sim.options.deploy_threshold, False)
    best = np.inf
    for _ in range(repeats + 1):  # the first call loads the compiled loop
        t0 = time.perf_counter()
        ys, n_done, *_ = integrators.integrate(sim.system, sim.y, 0.0, n_out, 0.01, opts)
        best = min(best, (time.perf_counter() - t0) / duration)
    hq = sample_outputs(sim.system, ys[: n_done + 1]).hinge_q
    folds = np.stack([hq[:, HINGES.index(f), 0] for f in FOLDS], axis=1)
    return folds, np.arange(n_done + 1) * 0.01, best


def cross_check(duration: float = 1.0, repeats: int = 3) -> CrossCheck:
    """Run both engines over ``duration`` s and compare (imports mujoco)."""
    import mujoco

    engine, t, engine_wall = _engine_run(duration, repeats)
    sim = engine_simulation(duration)
    model = mujoco.MjModel.from_xml_string(mujoco_xml(sim))
    data = mujoco.MjData(model)
    per_sample = round(0.01 / STEP_S)
    n = len(t)
    system = sim.system
    ws = make_workspace(system)

    def record(k: int, out: np.ndarray, gap: np.ndarray) -> None:
        for c, fold in enumerate(FOLDS[:3]):
            out[k, c] = data.qpos[model.joint(fold).qposadr[0]]
        # the cut fold's angle from the two bodies' orientations, as this engine measures it
        for i, name in enumerate(BODIES):
            ws.R[i] = data.body(name).xmat.reshape(3, 3)
            ws.p[i] = data.body(name).xpos
        cut_pose_into(system, ws)
        out[k, 3] = np.arctan2(ws.R_rel[2, 1], ws.R_rel[1, 1])
        gap[k] = np.linalg.norm(ws.cut_p[1] - ws.cut_p[0])

    best = np.inf
    muj = np.zeros((n, 4))
    gap = np.zeros(n)
    for _ in range(repeats):
        mujoco.mj_resetData(model, data)
        mujoco.mj_forward(model, data)
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=round(duration / STEP_S))
        best = min(best, (time.perf_counter() - t0) / duration)
    mujoco.mj_resetData(model, data)
    mujoco.mj_forward(model, data)
    record(0, muj, gap)
    for k in range(1, n):
        mujoco.mj_step(model, data, nstep=per_sample)
        record(k, muj, gap)
    theta = engine[:, 2]  # fold 4-3: flat is reached within 1 deg, or crossed between samples
    flat = np.nonzero((np.abs(theta) <= np.radians(1.0))
                      | (np.sign(theta) != np.sign(theta[0])))[0]
    n_dep = int(flat[0]) + 1 if flat.size else n
    diff = np.abs(np.angle(np.exp(1j * (engine[:n_dep] - muj[:n_dep]))))
    return CrossCheck(t, engine, muj, n_dep, float(np.max(diff)), engine_wall, best,
                      float(np.max(gap[:n_dep])))
