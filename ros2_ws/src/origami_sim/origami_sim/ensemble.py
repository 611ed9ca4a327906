"""Many independent runs of one model in one compiled call: calibration, sweeps, Monte Carlo.

ROS-free. The runs share the model, variant and :class:`~origami_sim.simulate.SimOptions`
of a template :class:`~origami_sim.simulate.Simulation`, and differ in fold 4-3's hinge-law
parameters and/or their initial states. The whole batch runs in
:func:`origami_sim.dynamics.ensemble_kernels.run_ensemble_kernel` (one workspace, no Python
between runs). Typical use::

    from origami_sim.ensemble import Ensemble
    from origami_sim.simulate import SimOptions
    ens = Ensemble.from_preset("cup_down", hinge_set="physical",
                               options=SimOptions(duration=1.5, step=5e-3))
    laws = [my_law(k) for k in stiffnesses]          # HingeModels of the same law kinds
    res = ens.run(hinge_models=laws)
    res.metrics["deployment_time_s"]                  # [n_runs] s, NaN where not deployed
    res.ok                                            # [n_runs] bool: ran the whole span
    res.reasons[i]                                    # "" or why run i stopped

Per-run metrics (:data:`~origami_sim.dynamics.ensemble_kernels.METRICS`, SI):
``deployment_time_s`` (first time fold 4-3 |theta1| <= ``deploy_threshold``, NaN if never),
``t_end_s`` (time reached), ``overshoot_rad`` (largest swing of theta1 past flat after the
deployment), ``peak_rate_rad_per_s`` (max |theta1_dot|), ``peak_kinetic_J``, ``final_kinetic_J``,
``energy_balance_error_J`` (max |KE + V_field - W_hinge - initial|, the same balance the
simulator guards), ``max_closure_gap_m`` and ``n_steps``. With ``keep_trajectories`` the
100 Hz states are kept and :meth:`EnsembleResult.hinge_states` gives the contract hinge states
of any run.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass

import numpy as np

from origami_sim.dynamics import integrators
from origami_sim.dynamics.ensemble_kernels import METRICS, run_ensemble_kernel
from origami_sim.dynamics.outputs import sample_outputs
from origami_sim.dynamics.system import System
from origami_sim.hinges.base import HingeModel
from origami_sim.model.assembly import joint_names
from origami_sim.model.prototype import HINGES, PrototypeModel
from origami_sim.simulate import SimOptions, Simulation, Trajectory


@dataclass
class EnsembleResult:
    """Outcome of :meth:`Ensemble.run` (arrays over runs, SI)."""

    t: np.ndarray
    """Output grid (s), ``n_out + 1`` samples from 0."""
    metrics: dict[str, np.ndarray]
    """Per-run metrics by name (:data:`METRICS`)."""
    status: np.ndarray
    """Per-run loop status (``origami_sim.dynamics.integrators.STATUS_*``)."""
    reasons: list[str]
    """Per run: "" when it ran its span (or stopped at deployment as asked), else why not."""
    states: np.ndarray | None
    """``[n_runs, n_out + 1, ny]`` integrator states on the grid (NaN after a failure), or None."""
    law_params: np.ndarray
    """``[n_runs, len(system.law_params)]`` each run's packed hinge-law parameters (SI)."""
    template: Simulation
    """The template simulation (system, variant, joint names, options)."""

    @property
    def ok(self) -> np.ndarray:
        """Per run: True when it ended as asked (done, or the deployment event with stop)."""
        return np.array([not r for r in self.reasons])

    def __len__(self) -> int:
        return int(self.status.shape[0])

    def trajectory(self, run: int) -> Trajectory:
        """Run ``run`` as a :class:`Trajectory` (needs ``keep_trajectories``); its samples'
        hinge energy and loads come from that run's own law parameters."""
        if self.states is None:
            raise ValueError("run the ensemble with keep_trajectories=True to get trajectories")
        states = self.states[run]
        good = np.all(np.isfinite(states), axis=1)
        sim = self.template
        system = sim.system._replace(law_params=self.law_params[run])
        dep = float(self.metrics["deployment_time_s"][run])
        return Trajectory(
            t=self.t[good],
            samples=sample_outputs(system, states[good]),
            states=states[good],
            variant=sim.variant,
            joint_names=joint_names(sim.system),
            deployment_time=None if np.isnan(dep) else dep,
            notes=[*sim.notes, f"ensemble run {run} of {len(self)}"],
            meta={"model": str(sim.model.source), "options": asdict(sim.options)},
        )

    def hinge_states(self, run: int) -> dict[str, np.ndarray]:
        """Contract hinge states (rad, m) of run ``run`` on the 100 Hz grid."""
        return self.trajectory(run).hinge_states()

    def rows(self) -> list[dict[str, float | str]]:
        """One dict per run: every metric, ``status`` (name) and ``reason``."""
        return [
            {
                **{k: float(v[i]) for k, v in self.metrics.items()},
                "status": integrators.STATUS_NAMES[int(self.status[i])],
                "reason": self.reasons[i],
            }
            for i in range(len(self))
        ]


