"""Time integration: fixed-step RK4, adaptive Dormand-Prince 5(4), sampling, events, guards.

:func:`integrate` is the whole step loop, compiled: it advances ``y`` from ``t0`` over ``n_out``
output intervals of ``dt_out`` seconds and returns the state at every output time. RK4 lands
on the grid (``dt_out / ceil(dt_out / h)``). Dormand-Prince steps across output times and
fills them from its continuous extension (the 4th-order dense output of Dormand & Prince /
Shampine, scipy's ``RK45`` coefficients); only the step to the last output time is clipped,
so the call ends on a true state. Clipping at every output time instead cost 54 % more steps
at a 500 Hz grid on a 1.5 s deployment (1189 against 770 accepted steps at 2 Hz), 10 % at
100 Hz. Its last stage, the derivative at the candidate, serves as the next step's
first (first same as last: six derivatives per step, not seven; a rejected step reuses it too),
although the projection then moves the state by about the local error: the calibration's
shipped trials take 13 % fewer derivatives for the same accepted steps, within 1e-12 s of the
same deployment time. After every step the root MRP switches to its shadow set when ``|sigma| > 1``
and, with ``projection`` on, the state is projected onto the closure manifolds
(:func:`origami_sim.dynamics.equations.project_into`; after a Dormand-Prince step from the
closure operators its last stage left in the workspace). A step whose projection does not
converge (or that leaves the finite range) is retried: RK4 halves its step (down to 1/64 of
it) for the rest of that sub-interval, Dormand-Prince treats it as a rejected step.

The loop runs in one :class:`~origami_sim.dynamics.workspace.Workspace` (:func:`run_into`);
nothing is allocated per step. :class:`LoopOptions` holds the scalar options.

Event: with ``event_index >= 0`` the loop watches ``g = |q[event_index]| - event_threshold`` and
reports the first time it falls to zero (from above), located on the cubic Hermite interpolant
of that joint coordinate over the step (its rate is in the state). With ``stop_at_event`` it
stops there.

Status codes (``STATUS_*``) report how the loop ended; the caller turns failures into errors.
"""

from typing import NamedTuple

import numpy as np

from origami_sim.dynamics.equations import derivative_into, project_into
from origami_sim.dynamics.forces import time_to_contact
from origami_sim.dynamics.spatial import mrp_shadow_into
from origami_sim.dynamics.system import System
from origami_sim.dynamics.workspace import Workspace, make_workspace
from origami_sim.numba_cache import inline_kernel, kernel

RK4 = 0
DOPRI5 = 1
STATUS_DONE = 0
STATUS_EVENT = 1
STATUS_NONFINITE = 2
STATUS_STEP_UNDERFLOW = 3
STATUS_PROJECTION_FAILED = 4
STATUS_ENERGY = 5
"""Not produced by the loop: the caller's work-energy balance check failed."""
STATUS_NAMES = {
    STATUS_DONE: "done",
    STATUS_EVENT: "event",
    STATUS_NONFINITE: "non-finite",
    STATUS_STEP_UNDERFLOW: "step underflow",
    STATUS_PROJECTION_FAILED: "projection failed",
    STATUS_ENERGY: "energy balance broken",
}

VELOCITY_LIMIT = 1e6
"""Any generalized velocity above this (rad/s or m/s) is treated as divergence."""
PROJECTION_ITERATIONS = 20
"""Gauss-Newton iterations of the closure projection after a step. The kernels pass it as
``np.int64``: numba compiles a separate specialisation of a callee for each integer literal
argument, and ``project_into`` for the literal 20 beside the Python callers' int64 made two
(together 14 s of a 104 s cold compile, by numba's compile events). The iteration exits early,
so the step loop does not gain from the literal."""
MAX_HALVINGS = 6
"""RK4 retries a failed step at h/2, h/4, ... down to h/2^MAX_HALVINGS."""
CONTACT_MARGIN = 0.05
"""Dormand-Prince: a step clipped at a contact's predicted onset lands this fraction short of
it (the first-order prediction errs by a few per cent at the deployed stop's approach)."""
H_BRIDGE = 1e-10
"""Dormand-Prince: the step (s) that crosses a contact's onset, once a prediction is below it.
A step straddling the jump of the stop's damping force (about 20 N m at 15 rad/s) is within
rtol 1e-8 only at this size (tighter tolerances shrink it further by rejections); before,
the error control found the onset by about 45 rejections."""
PI_BETA = 0.04
"""Dormand-Prince step control: the weight of the previous step's error (Hairer, Norsett and
Wanner, Solving ODEs I, IV.2 / their dopri5's default; 0 is the plain controller). At the
deployed stop the steps sit at the explicit method's stability limit, where the plain
controller oscillated: 316 of 1083 attempted steps were rejected on a 1.5 s deployment."""


