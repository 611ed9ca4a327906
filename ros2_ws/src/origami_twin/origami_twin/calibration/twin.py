"""The twin a parameter vector describes, and the ONE function that simulates a trial with it.

:func:`hinge_set_document` turns catalogue values (SI, :mod:`.parameters`) into the laws of a
hinge-set file (fold 4-3's ``laws``, the Kapton folds' ``other_folds``, the rig's
``lab_loads``), in the coefficient-file format of :mod:`origami_sim.hinges.loader`: the
calibrated file the fit writes and the model each residual evaluation simulates are the same
text, so the file reproduces the fitted trajectory by construction.

:func:`simulate_trial` runs one trial from its measured release (P4's measured pose, the fold 4-3
angle at release, rates zero) and returns the contract hinge states on the trial's measured
100 Hz stamps, shifted by the release-time offset. It is the only place the engine is called: a
faster entry point replaces its body, nothing else.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from origami_msgs_py import contract
from origami_sim.hinges.base import HingeModel, LabLoads
from origami_sim.hinges.loader import COEFFICIENT_DIR, HingeFileError, model_from_laws
from origami_sim.hinges.registry import load_hinge_model
from origami_sim.hinges.tape_spring import TapeGeometry
from origami_sim.model.prototype import BODIES, PrototypeModel, load_model
from origami_sim.simulate import DivergenceError, SimOptions, Simulation
from scipy.interpolate import CubicHermiteSpline

from origami_twin.calibration.parameters import SPLINE_KNOTS_DEG
from origami_twin.calibration.trials import CalibrationTrial, deployment_time

VARIANT = "4dof"
"""Multibody variant of the twin the calibration fits (fold 4-3 with its four states)."""
KAPTON_FOLDS = ("fold_1_4", "fold_2_1", "fold_3_2")


def _q(value: float, unit: str) -> str:
    return f"{float(value)!r} {unit}"


def fold_4_3_laws(values: Mapping[str, float], law: str) -> list[dict[str, Any]]:
    """Fold 4-3's laws (coefficient-file items) for catalogue ``values`` (SI)."""
    if law == "tape_spring":
        base = TapeGeometry()
        tape = replace(base, youngs_modulus=base.youngs_modulus * values["tape_modulus_scale"])
        ratio = values["tape_peak_to_steady"]
        primary: dict[str, Any] = {
            "law": "tape_spring", "sign_map": {"theta1": -1}, "n_tapes": 2,
            "youngs_modulus": _q(tape.youngs_modulus, "Pa"), "poisson_ratio": tape.poisson_ratio,
            "thickness": _q(tape.thickness, "m"), "radius": _q(tape.radius, "m"),
            "arc_length": _q(tape.arc_length, "m"), "length": _q(tape.length, "m"),
            "peak_moment_equal": _q(ratio * tape.steady_moment(equal_sense=True), "N*m"),
            "peak_moment_opposite": _q(ratio * tape.steady_moment(equal_sense=False), "N*m"),
            "linear_stiffness": _q(values["tape_prebuckling_scale"] * tape.linear_stiffness,
                                   "N*m/rad"),
        }
    else:
        moments = np.cumsum([values[f"spline_moment_{k}"] for k in range(len(SPLINE_KNOTS_DEG))])
        primary = {"law": "monotone_moment", "sign_map": {"theta1": -1},
                   "knots": [_q(np.radians(d), "rad") for d in SPLINE_KNOTS_DEG],
                   "moments": [_q(m, "N*m") for m in moments]}
    laws = [
        primary,
        {"law": "contact_stop", "component": "theta1", "sign_map": {"theta1": -1},
         "stop": _q(values["stop_angle"], "rad"),
         "stiffness": _q(values["stop_stiffness"], "N*m/rad"),
         "damping": _q(values["stop_damping"], "N*m*s/rad")},
        {"law": "spring_damper", "damping": {"theta1": _q(values["damping_4_3"], "N*m*s/rad")}},
    ]
    if values["preload_stiffness"] > 0:
        # theta1 is negative when folded: the preload engages for theta1 < -onset.
        laws.append({"law": "contact_stop", "component": "theta1", "sign_map": {"theta1": 1},
                     "stop": _q(-values["preload_onset"], "rad"),
                     "stiffness": _q(values["preload_stiffness"], "N*m/rad"),
                     "damping": "0 N*m*s/rad"})
    return laws


def hinge_set_document(
    values: Mapping[str, float], law: str, gravity_m_per_s2: float | None
) -> dict[str, Any]:
    """The hinge-set file body (``laws``, ``other_folds``, ``lab_loads``) for ``values`` (SI).

    ``gravity_m_per_s2``: the rig's gravity (None: free-floating twin, no offload lines).
    """
    kapton = [{"law": "spring_damper",
               "damping": {"theta1": _q(values["damping_kapton"], "N*m*s/rad")}}]
    doc: dict[str, Any] = {
        "laws": fold_4_3_laws(values, law),
        "other_folds": {fold: kapton for fold in KAPTON_FOLDS},
    }
    if gravity_m_per_s2 is not None:
        doc["lab_loads"] = {"gravity": _q(gravity_m_per_s2, "m/s^2"),
                            "offload_line_length": _q(values["offload_line_length"], "m")}
    return doc


