"""Simulator speed: wall seconds per simulated second, and what one evaluation costs.

Prints, on one pinned core (``os.sched_setaffinity``), with the load average of the machine:

1. the wall (and CPU) time per simulated second of the compiled step loop
   (:func:`origami_sim.dynamics.integrators.integrate`) for the 1-DOF (idealised start) and
   4-DOF (cup-down start) prototype with the default hinge law, RK4 at h = 5 ms and adaptive
   Dormand-Prince at rtol 1e-8, with the drift-free projection and with Baumgarte, and the ratio
   against the SAME loop run on numpy in the interpreter
   (:func:`origami_sim.dynamics.backend.interpreted`) over a short span;
2. the RK4 h = 5 ms accuracy against an adaptive rtol 1e-12 reference over the deployment;
3. one 4-DOF ``state_derivative`` and one projection (compiled loops, no dispatch), and the heap
   allocations per step of the whole step loop (numba NRT statistics, in a child process);
4. the cost of one evaluation on synthetic closed-loop chains and binary trees of 4, 16 and 64
   bodies (:mod:`origami_sim.dynamics.testbeds`), per body: it should stay flat (linear cost);
5. the throughput entry point (:mod:`origami_sim.ensemble`): 1,000 independent 1.5 s 4-DOF runs
   with the tape law's moments scaled by 0.9..1.1, at RK4 5 ms and adaptive rtol 1e-8 (the
   sweep's options); ``runs_per_s`` counts the runs that ended as asked (adaptive), and
   ``rk4_runs_ok`` how many did at RK4 5 ms (the default law's deployed stop is too stiff for
   it: the work-energy guard fails them);
6. the MuJoCo cross-check (``benchmarks/engine_mujoco.py``): the same unit in MuJoCo, the same
   RK4 step: wall ratio and fold-angle agreement (skipped with a message without ``mujoco``).

Targets (issue 12): 4-DOF RK4 5 ms + projection <= 3 ms per simulated second; adaptive <= 6 ms;
derivative <= 3 us; projection <= 2 us; 0 allocations per step; 1,000 runs <= 5 s; wall ratio
to MuJoCo <= 0.5. Compilation (or loading the on-disk cache) is timed separately, excluded.

Run: ``.venv/bin/python benchmarks/sim_speed.py [--duration 1.0] [--numpy-span 0.02]``. Ends with
``sim_speed: 4dof_wall_per_sim_s=... ratio_vs_numpy=... ratio_vs_mujoco=... derivative_us=...
allocations_per_step=... runs_per_s=...``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit
from origami_sim.dynamics import integrators
from origami_sim.dynamics.backend import interpreted
from origami_sim.dynamics.equations import derivative_into, project_into
from origami_sim.dynamics.outputs import sample_outputs
from origami_sim.dynamics.testbeds import synthetic_system
from origami_sim.dynamics.workspace import make_workspace
from origami_sim.ensemble import Ensemble
from origami_sim.hinges.kinds import TAPE_SPRING
from origami_sim.hinges.registry import default_hinge_set
from origami_sim.model.prototype import HINGES
from origami_sim.numba_cache import KERNEL_OPTIONS
from origami_sim.simulate import SimOptions, Simulation

DT_OUT = 0.01
"""Output interval (s): 100 Hz, as every run of the twin."""
H_RK4 = 5e-3
"""RK4 step of the targets (s)."""
TARGETS = {"rk4": 3e-3, "adaptive": 6e-3}
"""Wall seconds per simulated second, 4-DOF with projection."""
PROJECTION_TOL = SimOptions().projection_tol
BAUMGARTE = (SimOptions().baumgarte_alpha, SimOptions().baumgarte_beta)
MODELS = {"1dof": "idealised", "4dof": "cup_down"}
STATUS = integrators.STATUS_NAMES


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
    n_steps: int
    t_event: float


def load_case(variant: str) -> Case:
    """The prototype variant from its published start, default hinge law."""
    sim = Simulation.from_preset(MODELS[variant], default_hinge_set())
    return Case(variant, sim.system, sim.y.copy(), sim.event_index)


def loop_options(case: Case, method: int, h: float, rtol: float, constraint: str
                 ) -> integrators.LoopOptions:
    """The step-loop options of one benchmark run."""
    baum = constraint == "baumgarte"
    alpha, beta = BAUMGARTE if baum else (0.0, 0.0)
    return integrators.LoopOptions(method, h, rtol, rtol * 1e-2, alpha, beta, not baum,
                                   PROJECTION_TOL, case.event_index, float(np.radians(1.0)), False)


def integrate_with(fn: Callable[..., Any], case: Case, span: float, method: int, h: float,
                   rtol: float, constraint: str) -> Run:
    """Run the step loop ``fn`` (compiled or interpreted) over ``span`` s; time it."""
    opts = loop_options(case, method, h, rtol, constraint)
    t, c = time.perf_counter(), time.thread_time()
    ys, n_done, status, _, t_event, _, _, n_steps = fn(case.system, case.y0, 0.0,
                                                       round(span / DT_OUT), DT_OUT, opts)
    return Run(time.perf_counter() - t, time.thread_time() - c, ys, int(n_done), int(status),
               int(n_steps), float(t_event))


def best_of(repeats: int, run: Callable[[], Run]) -> Run:
    """The fastest of ``repeats`` identical runs (the machine may be shared); one if slow."""
    runs = [run()]
    while len(runs) < repeats and runs[0].wall_s < 2.0:
        runs.append(run())
    return min(runs, key=lambda r: r.wall_s)


def rk4_accuracy(case: Case, span: float) -> list[str]:
    """RK4 h = 5 ms against an adaptive rtol 1e-12 reference, over the deployment and the span."""
    ref = integrate_with(integrators.integrate, case, span, integrators.DOPRI5, 1e-4, 1e-12,
                         "projection")
    run = integrate_with(integrators.integrate, case, span, integrators.RK4, H_RK4, 0.0,
                         "projection")
    n_dep = ref.n_done + 1 if np.isnan(ref.t_event) else int(np.floor(ref.t_event / DT_OUT)) + 1
    n_dep = min(n_dep, run.n_done + 1)
    m = min(run.n_done, ref.n_done) + 1
    diff = np.abs(run.ys[:, case.event_index] - ref.ys[:, case.event_index])
    return [f"  {case.variant}: RK4 h = {H_RK4:g} s vs adaptive rtol 1e-12: max |theta1 - ref| "
            f"{np.max(diff[:n_dep]):.2e} rad over the deployment ({(n_dep - 1) * DT_OUT:.2f} s), "
            f"{np.max(diff[:m]):.2e} rad over {(m - 1) * DT_OUT:.2f} s ({STATUS[run.status]})"]


# ---------------------------------------------------------------- one evaluation (compiled loops)
@njit(cache=False, **KERNEL_OPTIONS)  # not cached (inlines kernels of any version); no NRT
def _p_derivative(sys: Any, ws: Any, y: np.ndarray, dy: np.ndarray, n: int) -> float:
    acc = 0.0
    for _ in range(n):
        derivative_into(sys, ws, y, 0.0, 0.0, dy)
        acc += dy[0]
    return acc


@njit(cache=False, **KERNEL_OPTIONS)  # not cached (inlines kernels of any version); no NRT
def _p_project(sys: Any, ws: Any, y: np.ndarray, work: np.ndarray, n: int) -> float:
    acc = 0.0
    for _ in range(n):
        for i in range(y.shape[0]):
            work[i] = y[i]
        project_into(sys, ws, work, PROJECTION_TOL, 20, False)
        acc += work[0]
    return acc


def per_call_us(fn: Callable[..., float], sys: Any, y: np.ndarray, n: int = 20000) -> float:
    """CPU microseconds of one call of the kernel looped by ``fn``."""
    ws = make_workspace(sys)
    work = np.empty_like(y)
    fn(sys, ws, y, work, 1)
    c = time.thread_time()
    fn(sys, ws, y, work, n)
    return (time.thread_time() - c) / n * 1e6


_ALLOCATIONS = """
import numpy as np
from numba.core.runtime import rtsys
from origami_sim.dynamics import integrators
from origami_sim.dynamics.workspace import make_workspace
from origami_sim.simulate import Simulation
sim = Simulation.from_preset("cup_down")
s = sim.system
for method, h in ((integrators.RK4, 5e-3), (integrators.DOPRI5, 1e-4)):
    opts = integrators.LoopOptions(method, h, 1e-8, 1e-10, 0.0, 0.0, True, 1e-12,
                                   sim.event_index, 0.0174, False)
    ws = make_workspace(s)
    ys = np.zeros((51, sim.y.shape[0]))
    counts = []
    for n_out in (2, 10, 50):  # the first call compiles/loads; the call itself unboxes arrays
        y = sim.y.copy()
        a = rtsys.get_allocation_stats().alloc
        n_steps = integrators.run_into(s, ws, y, ys, 0.0, n_out, 0.01, opts)[5]
        counts.append((n_steps, rtsys.get_allocation_stats().alloc - a))
    (s1, a1), (s2, a2) = counts[1], counts[2]
    print(method, s2 - s1, a2 - a1, a1)
