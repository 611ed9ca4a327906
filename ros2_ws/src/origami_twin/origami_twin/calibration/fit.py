"""The fit: bounded, multi-start, robust weighted least squares of the measured hinge states.

Residuals: for every trial, every fitted hinge state and every measured sample in the trial's
window (from ``pre_release_s`` before the detected release to ``window_s`` after it), the
difference predicted - measured divided by the state's noise sigma (:mod:`.trials`); dropped
frames simply have no residual. Several trials are fitted jointly: the ``shared`` parameters are
common to all, the ``trial`` parameters (initial fold, release offset) belong to one trial.
Gaussian priors add one residual ``(x - nominal) / prior_sd`` each.

The optimiser (``scipy.optimize.least_squares``, trust-region reflective, robust loss) works in
the unit box ``z = (x - lower) / (upper - lower)``. Its Jacobian is a forward difference whose
columns are independent simulations (a shared parameter's column re-simulates every trial, a
trial parameter's column only its own trial; a release offset's column is analytic, from the
engine's rates) at each local run's start and after a rejected step, and Broyden's secant update
of the last one (no simulation) after a step accepted at once (:attr:`FitSettings.broyden_steps`).
The fit's own Jacobian, from which the uncertainty follows, is a forward difference at the
estimate. Each local run fits shorter windows first, through the arrival on the deployed
stop and its first bounce (:attr:`FitSettings.horizons_s`), each from the last one's estimate.
The simulations, and the multi-start screening, go through ``map_fn`` (a
``map``-like callable, serial by default) so a parallel executor can run them. Local runs
after the first are skipped once one has fitted the data to their noise
(:attr:`FitSettings.good_fit_chi2`). A candidate whose simulation diverges gets a large
constant residual on the samples it did not reach (``divergence_penalty`` sigmas), is logged,
and never stops the fit.
"""

from __future__ import annotations

import contextlib
import logging
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from origami_msgs_py import contract
from scipy.optimize import least_squares

from origami_twin.calibration.parameters import CATALOGUE, Parameter, ParameterSet
from origami_twin.calibration.trials import CalibrationTrial
from origami_twin.calibration.twin import EngineSettings, SimulatedTrial, simulate_trial

if TYPE_CHECKING:
    from origami_twin.execution import ClusterSettings

LOG = logging.getLogger("origami_twin.calibration")
T = TypeVar("T")
R = TypeVar("R")
MapFn = Callable[[Callable[[T], R], Sequence[T]], list[R]]