class LoopOptions(NamedTuple):
    """Scalar options of the step loop (SI)."""

    method: int
    """RK4 or DOPRI5."""
    h: float
    """RK4 step (s), or Dormand-Prince initial step (s)."""
    rtol: float
    """Dormand-Prince relative tolerance (RMS norm over all state components)."""
    atol: float
    """Dormand-Prince absolute tolerance."""
    alpha: float
    """Baumgarte velocity gain (1/s); 0 for none."""
    beta: float
    """Baumgarte position gain (1/s); 0 for none."""
    projection: bool
    """Drift-free projection after each step."""
    projection_tol: float
    """Largest closure residual accepted by the projection (dimensionless rows)."""
    event_index: int
    """Joint coordinate watched for the deployment event, -1 for none."""
    event_threshold: float
    """Event when ``|q[event_index]|`` falls to this (rad)."""
    stop_at_event: bool
    """Stop the loop at the event."""
    project_outputs: bool = True
    """With ``projection``: project Dormand-Prince's interpolated output states onto the
    closure manifolds too (the interpolant alone is up to 3e-10 m off them; each step's own
    state is projected either way). A calibration's 500 Hz residual model has more output times
    than steps, and each projection costs about a derivative."""


# Butcher tableaux, padded to N_STAGES = 7 stages: A[s, :s] stage coefficients, B the weights,
# E = B - B* the embedded error weights (zero for RK4, which has no error estimate).
_A_RK4 = np.zeros((7, 7))
_A_RK4[1, 0] = 0.5
_A_RK4[2, 1] = 0.5
_A_RK4[3, 2] = 1.0
_B_RK4 = np.array([1 / 6, 1 / 3, 1 / 3, 1 / 6, 0.0, 0.0, 0.0])
_E_RK4 = np.zeros(7)
# Dormand-Prince 5(4)
_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0, 0.0],
        [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0],
    ]
)
_B5 = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
_E = _B5 - np.array([5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])
# Dense output of Dormand-Prince 5(4): y(t + s h) = y + h sum_i k_i sum_j _P[i, j] s^(j+1)
# (Shampine's 4th-order continuous extension; scipy.integrate.RK45's P).
_P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)


@inline_kernel
def _stage_state(y: np.ndarray, k: np.ndarray, coef: np.ndarray, n_terms: int, h: float,
                 out: np.ndarray) -> None:
    """``out = y + h sum_{j < n_terms} coef[j] k[j]`` (stages with a zero coefficient skipped)."""
    n = y.shape[0]
    for i in range(n):
        out[i] = y[i]
    for j in range(n_terms):
        f = h * coef[j]
        if f != 0.0:
            kj = k[j]
            for i in range(n):
                out[i] += f * kj[i]


@inline_kernel
def _dense_output_into(sys: System, ws: Workspace, opts: LoopOptions, y: np.ndarray, h: float,
                       s: float, out: np.ndarray) -> None:
    """``out`` = the state at ``t + s h`` (``0 < s <= 1``) of the accepted Dormand-Prince step
    of size ``h`` from ``y`` (its stages in ``ws.k``), with the step's projection and shadow-set
    correction ``ws.y_dense`` blended in linearly (``s = 1``: the step's final state), then, with
    the projection and ``opts.project_outputs`` on, projected onto the closure manifolds like a
    step's end. Uses the workspace's closure arrays, not the stages."""
    n = y.shape[0]
    for i in range(n):
        out[i] = y[i]
    for j in range(7):
        p = _P[j]
        b = h * s * (p[0] + s * (p[1] + s * (p[2] + s * p[3])))
        if b != 0.0:
            kj = ws.k[j]
            for i in range(n):
                out[i] += b * kj[i]
    mrp_shadow_into(out[0:3])
    for i in range(n):
        out[i] += s * ws.y_dense[i]
    if opts.projection and opts.project_outputs:
        project_into(sys, ws, out, opts.projection_tol, np.int64(PROJECTION_ITERATIONS),
                     np.bool_(False))