"""


def allocations() -> tuple[list[str], float]:
    """Heap allocations per step of the step loop (NRT statistics, child process)."""
    env = {**os.environ, "NUMBA_NRT_STATS": "1"}
    out = subprocess.run([sys.executable, "-c", _ALLOCATIONS], env=env, capture_output=True,
                         text=True, check=False)
    if out.returncode != 0:
        return [f"  allocation count unavailable: {out.stderr.strip().splitlines()[-1:]}"], np.nan
    lines, worst = [], 0.0
    for line in out.stdout.strip().splitlines():
        method, steps, allocs, per_call = (int(x) for x in line.split())
        per = allocs / max(steps, 1)
        worst = max(worst, per)
        name = "RK4 5 ms" if method == integrators.RK4 else "adaptive"
        lines.append(f"  step loop ({name}, projection): {allocs} heap allocations in {steps} more "
                     f"steps = {per:.3g} per step (each call: {per_call}, the unboxing of the "
                     "model's and the workspace's arrays)")
    return lines, worst


def scaling() -> list[str]:
    """Derivative cost on synthetic closed-loop chains and binary trees (per body: flat = linear)."""
    lines = []
    for label, branching in (("chain", 1), ("binary tree", 2)):
        for nb in (4, 16, 64):
            sys_ = synthetic_system(nb, branching=branching, closed=True)
            rng = np.random.default_rng(1)
            y = np.concatenate([rng.normal(size=sys_.nv) * 0.1, rng.normal(size=sys_.nv), [0.0]])
            us = per_call_us(_p_derivative, sys_, y, n=max(200, 40000 // nb))
            lines.append(f"  {label:<11} {nb:3d} bodies (nv {sys_.nv:3d}): state_derivative "
                         f"{us:8.2f} us cpu, {us / nb:6.3f} us per body")
    return lines


def ensemble(n_runs: int = 1000, duration: float = 1.5) -> tuple[list[str], float, int]:
    """1,000 independent 4-DOF runs through :mod:`origami_sim.ensemble`, twice: at RK4 5 ms
    (the issue's step) and adaptive rtol 1e-8 (the sweep's options). Returns the lines, the
    runs per second that ended as asked (adaptive) and the number of RK4 runs that did."""
    lines = []
    figures = {}
    for label, opts in (
        (f"RK4 {H_RK4:g} s", SimOptions(duration=duration, step=H_RK4)),
        ("adaptive rtol 1e-8", SimOptions(duration=duration, integrator="adaptive", rtol=1e-8)),
    ):
        ens = Ensemble.from_preset("cup_down", default_hinge_set(), options=opts)
        params = _scaled_tape_params(ens.system, n_runs)
        ens.run(law_params=params[:2])  # compile / load
        t, c = time.perf_counter(), time.thread_time()
        res = ens.run(law_params=params)
        wall, cpu = time.perf_counter() - t, time.thread_time() - c
        ok = int(np.sum(res.ok))
        dep = res.metrics["deployment_time_s"]
        spread = (f"deployment {np.nanmin(dep):.3f}..{np.nanmax(dep):.3f} s" if ok
                  else f"every run: {sorted(set(res.reasons))}")
        lines.append(f"  {n_runs} runs x {duration:g} s ({label}, projection): {wall:.2f} s wall "
                     f"({cpu:.2f} s cpu); {ok} ended as asked, {ok / wall:.1f} of them per s; "
                     f"{spread} over tape moments x0.9..1.1")
        figures[label] = (ok, ok / wall)
    rk4_ok = figures[f"RK4 {H_RK4:g} s"][0]
    if rk4_ok < n_runs:
        lines.append("  (at RK4 5 ms the default law's deployed stop, a stiff contact, breaks the "
                     "1 % work-energy guard: those runs count for nothing)")
    return lines, figures["adaptive rtol 1e-8"][1], rk4_ok


def _scaled_tape_params(sys_, n_runs: int) -> np.ndarray:
    """Law parameters of ``n_runs`` runs: the tape law's stiffness and steady moments x0.9..1.1."""
    h = HINGES.index("fold_4_3")
    k0 = sys_.hinge_kinds[h][0]
    o0 = sys_.hinge_offsets[h][0]
    p0 = sys_.hinge_params[h][0]
    assert sys_.law_kinds[k0] == TAPE_SPRING, "the default fold 4-3 law starts with the tape law"
    base = p0 + sys_.law_offsets[o0]
    scale = np.linspace(0.9, 1.1, n_runs)
    params = np.repeat(sys_.law_params[None, :], n_runs, axis=0)
    for k in (1, 3, 5):  # stiffness and the steady moments of the tape law
        params[:, base + k] *= scale
    return params


