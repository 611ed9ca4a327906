"""The run API of the multibody deployment model (ROS-free).

Typical use::

    from origami_sim.simulate import SimOptions, simulate
    traj = simulate("cup_down", hinge_set="physical", options=SimOptions(duration=2.0))
    traj.deployment_time            # s, first time |theta1| of fold 4-3 <= deploy_threshold
    traj.hinge_states()["fold_4_3/theta1"]   # rad, sampled at 100 Hz
    traj.to_npz("run.npz"); traj.to_csv("run.csv")

Streaming (what a ROS node drives in real time)::

    sim = Simulation.from_preset("cup_down", hinge_set="physical")
    # or Simulation.from_hinge_states(measured_states_at_release, variant="4dof", ...)
    sim.advance_to(0.5)             # integrates, returns the new 100 Hz samples (Trajectory)
    sim.current()                   # the latest sample as a one-row Trajectory

Pieces:

- :class:`SimOptions`: constraint method (``"projection"``: drift-free, the default;
  ``"baumgarte"`` with gains ``baumgarte_alpha``, ``baumgarte_beta`` in 1/s, the paper's),
  integrator (``"rk4"`` with ``step`` s; ``"adaptive"`` Dormand-Prince 5(4) with ``rtol``,
  ``atol``), gravity (m/s², world vector) and gravity-offload lines (``offload_line_length`` m,
  counterweighted constant tension = panel weight, anchors above the initial CoMs), duration (s),
  ``stop_at_deployment``, ``deploy_threshold`` (rad), output rate (Hz), ``backend``
  (``"compiled"`` numba, or ``"interpreted"``: the same kernels on numpy, for reference timing)
  and ``energy_guard``: the largest tolerated violation of the work-energy balance
  ``KE + V_field - W_hinge = const`` (which holds for every hinge law, damped or not), relative
  to the energy scale of the run; beyond it the run is declared numerically unstable.
- :class:`Simulation`: the stepping interface; :func:`simulate`: a whole run.
- :class:`Trajectory`: samples + metadata, with CSV/NPZ writers.
- :class:`DivergenceError`: raised (never NaN) with the time and the state.

Model conventions (frames, hinge states, signs) are in :mod:`origami_sim.model.prototype` and
``model/prototype.yaml``; the engine is :mod:`origami_sim.dynamics`.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from origami_msgs_py.provenance import Provenance

from origami_sim.dynamics import integrators
from origami_sim.dynamics.backend import interpreted
from origami_sim.dynamics.kinematics import forward_kinematics
from origami_sim.dynamics.outputs import Samples, sample_outputs
from origami_sim.dynamics.spatial import rot_to_mrp, rot_to_quat
from origami_sim.dynamics.system import System
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.energy_budget import energy_budget
from origami_sim.hinges.registry import default_hinge_set, hinge_sets, load_hinge_model
from origami_sim.model.assembly import (
    InitialState,
    assemble,
    coordinate_index,
    joint_names,
    preset_request,
)
from origami_sim.model.hinge_states import CONTRACT_COMPONENTS
from origami_sim.model.prototype import BODIES, HINGES, PrototypeModel, load_model

STANDARD_GRAVITY = 9.80665
"""m/s²."""
INTEGRABLE_RATIO = 1e3
"""Fold 4-3's law may release at most this many times the tapes' capacity (energy budget,
:mod:`origami_sim.hinges.energy_budget`) from the start to its resting point. Between the
plausible laws (ratio <= 1.5) and the published rad readings (5-7), which run, and the deg
readings (6e10: moments of 1e11 N·m, rates past any finite step) lie ten decades; past this
bound the run is refused before its first step unless told to try."""
MAX_REFINEMENTS = 4
"""Times a run whose work-energy balance breaks is integrated again finer (see
:meth:`Simulation.advance_to`): RK4's step down to 1/16, the adaptive tolerances to 1e-4 x."""


class HingeSetMismatchError(ValueError):
    """A registered hinge set was asked for on a variant it is not meant for."""


class ImplausibleHingeLawError(ValueError):
    """Fold 4-3's law releases far more energy than any step could integrate (see
    :data:`INTEGRABLE_RATIO`)."""


class DivergenceError(RuntimeError):
    """The integration left the finite/physical range; the message names the time and state."""

    def __init__(self, message: str, t: float, state: dict[str, float]) -> None:
        super().__init__(message)
        self.t = t
        self.state = state


