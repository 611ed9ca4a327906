"""The simulator node's core (ROS-free): its parameters, its configuration, and the stream of
predicted samples due by a clock.

:data:`PARAMETERS` is the one description of ``origami_sim``'s parameters: the node declares
them from it, ``--help`` prints it, and the README's table is generated from it
(``python -m origami_sim.prediction_stream``). :class:`SimConfig` is what they make, checked in
one place (the table's rows, then :meth:`SimOptions.validate` for the engine's options).

:class:`PredictionStream` schedules the output: sample ``k`` (stamp ``t0 + k / rate``) is
integrated and encoded only once the clock has reached its stamp, so predictions are never
ahead of the clock; when the clock jumps, or the integration is slower than the clock, the
missed samples all come, in order, at most :data:`MAX_SAMPLES_PER_STEP` per call.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.parameters import ParameterError, ParameterSpec, check, markdown_table

from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.registry import default_hinge_set, hinge_sets, load_hinge_model
from origami_sim.measured.measurement import MeasuredStart
from origami_sim.model.prototype import PrototypeModel, load_model
from origami_sim.predicted_streams import Encoded, predicted_messages, sample_stamp_ns
from origami_sim.simulate import DivergenceError, SimOptions, Simulation, Trajectory

NODE_NAME = "origami_sim"
SUMMARY = (
    "Predicts the deployment with the multibody model and publishes it on /predicted/*, from a "
    "preset or from the measured state at release (initial_state:=measured)."
)
PRESETS = ("idealised", "cup-up", "cup-down")
MEASURED = "measured"
MAX_SAMPLES_PER_STEP = 10
"""Samples integrated per call when catching up, so signals and /clock stay serviced."""

_DEFAULTS = SimOptions()
P = ParameterSpec
PARAMETERS: tuple[ParameterSpec, ...] = (
    P("model", "string", "", "Model file (YAML, units in its keys); empty = the packaged "
      "`prototype.yaml`"),
    P("variant", "string", "", "Fold 4-3 model variant; empty = the preset's (idealised 1dof, "
      "cups 4dof), 4dof for measured", choices=("", "1dof", "4dof")),
    P("hinge_set", "string", default_hinge_set(), "Fold 4-3 hinge law: a registered set "
      "(`python -m origami_sim.hinges` lists them) or a coefficient file"),
    P("initial_state", "string", "cup-down", "A preset of the model file, or the measured state "
      "at release from `/measured/release` (waits for it)", choices=(*PRESETS, MEASURED)),
    P("integrator", "string", "adaptive", "Fixed-step RK4 (the paper's) or Dormand-Prince 5(4) "
      "(keeps up with real time)", choices=("rk4", "adaptive")),
    P("step", "double", _DEFAULTS.step, "RK4 step; first step of the adaptive integrator",
      unit="s", positive=True, constraint="<= 1/publish_rate"),
    P("rtol", "double", _DEFAULTS.rtol, "Relative tolerance of the adaptive integrator",
      positive=True),
    P("atol", "double", _DEFAULTS.atol, "Absolute tolerance of the adaptive integrator (state "
      "units: rad, m, rad/s, m/s, J)", positive=True),
    P("constraint_method", "string", _DEFAULTS.constraint, "Loop closure at fold 3-2: drift-free "
      "projection after each step, or Baumgarte stabilization (the paper's)",
      choices=("projection", "baumgarte")),
    P("baumgarte_alpha", "double", _DEFAULTS.baumgarte_alpha, "Baumgarte velocity gain alpha: "
      "gamma -= 2 alpha G v", unit="1/s", minimum=0.0),
    P("baumgarte_beta", "double", _DEFAULTS.baumgarte_beta, "Baumgarte position gain beta: "
      "gamma -= beta^2 phi", unit="1/s", minimum=0.0),
    P("publish_rate", "double", _DEFAULTS.output_rate, "Output sample rate of every predicted "
      "topic", unit="Hz", positive=True),
    P("duration", "double", _DEFAULTS.duration, "Predicted span after time zero; the node exits "
      "once it is published", unit="s", minimum=0.0),
    P("subject", "string", contract.SUBJECT, "Vicon subject (topics `/predicted/<subject>/"
      "<panel>`; measured root pose `/vicon/<subject>/P4`)"),
)


def options_from(values: Mapping[str, Any]) -> SimOptions:
    """The engine's options (SI) from checked parameter values; validated by the engine.

    Raises:
        ParameterError: What :meth:`SimOptions.validate` refuses, naming the option.
    """
    options = SimOptions(
        constraint=values["constraint_method"],
        baumgarte_alpha=values["baumgarte_alpha"],
        baumgarte_beta=values["baumgarte_beta"],
        integrator=values["integrator"],
        step=values["step"],
        rtol=values["rtol"],
        atol=values["atol"],
        duration=values["duration"],
        output_rate=values["publish_rate"],
    )
    try:
        options.validate()
    except ValueError as exc:
        raise ParameterError(f"bad simulation parameter: {exc}") from exc
    return options


@dataclass(frozen=True)
class SimConfig:
    """What the simulator node runs with, loaded and checked (:meth:`from_parameters`)."""

    options: SimOptions
    hinge_set: str
    hinge_model: HingeModel
    model: PrototypeModel
    initial_state: str
    variant: str | None
    subject: str

    @classmethod
    def from_parameters(cls, given: Mapping[str, Any]) -> SimConfig:
        """Check the values, load the hinge law and the model.

        Raises:
            ParameterError: One line naming the parameter.
        """
        values = check(PARAMETERS, given)
        options = options_from(values)
        try:
            hinge_model = load_hinge_model(values["hinge_set"])
        except (OSError, ValueError) as exc:
            raise ParameterError(f"parameter hinge_set:={values['hinge_set']}: {exc}") from exc
        try:
            model = load_model(values["model"] or None)
        except (OSError, ValueError) as exc:
            raise ParameterError(f"parameter model:={values['model']}: {exc}") from exc
        variant = values["variant"] or None
        if variant is not None and variant not in model.variants:
            raise ParameterError(
                f"parameter variant:={variant} is not one of {', '.join(model.variants)}"
            )
        return cls(options, values["hinge_set"], hinge_model, model, values["initial_state"],
                   variant, values["subject"])

    @property
    def measured(self) -> bool:
        """Whether the prediction starts from the measured state at release."""
        return self.initial_state == MEASURED

    def preset_simulation(self) -> Simulation:
        """The simulation from the configured preset of the model file."""
        return Simulation.from_preset(self.initial_state.replace("-", "_"), self.hinge_model,
                                      self.variant, self.options, model=self.model)

    def measured_simulation(self, start: MeasuredStart) -> Simulation:
        """The simulation from the measured state at release (4dof unless configured)."""
        return Simulation.from_hinge_states(
            start.states, self.variant or "4dof", self.hinge_model, self.options,
            model=self.model, rates=start.rates, root_pose=start.root_body_pose(),
        )

    def warm_up(self) -> None:
        """Load the compiled kernels now, not when the release arrives (seconds of lag)."""
        Simulation.from_preset("cup_down", self.hinge_model, options=self.options,
                               model=self.model).advance_to(1.0 / self.options.output_rate)

    def hinge_set_note(self, variant: str) -> str | None:
        """A warning when the hinge set is meant for another variant than ``variant``."""
        info = hinge_sets().get(self.hinge_set)
        if info is not None and info.variant not in ("any", variant):
            return (f"hinge set {self.hinge_set} is meant for the {info.variant} model, "
                    f"running it on {variant}")
        return None


class PredictionStream:
    """The predicted samples of one simulation, due by a clock (see the module docstring).

    Args:
        sim: The simulation, at its initial state.
        t0_ns: Time zero (stamp of sample 0, ns of the node's clock).
        subject: Vicon subject of the predicted panel topics.
    """

    def __init__(self, sim: Simulation, t0_ns: int, subject: str) -> None:
        self.sim = sim
        self.t0_ns = int(t0_ns)
        self.subject = subject
        self.rate = sim.options.output_rate
        self.n_samples = math.floor(sim.options.duration * self.rate + 1e-9)
        self.next_index = 0
        self.behind = 0
        """Samples due but left for a later call (catching up)."""
        self.work_at_start = float(sim.y[-1])

    @property
    def finished(self) -> bool:
        """Every sample up to ``duration`` has been produced."""
        return self.next_index > self.n_samples

    def due(self, now_ns: int) -> Iterator[list[Encoded]]:
        """Integrate and encode the samples whose stamp ``now_ns`` has reached (bounded).

        Yields each sample's messages in order; a sample counts as produced once its messages
        were taken. A divergence raises after the samples integrated before it were yielded.

        Raises:
            DivergenceError, NonFinitePredictionError: The prediction cannot go on.
        """
        due = min(self.n_samples, math.floor((now_ns - self.t0_ns) * self.rate / 1e9 + 1e-9))
        if due < self.next_index:
            return
        last = min(due, self.next_index + MAX_SAMPLES_PER_STEP - 1)
        self.behind = due - last
        if self.next_index == 0:
            yield from self._samples(self.sim.current(), 0)
            return
        try:
            traj = self.sim.advance_to(last / self.rate)
        except DivergenceError:
            yield from self._samples(self.sim.trajectory(), self.next_index)
            raise
        yield from self._samples(traj, 0)

    def _samples(self, traj: Trajectory, first: int) -> Iterator[list[Encoded]]:
        for k in range(first, len(traj)):
            stamp = sample_stamp_ns(self.t0_ns, self.next_index, self.rate)
            yield predicted_messages(traj, k, stamp, self.work_at_start, self.subject)
            self.next_index += 1

    def summary(self) -> str:
        """One line: samples produced and the first deployment."""
        deploy = self.sim.deployment_time
        duration = self.sim.options.duration
        deployed = f"{deploy:.4f} s" if deploy is not None else f"not within {duration:g} s"
        return (f"prediction complete: {self.next_index} samples over {duration:g} s, "
                f"first deployment {deployed}")

    def singular_message(self, exc: Exception) -> str:
        """The divergence message of an engine failure that is not a DivergenceError."""
        last = self.sim.current()
        state = ", ".join(
            f"{n}={v[0] * 1e3:.4g} mm" if "delta" in n else f"{n}={np.degrees(v[0]):.4g} deg"
            for n, v in last.hinge_states().items()
        )
        return (f"the dynamics became non-finite or singular after t = {last.t[0]:.6f} s "
                f"({exc}); last good state: {state}")


if __name__ == "__main__":
    print(markdown_table(PARAMETERS), end="")