def serial_map(fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
    """The default ``map_fn``: one item after the other in this process."""
    return [fn(item) for item in items]


@contextlib.contextmanager
def simulation_map(cluster: ClusterSettings | None) -> Iterator[MapFn]:
    """The ``map_fn`` of a calibration: :func:`serial_map` when ``cluster`` is None, else the map
    of a Dask pool on that cluster, open while the block runs."""
    if cluster is None:
        yield serial_map
        return
    from origami_twin.execution import open_pool  # distributed only when a cluster is asked for

    with open_pool(cluster) as pool:
        yield pool.map


@dataclass(frozen=True)
class SimulationJob:
    """One independent simulation of the fit: everything a worker process needs (picklable).

    Attributes:
        trial: the trial (its stamps, release, root pose, rig gravity).
        values: every catalogue value (SI) of the candidate for this trial.
        law: fold 4-3 primary-moment law.
        window_s: simulated time after the release (s).
        engine: integration settings.
    """

    trial: CalibrationTrial
    values: Mapping[str, float]
    law: str
    window_s: float
    engine: EngineSettings


def run_simulation_job(job: SimulationJob) -> SimulatedTrial:
    """Run one :class:`SimulationJob` (a module-level function: a Dask worker imports it)."""
    return simulate_trial(job.trial, job.values, job.law, job.window_s, settings=job.engine)


@dataclass(frozen=True)
class FitSettings:
    """How a fit runs (SI).

    Attributes:
        states: contract hinge states fitted (fold 4-3 theta1 and the Kapton fold angles).
        window_s: fitted time after the detected release (s); None: each trial's measured
            deployment time plus ``margin_s``.
        margin_s: see ``window_s`` (s): the arrival on the stop belongs to the window.
        pre_release_s: fitted time before the detected release (s): it locates the release.
        loss: robust loss of ``least_squares`` (``linear``, ``soft_l1``, ``huber``, ``cauchy``).
        f_scale: residual (in noise sigmas) beyond which the robust loss tempers outliers.
        starts: local least-squares runs, from the best screened candidates.
        good_fit_chi2: the remaining starts are skipped once a local run fits the data to
            their noise: its reduced chi-square (:func:`reduced_chi2`, the one the uncertainty
            analysis reports) at or below this. Another optimum could then lower the cost by
            little more than the noise does, and each start is a whole local run: the six
            shipped trials' first run ends at 1.20, their second spent 164 s of 380 reaching a
            basin whose cost (5.6e4, against 1260) puts it above 50. Not the strict chi-square
            bound (1 + 3 sqrt(2 / dof), 1.09 there): each trial's sigmas are a median absolute
            deviation of a short clamped segment (:mod:`.trials`), uncertain by about 20 %, so
            a correct model's reduced chi-square sits a few tens of per cent either side of 1.
            A model that misses the data stays above and runs every start. None: every start.
        screen: candidates screened (the a-priori start, then Latin-hypercube draws in the box).
        max_nfev: residual evaluations per local run.
        ftol: a local run ends when a step lowers the cost by less than this fraction of it.
            A good fit's cost is about half its residual count (six shipped trials: 1260), so
            1e-5 ends it at a change of about 0.01, where moving any parameter by one sigma
            changes the cost by 0.5. (scipy's 1e-8 made the six-trial fit spend its last 14 of
            74 evaluations, 13 s of 119, lowering the cost by 0.03 in all.)
        diff_step: forward-difference step in the unit box. It must stay well below the sigma
            of the best-determined unknown, whose residuals curve on that scale, and well above
            the engine's noise (:class:`~.twin.EngineSettings` ``rtol``). On a leave-one-out fit
            of five shipped trials: at 1e-3 the step spanned 2-7 sigmas of the initial fold,
            tape stiffness and preload onset, and the secant Jacobian stopped the fit on
            ``xtol`` at cost 1111 (the truth's shape: 1074) with 16 of 30 truths inside 2 sigma;
            at 1e-5 (rtol 1e-10) it reaches cost 1072 in 62 evaluations (to ``xtol``; 55 with
            ``ftol`` 1e-5), 29 of 30 inside.
        divergence_penalty: residual (sigmas) of a sample a diverged candidate did not reach.
        broyden_steps: most consecutive Jacobians by Broyden's secant update (no simulation,
            :func:`broyden_update`) before a forward difference again; one is also taken at
            each local run's start and after every rejected step (the secant model failed).
            0: a forward difference at every accepted step. On the six shipped trials (a
            local run from the best screened start) the forward differences were 88 % of the
            simulations: 62 evaluations and 51 differences, 3,126 simulations. With the secant
            updates it takes 77 evaluations and 16 differences of 61 Jacobians, 1,326
            simulations (60 s instead of 181 on 2 workers), and ends at the same cost
            (1259.66) and estimates (within 0.13 % of each value). A difference at every third
            step instead took 1,710 simulations; at every fifth, 1,308 to a higher cost
            (1259.94, ``xtol``). The secant update after a rejected step too (from the accepted
            point only, or from every tried one) stopped the fit on ``ftol`` far from the
            optimum (cost 3560, 2235): a rejection says the secant model has drifted.
        horizons_s: horizon continuation: each local run first fits shorter windows, ending
            these times (s) after each trial's measured deployment, in order, each from the
            last one's estimate, and then the full window. The bounce and the settling on the
            deployed stop make a trial's residuals vary far from linearly with the parameters
            while its deployment is mistimed, and they cost most of its simulation (a shipped
            trial at the fit's estimate: 14 ms of CPU to its deployment, 21 ms to 0.1 s past
            it, 41 ms to 0.25 s past it, the default window: after its first bounce the fold
            lands again and settles on the stop in steps of about 0.1 ms). Through the
            arrival on the stop (0.03 s) the fit times the deployment; through the first
            bounce (0.12 s) it brings the stop near. The six shipped trials' local run (2
            workers, runs alternated on one machine): the full window at once, 95
            evaluations and 1,434 simulations in 44-47 s; with these horizons, 87 + 12 + 14
            evaluations and 1,542 simulations, most of them short, in 29-34 s, to the same
            cost (1260) and estimates within 0.2 sigma (the demo's three-twins command: 46
            s, about 80 s before). A horizon at or past a trial's full window is that
            window, no stage; (): the full window at once.
        seed: seed of the screening draws.
        engine: integration settings of the residual model.
    """

    states: tuple[str, ...] = ("fold_4_3/theta1", "fold_2_1/angle", "fold_1_4/angle",
                               "fold_3_2/angle")
    window_s: float | None = None
    margin_s: float = 0.25
    pre_release_s: float = 0.05
    loss: str = "soft_l1"
    f_scale: float = 5.0
    starts: int = 2
    good_fit_chi2: float | None = 2.0
    screen: int = 6
    max_nfev: int = 30
    ftol: float = 1e-5
    diff_step: float = 1e-5
    divergence_penalty: float = 1e3
    broyden_steps: int = 10
    horizons_s: tuple[float, ...] = (0.03, 0.12)
    seed: int = 0
    engine: EngineSettings = field(default_factory=EngineSettings)


@dataclass
class Problem:
    """The parameter layout and residual masks of one fit (built by :func:`make_problem`)."""

    trials: list[CalibrationTrial]
    pset: ParameterSet
    settings: FitSettings
    columns: list[tuple[Parameter, int | None]]
    """One entry per unknown: (parameter, trial index or None for shared)."""
    lower: np.ndarray
    upper: np.ndarray
    start: np.ndarray
    """Start of the fit (SI); also the prior centre (``initial_fold``: the measured one)."""
    prior_sd: np.ndarray
    """Prior standard deviation per unknown (SI), NaN for a flat prior."""
    windows: list[float]
    masks: list[np.ndarray]
    state_index: list[int]

    @property
    def n(self) -> int:
        """Number of unknowns."""
        return len(self.columns)

    def row_offsets(self) -> np.ndarray:
        """Where each trial's residual rows start (and, last, where the prior rows start)."""
        return np.concatenate([[0], np.cumsum([int(m.sum()) for m in self.masks])]).astype(int)

    def to_x(self, z: np.ndarray) -> np.ndarray:
        """Unit box -> SI."""
        return self.lower + np.clip(z, 0.0, 1.0) * (self.upper - self.lower)

    def to_z(self, x: np.ndarray) -> np.ndarray:
        """SI -> unit box."""
        return (x - self.lower) / (self.upper - self.lower)

    def values(self, x: np.ndarray, trial: int) -> dict[str, float]:
        """All catalogue values (SI) of one trial at unknowns ``x`` (SI)."""
        t = self.trials[trial]
        own = {"initial_fold": t.initial_fold}
        own.update({p.name: float(v) for (p, i), v in zip(self.columns, x, strict=True)
                    if i is None or i == trial})
        return self.pset.values(own)

    def label(self, j: int) -> str:
        """Name of unknown ``j``: the parameter, with ``[trial]`` for a per-trial one."""
        p, i = self.columns[j]
        return p.name if i is None else f"{p.name}[{self.trials[i].name}]"


def make_problem(trials: Sequence[CalibrationTrial], pset: ParameterSet,
                 settings: FitSettings, horizon_s: float | None = None) -> Problem:
    """Lay out the unknowns (shared, then per trial) and the residual masks; with
    ``horizon_s``, each trial's window ends at most that long (s) after its measured deployment
    (a stage of the horizon continuation, :attr:`FitSettings.horizons_s`)."""
    trials = list(trials)
    if not trials:
        raise ValueError("a fit needs at least one trial")
    if not pset.estimate:
        raise ValueError("a fit needs at least one parameter to estimate")
    columns: list[tuple[Parameter, int | None]] = [(p, None) for p in pset.shared]
    for i in range(len(trials)):
        columns += [(p, i) for p in pset.per_trial]
    lower, upper, start = [], [], []
    for p, i in columns:
        lo, hi, x0 = p.lower, p.upper, p.nominal
        if p.name == "initial_fold" and i is not None:
            x0 = trials[i].initial_fold
            lo, hi = max(lo, x0 - np.radians(3.0)), min(hi, x0 + np.radians(3.0))
            x0 = float(np.clip(x0, lo + 1e-9, hi - 1e-9))
        lower.append(lo)
        upper.append(hi)
        start.append(x0)
    index = [contract.HINGE_STATES.index(s) for s in settings.states]
    windows, masks = [], []
    for t in trials:
        w = settings.window_s if settings.window_s is not None else t.deployment_time + settings.margin_s
        if horizon_s is not None:
            w = min(w, t.deployment_time + horizon_s)
        w = min(w, float(t.t[-1]))
        windows.append(w)
        inside = (t.t >= -settings.pre_release_s) & (t.t <= w)
        masks.append(inside[:, None] & np.isfinite(t.measured[:, index]))
    prior = np.array([np.nan if p.prior_sd is None else p.prior_sd for p, _ in columns])
    return Problem(trials, pset, settings, columns, np.array(lower), np.array(upper),
                   np.array(start), prior, windows, masks, index)


def trial_residuals(problem: Problem, i: int, sim: SimulatedTrial) -> np.ndarray:
    """Normalised residuals of trial ``i`` (predicted - measured over sigma), flat."""
    t = problem.trials[i]
    idx = problem.state_index
    diff = (sim.states[:, idx] - t.measured[:, idx]) / t.sigma[idx]
    r = diff[problem.masks[i]]
    return np.where(np.isfinite(r), r, problem.settings.divergence_penalty)


def broyden_update(problem: Problem, J: np.ndarray, dz: np.ndarray, dr: np.ndarray,
                   sims: Sequence[SimulatedTrial]) -> np.ndarray:
    """The Jacobian after the step ``dz`` (unit box) that changed the residuals by ``dr``:
    Broyden's rank-one secant update ``J + (dr - J dz) dz^T / |dz|^2`` of each trial's block
    (its rows; the shared columns and its own), so a trial's rows never gain a column of
    another trial's unknowns. The prior rows are linear (left as they are) and the
    release-offset columns are analytic at the new point (``sims``, :func:`set_offset_columns`).
    """
    J = J.copy()
    offsets = problem.row_offsets()
    for i in range(len(problem.trials)):
        cols = [j for j, (_, owner) in enumerate(problem.columns) if owner is None or owner == i]
        rows = slice(offsets[i], offsets[i + 1])
        d = dz[cols]
        nn = float(d @ d)
        if nn > 0.0:
            block = J[rows][:, cols]
            J[rows, cols] = block + np.outer(dr[rows] - block @ d, d) / nn
    set_offset_columns(problem, J, sims)
    return J


def set_offset_columns(problem: Problem, J: np.ndarray, sims: Sequence[SimulatedTrial]
                       ) -> set[int]:
    """Write the analytic release-offset columns of ``J`` (unit box) from the trials simulated
    at its point; returns the columns written. The prediction at stamp t is the run's state at
    ``t - offset``, so d(residual)/d(offset) = ``-rate / sigma`` (0 where the run did not reach:
    those rows carry the constant divergence penalty). A trial simulated without rates (a
    rejected candidate, a stand-in) keeps its column as it was."""
    offsets = problem.row_offsets()
    done = set()
    for j, (p, i) in enumerate(problem.columns):
        if p.name != "release_offset" or i is None or sims[i].rates is None:
            continue
        t = problem.trials[i]
        idx = problem.state_index
        d = (-sims[i].rates[:, idx] / t.sigma[idx])[problem.masks[i]]
        J[offsets[i]:offsets[i + 1], j] = (np.where(np.isfinite(d), d, 0.0)
                                           * (problem.upper[j] - problem.lower[j]))
        done.add(j)
    return done


def _prior(problem: Problem, x: np.ndarray) -> np.ndarray:
    has = np.isfinite(problem.prior_sd)
    return (x[has] - problem.start[has]) / problem.prior_sd[has]


class Evaluator:
    """Simulates (trial, unknowns) pairs through ``map_fn`` and counts and logs rejections."""

    def __init__(self, problem: Problem, map_fn: MapFn) -> None:
        self.problem = problem
        self.map_fn = map_fn
        self.evaluations = 0
        self.rejected: list[str] = []

    def simulate(self, tasks: Sequence[tuple[int, np.ndarray]]) -> list[SimulatedTrial]:
        """Simulate each (trial index, unknowns SI) task."""
        return self.simulate_values([(i, self.problem.values(x, i)) for i, x in tasks])

    def simulate_values(self, tasks: Sequence[tuple[int, Mapping[str, float]]]
                        ) -> list[SimulatedTrial]:
        """Simulate each (trial index, catalogue values SI) task."""
        pb = self.problem
        jobs = [SimulationJob(pb.trials[i], values, pb.pset.law, pb.windows[i],
                              pb.settings.engine) for i, values in tasks]
        sims = self.map_fn(run_simulation_job, jobs)
        self.evaluations += len(tasks)
        for sim in sims:
            if sim.error:
                self.rejected.append(sim.error)
                LOG.warning("penalised candidate: %s", sim.error.splitlines()[0][:300])
        return sims

    def residuals(self, x: np.ndarray) -> tuple[np.ndarray, list[SimulatedTrial]]:
        """All residuals (trials in order, then priors) at unknowns ``x`` (SI)."""
        sims = self.simulate([(i, x) for i in range(len(self.problem.trials))])
        parts = [trial_residuals(self.problem, i, s) for i, s in enumerate(sims)]
        return np.concatenate([*parts, _prior(self.problem, x)]), sims

    def jacobian(self, z: np.ndarray, r0: np.ndarray,
                 sims0: Sequence[SimulatedTrial] | None = None) -> np.ndarray:
        """Forward-difference Jacobian in the unit box (only the affected trials re-run).

        With ``sims0``, the trials simulated at ``z``, a trial's release-offset column is
        analytic instead: the offset shifts the prediction in time, so its derivative is
        ``-rates / sigma`` (:attr:`~.twin.SimulatedTrial.rates`), without a simulation.
        """
        pb = self.problem
        h = pb.settings.diff_step
        offsets = pb.row_offsets()
        tasks, where = [], []
        steps = np.empty(pb.n)
        J = np.zeros((r0.size, pb.n))
        analytic = set_offset_columns(pb, J, sims0) if sims0 is not None else set()
        for j, (_, owner) in enumerate(pb.columns):
            if j in analytic:
                continue
            zj = z.copy()
            steps[j] = h if z[j] + h <= 1.0 else -h
            zj[j] += steps[j]
            for i in (range(len(pb.trials)) if owner is None else [owner]):
                tasks.append((i, pb.to_x(zj)))
                where.append((j, i))
        sims = self.simulate(tasks)
        for (j, i), sim in zip(where, sims, strict=True):
            r = trial_residuals(pb, i, sim)
            J[offsets[i]:offsets[i + 1], j] = (r - r0[offsets[i]:offsets[i + 1]]) / steps[j]
        # Prior rows: analytic.
        row = offsets[-1]
        for j in np.nonzero(np.isfinite(pb.prior_sd))[0]:
            J[row, j] = (pb.upper[j] - pb.lower[j]) / pb.prior_sd[j]
            row += 1
        return J


@dataclass
class FitResult:
    """The outcome of :func:`fit` (SI).

    Attributes:
        problem: the layout (trials, parameters, masks).
        x: estimated unknowns (SI), in ``problem.columns`` order.
        jacobian: Jacobian of the normalised residuals at ``x``, in the unit box.
        residuals: normalised residuals at ``x`` (trials then priors).
        sims: each trial simulated at ``x``.
        cost: final robust cost (0.5 sum rho(r^2)).
        evaluations: trial simulations run.
        rejected: messages of the penalised (diverged) candidates.
        starts: (start unknowns SI, final cost) of each local run.
        wall_s: wall time of the fit (s).
    """

    problem: Problem
    x: np.ndarray
    jacobian: np.ndarray
    residuals: np.ndarray
    sims: list[SimulatedTrial]
    cost: float
    evaluations: int
    rejected: list[str]
    starts: list[tuple[np.ndarray, float]]
    wall_s: float

    def values(self, trial: int) -> dict[str, float]:
        """All catalogue values (SI) the fit gives trial ``trial``."""
        return self.problem.values(self.x, trial)

    def shared_values(self) -> dict[str, float]:
        """The catalogue values (SI) common to every trial (per-trial ones at their nominal)."""
        pb = self.problem
        own = {p.name: float(v) for (p, i), v in zip(pb.columns, self.x, strict=True) if i is None}
        return pb.pset.values(own)


def fixed_jacobian(result: FitResult, names: Sequence[str], map_fn: MapFn = serial_map
                   ) -> np.ndarray:
    """Jacobian of ``result``'s residuals with respect to parameters it held fixed (unit box).

    Column ``k`` is the forward difference of the normalised residuals (trials, then the prior
    rows, which do not depend on a fixed parameter) when fixed parameter ``names[k]`` moves by
    ``diff_step`` of its catalogue bound range, every trial re-simulated at the estimate. It is
    what :func:`origami_twin.calibration.uncertainty.propagate_fixed` needs to carry the
    uncertainty of values a previous fit handed over (``n_fixed x n_trials`` simulations).
    """
    pb = result.problem
    h = pb.settings.diff_step
    offsets = pb.row_offsets()
    tasks, where, steps = [], [], []
    for k, name in enumerate(names):
        if name not in pb.pset.fixed:
            raise ValueError(f"{name}: not a parameter the fit held fixed "
                             f"(fixed: {', '.join(sorted(pb.pset.fixed)) or 'none'})")
        p = CATALOGUE[name]
        span = p.upper - p.lower
        steps.append(h if pb.pset.fixed[name] + h * span <= p.upper else -h)
        for i in range(len(pb.trials)):
            values = result.values(i)
            values[name] += steps[k] * span
            tasks.append((i, values))
            where.append((k, i))
    # Through the fit's evaluator: a diverged candidate is logged as in the fit itself.
    sims = Evaluator(pb, map_fn).simulate_values(tasks)
    J = np.zeros((result.residuals.size, len(names)))
    for (k, i), sim in zip(where, sims, strict=True):
        r = trial_residuals(pb, i, sim)
        rows = slice(offsets[i], offsets[i + 1])
        J[rows, k] = (r - result.residuals[rows]) / steps[k]
    return J


def reduced_chi2(problem: Problem, residuals: np.ndarray) -> tuple[float, int]:
    """``(chi2, dof)``: the sum of the squared data residuals (the prior rows left out, each
    square capped at ``divergence_penalty``) over ``dof`` = data residuals less unknowns (at
    least 1). About 1 for a model that fits the normalised residuals to their noise."""
    n_data = int(problem.row_offsets()[-1])
    r = residuals[:n_data]
    dof = max(1, n_data - problem.n)
    return float(np.sum(np.minimum(r * r, problem.settings.divergence_penalty)) / dof), dof


def _screen_points(problem: Problem, settings: FitSettings) -> np.ndarray:
    """The a-priori start, then Latin-hypercube points of the unit box (per-trial at their start)."""
    rng = np.random.default_rng(settings.seed)
    z0 = problem.to_z(problem.start)
    n = max(0, settings.screen - 1)
    pts = [z0]
    if n:
        lhs = (rng.permuted(np.tile(np.arange(n), (problem.n, 1)), axis=1).T
               + rng.random((n, problem.n))) / n
        for row in lhs:
            z = z0.copy()
            shared = [j for j, (_, i) in enumerate(problem.columns) if i is None]
            z[shared] = 0.1 + 0.8 * row[shared]  # keep away from the box edges
            pts.append(z)
    return np.array(pts)


def _robust_cost(r: np.ndarray, settings: FitSettings) -> float:
    """``least_squares``' cost of residuals ``r``: 0.5 f^2 sum rho((r/f)^2) for its loss."""
    f2 = settings.f_scale**2
    u = r * r / f2
    rho = {"linear": lambda u: u, "soft_l1": lambda u: 2.0 * (np.sqrt(1.0 + u) - 1.0),
           "huber": lambda u: np.where(u <= 1.0, u, 2.0 * np.sqrt(u) - 1.0),
           "cauchy": np.log1p, "arctan": np.arctan}[settings.loss](u)
    return float(0.5 * f2 * np.sum(rho))


def _candidate_costs(ev: Evaluator, points: np.ndarray) -> list[float]:
    """The robust cost of every candidate (unit box), all trials simulated in one batch."""
    pb = ev.problem
    k = len(pb.trials)
    sims = ev.simulate([(i, pb.to_x(z)) for z in points for i in range(k)])
    return [_robust_cost(np.concatenate([*(trial_residuals(pb, i, sims[c * k + i])
                                           for i in range(k)), _prior(pb, pb.to_x(z))]),
                         pb.settings)
            for c, z in enumerate(points)]


@dataclass
class _LastJacobian:
    """A local run's last Jacobian, where it was taken, and what happened since."""

    J: np.ndarray | None = None
    z: np.ndarray | None = None
    r: np.ndarray | None = None
    evaluations: int = 0
    """Residual evaluations since (the local run's first counts as one)."""
    updates: int = 0
    """Consecutive Broyden updates that made it."""
    differences: int = 0
    """Forward-difference Jacobians of this local run."""


def _local_run(ev: Evaluator, z0: np.ndarray) -> tuple[Any, int]:
    """One ``least_squares`` run on ``ev``'s problem from ``z0`` (unit box): its result and
    the forward-difference Jacobians it took (the others: Broyden updates)."""
    problem, settings = ev.problem, ev.problem.settings
    cache: dict[bytes, tuple[np.ndarray, list[SimulatedTrial]]] = {}
    last = _LastJacobian()

    def fun(z: np.ndarray) -> np.ndarray:
        r, sims = ev.residuals(problem.to_x(z))
        cache[z.tobytes()] = (r, sims)
        last.evaluations += 1
        return r

    def jac(z: np.ndarray) -> np.ndarray:
        if z.tobytes() not in cache:
            fun(z)
        r, sims = cache[z.tobytes()]
        # least_squares evaluates the residuals at each trial step and the Jacobian at each
        # accepted one: more than one evaluation since the last Jacobian means a rejection.
        secant = (last.J is not None and last.evaluations == 1
                  and last.updates < settings.broyden_steps)
        if secant:
            J = broyden_update(problem, last.J, z - last.z, r - last.r, sims)
            last.updates += 1
        else:
            J = ev.jacobian(z, r, sims)
            last.updates = 0
            last.differences += 1
        last.J, last.z, last.r, last.evaluations = J, z.copy(), r, 0
        return J

    res = least_squares(fun, z0, jac=jac, bounds=(0.0, 1.0), loss=settings.loss,
                        f_scale=settings.f_scale, max_nfev=settings.max_nfev,
                        ftol=settings.ftol, x_scale="jac", method="trf")
    return res, last.differences


def fit(
    trials: Sequence[CalibrationTrial],
    pset: ParameterSet,
    settings: FitSettings | None = None,
    map_fn: MapFn = serial_map,
    progress: Callable[[str], None] | None = None,
    start: Mapping[str, float] | None = None,
) -> FitResult:
    """Estimate ``pset`` from ``trials`` jointly (see the module docstring).

    Args:
        trials: the trials (:func:`origami_twin.calibration.trials.load_trial`).
        pset: what to estimate and what to hold fixed.
        settings: :class:`FitSettings` (defaults if None).
        map_fn: ``map``-like callable running independent simulations (serial by default).
        progress: called with one line per stage (console progress), optional.
        start: start values (SI) by unknown label (:meth:`Problem.label`), e.g. a previous
            fit's estimate; the screening's first candidate (priors stay where they are).
    """
    settings = settings or FitSettings()
    say = progress or (lambda line: LOG.info("%s", line))
    t_wall = time.perf_counter()
    problem = make_problem(trials, pset, settings)
    ev = Evaluator(problem, map_fn)
    # Screening: one simulation per trial per candidate, through map_fn at once.
    points = _screen_points(problem, settings)
    for j in range(problem.n):
        if start and problem.label(j) in start:
            span = problem.upper[j] - problem.lower[j]
            points[0, j] = float(np.clip((start[problem.label(j)] - problem.lower[j]) / span,
                                         0.0, 1.0))
    costs = _candidate_costs(ev, points)
    order = np.argsort(costs)[: max(1, settings.starts)]
    say(f"screened {len(points)} candidates x {len(problem.trials)} trials: "
        f"best cost {costs[order[0]]:.4g}")
    # Horizon continuation: the shorter windows first (the same unknowns, fewer residuals).
    stages = []
    for h in settings.horizons_s:
        short = make_problem(trials, pset, settings, horizon_s=h)
        if short.windows != problem.windows:
            stages.append((h, Evaluator(short, map_fn)))
    evaluators = [*(e for _, e in stages), ev]  # each simulation of the fit counts in one
    best: Any = None
    runs: list[tuple[np.ndarray, float]] = []
    for run, c in enumerate(order):
        t_run = time.perf_counter()
        sims_before = sum(e.evaluations for e in evaluators)
        z, done = points[c], ""
        for k, (h, stage) in enumerate(stages):
            res, _ = _local_run(stage, z)
            z = res.x
            done += (f"through {h:g} s past the deployment" if k == 0 else f", {h:g} s")
            done += f" cost {res.cost:.4g} ({res.nfev} evaluations)"
        res, differences = _local_run(ev, z)
        runs.append((problem.to_x(points[c]), float(res.cost)))
        sims = sum(e.evaluations for e in evaluators) - sims_before
        say(f"local run {run + 1}/{len(order)}: {done + ', full window: ' if done else ''}cost "
            f"{res.cost:.4g} after {res.nfev} evaluations ({res.message}), {res.njev} Jacobians "
            f"({differences} by forward difference), {sims} simulations in "
            f"{time.perf_counter() - t_run:.1f} s")
        if best is None or res.cost < best.cost:
            best = res
        chi2, dof = reduced_chi2(problem, best.fun)
        if (run + 1 < len(order) and settings.good_fit_chi2 is not None
                and chi2 <= settings.good_fit_chi2):
            say(f"reduced chi-square {chi2:.3g} <= {settings.good_fit_chi2:g} ({dof} degrees of "
                f"freedom): fitted to the noise, {len(order) - run - 1} more start(s) skipped")
            break
    x = problem.to_x(best.x)
    r, sims_best = ev.residuals(x)
    J = ev.jacobian(best.x, r, sims_best)
    return FitResult(problem, x, J, r, sims_best, float(best.cost),
                     sum(e.evaluations for e in evaluators),
                     [m for e in evaluators for m in e.rejected], runs, time.perf_counter() - t_wall)