@dataclass
class SimOptions:
    """Options of one run (SI units; see the module docstring)."""

    constraint: str = "projection"
    baumgarte_alpha: float = 20.0
    baumgarte_beta: float = 20.0
    integrator: str = "rk4"
    step: float = 1e-4
    rtol: float = 1e-8
    atol: float = 1e-10
    gravity: Sequence[float] | None = None
    offload_line_length: float | None = None
    duration: float = 2.0
    stop_at_deployment: bool = False
    deploy_threshold: float = float(np.radians(1.0))
    output_rate: float = 100.0
    projection_tol: float = 1e-12
    project_outputs: bool = True
    """Project the adaptive integrator's interpolated outputs onto the closure too (within
    1e-12 instead of 3e-10 m; see :class:`~origami_sim.dynamics.integrators.LoopOptions`)."""
    backend: str = "compiled"
    energy_guard: float = 0.01
    allow_hinge_set_mismatch: bool = False
    """Run a registered hinge set on a variant it is not meant for (else HingeSetMismatchError)."""
    allow_implausible_law: bool = False
    """Try a fold 4-3 law past the energy budget's integrable bound (else
    ImplausibleHingeLawError before the first step)."""

    def validate(self) -> None:
        """Raise ValueError naming the first bad option."""
        if self.constraint not in ("projection", "baumgarte"):
            raise ValueError(
                f"constraint must be 'projection' or 'baumgarte', got {self.constraint!r}"
            )
        if self.integrator not in ("rk4", "adaptive"):
            raise ValueError(f"integrator must be 'rk4' or 'adaptive', got {self.integrator!r}")
        if self.backend not in ("compiled", "interpreted"):
            raise ValueError(f"backend must be 'compiled' or 'interpreted', got {self.backend!r}")
        for name in ("step", "rtol", "atol", "output_rate", "projection_tol", "energy_guard"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.duration < 0 or self.baumgarte_alpha < 0 or self.baumgarte_beta < 0:
            raise ValueError("duration and Baumgarte gains must be >= 0")
        if self.step > 1.0 / self.output_rate:
            raise ValueError(
                f"step {self.step} s exceeds the output interval {1 / self.output_rate} s"
            )
        if self.offload_line_length is not None and (
            self.gravity is None or self.offload_line_length <= 0
        ):
            raise ValueError("offload lines need gravity and a positive line length (m)")


@dataclass
class Trajectory:
    """Samples of a run on the output grid, and what produced them.

    ``samples`` holds the arrays of :class:`origami_sim.dynamics.outputs.Samples` (SI; body
    order ``BODIES`` = P4, P1, P2, P3; hinge order ``HINGES`` = fold_1_4, fold_2_1, fold_4_3,
    fold_3_2). ``states`` are the raw integrator states [q, v, W].
    """

    t: np.ndarray
    samples: Samples
    states: np.ndarray
    variant: str
    joint_names: list[str]
    deployment_time: float | None = None
    notes: list[str] = field(default_factory=list)
    meta: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def tail(self, k: int) -> Trajectory:
        """The samples from the ``k``-th on (views, no copy)."""
        if k == 0:
            return self
        return replace(self, t=self.t[k:], samples=Samples(*(a[k:] for a in self.samples)),
                       states=self.states[k:])

    def hinge_states(self) -> dict[str, np.ndarray]:
        """Contract hinge states (``origami_msgs_py.contract.HINGE_STATES`` names; rad or m)."""
        return {
            n: self.samples.hinge_q[:, HINGES.index(f), k]
            for n, (f, k) in CONTRACT_COMPONENTS.items()
        }

    def hinge_rates(self) -> dict[str, np.ndarray]:
        """Contract hinge-state rates (rad/s or m/s)."""
        return {
            n: self.samples.hinge_qd[:, HINGES.index(f), k]
            for n, (f, k) in CONTRACT_COMPONENTS.items()
        }

    def hinge_loads(self) -> dict[str, np.ndarray]:
        """Hinge loads conjugate to the contract states (N·m or N)."""
        return {
            n: self.samples.hinge_load[:, HINGES.index(f), k]
            for n, (f, k) in CONTRACT_COMPONENTS.items()
        }

    def panel_pose(self, panel: str) -> tuple[np.ndarray, np.ndarray]:
        """``(position [N, 3] m, quaternion [N, 4] x y z w)`` of a panel's body frame in world."""
        i = BODIES.index(panel)
        quat = np.array([rot_to_quat(R) for R in self.samples.rotation[:, i]])
        return self.samples.position[:, i], quat

    @property
    def hinge_energy(self) -> np.ndarray:
        """Hinge strain energy (J): the laws' potential, or minus their work when one has none."""
        pot = self.samples.hinge_potential
        if np.all(np.isfinite(pot)):
            return pot
        return self.samples.hinge_work[0] - self.samples.hinge_work

    @property
    def total_energy(self) -> np.ndarray:
        """Kinetic + hinge strain + field (gravity, offload) energy (J)."""
        return self.samples.kinetic + self.hinge_energy + self.samples.field_potential

    def columns(self) -> dict[str, np.ndarray]:
        """Flat named columns (name carries the unit) for CSV output."""
        cols: dict[str, np.ndarray] = {"t_s": self.t}
        for name, arr in self.hinge_states().items():
            unit = "m" if "delta" in name else "rad"
            cols[f"{name}_{unit}"] = arr
        for name, arr in self.hinge_rates().items():
            unit = "m_per_s" if "delta" in name else "rad_per_s"
            cols[f"{name}_rate_{unit}"] = arr
        for name, arr in self.hinge_loads().items():
            unit = "N" if "delta" in name else "N_m"
            cols[f"{name}_load_{unit}"] = arr
        for panel in BODIES:
            pos, quat = self.panel_pose(panel)
            for k, ax in enumerate("xyz"):
                cols[f"{panel}/position_{ax}_m"] = pos[:, k]
            for k, ax in enumerate("xyzw"):
                cols[f"{panel}/quaternion_{ax}"] = quat[:, k]
        s = self.samples
        for k in range(3):
            cols[f"root/mrp_{k + 1}"] = s.root_mrp[:, k]
            cols[f"root/omega_{'xyz'[k]}_rad_per_s"] = s.root_rate[:, k]
        cols["kinetic_energy_J"] = s.kinetic
        cols["hinge_energy_J"] = self.hinge_energy
        cols["hinge_work_J"] = s.hinge_work
        cols["field_potential_J"] = s.field_potential
        cols["total_energy_J"] = self.total_energy
        for k, ax in enumerate("xyz"):
            cols[f"angular_momentum_{ax}_N_m_s"] = s.momentum[:, k]
            cols[f"linear_momentum_{ax}_N_s"] = s.momentum[:, 3 + k]
        for k, comp in enumerate(("x_m", "y_m", "z_m", "rx_rad", "ry_rad", "rz_rad")):
            cols[f"closure_{comp}"] = s.closure_pos[:, k]
        for k, comp in enumerate(
            ("x_m_per_s", "y_m_per_s", "z_m_per_s", "rx_rad_per_s", "ry_rad_per_s", "rz_rad_per_s")
        ):
            cols[f"closure_rate_{comp}"] = s.closure_vel[:, k]
        cols["closure_gap_m"] = s.closure_gap
        cols["closure_gap_rate_m_per_s"] = s.closure_gap_rate
        return cols

    def to_csv(self, path: str | Path, provenance: Provenance | None = None) -> Path:
        """Write one row per sample, named columns with units in their names, after
        ``# provenance/<field>: value`` comment lines (default: this process's)."""
        path = Path(path)
        cols = self.columns()
        with path.open("w", newline="") as fh:
            fh.write((provenance or Provenance.of_process()).csv_header())
            w = csv.writer(fh)
            w.writerow(cols)
            w.writerows(np.column_stack(list(cols.values())).tolist())
        return path

    def to_npz(self, path: str | Path, provenance: Provenance | None = None) -> Path:
        """Write every sample array (SI) plus metadata (JSON-like strings) and the provenance
        (a JSON string; default: this process's) to a compressed NPZ."""
        path = Path(path)
        meta = {
            **self.meta,
            "variant": self.variant,
            "joint_names": self.joint_names,
            "deployment_time_s": self.deployment_time,
            "notes": self.notes,
            "body_order": list(BODIES),
            "hinge_order": list(HINGES),
        }
        np.savez_compressed(
            path,
            t=self.t,
            states=self.states,
            meta=np.array(repr(meta)),
            provenance=np.array((provenance or Provenance.of_process()).as_json()),
            **self.samples._asdict(),
        )
        return path

    def closure_summary(self) -> dict[str, float]:
        """Peak closure gap (m), its rate (m/s) and the peak rotation misalignment (rad)."""
        s = self.samples
        return {
            "max_gap_m": float(np.max(s.closure_gap)),
            "max_gap_rate_m_per_s": float(np.max(s.closure_gap_rate)),
            "max_rotation_rad": float(np.max(np.linalg.norm(s.closure_pos[:, 3:], axis=1))),
        }


def _fold_laws(
    hinge_set: str | HingeModel | None, kapton: Mapping[str, HingeModel] | None
) -> dict[str, HingeModel]:
    laws = dict(kapton or {})
    if "fold_4_3" in laws:
        raise ValueError("give fold 4-3's law as hinge_set, not among the Kapton fold laws")
    if hinge_set is not None:
        fold_4_3 = hinge_set if isinstance(hinge_set, HingeModel) else load_hinge_model(hinge_set)
        laws["fold_4_3"] = fold_4_3
        if kapton is None:  # a calibrated hinge set carries its Kapton folds' laws
            laws.update(fold_4_3.other_folds)
    return laws


def _check_hinge_set_variant(
    hinge_set: str | HingeModel | None, variant: str, options: SimOptions
) -> None:
    """Raise HingeSetMismatchError when a registered set is meant for another variant."""
    if not isinstance(hinge_set, str) or options.allow_hinge_set_mismatch:
        return
    info = hinge_sets().get(hinge_set)
    if info is not None and info.variant not in ("any", variant):
        raise HingeSetMismatchError(
            f"hinge set {hinge_set} is meant for the {info.variant} model, not {variant} "
            "(set SimOptions.allow_hinge_set_mismatch to run it anyway)"
        )


def _with_lab_loads(options: SimOptions, fold_4_3: HingeModel | None) -> SimOptions:
    """``options`` with the hinge set's lab loads (gravity along world -z, offload lines) when
    the caller set no gravity of its own; the caller's options are not modified."""
    lab = None if fold_4_3 is None else fold_4_3.lab_loads
    if lab is None or options.gravity is not None:
        return options
    return replace(options, gravity=(0.0, 0.0, -lab.gravity_m_per_s2),
                   offload_line_length=lab.offload_line_length_m)


class Simulation:
    """A running simulation: state, time and the samples produced so far.

    Build with :meth:`from_preset`, :meth:`from_hinge_states` or directly from an assembled
    :class:`origami_sim.model.assembly.InitialState`.
    """

    def __init__(
        self,
        model: PrototypeModel,
        initial: InitialState,
        hinge_laws: Mapping[str, HingeModel],
        options: SimOptions | None = None,
        notes: Sequence[str] = (),
    ) -> None:
        self.model = model
        self.options = options or SimOptions()
        self.options.validate()
        self.variant = initial.variant
        self.initial = initial
        self.hinge_laws = dict(hinge_laws)
        self.notes = [*notes, *initial.notes]
        self.system = self._build_system(initial.y0)
        self.event_index = coordinate_index(self.system, "fold_4_3/theta1")
        self.t = 0.0
        self.y = initial.y0.copy()
        self._check_law_integrable()
        self._h = self.options.step
        self._refinements = 0
        self._states = [self.y.copy()]
        self._times = [0.0]
        self.deployment_time: float | None = None
        self.stopped = False
        run = interpreted if self.options.backend == "interpreted" else (lambda f: f)
        self._integrate = run(integrators.integrate)
        self._check(integrators.STATUS_DONE, 0.0, self.y)
        first = self._trajectory(0).samples
        self._w0 = float(first.hinge_work[0])
        self._reference = float(first.kinetic[0] + first.field_potential[0] - first.hinge_work[0])
        self._scale = 1e-12

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_preset(
        cls,
        preset: str,
        hinge_set: str | HingeModel | None = None,
        variant: str | None = None,
        options: SimOptions | None = None,
        kapton_laws: Mapping[str, HingeModel] | None = None,
        model: PrototypeModel | None = None,
    ) -> Simulation:
        """Start from a preset of the model file (``idealised``, ``cup_up``, ``cup_down``).

        ``hinge_set``: fold 4-3's law, a registered set name or a :class:`HingeModel`
        (default: the registry default); ``variant`` overrides the preset's.
        """
        model = model or load_model()
        pv, req, notes = preset_request(model, preset)
        return cls.from_hinge_states(
            req, variant or pv, hinge_set, options, kapton_laws, model, notes=notes
        )

    @classmethod
    def from_hinge_states(
        cls,
        hinge_states: Mapping[str, float],
        variant: str = "4dof",
        hinge_set: str | HingeModel | None = None,
        options: SimOptions | None = None,
        kapton_laws: Mapping[str, HingeModel] | None = None,
        model: PrototypeModel | None = None,
        rates: Mapping[str, float] | None = None,
        root_pose: tuple[np.ndarray, np.ndarray] | None = None,
        notes: Sequence[str] = (),
    ) -> Simulation:
        """Start from hinge states by contract name (rad, m), e.g. the measured state at release.

        The state is assembled onto the closure constraint holding ``fold_4_3/theta1``
        (:func:`origami_sim.model.assembly.assemble`); names the variant freezes are ignored
        (with a note); ``fold_3_2/angle`` follows from the closure. ``rates`` (rad/s, m/s) are
        projected onto the velocity constraint. ``root_pose`` = P4's body-frame (axes, origin m)
        in world, default identity at the origin.
        """
        model = model or load_model()
        options = options or SimOptions()
        _check_hinge_set_variant(hinge_set, variant, options)
        laws = _fold_laws(hinge_set if hinge_set is not None else default_hinge_set(), kapton_laws)
        options = _with_lab_loads(options, laws.get("fold_4_3"))
        system = model.system(variant, laws)
        req = {k: float(v) for k, v in hinge_states.items() if k != "fold_3_2/angle"}
        init = assemble(model, system, variant, req, rates)
        if root_pose is not None:
            R, p = (np.asarray(a, float) for a in root_pose)
            init.y0[0:3] = rot_to_mrp(R)
            init.y0[3:6] = p
        return cls(model, init, laws, options, notes)

    def _build_system(self, y0: np.ndarray) -> System:
        opts = self.options
        g = None if opts.gravity is None else np.asarray(opts.gravity, float)
        system = self.model.system(self.variant, self.hinge_laws, gravity=g)
        if opts.offload_line_length is not None:
            assert g is not None
            R, p, _, _ = forward_kinematics(system, y0[: system.nv])
            com = np.array([p[i] + R[i] @ system.com[i] for i in range(system.n_bodies)])
            up = -g / np.linalg.norm(g)
            system = system._replace(
                offload_anchor=com + opts.offload_line_length * up,
                offload_tension=system.mass * np.linalg.norm(g),
            )
        return system

    def _check_law_integrable(self) -> None:
        """Raise ImplausibleHingeLawError when fold 4-3's law, from this start to its resting
        point, releases more than INTEGRABLE_RATIO times the tapes' capacity."""
        law = self.hinge_laws.get("fold_4_3")
        if law is None or self.options.allow_implausible_law:
            return
        theta1 = float(self.y[self.event_index])
        # 200 points give the ratio to a few per cent (about 1.5 ms): ample against a bound ten
        # decades wide, and cheap beside the run it guards
        budget = energy_budget(law, start_deg=float(np.degrees(abs(theta1))),
                               fold_sign=-1.0 if theta1 <= 0 else 1.0, samples=200)
        if budget.ratio > INTEGRABLE_RATIO:
            raise ImplausibleHingeLawError(
                f"hinge law {law.name} releases {budget.released_j:.3g} J from "
                f"{budget.start_deg:.1f} deg to rest ({budget.ratio:.3g} x the tapes' capacity, "
                f"moment at start {budget.moment_at_start_nm:.3g} N·m): past any step a run "
                "could take, so not integrated (to try anyway: SimOptions.allow_implausible_law, "
                "origami_batch --allow-implausible-law)"
            )

    # ------------------------------------------------------------------ stepping
    def _check(self, status: int, t: float, y: np.ndarray, reason: str = "") -> None:
        """Raise :class:`DivergenceError` with the last good state when ``status`` or ``y``
        says the run diverged at ``t`` (s)."""
        if status == integrators.STATUS_NONFINITE or not np.all(np.isfinite(y)):
            msg = "the state became non-finite or a rate exceeded the divergence limit"
        elif status == integrators.STATUS_STEP_UNDERFLOW:
            msg = "the adaptive step size underflowed (stiff or singular dynamics)"
        elif status == integrators.STATUS_PROJECTION_FAILED:
            msg = "the closure projection did not converge (singular loop configuration)"
        elif status == integrators.STATUS_ENERGY:
            msg = reason
        else:
            return
        names = joint_names(self.system)
        nv = self.system.nv
        state = {n: float(y[coordinate_index(self.system, n)]) for n in names}
        state.update({f"{n}_rate": float(y[nv + coordinate_index(self.system, n)]) for n in names})
        pretty = ", ".join(
            f"{k}={np.degrees(v) if 'delta' not in k else v * 1e3:.4g}{' deg' if 'delta' not in k else ' mm'}"
            + ("/s" if k.endswith("_rate") else "")
            for k, v in state.items()
        )
        raise DivergenceError(
            f"simulation diverged at t = {t:.6f} s: {msg}; last good state: {pretty}", t, state
        )

    def advance_to(self, t_target: float) -> Trajectory:
        """Integrate to the last output time <= ``t_target`` (s); return the new samples.

        Where the work-energy balance breaks (a law stiffer than the step resolves) the
        samples from that one on are integrated again from the last good one, finer: RK4's
        step halved, or the adaptive tolerances / 10, up to :data:`MAX_REFINEMENTS` times for
        the rest of the run, each time with a note; past that, :class:`DivergenceError`.
        After the deployment event with ``stop_at_deployment`` the simulation is
        :attr:`stopped` and further calls return no samples.
        """
        return self._advance(t_target, len(self._states))

    def _advance(self, t_target: float, since: int) -> Trajectory:
        """:meth:`advance_to`, returning the samples from state index ``since`` (no later
        than the first new state) on: each pass evaluates its outputs once, to judge the new
        samples and to return them (:meth:`run` takes them all, the initial state's too)."""
        while True:
            start = len(self._states)
            h_before, deployment_before = self._h, self.deployment_time
            self._integrate_to(t_target)
            out = self._trajectory(since)
            new = out.tail(start - since)
            broken = self._energy_break(new)
            if broken is None:
                return out
            k, t_bad, reason = broken
            if self._refinements == MAX_REFINEMENTS:
                self._check(integrators.STATUS_ENERGY, t_bad, new.states[k], reason)
            del self._states[start + k:], self._times[start + k:]  # k - 1 was good: go on there
            self.t, self.y = self._times[-1], self._states[-1].copy()
            self._h = h_before
            if self.deployment_time is not None and self.deployment_time > self.t:
                self.deployment_time = deployment_before  # found in the discarded stretch
            self.stopped = False  # a stop at the event ends the pass after its last sample
            self._refinements += 1
            step, rtol, atol = self._loop_tolerances()
            finer = (f"RK4 step {step:.3g} s" if self.options.integrator == "rk4"
                     else f"rtol {rtol:.3g}, atol {atol:.3g}")
            self.notes.append(f"at t = {t_bad:.4f} s {reason.split(':')[0]}: integrated again "
                              f"from t = {self.t:.4f} s with {finer}")

    def _loop_tolerances(self) -> tuple[float, float, float]:
        """RK4 step (s), rtol and atol after the refinements so far (see :meth:`advance_to`)."""
        opts = self.options
        r = self._refinements
        return opts.step / 2**r, opts.rtol / 10**r, opts.atol / 10**r

    def _integrate_to(self, t_target: float) -> None:
        """One compiled pass to the last output time <= ``t_target``, its samples appended."""
        opts = self.options
        dt = 1.0 / opts.output_rate
        n_out = int(np.floor((t_target - self.t) / dt + 1e-9))
        if n_out <= 0 or self.stopped:
            return
        method = integrators.RK4 if opts.integrator == "rk4" else integrators.DOPRI5
        baum = opts.constraint == "baumgarte"
        watch = self.event_index if self.deployment_time is None else -1
        step, rtol, atol = self._loop_tolerances()
        loop = integrators.LoopOptions(
            method=method,
            h=step if method == integrators.RK4 else self._h,
            rtol=rtol,
            atol=atol,
            alpha=opts.baumgarte_alpha if baum else 0.0,
            beta=opts.baumgarte_beta if baum else 0.0,
            projection=not baum,
            projection_tol=opts.projection_tol,
            event_index=watch,
            event_threshold=opts.deploy_threshold,
            stop_at_event=opts.stop_at_deployment,
            project_outputs=opts.project_outputs,
        )
        try:
            ys, n_done, status, t_end, t_event, y_end, h_next, _ = self._integrate(
                self.system, self.y, self.t, n_out, dt, loop
            )
        except ZeroDivisionError:  # a singular state, interpreted backend (compiled: inf/NaN)
            self._check(integrators.STATUS_NONFINITE, self.t, self.y)
            raise
        for k in range(1, n_done + 1):
            self._states.append(ys[k].copy())
            self._times.append(self.t + k * dt)
        self._h = h_next
        if np.isfinite(t_event) and self.deployment_time is None:
            self.deployment_time = float(t_event)
        self._check(status, t_end, y_end)
        if status == integrators.STATUS_EVENT:
            self.stopped = True
        self.t = self._times[-1]
        self.y = self._states[-1]

    def _energy_break(self, new: Trajectory) -> tuple[int, float, str] | None:
        """The first of the ``new`` samples where the work-energy balance breaks (its index in
        ``new``, time and the reason), or None; each sample is judged against the energy scale
        reached up to it, which is kept only for good samples."""
        if not len(new):
            return None
        s = new.samples
        balance = (s.kinetic + s.field_potential - s.hinge_work) - self._reference
        scale = np.maximum.accumulate(
            np.maximum(s.kinetic + np.abs(s.hinge_work - self._w0), self._scale)
        )
        bad = np.nonzero(np.abs(balance) > self.options.energy_guard * scale)[0]
        if not bad.size:
            self._scale = float(scale[-1])
            return None
        k = int(bad[0])
        if k:
            self._scale = float(scale[k - 1])
        return (k, float(new.t[k]),
                f"the work-energy balance broke by {balance[k]:.3g} J (scale {scale[k]:.3g} J): "
                "unstable integration, reduce the step or tighten the tolerance")

    def run(self) -> Trajectory:
        """Integrate to ``options.duration`` (or the deployment event) and return everything."""
        return self._advance(self.options.duration, 0)

    def current(self) -> Trajectory:
        """The latest sample as a one-row trajectory."""
        return self._trajectory(len(self._states) - 1)

    def trajectory(self) -> Trajectory:
        """All samples so far."""
        return self._trajectory(0)

    def _trajectory(self, first: int) -> Trajectory:
        states = np.array(self._states[first:]).reshape(-1, self.y.shape[0])
        samples = sample_outputs(self.system, states) if len(states) else None
        if samples is None:
            samples = sample_outputs(self.system, self.y[None, :])
            samples = Samples(*(a[:0] for a in samples))
        return Trajectory(
            t=np.array(self._times[first:]),
            samples=samples,
            states=states,
            variant=self.variant,
            joint_names=joint_names(self.system),
            deployment_time=self.deployment_time,
            notes=list(self.notes),
            meta={
                "model": str(self.model.source),
                "options": asdict(self.options),
                "hinge_laws": {k: repr(v) for k, v in self.hinge_laws.items()},
            },
        )


def simulate(
    initial: str | Mapping[str, float],
    hinge_set: str | HingeModel | None = None,
    variant: str | None = None,
    options: SimOptions | None = None,
    kapton_laws: Mapping[str, HingeModel] | None = None,
    model: PrototypeModel | None = None,
) -> Trajectory:
    """Run one simulation and return its trajectory.

    Args:
        initial: a preset name of the model file, or hinge states by contract name (rad, m).
        hinge_set: fold 4-3's law: a registered set name, a coefficient file or a HingeModel
            (default: the registry default, ``physical``).
        variant: "1dof" or "4dof" (default: the preset's; "4dof" for explicit states).
        options: :class:`SimOptions`.
        kapton_laws: optional laws on folds ``fold_1_4``, ``fold_2_1``, ``fold_3_2``.
        model: a loaded model (default: the shipped prototype).
    """
    if isinstance(initial, str):
        sim = Simulation.from_preset(initial, hinge_set, variant, options, kapton_laws, model)
    else:
        sim = Simulation.from_hinge_states(
            initial, variant or "4dof", hinge_set, options, kapton_laws, model
        )
    return sim.run()