def hinge_model(values: Mapping[str, float], law: str, gravity_m_per_s2: float | None) -> HingeModel:
    """The fold 4-3 hinge model (with its other folds and lab loads) for ``values`` (SI)."""
    doc = hinge_set_document(values, law, gravity_m_per_s2)
    model = model_from_laws(doc["laws"], COEFFICIENT_DIR, "calibration candidate", "calibrated")
    model.other_folds = {f: model_from_laws(items, COEFFICIENT_DIR, f"calibration candidate: {f}", f)
                         for f, items in doc["other_folds"].items()}
    if gravity_m_per_s2 is not None:
        model.lab_loads = LabLoads(gravity_m_per_s2, values["offload_line_length"])
    return model


@dataclass
class SimulatedTrial:
    """A trial simulated with one parameter vector, on the trial's measured stamps.

    Attributes:
        states: (n, 7) contract hinge states (rad, m) at ``trial.t``; NaN where the run did not
            reach (before the release, after a divergence).
        deployment_time: s after the detected release at which the fold 4-3 angle first comes
            within the deployment threshold, on the measured stamps (as for the measurement), or
            None.
        error: the divergence or law-building message, or None.
        panel_positions: (n, 4, 3) origins of the panels :data:`origami_msgs_py.contract.PANELS`
            in world (m) at ``trial.t``, NaN where the run did not reach (held still before the
            release); None when the candidate was rejected before it ran.
        rates: (n, 7) time derivatives of ``states`` (rad/s, m/s) at ``trial.t``: the engine's
            rates, 0 while held before the release, NaN where the run did not reach; None when
            the candidate was rejected before it ran (or a stand-in gives none). The
            residuals' derivative with respect to the release offset is ``-rates / sigma``.
    """

    states: np.ndarray
    deployment_time: float | None
    error: str | None = None
    panel_positions: np.ndarray | None = None
    rates: np.ndarray | None = None


@functools.cache
def shipped_model() -> PrototypeModel:
    """The shipped model file, parsed once per process: every residual evaluation of a fit
    simulates with it (parsing and validating it took 11 ms of a 110 ms simulation)."""
    return load_model()


@dataclass(frozen=True)
class EngineSettings:
    """Integration settings of the residual model (SI).

    Attributes:
        integrator: ``"adaptive"`` (Dormand-Prince 5(4) at ``rtol``) or ``"rk4"`` (fixed
            ``step``). Adaptive by default: on a shipped trial (cup_down_01, 0.77 s) it runs in
            133 ms at rtol 1e-8 against RK4 0.25 ms's 366 ms, and is the more accurate. Against
            adaptive rtol 1e-10, rtol 1e-8 is within 2e-4 deg of fold 4-3's theta1 everywhere;
            RK4 0.25 ms is 1.8 deg off during the bounce on the deployed stop (0.125 ms: 0.08).
        rtol: relative tolerance of the adaptive integrator (its atol is the simulator's).
            1e-10, not the 1e-8 that is already within 2e-4 deg of it, because a fit
            differentiates the residuals: at 1e-8 the step-size controller's accept/reject
            decisions make them rough on the scale of a forward difference (1e-5 of a bound
            range, :class:`~.fit.FitSettings`), the Jacobian columns of a shipped trial's
            per-trial unknowns changed by 10-790 % between steps 1e-5 and 1e-6, and a
            five-trial fit took 196 evaluations (8,990 simulations) to its optimum. At 1e-10
            they agree within 3 %, and the same fit takes 62 evaluations (2,570 simulations)
            for 24 % more time per simulation (the stiff deployed stop, where the step is at
            the stability limit whatever the tolerance, dominates the cost).
        step: fixed RK4 step (s), with ``integrator="rk4"``; 0.5 ms breaks the engine's
            work-energy guard at a stiff (5000 N·m/rad) deployed stop, 0.25 ms keeps it.
        output_rate: output grid of the engine (Hz); the states are interpolated from it onto
            the measured stamps by cubic Hermite with the engine's rates (finer than the 100 Hz
            capture so the release offset acts continuously; at 500 Hz within one noise sigma
            of an 8x finer grid through the bounce on the stop, where linear was 14 sigmas off).
        project_outputs: project the interpolated output states onto the closure as well
            (:class:`~origami_sim.simulate.SimOptions`). Off: the interpolant's 1e-11 m off the
            closure (at rtol 1e-10) is below 1e-6 of a noise sigma, and at 500 Hz there are
            more outputs than steps, each projection costing about a derivative (a shipped
            trial's run: 24 ms with them, 19 without).
    """

    integrator: str = "adaptive"
    rtol: float = 1e-10
    step: float = 2.5e-4
    output_rate: float = 500.0
    project_outputs: bool = False