def mujoco_check(duration: float) -> tuple[list[str], float]:
    """The MuJoCo cross-check (same unit, same RK4 step); ratio engine / MuJoCo wall."""
    try:
        import mujoco  # noqa: F401  (benchmark/test-only extra)
    except ImportError as exc:
        return [f"  skipped: mujoco is not importable ({exc})"], np.nan
    sys.path.insert(0, str(Path(__file__).parent))
    from engine_mujoco import ANGLE_TOL_RAD, STEP_S, cross_check

    res = cross_check(duration)
    ratio = res.engine_wall_per_sim_s / res.mujoco_wall_per_sim_s
    verdict = "within" if res.max_diff_rad <= ANGLE_TOL_RAD else "OUTSIDE"
    return [
        f"  1-DOF unit, linear spring at fold 4-3, RK4 h = {STEP_S:g} s, {duration:g} s: this engine "
        f"{res.engine_wall_per_sim_s * 1e3:.3f} ms, MuJoCo mj_step {res.mujoco_wall_per_sim_s * 1e3:.3f}"
        f" ms wall per simulated s (ratio {ratio:.3f})",
        f"  fold angles over the deployment ({(res.n_deploy - 1) * DT_OUT:.2f} s): max difference "
        f"{res.max_diff_rad:.2e} rad ({verdict} the expected {ANGLE_TOL_RAD} rad: MuJoCo's soft "
        f"loop opens by up to {res.mujoco_closure_m * 1e3:.3f} mm)",
    ], ratio


