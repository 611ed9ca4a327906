"""Physics of the simulator: conservation laws, closure, convergence, analytic cases.

Every figure the assertions bound is also printed (run with ``-s`` to see them).
"""

from dataclasses import replace

import numpy as np
import pytest
from origami_sim.dynamics import integrators
from origami_sim.dynamics.outputs import sample_outputs
from origami_sim.dynamics.spatial import spatial_inertia
from origami_sim.dynamics.system import System, pack_system
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.spring_damper import LinearSpringDamper
from origami_sim.model.prototype import BODIES, load_model
from origami_sim.simulate import SimOptions, Trajectory, simulate

SPRINGS = HingeModel([LinearSpringDamper([0.5, 2.0, 2.0, 100.0, 100.0, 100.0])])
KAPTON_SPRINGS = {
    f: HingeModel([LinearSpringDamper([0.02, 0, 0, 0, 0, 0])])
    for f in ("fold_1_4", "fold_2_1", "fold_3_2")
}
TIGHT = SimOptions(duration=2.0, integrator="adaptive", rtol=1e-10, atol=1e-12)


def _report(label: str, traj: Trajectory) -> tuple[float, float, float]:
    s = traj.samples
    scale = max(abs(traj.total_energy[0]), float(np.max(s.kinetic)))
    drift = float(np.max(np.abs(traj.total_energy - traj.total_energy[0]))) / scale
    mom = float(np.max(np.abs(s.momentum)))
    gap = float(np.max(s.closure_gap))
    print(
        f"\n{label}: deployment {traj.deployment_time} s, peak KE {np.max(s.kinetic):.4g} J, "
        f"energy drift {drift:.2e} (relative), |momentum| {mom:.2e} SI, closure gap {gap:.2e} m"
    )
    return drift, mom, gap


@pytest.mark.parametrize(
    ("label", "hinge_set", "kapton"),
    [
        ("linear springs", SPRINGS, KAPTON_SPRINGS),
        ("physics-based tape law", "physical-conservative", None),
        ("Eq. 5 (Table A1, rad)", "published-A1-rad", None),
    ],
)
def test_conservative_laws_conserve_energy_momentum_and_closure(
    label: str, hinge_set: object, kapton: object
) -> None:
    # Table A1 is the 1-DOF model's set: run on the 4-DOF variant on purpose (a conservative law)
    opts = replace(TIGHT, allow_hinge_set_mismatch=hinge_set == "published-A1-rad")
    traj = simulate(
        "cup_down", hinge_set=hinge_set, variant="4dof", options=opts, kapton_laws=kapton
    )
    assert np.all(np.isfinite(traj.samples.hinge_potential)), (
        "a conservative law must report its potential"
    )
    drift, mom, gap = _report(label, traj)
    assert traj.t[-1] == pytest.approx(2.0)
    assert np.max(traj.samples.kinetic) > 1e-3  # it did deploy
    assert drift <= 1e-6
    assert mom <= 1e-9
    assert gap <= 1e-9


def test_eq4_loads_kinetic_energy_change_equals_hinge_work() -> None:
    traj = simulate("cup_down", hinge_set="published-A3-scaled-rad", variant="4dof", options=TIGHT)
    s = traj.samples
    assert not np.all(np.isfinite(s.hinge_potential))  # Eq. 4 has no potential
    balance = (s.kinetic - s.kinetic[0]) - (s.hinge_work - s.hinge_work[0])
    rel = float(np.max(np.abs(balance)) / np.max(s.kinetic))
    _, mom, gap = _report("Eq. 4 + Eq. 5 (A3 scaled, A2)", traj)
    print(f"  max |dKE - W| / max KE = {rel:.2e}")
    assert np.max(s.kinetic) > 1e-3
    assert rel <= 1e-6
    assert mom <= 1e-9
    assert gap <= 1e-9


def test_baumgarte_shows_the_drift_the_projection_removes() -> None:
    base = dict(duration=0.5, step=2e-4)
    proj = simulate("cup_down", hinge_set=SPRINGS, options=SimOptions(**base))
    baum = simulate(
        "cup_down", hinge_set=SPRINGS, options=SimOptions(constraint="baumgarte", **base)
    )
    gp, gb = proj.closure_summary()["max_gap_m"], baum.closure_summary()["max_gap_m"]
    rp, rb = proj.closure_summary()["max_rotation_rad"], baum.closure_summary()["max_rotation_rad"]
    print(
        f"\nclosure gap, RK4 h = 2e-4 s over 0.5 s: Baumgarte (alpha = beta = 20/s) {gb:.2e} m, "
        f"{rb:.2e} rad; projection {gp:.2e} m, {rp:.2e} rad"
    )
    assert gp <= 1e-9
    assert gb > 100 * gp and gb > 1e-10