@inline_kernel
def _rk_step_into(
    sys: System, ws: Workspace, y: np.ndarray, h: float, n_stages: int, A: np.ndarray,
    B: np.ndarray, E: np.ndarray, alpha: float, beta: float, first_stage: int
) -> None:
    """One explicit Runge-Kutta step of size ``h`` (s) from ``y`` with the tableau ``(A, B, E)``.

    ``k_s = f(y + h sum_{j<s} A[s, j] k_j)``; ``ws.y_new = y + h sum_s B[s] k_s``;
    ``ws.y_err = h sum_s E[s] k_s``. Stages before ``first_stage`` are already in ``ws.k``
    (Dormand-Prince's first stage is the last step's last, see :func:`_run_adaptive_into`).
    One call site of the derivative serves both methods (RK4: 4 stages; Dormand-Prince: 7),
    so the step loop compiles it once.
    """
    for s in range(first_stage, n_stages):
        _stage_state(y, ws.k, A[s], s, h, ws.y_stage)
        derivative_into(sys, ws, ws.y_stage, alpha, beta, ws.k[s])
    _stage_state(y, ws.k, B, n_stages, h, ws.y_new)
    n = y.shape[0]
    for i in range(n):
        acc = 0.0
        for s in range(n_stages):
            acc += E[s] * ws.k[s, i]
        ws.y_err[i] = h * acc


@inline_kernel
def _finish_step(sys: System, ws: Workspace, opts: LoopOptions, last_stage_at_new: bool) -> bool:
    """Shadow-set switch of ``ws.y_new``'s root MRP, then the optional closure projection;
    False when the projection did not converge or the state is not finite / too fast.
    ``last_stage_at_new``: the step's last derivative was evaluated at ``ws.y_new``
    (Dormand-Prince), so the projection starts from its closure operators unless the switch
    changed ``q``: the same result to the bit, one operator evaluation fewer per step (1.5 s
    adaptive runs of the physical law, ensemble, alternated: 41.5 against 37.8 ms per run)."""
    y = ws.y_new
    switched = mrp_shadow_into(y[0:3])
    if opts.projection and not project_into(sys, ws, y, opts.projection_tol,
                                            np.int64(PROJECTION_ITERATIONS),
                                            last_stage_at_new and not switched):
        return False
    return _healthy(y)


@inline_kernel
def _healthy(y: np.ndarray) -> bool:
    """All components finite and every generalized velocity below VELOCITY_LIMIT."""
    nv = (y.shape[0] - 1) // 2
    for i in range(y.shape[0]):
        if not np.isfinite(y[i]):
            return False
    for i in range(nv, 2 * nv):  # noqa: SIM110 (a loop compiles; a generator does not)
        if abs(y[i]) >= VELOCITY_LIMIT:
            return False
    return True


@inline_kernel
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


@inline_kernel
def _event_in_step(opts: LoopOptions, nv: int, y: np.ndarray, y_new: np.ndarray, t: float,
                   h: float) -> float:
    """Time (s) in the step ``t -> t + h`` where the watched joint coordinate reaches the event
    threshold (cubic Hermite interpolant of it and its rate), or NaN if it does not."""
    ev = opts.event_index
    q_new = y_new[ev]
    if abs(q_new) <= opts.event_threshold or q_new * y[ev] < 0.0:
        s = _hermite_root(y[ev], y[nv + ev], q_new, y_new[nv + ev], h, opts.event_threshold)
        return t + s * h
    return np.nan


@kernel
def run_into(
    sys: System,
    ws: Workspace,
    y: np.ndarray,
    ys: np.ndarray,
    t0: float,
    n_out: int,
    dt_out: float,
    opts: LoopOptions,
) -> tuple[int, int, float, float, float, int]:
    """Advance ``y`` (in place) over ``n_out`` output intervals; states on the grid into ``ys``.

    ``ys[0] = y`` on entry and ``ys[k]`` the state at ``t0 + k dt_out``. Returns
    ``(n_done, status, t_end, t_event, h_next, n_steps)``: output rows ``0..n_done`` valid, how
    the loop ended, the time reached (``y`` is the last good state there), the event time (NaN
    if none), the step to continue with, the number of accepted steps.
    """
    for i in range(y.shape[0]):
        ys[0, i] = y[i]
    if opts.method == RK4:
        return _run_fixed_into(sys, ws, y, ys, t0, n_out, dt_out, opts)
    return _run_adaptive_into(sys, ws, y, ys, t0, n_out, dt_out, opts)