def simulate_trial(
    trial: CalibrationTrial,
    values: Mapping[str, float],
    law: str,
    window_s: float,
    *,
    settings: EngineSettings = EngineSettings(),
    model: PrototypeModel | None = None,
    hinge_set: str | Path | HingeModel | None = None,
) -> SimulatedTrial:
    """Simulate ``trial`` with catalogue ``values`` (SI) over ``window_s`` after the release.

    The run starts from the measured release with fold 4-3 at ``values["initial_fold"]`` (rad;
    the other states follow from the closure), P4's measured pose, rates zero, at the
    instant ``trial.release_s + values["release_offset"]``. The hinge laws and lab loads are
    those of ``values`` (with the trial's rig gravity), or those of ``hinge_set`` (a set name, a
    hinge-set file such as a calibrated one, or a model) when given. Never raises for a bad
    candidate: a divergence or an unbuildable law is returned in :attr:`SimulatedTrial.error`.
    """
    n = trial.t.size
    offset = values["release_offset"]
    states = np.full((n, len(contract.HINGE_STATES)), np.nan)
    gravity = trial.gravity_m_per_s2
    options = SimOptions(integrator=settings.integrator, step=settings.step, rtol=settings.rtol,
                         output_rate=settings.output_rate, project_outputs=settings.project_outputs,
                         duration=max(0.0, window_s - offset) + 2.0 / settings.output_rate)
    error = None
    try:
        if hinge_set is None:
            fold = hinge_model(values, law, gravity)
        else:
            fold = hinge_set if isinstance(hinge_set, HingeModel) else load_hinge_model(hinge_set)
        # As the truth of a clamped start: the fold angle; the closure gives the other states.
        start = {"fold_4_3/theta1": -values["initial_fold"]}
        sim = Simulation.from_hinge_states(start, variant=VARIANT, hinge_set=fold,
                                           options=options, model=model or shipped_model(),
                                           root_pose=trial.root_pose)
    except (HingeFileError, ValueError, DivergenceError) as exc:
        return SimulatedTrial(states, None, f"{trial.name}: candidate rejected: {exc}")
    try:
        traj = sim.run()
    except DivergenceError as exc:
        error = f"{trial.name}: {exc}"
        traj = sim.trajectory()  # what was integrated before the divergence
    hs = traj.hinge_states()
    rates = traj.hinge_rates()
    t_sim = traj.t + offset  # since the detected release
    inside = (trial.t >= t_sim[0]) & (trial.t <= t_sim[-1])
    state_rates = np.full_like(states, np.nan)
    values = np.column_stack([hs[name] for name in contract.HINGE_STATES])
    slopes = np.column_stack([rates[name] for name in contract.HINGE_STATES])
    # Cubic Hermite with the engine's rates (one spline of all the states): straight lines
    # between 2 ms outputs cut the corner of the bounce on the deployed stop (at the campaign's
    # truth, linear at 500 Hz costs 1621 against 1408 at 2000 Hz), a systematic residual the
    # fit trades against.
    if t_sim.size > 1:
        spline = CubicHermiteSpline(t_sim, values, slopes)
        states[inside] = spline(trial.t[inside])
        state_rates[inside] = spline(trial.t[inside], 1)
    else:
        states[inside] = values[0]
        state_rates[inside] = slopes[0]
    # Clamped still before the true release.
    before = trial.t < t_sim[0]
    states[before] = values[0]
    state_rates[before] = 0.0
    positions = np.full((n, len(contract.PANELS), 3), np.nan)
    for k, panel in enumerate(contract.PANELS):
        p = traj.samples.position[:, BODIES.index(panel)]  # (the rotations are not needed)
        for axis in range(3):
            positions[inside, k, axis] = np.interp(trial.t[inside], t_sim, p[:, axis])
        positions[before, k] = p[0]
    deployment = deployment_time(trial.t, states[:, 0], trial.deploy_threshold_rad)
    return SimulatedTrial(states, deployment, error, positions, state_rates)


APRIORI_HINGE_SET = "physical"
"""The a-priori twin the calibration is compared with: the registry default, free-floating."""


def apriori_trial(trial: CalibrationTrial, window_s: float,
                  settings: EngineSettings = EngineSettings()) -> SimulatedTrial:
    """``trial`` predicted by the a-priori twin from its measured release (no offset)."""
    values = {"initial_fold": trial.initial_fold, "release_offset": 0.0}
    return simulate_trial(trial, values, "tape_spring", window_s, settings=settings,
                          hinge_set=APRIORI_HINGE_SET)