def test_rk4_is_fourth_order_and_adaptive_agrees() -> None:
    def theta1(opts: SimOptions) -> np.ndarray:
        return simulate("cup_down", hinge_set=SPRINGS, options=opts).hinge_states()[
            "fold_4_3/theta1"
        ]

    ref = theta1(SimOptions(duration=0.2, integrator="adaptive", rtol=1e-12, atol=1e-14))
    steps = [2e-3, 1e-3, 5e-4]
    errs = [np.max(np.abs(theta1(SimOptions(duration=0.2, step=h)) - ref)) for h in steps]
    orders = [np.log2(errs[i] / errs[i + 1]) for i in range(2)]
    fine = theta1(SimOptions(duration=0.2, step=1e-4))
    print(
        f"\nRK4 theta1 errors {[f'{e:.2e}' for e in errs]} rad, "
        f"observed orders {[f'{o:.2f}' for o in orders]}; "
        f"fine RK4 vs adaptive {np.max(np.abs(fine - ref)):.2e} rad"
    )
    assert all(3.6 <= o <= 4.4 for o in orders)
    assert np.max(np.abs(fine - ref)) <= 1e-8


def _two_bodies(k: float, I1: float, I2: float) -> System:
    """Two bodies joined by a revolute about x through both centres of mass (principal axes)."""
    eye = (np.eye(3), np.zeros(3))
    inertia = [
        spatial_inertia(1.0, np.zeros(3), np.diag([I1, 0.02, 0.03])),
        spatial_inertia(2.0, np.zeros(3), np.diag([I2, 0.05, 0.04])),
    ]
    law = HingeModel([LinearSpringDamper([k, 0, 0, 0, 0, 0])]).pack()
    return pack_system(
        [-1, 0], [eye, eye], [eye, eye], [(), (0,)], inertia, [1.0, 2.0], [np.zeros(3)] * 2, [law]
    )


def _run(
    sys: System, y0: np.ndarray, n_out: int, dt: float, method: int = integrators.DOPRI5
) -> np.ndarray:
    opts = integrators.LoopOptions(method, 1e-4, 1e-12, 1e-14, 0.0, 0.0, False, 1e-13, -1, 0.0, False)
    ys, n, status, *_ = integrators.integrate(sys, y0, 0.0, n_out, dt, opts)
    assert status == integrators.STATUS_DONE and n == n_out
    return ys


def test_single_body_on_a_linear_hinge_oscillates_at_the_analytic_period() -> None:
    k, I1, I2 = 0.8, 0.01, 0.03
    sys = _two_bodies(k, I1, I2)
    y0 = np.zeros(2 * sys.nv + 1)
    y0[6] = 0.3  # rad
    dt = 1e-3
    ys = _run(sys, y0, 3000, dt)
    theta = ys[:, 6]
    t = np.arange(len(theta)) * dt
    # analytic: theta = 0.3 cos(w t), w^2 = k (I1 + I2) / (I1 I2)
    w = np.sqrt(k * (I1 + I2) / (I1 * I2))
    err = np.max(np.abs(theta - 0.3 * np.cos(w * t)))
    down = np.nonzero((theta[:-1] > 0) & (theta[1:] <= 0))[0]
    tz = t[down] - theta[down] * dt / (theta[down + 1] - theta[down])
    period = float(np.mean(np.diff(tz)))
    print(
        f"\nrevolute spring: period {period:.9f} s vs analytic {2 * np.pi / w:.9f} s; "
        f"max |theta - exact| {err:.2e} rad"
    )
    assert period == pytest.approx(2 * np.pi / w, rel=1e-6)
    assert err <= 1e-8


