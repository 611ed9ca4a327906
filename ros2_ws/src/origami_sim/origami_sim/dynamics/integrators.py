"""Time integration: fixed-step RK4, adaptive Dormand-Prince 5(4), sampling, events, guards.

:func:`integrate` is the whole step loop, compiled: it advances ``y`` from ``t0`` over ``n_out``
output intervals of ``dt_out`` seconds and returns the state at every output time (exactly on
the grid: RK4 uses ``dt_out / ceil(dt_out / h)``; Dormand-Prince clips its step at the next
output time). After every accepted step the root MRP switches to its shadow set when
``|sigma| > 1`` and, with ``projection`` on, the state is projected onto the closure manifolds
(:func:`origami_sim.dynamics.equations.project`).

Event: with ``event_index >= 0`` the loop watches ``g = |q[event_index]| - event_threshold`` and
reports the first time it falls to zero (from above), located on the cubic Hermite interpolant
of that joint coordinate over the step (its rate is in the state). With ``stop_at_event`` it
stops there.

Status codes (``STATUS_*``) report how the loop ended; the caller turns failures into errors.
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.equations import project, state_derivative
from origami_sim.dynamics.linalg import tmv
from origami_sim.dynamics.spatial import mrp_shadow
from origami_sim.dynamics.system import System

RK4 = 0
DOPRI5 = 1
STATUS_DONE = 0
STATUS_EVENT = 1
STATUS_NONFINITE = 2
STATUS_STEP_UNDERFLOW = 3
STATUS_PROJECTION_FAILED = 4
STATUS_ENERGY = 5
"""Not produced by the loop: the caller's work-energy balance check failed."""

VELOCITY_LIMIT = 1e6
"""Any generalized velocity above this (rad/s or m/s) is treated as divergence."""

# Dormand-Prince 5(4) tableau
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0],
        [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
    ]
)
_B5 = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
_B4 = np.array([5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])


@njit(cache=True)
def rk4_step(sys: System, y: np.ndarray, h: float, alpha: float, beta: float) -> np.ndarray:
    """One classical fourth-order Runge-Kutta step of size ``h`` (s)."""
    k1 = state_derivative(sys, y, alpha, beta)
    k2 = state_derivative(sys, y + 0.5 * h * k1, alpha, beta)
    k3 = state_derivative(sys, y + 0.5 * h * k2, alpha, beta)
    k4 = state_derivative(sys, y + h * k3, alpha, beta)
    return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@njit(cache=True)
def dopri5_step(
    sys: System, y: np.ndarray, h: float, alpha: float, beta: float
) -> tuple[np.ndarray, np.ndarray]:
    """One Dormand-Prince step: the fifth-order solution and its (5th - 4th order) error."""
    n = y.shape[0]
    k = np.zeros((7, n))
    ys = np.empty(n)
    for s in range(7):
        ys[:] = y
        for j in range(s):
            f = h * _A[s, j]
            for i in range(n):
                ys[i] += f * k[j, i]
        k[s] = state_derivative(sys, ys, alpha, beta)
    y5 = y + h * tmv(k, _B5)
    err = h * tmv(k, _B5 - _B4)
    return y5, err


@njit(cache=True)
def _finish_step(
    sys: System, y: np.ndarray, projection: bool, tol: float
) -> tuple[np.ndarray, bool]:
    """Shadow-set switch of the root MRP, then the optional closure projection."""
    y[0:3] = mrp_shadow(y[0:3])
    if projection:
        return project(sys, y, tol, 20)
    return y, True


@njit(cache=True)
def _healthy(y: np.ndarray, nv: int) -> bool:
    if not np.all(np.isfinite(y)):
        return False
    return np.max(np.abs(y[nv : 2 * nv])) < VELOCITY_LIMIT


@njit(cache=True)
def _hermite_root(q0: float, d0: float, q1: float, d1: float, h: float, threshold: float) -> float:
    """Fraction s in [0, 1] of the step where the interpolant first reaches ``|q| <= threshold``.

    Bisection on "reached" (within the threshold, or already through zero), so a step that
    jumps across the whole threshold band is located too.
    """
    lo = 0.0
    hi = 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        s = mid
        h00 = 2 * s**3 - 3 * s**2 + 1
        h10 = s**3 - 2 * s**2 + s
        h01 = -2 * s**3 + 3 * s**2
        h11 = s**3 - s**2
        val = h00 * q0 + h10 * h * d0 + h01 * q1 + h11 * h * d1
        if abs(val) > threshold and val * q0 > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@njit(cache=True)