class Ensemble:
    """Independent runs of one template simulation; see the module docstring."""

    def __init__(self, template: Simulation) -> None:
        if template.options.backend != "compiled":
            raise ValueError("the ensemble runs compiled only (backend='compiled')")
        self.template = template
        self.system: System = template.system
        self._fold = HINGES.index("fold_4_3")

    @classmethod
    def from_preset(
        cls,
        preset: str,
        hinge_set: str | HingeModel | None = None,
        variant: str | None = None,
        options: SimOptions | None = None,
        kapton_laws: Mapping[str, HingeModel] | None = None,
        model: PrototypeModel | None = None,
    ) -> Ensemble:
        """Template from a preset (arguments as :meth:`Simulation.from_preset`)."""
        return cls(Simulation.from_preset(preset, hinge_set, variant, options, kapton_laws, model))

    def law_params_of(self, hinge_model: HingeModel) -> np.ndarray:
        """The packed ``law_params`` of the whole system with fold 4-3's law replaced.

        Raises ValueError when ``hinge_model`` is not made of the same law kinds (in the same
        order and sizes) as the template's fold 4-3 law: only parameters may differ.
        """
        sys = self.system
        k0, k1 = sys.hinge_kinds[self._fold]
        o0, o1 = sys.hinge_offsets[self._fold]
        p0, p1 = sys.hinge_params[self._fold]
        kinds, offsets, params = hinge_model.pack()
        if not (np.array_equal(kinds, sys.law_kinds[k0:k1])
                and np.array_equal(offsets, sys.law_offsets[o0:o1])):
            raise ValueError(
                f"hinge model {hinge_model!r} has other law kinds than the template's fold 4-3 "
                "law: an ensemble varies parameters only (build another Ensemble for other laws)"
            )
        out = sys.law_params.copy()
        out[p0:p1] = params
        return out

    def run(
        self,
        hinge_models: Sequence[HingeModel] | None = None,
        law_params: np.ndarray | None = None,
        initial_states: Sequence[Mapping[str, float]] | np.ndarray | None = None,
        n_runs: int | None = None,
        keep_trajectories: bool = False,
    ) -> EnsembleResult:
        """Run the ensemble.

        Args:
            hinge_models: one fold 4-3 law per run (same kinds as the template's, see
                :meth:`law_params_of`).
            law_params: alternatively ``[n_runs, len(system.law_params)]`` packed parameters of
                every hinge (SI, :meth:`HingeModel.pack` layout).
            initial_states: per run either contract hinge states (rad, m; assembled onto the
                closure like :meth:`Simulation.from_hinge_states`, Python cost ~ms per run) or
                integrator states ``[n_runs, ny]``; default: the template's initial state.
            n_runs: number of runs when neither of the above gives it (repeats of the template).
            keep_trajectories: keep the 100 Hz states of every run (``n_runs * n_out * ny``
                floats).
        """
        sim = self.template
        opts = sim.options
        sizes = {len(x) for x in (hinge_models, law_params, initial_states) if x is not None}
        if n_runs is not None:
            sizes.add(n_runs)
        if len(sizes) != 1:
            raise ValueError(f"give the number of runs once, consistently (got sizes {sorted(sizes)})")
        n = sizes.pop()
        if hinge_models is not None and law_params is not None:
            raise ValueError("give hinge_models or law_params, not both")
        if hinge_models is not None:
            params = np.array([self.law_params_of(m) for m in hinge_models], float)
        elif law_params is not None:
            params = np.array(law_params, float)
            if params.shape != (n, self.system.law_params.shape[0]):
                raise ValueError(f"law_params must be [{n}, {self.system.law_params.shape[0]}], "
                                 f"got {params.shape}")
        else:
            params = np.repeat(self.system.law_params[None, :], n, axis=0)
        y0s = self._initial_states(initial_states, n)
        dt = 1.0 / opts.output_rate
        n_out = int(np.floor(opts.duration / dt + 1e-9))
        method = integrators.RK4 if opts.integrator == "rk4" else integrators.DOPRI5
        baum = opts.constraint == "baumgarte"
        loop = integrators.LoopOptions(
            method, float(opts.step), float(opts.rtol), float(opts.atol),
            float(opts.baumgarte_alpha) if baum else 0.0,
            float(opts.baumgarte_beta) if baum else 0.0,
            not baum, float(opts.projection_tol), int(sim.event_index),
            float(opts.deploy_threshold), bool(opts.stop_at_deployment),
            bool(opts.project_outputs),
        )
        private = self.system._replace(law_params=self.system.law_params.copy())

        # numpy's error model (numba_cache.KERNEL_OPTIONS): a singular state in some run is
        # inf/NaN in that run alone, which its status reports; the others are unaffected
        metrics, status, states = run_ensemble_kernel(
            private, y0s, params, n_out, dt, loop, int(sim.event_index),
            keep_trajectories, float(opts.energy_guard),
        )
        ended_as_asked = {integrators.STATUS_DONE, integrators.STATUS_EVENT}
        reasons = [
            "" if int(s) in ended_as_asked else integrators.STATUS_NAMES[int(s)]
            for s in status
        ]
        return EnsembleResult(
            t=np.arange(n_out + 1) * dt,
            metrics={name: metrics[:, k] for k, name in enumerate(METRICS)},
            status=status,
            reasons=reasons,
            states=states if keep_trajectories else None,
            law_params=params,
            template=sim,
        )

    def _initial_states(
        self, initial: Sequence[Mapping[str, float]] | np.ndarray | None, n: int
    ) -> np.ndarray:
        sim = self.template
        ny = sim.y.shape[0]
        if initial is None:
            return np.repeat(sim.initial.y0[None, :], n, axis=0)
        if isinstance(initial, np.ndarray):
            if initial.shape != (n, ny):
                raise ValueError(f"initial states must be [{n}, {ny}], got {initial.shape}")
            return np.ascontiguousarray(initial, float)
        rows = []
        for states in initial:
            one = Simulation.from_hinge_states(
                states, sim.variant, sim.hinge_laws["fold_4_3"], SimOptions(duration=0.0),
                {k: v for k, v in sim.hinge_laws.items() if k != "fold_4_3"}, sim.model,
            )
            rows.append(one.initial.y0)
        return np.array(rows)