def test_free_body_keeps_its_momentum_through_mrp_switching() -> None:
    inertia = spatial_inertia(1.5, np.array([0.05, -0.02, 0.01]), np.diag([0.01, 0.02, 0.035]))
    eye = (np.eye(3), np.zeros(3))
    sys = pack_system(
        [-1], [eye], [eye], [()], [inertia], [1.5], [np.array([0.05, -0.02, 0.01])], []
    )
    y0 = np.zeros(13)
    y0[:3] = [0.1, -0.2, 0.3]
    y0[6:12] = [0.2, 6.0, 0.1, 0.3, -0.1, 0.2]  # near the intermediate axis: it tumbles
    ys = _run(sys, y0, 400, 1e-2)
    s = sample_outputs(sys, ys)
    dmom = np.max(np.abs(s.momentum - s.momentum[0]))
    de = np.max(np.abs(s.kinetic - s.kinetic[0])) / s.kinetic[0]
    sig = np.linalg.norm(s.root_mrp, axis=1)
    print(
        f"\nfree body over 4 s: |momentum change| {dmom:.2e} SI, energy drift {de:.2e}, "
        f"max |sigma| {sig.max():.6f}"
    )
    assert dmom <= 1e-9
    assert de <= 1e-9
    assert sig.max() <= 1.0 + 1e-12
    flips = np.sum(s.root_mrp[1:] * s.root_mrp[:-1], axis=1) < 0  # sigma -> -sigma / |sigma|^2
    assert np.any(flips)  # the shadow switch happened


def _centre_of_mass(traj: Trajectory) -> np.ndarray:
    """Whole-structure CoM (m, world) per sample from the panel poses."""
    m = load_model()
    s = traj.samples
    total = np.zeros((len(traj), 3))
    for i, b in enumerate(BODIES):
        pm = m.masses[b]
        total += pm.mass * (s.position[:, i] + np.einsum("nij,j->ni", s.rotation[:, i], pm.com))
    return total / m.total_mass


def test_gravity_drops_the_centre_of_mass_and_offload_lines_hold_it() -> None:
    g = [0.0, 0.0, -9.80665]
    opts = dict(duration=0.3, integrator="adaptive", rtol=1e-10, atol=1e-12, gravity=g)
    fall = simulate("cup_down", hinge_set=SPRINGS, options=SimOptions(**opts))
    com = _centre_of_mass(fall)
    expected = com[0] + 0.5 * np.array(g) * fall.t[:, None] ** 2
    drop_err = float(np.max(np.abs(com - expected)))
    held = simulate("cup_down", hinge_set=SPRINGS, options=SimOptions(offload_line_length=1.83, **opts))
    e = held.total_energy
    drift = float(np.max(np.abs(e - e[0])) / np.max(held.samples.kinetic))
    com_h = _centre_of_mass(held)
    print(f"\ngravity: CoM vs free fall {drop_err:.2e} m; offload lines (1.83 m): CoM moved "
          f"{np.max(np.abs(com_h - com_h[0])):.2e} m, energy drift {drift:.2e}")
    assert drop_err <= 1e-9
    assert np.max(np.abs(com_h - com_h[0])) < 1e-3  # lines carry the weight (only small sway)
    assert drift <= 1e-6


def test_interpreted_backend_runs_the_same_simulation() -> None:
    base = dict(duration=0.02, step=1e-3)
    compiled = simulate("cup_down", hinge_set=SPRINGS, options=SimOptions(**base))
    numpy_run = simulate("cup_down", hinge_set=SPRINGS, options=SimOptions(backend="interpreted", **base))
    # same equations; only summation order differs (loops vs BLAS, LAPACK eigh)
    np.testing.assert_allclose(numpy_run.states, compiled.states, rtol=0, atol=1e-10)


def test_adaptive_output_times_come_from_the_dense_output_not_from_shorter_steps() -> None:
    """Dormand-Prince fills output times inside a step from its continuous extension: the
    steps, and so the solution, are the same at a 1000 Hz and a 20 Hz grid (it clipped every
    step at the grid before: 2.4x the steps at 1000 Hz); the interpolated samples are as
    accurate as the steps (against a rtol 1e-12 run) and are projected onto the closure
    manifold like the steps' ends."""
    from origami_sim.simulate import Simulation

    sim = Simulation.from_preset("cup_down")

    def run(rate: float, rtol: float) -> tuple[np.ndarray, int]:
        opts = integrators.LoopOptions(integrators.DOPRI5, 1e-4, rtol, 1e-10, 0.0, 0.0, True,
                                       1e-12, -1, 0.0, False)
        n_out = round(rate)  # over 1 s
        ys, n, status, *_, n_steps = integrators.integrate(sim.system, sim.y, 0.0, n_out,
                                                           1.0 / rate, opts)
        assert status == integrators.STATUS_DONE and n == n_out
        return ys, n_steps

    fine, steps_fine = run(1000.0, 1e-8)
    coarse, steps_coarse = run(20.0, 1e-8)
    ref, _ = run(1000.0, 1e-12)
    print(f"\naccepted steps: {steps_fine} at 1000 Hz, {steps_coarse} at 20 Hz")
    assert steps_fine == steps_coarse
    np.testing.assert_allclose(fine[::50], coarse, rtol=1e-12, atol=1e-12)
    err = float(np.max(np.abs(fine[:, 6:12] - ref[:, 6:12])))  # joint coordinates (rad, m)
    print(f"dense-output samples vs rtol 1e-12: max joint-coordinate error {err:.2e}")
    assert err < 1e-5
    gap = sample_outputs(sim.system, fine).closure_gap
    print(f"closure gap of the interpolated samples: max {np.max(gap):.2e} m")
    assert np.max(gap) < 1e-12  # projected like the steps' ends (unprojected: up to 3e-10 m)