def integrate(
    sys: System,
    y0: np.ndarray,
    t0: float,
    n_out: int,
    dt_out: float,
    method: int,
    h: float,
    rtol: float,
    atol: float,
    alpha: float,
    beta: float,
    projection: bool,
    projection_tol: float,
    event_index: int,
    event_threshold: float,
    stop_at_event: bool,
) -> tuple[np.ndarray, int, int, float, float, np.ndarray, float, int]:
    """Advance ``y0`` over ``n_out`` output intervals.

    Args:
        h: RK4 step (s), or Dormand-Prince initial step (s).
        rtol, atol: Dormand-Prince tolerances (RMS norm over all state components).
        alpha, beta: Baumgarte gains (1/s); 0 for none.
        projection, projection_tol: drift-free projection after each step and its tolerance.
        event_index: joint coordinate watched for the deployment event, -1 for none.

    Returns:
        ``(ys[n_out + 1, ny], n_done, status, t_end, t_event, y_end, h_next, n_steps)``: states
        on the output grid (rows ``0..n_done`` valid), how the loop ended, the time reached,
        the event time (NaN if none), the last good state, the step to continue with, the
        number of accepted steps.
    """
    nv = (y0.shape[0] - 1) // 2
    ys = np.zeros((n_out + 1, y0.shape[0]))
    ys[0] = y0
    y = y0.copy()
    t = t0
    t_event = np.nan
    n_steps = 0
    h_next = h
    watching = event_index >= 0 and abs(y[event_index]) > event_threshold
    for k in range(n_out):
        t_target = t0 + (k + 1) * dt_out
        if method == RK4:
            nsub = int(np.ceil(dt_out / h - 1e-9))
            hs = dt_out / nsub
        else:
            nsub = 1 << 60
            hs = h_next
        sub = 0
        while sub < nsub:
            if method == RK4:
                y_new = rk4_step(sys, y, hs, alpha, beta)
                h_used = hs
                sub += 1
            else:
                remaining = t_target - t
                if remaining <= 1e-12 * max(1.0, abs(t_target)):
                    break
                h_try = min(hs, remaining)
                y5, err = dopri5_step(sys, y, h_try, alpha, beta)
                scale = atol + rtol * np.maximum(np.abs(y), np.abs(y5))
                enorm = np.sqrt(np.mean((err / scale) ** 2))
                if not np.isfinite(enorm):
                    enorm = 1e10
                factor = min(5.0, max(0.2, 0.9 * enorm ** (-0.2))) if enorm > 0 else 5.0
                if enorm > 1.0:
                    hs = h_try * factor
                    if hs < 1e-14 * max(1.0, abs(t)):
                        return ys, k, STATUS_STEP_UNDERFLOW, t, t_event, y, hs, n_steps
                    continue
                y_new = y5
                h_used = h_try
                if h_try == hs or factor < 1.0:
                    hs = h_try * factor
                # a step clipped by the output grid keeps its unclipped proposal
            y_new, ok = _finish_step(sys, y_new, projection, projection_tol)
            if not _healthy(y_new, nv):
                return ys, k, STATUS_NONFINITE, t, t_event, y, hs, n_steps
            if not ok:
                return ys, k, STATUS_PROJECTION_FAILED, t, t_event, y, hs, n_steps
            n_steps += 1
            q_new = y_new[event_index]
            if watching and (abs(q_new) <= event_threshold or q_new * y[event_index] < 0.0):
                s = _hermite_root(
                    y[event_index],
                    y[nv + event_index],
                    y_new[event_index],
                    y_new[nv + event_index],
                    h_used,
                    event_threshold,
                )
                t_event = t + s * h_used
                watching = False
                if stop_at_event:
                    return ys, k, STATUS_EVENT, t + h_used, t_event, y_new, hs, n_steps
            y = y_new
            t = t + h_used
        t = t_target
        ys[k + 1] = y
        h_next = hs
    return ys, n_out, STATUS_DONE, t, t_event, y, h_next, n_steps