@inline_kernel
def _run_fixed_into(
    sys: System, ws: Workspace, y: np.ndarray, ys: np.ndarray, t0: float, n_out: int,
    dt_out: float, opts: LoopOptions,
) -> tuple[int, int, float, float, float, int]:
    """:func:`run_into` for RK4: ``ceil(dt_out / h)`` equal steps per output interval; a failed
    step is retried at half its size (down to ``h / 2^MAX_HALVINGS``) for the rest of it."""
    nv = (y.shape[0] - 1) // 2
    ny = y.shape[0]
    t = t0
    t_event = np.nan
    n_steps = 0
    watching = opts.event_index >= 0 and abs(y[opts.event_index]) > opts.event_threshold
    nsub = int(np.ceil(dt_out / opts.h - 1e-9))
    hs = dt_out / nsub
    for k in range(n_out):
        t_target = t0 + (k + 1) * dt_out
        sub = 0  # sub-intervals of length hs done; a failed step is retried at hs / 2^halved
        frac = 0.0  # fraction of the current sub-interval done
        halved = 0
        while sub < nsub:
            h_try = hs / (1 << halved)
            _rk_step_into(sys, ws, y, h_try, 4, _A_RK4, _B_RK4, _E_RK4, opts.alpha, opts.beta, 0)
            if not _finish_step(sys, ws, opts, np.bool_(False)):
                if halved < MAX_HALVINGS:
                    halved += 1
                    continue
                status = STATUS_NONFINITE if not _healthy(ws.y_new) else STATUS_PROJECTION_FAILED
                return k, status, t, t_event, hs, n_steps
            frac += 1.0 / (1 << halved)
            if frac >= 1.0 - 1e-12:
                sub += 1
                frac = 0.0
                halved = 0
            n_steps += 1
            if watching:
                t_event = _event_in_step(opts, nv, y, ws.y_new, t, h_try)
                if np.isfinite(t_event):
                    watching = False
                    if opts.stop_at_event:
                        for i in range(ny):
                            y[i] = ws.y_new[i]
                        return k, STATUS_EVENT, t + h_try, t_event, hs, n_steps
            for i in range(ny):
                y[i] = ws.y_new[i]
            t = t + h_try
        t = t_target
        for i in range(ny):
            ys[k + 1, i] = y[i]
    return n_out, STATUS_DONE, t, t_event, hs, n_steps