def test_an_impact_on_the_damped_stop_converges_and_its_onset_is_predicted() -> None:
    """The damped stop's force jumps from zero to ``c |dx/dt|`` at its onset; the adaptive loop
    clips its steps at the onset predicted by ``forces.time_to_contact`` instead of straddling
    the jump. Through the first impact on the deployed stop and the rebound (default hinge
    set), rtol 1e-8 agrees with rtol 1e-11; the prediction from the last sample before the
    impact matches the onset the reference run shows (first order: within 5 %)."""
    from origami_sim.dynamics.equations import derivative_into
    from origami_sim.dynamics.forces import time_to_contact
    from origami_sim.dynamics.workspace import make_workspace
    from origami_sim.simulate import Simulation

    sim = Simulation.from_preset("cup_down")
    ev = sim.event_index
    rate = 2000.0

    def run(rtol: float) -> np.ndarray:
        opts = integrators.LoopOptions(integrators.DOPRI5, 1e-4, rtol, rtol * 1e-2, 0.0, 0.0,
                                       True, 1e-12, -1, 0.0, False)
        ys, n, status, *_ = integrators.integrate(sim.system, sim.y, 0.0, round(1.2 * rate),
                                                  1.0 / rate, opts)
        assert status == integrators.STATUS_DONE and n == round(1.2 * rate)
        return ys

    ref, run8 = run(1e-11), run(1e-8)
    stop = np.radians(1.0)
    inside = np.nonzero(np.abs(ref[:, ev]) < stop)[0]
    assert inside.size, "the run never reached the deployed stop"
    k = int(inside[0])  # first sample past the onset
    err = float(np.max(np.abs(run8[:, 6:12] - ref[:, 6:12])))
    print(f"\nfirst contact between samples {k - 1} and {k} ({(k - 1) / rate:.4f} s); "
          f"rtol 1e-8 vs 1e-11 through the impact: max joint-coordinate error {err:.2e} rad")
    assert err < 1e-5
    # The onset on the reference (linear between the two samples, 0.5 ms apart) and the
    # prediction from the sample before it.
    a, b = abs(ref[k - 1, ev]) - stop, abs(ref[k, ev]) - stop
    onset = (k - 1 + a / (a - b)) / rate
    ws = make_workspace(sim.system)
    derivative_into(sim.system, ws, ref[k - 1].copy(), 0.0, 0.0, np.empty_like(ref[k - 1]))
    predicted = (k - 1) / rate + time_to_contact(sim.system, ws)
    print(f"onset {onset:.6f} s, predicted from {(k - 1) / rate:.4f} s: {predicted:.6f} s")
    assert abs(predicted - onset) < 0.05 / rate


def test_unprojected_dense_outputs_stay_on_the_closure_to_the_interpolants_accuracy() -> None:
    """``project_outputs=False`` leaves Dormand-Prince's interpolated output states as the
    interpolant gives them: the steps (and so the run) are the same, the outputs differ from
    the projected ones by the interpolant's closure error only (rtol 1e-10, 500 Hz, through the
    deployment and the impact on the deployed stop: 8e-12 m against 5e-13 projected)."""
    options = SimOptions(duration=1.0, integrator="adaptive", rtol=1e-10, output_rate=500.0)
    on = simulate("cup_down", hinge_set="physical", options=options)
    off = simulate("cup_down", hinge_set="physical", options=replace(options, project_outputs=False))
    assert on.deployment_time is not None and off.deployment_time == on.deployment_time
    gap_on = float(np.max(on.samples.closure_gap))
    gap_off = float(np.max(off.samples.closure_gap))
    print(f"closure gap of the outputs: projected {gap_on:.2e} m, unprojected {gap_off:.2e} m")
    assert gap_on <= 1e-12 and gap_on < gap_off <= 1e-10
    diff = np.max(np.abs(off.states - on.states))
    assert 0.0 < diff <= 1e-7, diff
    np.testing.assert_array_equal(off.states[-1], on.states[-1])  # the last output is a step's end
