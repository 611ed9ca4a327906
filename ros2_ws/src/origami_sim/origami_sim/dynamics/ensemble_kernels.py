"""Compiled loop over many independent runs of one model: the throughput kernel.

:func:`run_ensemble_kernel` runs ``n_runs`` simulations of the same packed system that differ
in their hinge-law parameters (rows of ``params``, the packed ``law_params`` of every hinge) and
initial states (rows of ``y0s``), with the same loop options, in one compiled call: one
workspace, no Python between runs. Per run it returns the metrics below (SI), the loop status,
and optionally the states on the output grid. The Python API is :mod:`origami_sim.ensemble`.
"""

import numpy as np

from origami_sim.dynamics.closure import closure_error_into
from origami_sim.dynamics.integrators import STATUS_DONE, STATUS_ENERGY, LoopOptions, run_into
from origami_sim.dynamics.outputs import evaluate_into
from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import Workspace, make_workspace
from origami_sim.numba_cache import kernel

METRICS = (
    "deployment_time_s",
    "t_end_s",
    "overshoot_rad",
    "peak_rate_rad_per_s",
    "peak_kinetic_J",
    "final_kinetic_J",
    "energy_balance_error_J",
    "max_closure_gap_m",
    "n_steps",
)
"""Columns of the metrics array, in order (NaN where a run produced no value)."""
N_METRICS = 9
"""``len(METRICS)`` (a compile-time constant of the kernel)."""


def run_ensemble_kernel(
    sys: System,
    y0s: np.ndarray,
    params: np.ndarray,
    n_out: int,
    dt_out: float,
    opts: LoopOptions,
    theta_index: int,
    keep_states: bool,
    energy_guard: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run every row of ``y0s`` / ``params``; returns ``(metrics[n, len(METRICS)], status[n], states)``.

    ``sys.law_params`` is overwritten with each row of ``params`` in turn (pass a private copy).
    ``theta_index`` is the joint coordinate of fold 4-3's theta1 (rad): overshoot is the
    largest swing past flat after the deployment event (same sign convention as the start:
    ``max(-sign(theta0) theta1)``, 0 if it never passes), the peak rate is ``max |theta1_dot|``.
    The energy balance is ``max |KE + V_field - W_hinge - (initial)|`` over the output grid; a
    run whose balance exceeds ``energy_guard`` times its energy scale gets ``STATUS_ENERGY``.
    ``states`` is ``[n, n_out + 1, ny]`` with ``keep_states``, else empty. Allocates the
    outputs and one workspace, then runs :func:`ensemble_into` (compiled).
    """
    n_runs, ny = y0s.shape
    metrics = np.full((n_runs, N_METRICS), np.nan)
    status = np.zeros(n_runs, np.int64)
    states = np.zeros((n_runs if keep_states else 0, n_out + 1, ny))
    ensemble_into(sys, make_workspace(sys), np.ascontiguousarray(y0s, float),
                  np.ascontiguousarray(params, float), int(n_out), float(dt_out), opts,
                  int(theta_index), bool(keep_states), float(energy_guard),
                  np.zeros((n_out + 1, ny)), np.zeros(ny), np.zeros(6), np.zeros(6),
                  metrics, status, states)
    return metrics, status, states


@kernel
def ensemble_into(
    sys: System,
    ws: Workspace,
    y0s: np.ndarray,
    params: np.ndarray,
    n_out: int,
    dt_out: float,
    opts: LoopOptions,
    theta_index: int,
    keep_states: bool,
    energy_guard: float,
    ys: np.ndarray,
    y: np.ndarray,
    pos: np.ndarray,
    vel: np.ndarray,
    metrics: np.ndarray,
    status: np.ndarray,
    states: np.ndarray,
) -> None:
    """The loop of :func:`run_ensemble_kernel` in preallocated arrays: ``ys[n_out + 1, ny]``,
    ``y[ny]``, ``pos[6]``, ``vel[6]`` scratch; ``metrics``, ``status``, ``states`` written."""
    n_runs = y0s.shape[0]
    ny = y0s.shape[1]
    nv = (ny - 1) // 2
    closed = sys.cut_bodies[0] >= 0
    for r in range(n_runs):
        for k in range(params.shape[1]):
            sys.law_params[k] = params[r, k]
        for k in range(ny):
            y[k] = y0s[r, k]
        n_done, st, t_end, t_event, _, n_steps = run_into(sys, ws, y, ys, 0.0, n_out, dt_out, opts)
        sign = -1.0 if ys[0, theta_index] > 0.0 else 1.0
        ref = 0.0
        w0 = ys[0, 2 * nv]
        peak_ke = 0.0
        overshoot = 0.0
        peak_rate = 0.0
        worst = 0.0
        scale = 1e-12
        gap_max = 0.0
        ke = 0.0
        for k in range(n_done + 1):
            yk = ys[k]
            ke, _, vf = evaluate_into(sys, ws, yk)
            w = yk[2 * nv]
            if k == 0:
                ref = ke + vf - w
            worst = max(worst, abs(ke + vf - w - ref))
            scale = max(scale, ke + abs(w - w0))
            peak_ke = max(peak_ke, ke)
            peak_rate = max(peak_rate, abs(yk[nv + theta_index]))
            if np.isfinite(t_event) and k * dt_out >= t_event:
                overshoot = max(overshoot, sign * yk[theta_index])
            if closed:
                gap, _ = closure_error_into(sys, ws, pos, vel)
                gap_max = max(gap_max, gap)
        if st == STATUS_DONE and worst > energy_guard * scale:
            st = STATUS_ENERGY
        status[r] = st
        m = metrics[r]
        m[0] = t_event
        m[1] = t_end
        m[2] = overshoot if np.isfinite(t_event) else np.nan
        m[3] = peak_rate
        m[4] = peak_ke
        m[5] = ke
        m[6] = worst
        m[7] = gap_max if closed else np.nan
        m[8] = n_steps
        if keep_states:
            for k in range(n_done + 1):
                for j in range(ny):
                    states[r, k, j] = ys[k, j]
            for k in range(n_done + 1, n_out + 1):
                for j in range(ny):
                    states[r, k, j] = np.nan