@inline_kernel
def _run_adaptive_into(
    sys: System, ws: Workspace, y: np.ndarray, ys: np.ndarray, t0: float, n_out: int,
    dt_out: float, opts: LoopOptions,
) -> tuple[int, int, float, float, float, int]:
    """:func:`run_into` for Dormand-Prince 5(4): steps chosen by the error estimate (RMS norm,
    ``atol + rtol |y|``) with Hairer's PI controller (:data:`PI_BETA`), output times inside a
    step filled by :func:`_dense_output_into`, the step to the last output time clipped; a
    step whose projection fails is rejected (h / 4). A step is also clipped at the
    predicted onset of a closing contact stop (:func:`~.forces.time_to_contact`, from the
    previous step's end): short of it by :data:`CONTACT_MARGIN`, then across it in a step of at
    most 2 :data:`H_BRIDGE`, so no larger step straddles the jump of its force."""
    nv = (y.shape[0] - 1) // 2
    ny = y.shape[0]
    t = t0
    t_event = np.nan
    n_steps = 0
    n_done = 0
    watching = opts.event_index >= 0 and abs(y[opts.event_index]) > opts.event_threshold
    t_last = t0 + n_out * dt_out
    hs = opts.h
    err_old = 1e-4  # PI controller memory (Hairer's dopri5 start)
    rejected_last = False
    to_contact = np.inf  # predicted at the end of the last accepted step
    first_stage_known = False  # ws.k[0] = f(y): after a rejection, or first-same-as-last
    while n_done < n_out:
        remaining = t_last - t
        if remaining <= 1e-12 * max(1.0, abs(t_last)):
            break
        h_try = min(hs, remaining)
        contact_clip = to_contact < h_try
        if contact_clip:
            # Approach the onset from the open side (each prediction from a step's end lands
            # CONTACT_MARGIN short of it), then cross it in a step of at most 2 H_BRIDGE: a
            # step whose stages mix both sides of the force jump is accepted only when tiny.
            # (Only ever shorter: after a rejected crossing the error control's h / 5 rules.)
            far = to_contact > H_BRIDGE
            h_try = to_contact * (1.0 - CONTACT_MARGIN) if far else min(h_try, to_contact + H_BRIDGE)
        _rk_step_into(sys, ws, y, h_try, 7, _A, _B5, _E, opts.alpha, opts.beta,
                      1 if first_stage_known else 0)
        to_contact_new = time_to_contact(sys, ws)  # stage 7 is evaluated at ws.y_new
        acc = 0.0
        for i in range(ny):
            sc = opts.atol + opts.rtol * max(abs(y[i]), abs(ws.y_new[i]))
            e = ws.y_err[i] / sc
            acc += e * e
        enorm = np.sqrt(acc / ny)
        if not np.isfinite(enorm):
            enorm = 1e10
        fac11 = enorm ** (0.2 - 0.75 * PI_BETA)
        accepted = False
        switched = False
        if enorm <= 1.0:
            for i in range(ny):  # the candidate, in the set the finish switches it to
                ws.y_dense[i] = ws.y_new[i]
            switched = mrp_shadow_into(ws.y_dense[0:3])
            accepted = _finish_step(sys, ws, opts, np.bool_(True))
        # a rejected step starts again from y, whose derivative ws.k[0] still holds
        first_stage_known = True
        if not accepted:  # error too large: shrink by the error (at most 5x); projection: 4x
            hs = h_try / min(5.0, fac11 / 0.9) if enorm > 1.0 else h_try * 0.25
            rejected_last = True
            if hs < 1e-14 * max(1.0, abs(t)):
                status = STATUS_STEP_UNDERFLOW
                if enorm <= 1.0:
                    status = STATUS_NONFINITE if not _healthy(ws.y_new) else STATUS_PROJECTION_FAILED
                return n_done, status, t, t_event, hs, n_steps
            continue
        # PI control: h_new = h / fac, fac = 0.9^-1 err^(0.2 - 0.75 beta) / err_old^beta,
        # within [1/10, 5]; no growth right after a rejection
        fac = min(5.0, max(0.1, fac11 / err_old**PI_BETA / 0.9))
        h_new = h_try / fac
        if rejected_last:
            h_new = min(h_new, h_try)
        err_old = max(enorm, 1e-4)
        rejected_last = False
        to_contact = to_contact_new
        if not contact_clip and (h_try == hs or h_new < hs):
            hs = h_new  # a contact-clipped step keeps the proposal from before the approach
        # a step clipped at the last output time keeps its unclipped proposal
        for i in range(ny):  # the projection's correction, blended into the dense output
            ws.y_dense[i] = ws.y_new[i] - ws.y_dense[i]
        n_steps += 1
        t_new = t + h_try
        if n_done + 1 == n_out and h_try == remaining:
            t_new = t_last  # the clipped last step lands on the grid exactly
        stop = False
        if watching:
            t_event = _event_in_step(opts, nv, y, ws.y_new, t, h_try)
            if np.isfinite(t_event):
                watching = False
                stop = opts.stop_at_event
        while n_done < n_out:
            t_out = t0 + (n_done + 1) * dt_out
            if t_out > t_new + 1e-12 * max(1.0, abs(t_out)):
                break
            if n_done + 1 == n_out or t_out >= t_new:
                for i in range(ny):
                    ys[n_done + 1, i] = ws.y_new[i]
            else:
                _dense_output_into(sys, ws, opts, y, h_try, (t_out - t) / h_try,
                                   ys[n_done + 1])
            n_done += 1
        # First same as last (after the dense output, which needs this step's stages): stage
        # 7 is f(candidate), the next step's stage 1 up to the projection's correction (about
        # the step's local error in size, so the difference it makes to the next step is a
        # fraction of that), unless the root MRP switched to its shadow set, whose attitude
        # rate differs.
        first_stage_known = not switched
        if first_stage_known:
            for i in range(ny):
                ws.k[0, i] = ws.k[6, i]
        for i in range(ny):
            y[i] = ws.y_new[i]
        t = t_new
        if stop:
            return n_done, STATUS_EVENT, t, t_event, hs, n_steps
    return n_done, STATUS_DONE, t, t_event, hs, n_steps


def integrate(
    sys: System, y0: np.ndarray, t0: float, n_out: int, dt_out: float, opts: LoopOptions
) -> tuple[np.ndarray, int, int, float, float, np.ndarray, float, int]:
    """Advance ``y0`` over ``n_out`` output intervals of ``dt_out`` s (allocates ws and outputs).

    Returns ``(ys[n_out + 1, ny], n_done, status, t_end, t_event, y_end, h_next, n_steps)``
    (see :func:`run_into`; ``y_end`` is the last good state). Plain Python around the compiled
    :func:`run_into` (kernels never allocate).
    """
    ws = make_workspace(sys)
    y = np.array(y0, dtype=float)
    ys = np.zeros((n_out + 1, y.shape[0]))
    n_done, status, t_end, t_event, h_next, n_steps = run_into(
        sys, ws, y, ys, float(t0), int(n_out), float(dt_out), opts
    )
    return ys, n_done, status, t_end, t_event, y, h_next, n_steps