def cold_compile() -> tuple[list[str], float]:
    """CPU seconds of a cold compile, and where they go: ``benchmarks/compile_profile.py``.

    A child process compiles every kernel into a fresh temporary numba cache, on this
    process's core; its CPU time (interpreter start and imports included) from
    ``RUSAGE_CHILDREN``, its per-unit profile printed below the figure.
    """
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    out = subprocess.run([sys.executable, str(Path(__file__).with_name("compile_profile.py")),
                          "--top", "6"], capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode != 0:
        return [f"  cold compile failed: {out.stderr.strip().splitlines()[-1:]}"], np.nan
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    profile = [f"  {line}" for line in out.stdout.splitlines() if not line.startswith("compile_")]
    return [f"  a child compiling every kernel into an empty cache: {cpu:.1f} s cpu "
            f"({wall:.1f} s wall), target 30 s cpu: {'meets' if cpu <= 30 else 'misses'}",
            *profile], cpu


def main() -> None:
    """Measure and print; ends with the headline line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=1.0, help="simulated span (s)")
    parser.add_argument("--numpy-span", type=float, default=0.02,
                        help="span (s) of the interpreted (numpy) comparison runs")
    parser.add_argument("--repeats", type=int, default=3, help="timed repeats (best is kept)")
    parser.add_argument("--runs", type=int, default=1000, help="runs of the ensemble figure")
    parser.add_argument("--no-cold-compile", action="store_true",
                        help="skip the cold-compile figure (a child compiles the engine afresh)")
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
    compiled = integrators.integrate
    for case in cases.values():
        integrate_with(compiled, case, DT_OUT, integrators.RK4, H_RK4, 0.0, "projection")
        sample_outputs(case.system, case.y0[None, :])
    print(f"model build + first calls (compile, or load the on-disk numba cache): "
          f"{time.perf_counter() - t:.2f} s")

    print(f"\nwall seconds per simulated second (best of {args.repeats}; compiled over "
          f"{args.duration:g} s; numpy twin over the first {args.numpy_span:g} s, ratio = "
          "compiled / numpy per step over that span)")
    print(f"  {'model':<5} {'integrator':<20} {'constraint':<11} {'steps/s':>8} {'wall':>10} "
          f"{'(cpu)':>10} {'numpy':>10} {'ratio':>8}  reached")
    numpy_loop = interpreted(integrators.integrate)
    results: dict[tuple[str, str, str], tuple[float, float, float]] = {}
    for variant, case in cases.items():
        for label, method, h, rtol in (
            (f"rk4 h={H_RK4:g}", integrators.RK4, H_RK4, 0.0),
            ("adaptive rtol=1e-8", integrators.DOPRI5, 1e-4, 1e-8),
        ):
            for constraint in ("projection", "baumgarte"):
                def timed(span: float, fn: Callable[..., Any] = compiled, c: Case = case,
                          m: int = method, hh: float = h, r: float = rtol,
                          k: str = constraint) -> Run:
                    return integrate_with(fn, c, span, m, hh, r, k)

                full = best_of(args.repeats, lambda: timed(args.duration))
                reached = full.n_done * DT_OUT
                per_s = full.wall_s / reached if reached > 0 else float("nan")
                cpu_per_s = full.cpu_s / reached if reached > 0 else float("nan")
                short_c = best_of(args.repeats, lambda: timed(args.numpy_span))
                short_n = timed(args.numpy_span, numpy_loop)
                # The twins differ by roundoff (numpy's matmul against the compiled loops),
                # which can flip one accept/reject decision of the adaptive loop (4-DOF
                # Baumgarte: 5 against 4 steps over 0.01 s): the same solution, compared per step.
                assert abs(short_n.n_steps - short_c.n_steps) <= max(1, short_c.n_steps // 10), (
                    f"numpy twin took {short_n.n_steps} steps, compiled {short_c.n_steps}")
                np.testing.assert_allclose(short_n.ys, short_c.ys, rtol=1e-6, atol=1e-9)
                ratio = ((short_c.wall_s / max(short_c.n_steps, 1))
                         / (short_n.wall_s / max(short_n.n_steps, 1)))
                results[(variant, label.split()[0], constraint)] = (per_s, ratio, cpu_per_s)
                note = "" if full.status == integrators.STATUS_DONE else f" ({STATUS[full.status]})"
                print(f"  {variant:<5} {label:<20} {constraint:<11} "
                      f"{full.n_steps / max(reached, 1e-12):8.0f} {per_s * 1e3:8.3f}ms "
                      f"{cpu_per_s * 1e3:8.3f}ms {short_n.wall_s / args.numpy_span:9.3f}s "
                      f"{ratio:8.5f}  {reached:.2f} s{note}")

    print("\naccuracy of the RK4 target step:")
    for case in cases.values():
        print("\n".join(rk4_accuracy(case, args.duration)))

    case = cases["4dof"]
    run = integrate_with(compiled, case, args.duration, integrators.DOPRI5, 1e-4, 1e-8,
                         "projection")
    mid = run.ys[min(run.n_done, round(0.5 / DT_OUT))]
    derivative_us = per_call_us(_p_derivative, case.system, mid)
    projection_us = per_call_us(_p_project, case.system, mid)
    print(f"\none evaluation, 4-DOF at t = 0.5 s (compiled loops, no dispatch): state_derivative "
          f"{derivative_us:.2f} us cpu; projection after a step {projection_us:.2f} us cpu")
    alloc_lines, alloc_per_step = allocations()
    print("\n".join(alloc_lines))

    print("\ncost versus size (synthetic closed-loop systems, testbeds, seed 0):")
    print("\n".join(scaling()))

    print("\nthroughput entry point (origami_sim.ensemble):")
    ens_lines, runs_per_s, rk4_runs_ok = ensemble(args.runs)
    print("\n".join(ens_lines))

    print("\nMuJoCo cross-check (benchmarks/engine_mujoco.py):")
    muj_lines, ratio_mujoco = mujoco_check(args.duration)
    print("\n".join(muj_lines))

    print("\ncold compile (empty numba cache):")
    cold_lines, cold_cpu = (["  skipped (--no-cold-compile)"], np.nan) if args.no_cold_compile \
        else cold_compile()
    print("\n".join(cold_lines))

    print("\n4-DOF targets with projection:")
    for key, target in TARGETS.items():
        per_s, _, cpu_per_s = results[("4dof", key, "projection")]
        verdict = "meets" if per_s <= target else "misses"
        print(f"  {key}: {per_s * 1e3:.2f} ms wall ({cpu_per_s * 1e3:.2f} ms cpu) per simulated s, "
              f"target {target * 1e3:g} ms: {verdict}")
    per_s, ratio, _ = results[("4dof", "rk4", "projection")]
    adaptive_s = results[("4dof", "adaptive", "projection")][0]
    one_dof_s = results[("1dof", "rk4", "projection")][0]
    one_dof_adaptive_s = results[("1dof", "adaptive", "projection")][0]
    print(f"sim_speed: 4dof_wall_per_sim_s={per_s:.4g} ratio_vs_numpy={ratio:.4g} "
          f"ratio_vs_mujoco={ratio_mujoco:.4g} derivative_us={derivative_us:.4g} "
          f"projection_us={projection_us:.4g} allocations_per_step={alloc_per_step:.4g} "
          f"runs_per_s={runs_per_s:.4g} rk4_runs_ok={rk4_runs_ok}/{args.runs} "
          f"4dof_adaptive_wall_per_sim_s={adaptive_s:.4g} "
          f"1dof_wall_per_sim_s={one_dof_s:.4g} 1dof_adaptive_wall_per_sim_s={one_dof_adaptive_s:.4g} "
          f"cold_compile_cpu_s={cold_cpu:.4g} load_average={os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
