"""Simulator speed: wall seconds per simulated second, compiled step loop vs its numpy twin.

Prints, for the 1-DOF (idealised start) and 4-DOF (cup-down start) prototype with the default
hinge law, for each integrator (RK4, adaptive Dormand-Prince) and constraint method
(projection, Baumgarte), the wall time per simulated second of the compiled step loop
(:func:`origami_sim.dynamics.integrators.integrate`) and the ratio against the SAME loop run
on numpy in the interpreter (:func:`origami_sim.dynamics.backend.interpreted`), both measured
in this run over the same span and steps. Compilation (or loading the on-disk cache) is
timed separately and excluded.

The RK4 step of the target is determined here: the largest step (0.01 s / 2^k) whose
fold-4-3 theta1 stays within 1e-6 rad of a reference run (adaptive, rtol 1e-12) on the 100 Hz
grid up to the first deployment, and that completes the span. Target: 1 s of 4-DOF
deployment with the default law, RK4 at that step or adaptive at rtol 1e-8, projection, in
<= 50 ms of wall time on one core. A stage profile of one
evaluation of the equations of motion (compiled loops, no dispatch) says where time goes.

Run: ``.venv/bin/python benchmarks/sim_speed.py [--duration 1.0] [--numpy-span 0.02]``.
Ends with one line ``sim_speed: 4dof_wall_per_sim_s=<x> ratio_vs_numpy=<y>`` (ratio =
compiled wall / numpy wall; below 1 means the compiled loop is faster).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit
from origami_sim.dynamics import integrators
from origami_sim.dynamics.aba import aba_solve, articulated_inertias, bias_forces
from origami_sim.dynamics.backend import interpreted
from origami_sim.dynamics.closure import (
    closure_bias,
    closure_jacobian,
    closure_residual,
    cut_transforms,
)
from origami_sim.dynamics.equations import inverse_mass_times, pinv_psd, project, state_derivative
from origami_sim.dynamics.forces import field_forces, hinge_loads
from origami_sim.dynamics.kinematics import body_jacobians, forward_kinematics, velocity_pass
from origami_sim.dynamics.linalg import mm
from origami_sim.dynamics.outputs import sample_outputs
from origami_sim.hinges.registry import default_hinge_set
from origami_sim.simulate import SimOptions, Simulation

DT_OUT = 0.01
"""Output interval (s): 100 Hz, as every run of the twin."""
THETA_TOL = 1e-6
"""RK4 accuracy the target asks for: fold 4-3 theta1 within this of the reference (rad)."""
TARGET_S = 0.050
"""Target wall time (s) for 1 s of 4-DOF deployment."""
PROJECTION_TOL = SimOptions().projection_tol
BAUMGARTE = (SimOptions().baumgarte_alpha, SimOptions().baumgarte_beta)
MODELS = {"1dof": "idealised", "4dof": "cup_down"}


@dataclass
class Case:
    """One model: packed system, initial state, the watched theta1 coordinate."""

    variant: str
    system: Any
    y0: np.ndarray
    event_index: int


@dataclass
class Run:
    """Outcome of one integrate call."""

    wall_s: float
    cpu_s: float
    """CPU time of this thread (s): the one-core cost even when the machine is shared."""
    ys: np.ndarray
    n_done: int
    status: int
    t_end: float
    n_steps: int
    t_event: float
    """First time fold 4-3 |theta1| falls to 1 deg (s), NaN if not within the span."""


def load_case(variant: str) -> Case:
    """The prototype variant from its published start, default hinge law."""
    sim = Simulation.from_preset(MODELS[variant], default_hinge_set())
    return Case(variant, sim.system, sim.y.copy(), sim.event_index)


def integrate_with(
    fn: Callable[..., Any], case: Case, span: float, method: int, h: float, rtol: float,
    constraint: str,
) -> Run:
    """Run the step loop ``fn`` (compiled or interpreted) over ``span`` s; time it."""
    n_out = round(span / DT_OUT)
    baum = constraint == "baumgarte"
    alpha, beta = BAUMGARTE if baum else (0.0, 0.0)
    t, c = time.perf_counter(), time.thread_time()
    ys, n_done, status, t_end, t_event, _, _, n_steps = fn(
        case.system, case.y0, 0.0, n_out, DT_OUT, method, h, rtol, rtol * 1e-2, alpha, beta,
        not baum, PROJECTION_TOL, case.event_index, np.radians(1.0), False,
    )
    return Run(time.perf_counter() - t, time.thread_time() - c, ys, int(n_done), int(status),
               float(t_end), int(n_steps), float(t_event))


def best_of(repeats: int, run: Callable[[], Run]) -> Run:
    """The fastest of ``repeats`` identical runs (the machine may be shared); one if slow."""
    runs = [run()]
    while len(runs) < repeats and runs[0].wall_s < 2.0:
        runs.append(run())
    return min(runs, key=lambda r: r.wall_s)


STATUS = {
    integrators.STATUS_DONE: "done",
    integrators.STATUS_EVENT: "event",
    integrators.STATUS_NONFINITE: "non-finite",
    integrators.STATUS_STEP_UNDERFLOW: "step underflow",
    integrators.STATUS_PROJECTION_FAILED: "projection failed",
}


def rk4_step_for_tolerance(case: Case, span: float) -> tuple[float, float, float, list[str]]:
    """Largest RK4 step holding theta1 within THETA_TOL of the reference; (h, err, span, lines).

    The error is taken over the deployment itself: the 100 Hz samples before the reference
    first reaches flat (|theta1| <= 1 deg). After that the folds pass the flat state, where the
    closed loop is a bifurcation and trajectories of any two integrators separate; the error
    over the whole span is printed as well. "Reaches flat" is the integrator's event (between
    samples: the deployed stop makes the fold rebound within one output interval). The step
    must also carry the run through the whole span: the stiff deployed stop (5000 N·m/rad)
    makes RK4 unstable above a few ms.
    """
    compiled = integrators.integrate
    ref = integrate_with(compiled, case, span, integrators.DOPRI5, 1e-4, 1e-12, "projection")
    n_dep = ref.n_done + 1 if np.isnan(ref.t_event) else int(np.floor(ref.t_event / DT_OUT)) + 1
    lines = [f"  reference: adaptive rtol 1e-12, {ref.n_steps} steps, reached t = "
             f"{ref.t_end:.3f} s ({STATUS[ref.status]}); deployment phase: the first "
             f"{(n_dep - 1) * DT_OUT:.2f} s"]
    h, err = DT_OUT, float("inf")
    for k in range(10):
        h = DT_OUT / 2**k
        run = integrate_with(compiled, case, span, integrators.RK4, h, 0.0, "projection")
        n = min(run.n_done + 1, n_dep)
        diff = np.abs(run.ys[:, case.event_index] - ref.ys[:, case.event_index])
        m = min(run.n_done, ref.n_done) + 1
        err = float(np.max(diff[:n]))
        lines.append(f"  RK4 h = {h:.3e} s: max |theta1 - ref| = {err:.2e} rad during deployment, "
                     f"{np.max(diff[:m]):.2e} rad over {(m - 1) * DT_OUT:.2f} s "
                     f"({STATUS[run.status]})")
        if err <= THETA_TOL and run.status == integrators.STATUS_DONE:
            return h, err, (n - 1) * DT_OUT, lines
    lines.append(f"  no step down to {h:.2e} s holds theta1 to {THETA_TOL:g} rad")
    return h, err, (n_dep - 1) * DT_OUT, lines


# ---------------------------------------------------------------- stage profile (compiled loops)
@njit(cache=True)
def _p_kinematics(sys: Any, y: np.ndarray, n: int) -> float:
    nv = (y.shape[0] - 1) // 2
    acc = 0.0
    for _ in range(n):
        R, _, _, _ = forward_kinematics(sys, y[:nv])
        acc += R[1, 0, 0]
    return acc


@njit(cache=True)
def _p_velocity(sys: Any, y: np.ndarray, n: int) -> float:
    nv = (y.shape[0] - 1) // 2
    _, _, Xup, S = forward_kinematics(sys, y[:nv])
    acc = 0.0
    for _ in range(n):
        _, c = velocity_pass(sys, y[:nv], y[nv : 2 * nv], Xup, S)
        acc += c[1, 0]
    return acc


@njit(cache=True)
def _p_loads(sys: Any, y: np.ndarray, n: int) -> float:
    nv = (y.shape[0] - 1) // 2
    R, p, Xup, S = forward_kinematics(sys, y[:nv])
    vb, _ = velocity_pass(sys, y[:nv], y[nv : 2 * nv], Xup, S)
    acc = 0.0
    for _ in range(n):
        tau, _, _, _, _, power, _ = hinge_loads(sys, y[:nv], y[nv : 2 * nv], R, p, vb)
        f_field, _ = field_forces(sys, R, p)
        acc += tau[6] + f_field[0, 0] + power
    return acc


@njit(cache=True)
def _p_aba(sys: Any, y: np.ndarray, n: int) -> float:
    nv = (y.shape[0] - 1) // 2
    R, p, Xup, S = forward_kinematics(sys, y[:nv])
    vb, c = velocity_pass(sys, y[:nv], y[nv : 2 * nv], Xup, S)
    tau, f_cut, _, _, _, _, _ = hinge_loads(sys, y[:nv], y[nv : 2 * nv], R, p, vb)
    acc = 0.0
    for _ in range(n):
        pA = bias_forces(sys, vb, f_cut)
        IA, Ia, U, Dinv = articulated_inertias(sys, Xup, S)
        vd = aba_solve(sys, Xup, S, IA, Ia, U, Dinv, pA, c, tau.reshape(tau.shape[0], 1))[0]
        acc += vd[0, 0]
    return acc


@njit(cache=True)
def _p_closure_rows(sys: Any, y: np.ndarray, n: int) -> float:
    nv = (y.shape[0] - 1) // 2
    R, p, Xup, S = forward_kinematics(sys, y[:nv])
    vb, _ = velocity_pass(sys, y[:nv], y[nv : 2 * nv], Xup, S)
    nb = sys.parent.shape[0]
    acc = 0.0
    for _ in range(n):
        Xa, Xb = cut_transforms(sys, R, p)
        J = body_jacobians(sys, Xup, S)
        G = closure_jacobian(sys, Xa, Xb, J)
        a0 = np.zeros((nb, 6))
        gamma = closure_bias(sys, Xa, Xb, vb, a0)
        phi = closure_residual(sys, R, p)
        acc += G[0, 0] + gamma[0] + phi[0]
    return acc


@njit(cache=True)
def _p_constraint_solve(sys: Any, y: np.ndarray, n: int) -> float:
    nv = (y.shape[0] - 1) // 2
    R, p, Xup, S = forward_kinematics(sys, y[:nv])
    IA, Ia, U, Dinv = articulated_inertias(sys, Xup, S)
    Xa, Xb = cut_transforms(sys, R, p)
    G = closure_jacobian(sys, Xa, Xb, body_jacobians(sys, Xup, S))
    acc = 0.0
    for _ in range(n):
        MiG = inverse_mass_times(sys, Xup, S, IA, Ia, U, Dinv, G)
        acc += MiG[0, 0]
    return acc


@njit(cache=True)
def _p_pinv(sys: Any, y: np.ndarray, n: int) -> float:
    nv = (y.shape[0] - 1) // 2
    R, p, Xup, S = forward_kinematics(sys, y[:nv])
    IA, Ia, U, Dinv = articulated_inertias(sys, Xup, S)
    Xa, Xb = cut_transforms(sys, R, p)
    G = closure_jacobian(sys, Xa, Xb, body_jacobians(sys, Xup, S))
    MiG = inverse_mass_times(sys, Xup, S, IA, Ia, U, Dinv, G)
    K = mm(G, MiG)
    acc = 0.0
    for _ in range(n):
        acc += pinv_psd(K)[0, 0]
    return acc


@njit(cache=True)
def _p_derivative(sys: Any, y: np.ndarray, n: int) -> float:
    acc = 0.0
    for _ in range(n):
        acc += state_derivative(sys, y, 0.0, 0.0)[0]
    return acc


@njit(cache=True)
def _p_project(sys: Any, y: np.ndarray, n: int) -> float:
    acc = 0.0
    for _ in range(n):
        out, _ = project(sys, y, PROJECTION_TOL, 20)
        acc += out[0]
    return acc


STAGES: list[tuple[str, Callable[..., float]]] = [
    ("forward kinematics (poses, X, S)", _p_kinematics),
    ("velocity pass (v_i, c_i)", _p_velocity),
    ("hinge + field loads (kernel)", _p_loads),
    ("ABA (bias, articulated inertias, solve)", _p_aba),
    ("closure rows (G, gamma, phi)", _p_closure_rows),
    ("M^-1 G^T (ABA matrix sweep)", _p_constraint_solve),
    ("(G M^-1 G^T)^+ (eigh)", _p_pinv),
]


def profile(case: Case, y: np.ndarray) -> list[str]:
    """Per-stage microseconds of one evaluation of the equations of motion at state ``y``."""
    n = 2000
    lines = []
    stage_sum = 0.0
    for name, fn in [*STAGES, ("= state_derivative (whole)", _p_derivative),
                     ("projection after a step (drift-free)", _p_project)]:
        fn(case.system, y, 1)  # compile
        t, c = time.perf_counter(), time.thread_time()
        fn(case.system, y, n)
        us = (time.perf_counter() - t) / n * 1e6
        cpu = (time.thread_time() - c) / n * 1e6
        if fn in dict(STAGES).values():
            stage_sum += cpu
        lines.append(f"  {name:<42s} {cpu:9.2f} us cpu {us:9.2f} us wall")
    lines.insert(len(STAGES), f"  {'(sum of the stages above)':<42s} {stage_sum:9.2f} us cpu")
    state_derivative(case.system, y, 0.0, 0.0)
    c = time.thread_time()
    for _ in range(200):
        state_derivative(case.system, y, 0.0, 0.0)
    py = (time.thread_time() - c) / 200 * 1e6
    lines.append(f"  {'state_derivative called from Python':<42s} {py:9.2f} us cpu "
                 "(dispatch + unboxing of the System tuple; not paid inside the step loop)")
    return lines


_ALLOCATIONS = """
from numba.core.runtime import rtsys
from origami_sim.dynamics.equations import project, state_derivative
from origami_sim.simulate import Simulation
sim = Simulation.from_preset("cup_down")
s, y = sim.system, sim.y
for name, f in (("state_derivative", lambda: state_derivative(s, y, 0.0, 0.0)),
                ("projection", lambda: project(s, y, 1e-13, 20))):
    f()
    a = rtsys.get_allocation_stats().alloc
    for _ in range(100):
        f()
    print(name, (rtsys.get_allocation_stats().alloc - a) // 100)
"""


@njit(cache=True)
def _p_alloc(n: int) -> float:
    acc = 0.0
    for i in range(n):
        a = np.zeros(6)
        a[0] = i
        acc += a[0]
    return acc


def allocations() -> list[str]:
    """Heap allocations per call (NRT statistics, in a child process) and the cost of one."""
    env = {**os.environ, "NUMBA_NRT_STATS": "1"}
    out = subprocess.run([sys.executable, "-c", _ALLOCATIONS], env=env, capture_output=True,
                         text=True, check=False)
    if out.returncode != 0:
        return [f"  allocation count unavailable: {out.stderr.strip().splitlines()[-1:]}"]
    _p_alloc(10)
    n = 1_000_000
    c = time.thread_time()
    _p_alloc(n)
    ns = (time.thread_time() - c) / n * 1e9
    lines = [f"  {name}: {count} heap allocations per call" for name, count in
             (line.split() for line in out.stdout.strip().splitlines())]
    lines.append(f"  one small-array allocation + free (np.zeros(6)): {ns:.0f} ns cpu")
    return lines


def main() -> None:
    """Measure and print; ends with the headline line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=1.0, help="simulated span (s)")
    parser.add_argument("--numpy-span", type=float, default=0.02,
                        help="span (s) of the interpreted (numpy) comparison runs")
    parser.add_argument("--repeats", type=int, default=3, help="timed repeats (best is kept)")
    parser.add_argument("--no-profile", action="store_true", help="skip the stage profile")
    args = parser.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core, as the target says
        core = f"pinned to core {min(os.sched_getaffinity(0))}"
    except (AttributeError, OSError):
        core = "not pinned"
    print(f"sim_speed: default hinge law {default_hinge_set()}, output {1 / DT_OUT:g} Hz, "
          f"{core}, load average {os.getloadavg()[0]:.2f}")

    t = time.perf_counter()
    cases = {v: load_case(v) for v in MODELS}
    print(f"model build + assembly (both variants): {time.perf_counter() - t:.2f} s")
    compiled = integrators.integrate
    numpy_loop = interpreted(integrators.integrate)
    t = time.perf_counter()
    for case in cases.values():
        for method in (integrators.RK4, integrators.DOPRI5):
            for constraint in ("projection", "baumgarte"):
                integrate_with(compiled, case, DT_OUT, method, DT_OUT / 4, 1e-8, constraint)
        sample_outputs(case.system, case.y0[None, :])
    print(f"first calls (compile, or load the on-disk numba cache; excluded below): "
          f"{time.perf_counter() - t:.2f} s")

    print(f"\nRK4 step holding 4-DOF theta1 to {THETA_TOL:g} rad over {args.duration:g} s:")
    h_star, err, span, lines = rk4_step_for_tolerance(cases["4dof"], args.duration)
    print("\n".join(lines))
    print(f"  -> RK4 step {h_star:.4e} s (max error {err:.2e} rad over {span:.2f} s)")

    print(f"\nwall seconds per simulated second (best of {args.repeats}; compiled over "
          f"{args.duration:g} s; numpy twin: same loop over the first {args.numpy_span:g} s, "
          "ratio = compiled / numpy over that span)")
    header = (f"  {'model':<5} {'integrator':<22} {'constraint':<11} {'steps/s':>8} "
              f"{'compiled':>10} {'(cpu)':>10} {'numpy':>10} {'ratio':>8}  reached")
    print(header)
    results: dict[tuple[str, str, str], tuple[float, float]] = {}
    for variant, case in cases.items():
        for label, method, h, rtol in (
            (f"rk4 h={h_star:.3g}", integrators.RK4, h_star, 0.0),
            ("adaptive rtol=1e-8", integrators.DOPRI5, 1e-4, 1e-8),
        ):
            for constraint in ("projection", "baumgarte"):
                full = best_of(args.repeats, lambda c=case, m=method, hh=h, r=rtol, k=constraint:
                               integrate_with(compiled, c, args.duration, m, hh, r, k))
                reached = full.n_done * DT_OUT
                per_s = full.wall_s / reached if reached > 0 else float("nan")
                cpu_per_s = full.cpu_s / reached if reached > 0 else float("nan")
                short_c = best_of(args.repeats, lambda c=case, m=method, hh=h, r=rtol,
                                  k=constraint: integrate_with(compiled, c, args.numpy_span, m,
                                                               hh, r, k))
                short_n = best_of(args.repeats, lambda c=case, m=method, hh=h, r=rtol,
                                  k=constraint: integrate_with(numpy_loop, c, args.numpy_span,
                                                               m, hh, r, k))
                assert short_n.n_steps == short_c.n_steps, "numpy twin took different steps"
                np.testing.assert_allclose(short_n.ys, short_c.ys, rtol=1e-6, atol=1e-9)
                ratio = short_c.wall_s / short_n.wall_s
                numpy_per_s = short_n.wall_s / args.numpy_span
                results[(variant, label.split()[0], constraint)] = (per_s, ratio, cpu_per_s)
                note = "" if full.status == integrators.STATUS_DONE else f" ({STATUS[full.status]})"
                print(f"  {variant:<5} {label:<22} {constraint:<11} "
                      f"{full.n_steps / max(reached, 1e-12):8.0f} {per_s:10.4f} {cpu_per_s:10.4f} "
                      f"{numpy_per_s:10.3f} {ratio:8.4f}  {reached:.2f} s{note}")

    case = cases["4dof"]
    run = integrate_with(compiled, case, args.duration, integrators.DOPRI5, 1e-4, 1e-8,
                         "projection")
    t = time.perf_counter()
    sample_outputs(case.system, run.ys[: run.n_done + 1])  # compiled already (first calls)
    print(f"\noutputs of {run.n_done + 1} samples (poses, hinge states, energies, closure): "
          f"{(time.perf_counter() - t) * 1e3:.2f} ms (not in the figures above)")

    if not args.no_profile:
        mid = run.ys[min(run.n_done, round(0.5 / DT_OUT))]
        print("\nprofile: one evaluation of the 4-DOF equations of motion at t = 0.5 s "
              "(compiled loops, no dispatch)")
        print("\n".join(profile(case, mid)))
        print("\n".join(allocations()))

    best = min(("rk4", "adaptive"), key=lambda k: results[("4dof", k, "projection")][0])
    per_s, ratio, cpu_per_s = results[("4dof", best, "projection")]
    verdict = "meets" if per_s <= TARGET_S else "misses"
    print(f"\n4-DOF target ({TARGET_S * 1e3:.0f} ms per simulated s): best is {best} with "
          f"projection at {per_s * 1e3:.1f} ms wall ({cpu_per_s * 1e3:.1f} ms cpu): {verdict} "
          "the target")
    print(f"sim_speed: 4dof_wall_per_sim_s={per_s:.4g} ratio_vs_numpy={ratio:.4g}")


if __name__ == "__main__":
    main()
