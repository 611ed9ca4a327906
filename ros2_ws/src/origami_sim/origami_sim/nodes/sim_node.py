"""``origami_sim``: the multibody deployment prediction, published on the contract's topics.

Thin rclpy shell around :class:`origami_sim.simulate.Simulation` (ROS-free). The prediction
starts either from a preset of the model file (time zero = the node's clock when the
simulation is ready; under ``use_sim_time`` the first ``/clock`` it sees) or from the measured
state at release (``initial_state:=measured``; time zero = the release stamp of the latched
``/measured/release``, the state from that message or, when it carries none, from the
``/measured/hinge_states`` sample nearest to the stamp; the root pose from ``/vicon/<subject>/P4``).

Output sample ``k`` (``k / publish_rate`` seconds after time zero) is integrated and published
only once the node's clock has reached its stamp, so predictions are never ahead of the clock;
when the clock jumps, or the integration is slower than the clock, the missed samples are all
published, in order. After ``duration`` seconds the node prints a summary and exits 0.

A diverging run (non-finite state, runaway rate, failed closure projection) is never
published: the node logs the time and the last good state and exits 1. Bad parameters exit 2.
SIGINT / SIGTERM end the node cleanly after the current tick (exit 0).

Run: ``origami_sim --ros-args -p initial_state:=cup-down -p hinge_set:=physical`` or
``python -m origami_sim.nodes.sim_node --ros-args -p use_sim_time:=true -p initial_state:=measured``.
"""

from __future__ import annotations

import math
import signal
import sys
from collections import deque
from collections.abc import Iterable
from typing import Any

import numpy as np
import rclpy
from origami_msgs_py import contract
from origami_msgs_py.convert import from_message, rclpy_class
from origami_msgs_py.readiness import ReadinessReporter
from origami_msgs_py.samples import HingeStates, PanelPose
from rcl_interfaces.msg import ParameterDescriptor, ParameterType
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.exceptions import InvalidParameterTypeException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from scipy.spatial.transform import Rotation

from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.registry import default_hinge_set, hinge_sets, load_hinge_model
from origami_sim.model.prototype import load_model
from origami_sim.predicted_streams import (
    NonFinitePredictionError,
    predicted_messages,
    sample_stamp_ns,
)
from origami_sim.simulate import DivergenceError, SimOptions, Simulation, Trajectory

NODE_NAME = "origami_sim"
PRESETS = ("idealised", "cup-up", "cup-down")
MEASURED = "measured"
MAX_SAMPLES_PER_TICK = 10
"""Samples integrated per timer tick when catching up, so signals and /clock stay serviced."""
HISTORY = 1000
"""Measured hinge-state and P4 pose messages kept to look up the state at the release stamp."""
ROOT_WAIT_S = 1.0
"""How long (wall s) after the release the node waits for a measured P4 pose near its stamp."""
WAIT_LOG_S = 5.0
"""Period (wall s) of the 'still waiting' messages."""

EXIT_OK = 0
EXIT_DIVERGED = 1
EXIT_BAD_CONFIG = 2


class ConfigError(ValueError):
    """A parameter value the node cannot run with (the message names the parameter)."""


def _descriptor(description: str, kind: int, constraints: str = "") -> ParameterDescriptor:
    return ParameterDescriptor(
        description=description, type=kind, additional_constraints=constraints, read_only=True
    )


_STR, _DBL = ParameterType.PARAMETER_STRING, ParameterType.PARAMETER_DOUBLE


def parameter_table() -> list[tuple[str, Any, ParameterDescriptor]]:
    """``(name, default, descriptor)`` of every parameter; descriptions name the units."""
    defaults = SimOptions()
    return [
        (
            "model",
            "",
            _descriptor(
                "Model file (YAML, units in its keys); empty = the packaged prototype.yaml", _STR
            ),
        ),
        (
            "variant",
            "",
            _descriptor(
                "Fold 4-3 model variant; empty = the preset's (idealised: 1dof, cup-up/cup-down: "
                "4dof), 4dof for measured",
                _STR,
                "'' | 1dof | 4dof",
            ),
        ),
        (
            "hinge_set",
            default_hinge_set(),
            _descriptor(
                "Fold 4-3 hinge law: a registered set (python -m origami_sim.hinges) or a "
                "coefficient file path",
                _STR,
            ),
        ),
        (
            "initial_state",
            "cup-down",
            _descriptor(
                "Initial state: a preset of the model file, or 'measured' = the measured state at "
                "release from /measured/release (waits for it)",
                _STR,
                " | ".join((*PRESETS, MEASURED)),
            ),
        ),
        (
            "integrator",
            "adaptive",
            _descriptor(
                "rk4 = fixed-step RK4 (the paper's), adaptive = Dormand-Prince 5(4); adaptive keeps "
                "up with real time",
                _STR,
                "rk4 | adaptive",
            ),
        ),
        (
            "step",
            defaults.step,
            _descriptor(
                "RK4 step (s); initial step of the adaptive integrator",
                _DBL,
                "> 0, <= 1/publish_rate",
            ),
        ),
        (
            "rtol",
            defaults.rtol,
            _descriptor(
                "Relative tolerance of the adaptive integrator (dimensionless)", _DBL, "> 0"
            ),
        ),
        (
            "atol",
            defaults.atol,
            _descriptor(
                "Absolute tolerance of the adaptive integrator (state units: rad, m, rad/s, m/s, J)",
                _DBL,
                "> 0",
            ),
        ),
        (
            "constraint_method",
            defaults.constraint,
            _descriptor(
                "Loop closure at fold 3-2: projection = drift-free projection after each step, "
                "baumgarte = Baumgarte stabilization (the paper's)",
                _STR,
                "projection | baumgarte",
            ),
        ),
        (
            "baumgarte_alpha",
            defaults.baumgarte_alpha,
            _descriptor("Baumgarte velocity gain alpha (1/s): gamma -= 2 alpha G v", _DBL, ">= 0"),
        ),
        (
            "baumgarte_beta",
            defaults.baumgarte_beta,
            _descriptor("Baumgarte position gain beta (1/s): gamma -= beta^2 phi", _DBL, ">= 0"),
        ),
        (
            "publish_rate",
            defaults.output_rate,
            _descriptor("Output sample rate (Hz) of every predicted topic", _DBL, "> 0"),
        ),
        (
            "duration",
            defaults.duration,
            _descriptor(
                "Predicted time span (s) after time zero; the node exits when it is published",
                _DBL,
                ">= 0",
            ),
        ),
        (
            "subject",
            contract.SUBJECT,
            _descriptor(
                "Vicon subject name of the test article (topic names /predicted/<subject>/<panel>, "
                "measured root pose /vicon/<subject>/P4)",
                _STR,
            ),
        ),
    ]


def options_from(values: dict[str, Any]) -> SimOptions:
    """The simulation options of a parameter set (SI), validated; ConfigError names the problem."""
    if values["integrator"] not in ("rk4", "adaptive"):
        raise ConfigError(f"integrator must be rk4 or adaptive, got {values['integrator']!r}")
    if values["constraint_method"] not in ("projection", "baumgarte"):
        raise ConfigError(
            f"constraint_method must be projection or baumgarte, got {values['constraint_method']!r}"
        )
    options = SimOptions(
        constraint=values["constraint_method"],
        baumgarte_alpha=float(values["baumgarte_alpha"]),
        baumgarte_beta=float(values["baumgarte_beta"]),
        integrator=values["integrator"],
        step=float(values["step"]),
        rtol=float(values["rtol"]),
        atol=float(values["atol"]),
        duration=float(values["duration"]),
        output_rate=float(values["publish_rate"]),
    )
    try:
        options.validate()
    except ValueError as exc:
        raise ConfigError(f"bad simulation parameter: {exc}") from exc
    return options


def nearest(samples: Iterable[Any], stamp_ns: int, tolerance_ns: int) -> Any | None:
    """The sample (with ``stamp_ns``) nearest to ``stamp_ns`` if within ``tolerance_ns``."""
    best = min(samples, key=lambda s: abs(s.stamp_ns - stamp_ns), default=None)
    if best is None or abs(best.stamp_ns - stamp_ns) > tolerance_ns:
        return None
    return best


class SimNode(Node):
    """Publishes the predicted deployment on the contract's ``/predicted/*`` topics."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        for name, default, descriptor in parameter_table():
            try:
                self.declare_parameter(name, default, descriptor)
            except InvalidParameterTypeException as exc:
                raise ConfigError(
                    f"parameter {name} must be a {type(default).__name__} "
                    f"(e.g. {name}:={default!r}): {exc}"
                ) from exc
        values = {name: self.get_parameter(name).value for name, _, _ in parameter_table()}
        self.options = options_from(values)
        self.subject = str(values["subject"])
        self.hinge_set = str(values["hinge_set"])
        try:
            self.hinge_model: HingeModel = load_hinge_model(self.hinge_set)
        except (OSError, ValueError) as exc:
            raise ConfigError(f"hinge_set: {exc}") from exc
        self.initial_state = str(values["initial_state"])
        if self.initial_state not in (*PRESETS, MEASURED):
            raise ConfigError(
                f"initial_state must be one of {', '.join((*PRESETS, MEASURED))}, "
                f"got {self.initial_state!r}"
            )
        self.variant = str(values["variant"]) or None
        try:
            self.model = load_model(values["model"] or None)
        except (OSError, ValueError) as exc:
            raise ConfigError(f"model: {exc}") from exc
        if self.variant is not None and self.variant not in self.model.variants:
            raise ConfigError(
                f"variant must be one of {', '.join(self.model.variants)}, got {self.variant!r}"
            )
        self.rate = self.options.output_rate
        self.n_samples = math.floor(self.options.duration * self.rate + 1e-9)
        self.exit_code: int | None = None
        self.sim: Simulation | None = None
        self.t0_ns: int | None = None
        self.next_index = 0
        self.work_at_start = 0.0
        self._lagging = False
        self._last_wait_log = -math.inf
        self._wall = Clock(clock_type=ClockType.STEADY_TIME)

        self.publishers_by_topic = {}
        specs = [*contract.predicted_panel_topics(self.subject), *contract.PREDICTED_TOPICS]
        for spec in specs:
            self.publishers_by_topic[spec.name] = self.create_publisher(
                rclpy_class(spec.msgtype), spec.name, spec.qos.to_rclpy()
            )
        self.release: HingeStates | None = None
        self._release_wall_s = math.inf
        self.hinge_history: deque[HingeStates] = deque(maxlen=HISTORY)
        self.root_history: deque[PanelPose] = deque(maxlen=HISTORY)
        if self.initial_state == MEASURED:
            self._subscribe_measured()
            # Load the compiled kernels now, not when the release arrives (seconds of lag).
            Simulation.from_preset("cup_down", self.hinge_model, options=self.options,
                                   model=self.model).advance_to(1.0 / self.rate)
        self.timer = self.create_timer(
            0.5 / self.rate, self._tick, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        self.readiness = ReadinessReporter(self)
        self.get_logger().info(
            f"hinge set {self.hinge_set}, initial state {self.initial_state}, "
            f"{self.options.integrator} / {self.options.constraint}, {self.rate:g} Hz for "
            f"{self.options.duration:g} s"
        )

    # ------------------------------------------------------------------ measured start
    def _subscribe_measured(self) -> None:
        def keep(spec: contract.TopicSpec, store: Any) -> Any:
            def callback(msg: Any) -> None:
                store(from_message(msg, spec.msgtype))

            return callback

        def on_release(sample: Any) -> None:
            self.release = sample
            self._release_wall_s = self._wall.now().nanoseconds / 1e9

        for spec, store in (
            (contract.RELEASE, on_release),
            (contract.MEASURED_HINGE_STATES, self.hinge_history.append),
            (contract.panel_pose_topic("P4", self.subject), self.root_history.append),
        ):
            self.create_subscription(
                rclpy_class(spec.msgtype), spec.name, keep(spec, store), spec.qos.to_rclpy()
            )

    def _measured_start(self) -> tuple[dict[str, float], dict[str, float], Any] | None:
        """(hinge states, rates, root pose or None) at the release stamp, or None to wait."""
        if self.release is None:
            self._wait_log(f"waiting for the release on {contract.RELEASE.name}")
            return None
        stamp = self.release.stamp_ns
        period_ns = round(1.5e9 / self.rate)
        source: HingeStates | None = self.release if len(self.release.names) else None
        if source is None:
            source = nearest(self.hinge_history, stamp, period_ns)
            if source is None:
                self._wait_log(
                    f"{contract.RELEASE.name} (stamp {stamp} ns) carries no state; waiting for "
                    f"{contract.MEASURED_HINGE_STATES.name} within {period_ns / 1e6:.0f} ms of it"
                )
                return None
        states = dict(zip(source.names, (float(x) for x in source.position), strict=True))
        bad = [n for n, x in states.items() if not math.isfinite(x)]
        if bad:
            raise ConfigError(
                f"measured state at release (stamp {stamp} ns) has no value for {bad}"
            )
        rates = {}
        if len(source.velocity) == len(source.names):
            rates = {
                n: float(v)
                for n, v in zip(source.names, source.velocity, strict=True)
                if math.isfinite(v) and n in states
            }
        root = nearest(self.root_history, stamp, period_ns)
        pose = None
        if root is None and self._wall.now().nanoseconds / 1e9 - self._release_wall_s < ROOT_WAIT_S:
            return None  # the pose stream may still be arriving
        if root is None:
            self.get_logger().warning(
                f"no measured P4 pose within {period_ns / 1e6:.0f} ms of the release: the "
                "predicted structure starts with P4 at the world origin"
            )
        else:
            R = Rotation.from_quat(root.pose.quaternion).as_matrix()
            pose = (R, root.pose.translation)
        return states, rates, pose

    def _wait_log(self, message: str) -> None:
        now = self._wall.now().nanoseconds / 1e9
        if now - self._last_wait_log >= WAIT_LOG_S:
            self.get_logger().info(message)
            self._last_wait_log = now

    # ------------------------------------------------------------------ start
    def _start(self) -> bool:
        """Build the simulation and fix time zero; False while waiting for inputs."""
        now_ns = self.get_clock().now().nanoseconds
        if self.initial_state == MEASURED:
            start = self._measured_start()
            if start is None:
                return False
            assert self.release is not None
            states, rates, pose = start
            sim = Simulation.from_hinge_states(
                states,
                self.variant or "4dof",
                self.hinge_model,
                self.options,
                model=self.model,
                rates=rates,
                root_pose=pose,
            )
            t0_ns = self.release.stamp_ns
            if abs(now_ns - t0_ns) > 60e9:
                self.get_logger().warning(
                    f"the release stamp is {(now_ns - t0_ns) / 1e9:.1f} s from this node's clock; "
                    "set use_sim_time:=true when the release comes from a replayed bag"
                )
        else:
            if now_ns == 0:  # use_sim_time and no /clock yet
                self._wait_log("waiting for /clock (use_sim_time is set)")
                return False
            sim = Simulation.from_preset(
                self.initial_state.replace("-", "_"),
                self.hinge_model,
                self.variant,
                self.options,
                model=self.model,
            )
            # The clock moved while the model was assembled and compiled kernels loaded.
            t0_ns = self.get_clock().now().nanoseconds
        self._check_hinge_set(sim.variant)
        for note in sim.notes:
            self.get_logger().info(note)
        self.sim = sim
        self.t0_ns = t0_ns
        self.work_at_start = float(sim.y[-1])
        self.get_logger().info(
            f"predicting {sim.variant} from {self.initial_state}, time zero {t0_ns} ns"
        )
        return True

    def _check_hinge_set(self, variant: str) -> None:
        info = hinge_sets().get(self.hinge_set)
        if info is not None and info.variant not in ("any", variant):
            self.get_logger().warning(
                f"hinge set {self.hinge_set} is meant for the {info.variant} model, "
                f"running it on {variant}"
            )

    # ------------------------------------------------------------------ stepping
    def _tick(self) -> None:
        if self.exit_code is not None:
            return
        try:
            if self.sim is None and not self._start():
                return
            self._publish_due()
        except ConfigError as exc:
            self._fail(EXIT_BAD_CONFIG, str(exc))
        except (DivergenceError, NonFinitePredictionError) as exc:
            self._fail(EXIT_DIVERGED, f"prediction stopped: {exc}")
        except np.linalg.LinAlgError as exc:  # NaN reached a linear solve inside the engine
            self._fail(EXIT_DIVERGED, f"prediction stopped: {self._singular(exc)}")
        except ValueError as exc:  # hinge file, assembly: bad input, named by the core
            self._fail(EXIT_BAD_CONFIG, str(exc))

    def _publish_due(self) -> None:
        """Integrate and publish every sample whose stamp the clock has reached (bounded)."""
        sim, t0_ns = self.sim, self.t0_ns
        assert sim is not None and t0_ns is not None
        now_ns = self.get_clock().now().nanoseconds
        due = min(self.n_samples, math.floor((now_ns - t0_ns) * self.rate / 1e9 + 1e-9))
        if due < self.next_index:
            return
        last = min(due, self.next_index + MAX_SAMPLES_PER_TICK - 1)
        self._lag_notice(due - last)
        if self.next_index == 0:
            self._publish(sim.current(), 0)
        else:
            try:
                traj = sim.advance_to(last / self.rate)
            except DivergenceError:
                # The samples integrated before the failure are due and valid: publish them.
                self._publish(sim.trajectory(), self.next_index)
                raise
            self._publish(traj, 0)
        if self.next_index > self.n_samples:
            self._finish()

    def _singular(self, exc: Exception) -> str:
        """Divergence message for an engine failure that is not a DivergenceError."""
        assert self.sim is not None
        last = self.sim.current()
        state = ", ".join(
            f"{n}={v[0] * 1e3:.4g} mm" if "delta" in n else f"{n}={np.degrees(v[0]):.4g} deg"
            for n, v in last.hinge_states().items()
        )
        return (
            f"the dynamics became non-finite or singular after t = {last.t[0]:.6f} s "
            f"({exc}); last good state: {state}"
        )

    def _publish(self, traj: Trajectory, first: int) -> None:
        """Publish rows ``first..`` of ``traj`` as samples ``next_index..``."""
        assert self.t0_ns is not None
        for k in range(first, len(traj)):
            if not self.context.ok():  # shut down by a signal mid-tick
                return
            stamp = sample_stamp_ns(self.t0_ns, self.next_index, self.rate)
            for item in predicted_messages(traj, k, stamp, self.work_at_start, self.subject):
                self.publishers_by_topic[item.topic].publish(item.data)
            self.next_index += 1

    def _lag_notice(self, behind: int) -> None:
        lagging = behind > MAX_SAMPLES_PER_TICK
        if lagging and not self._lagging:
            self.get_logger().warning(
                f"prediction is {behind} samples behind the clock (integration slower than the "
                "clock, or the clock jumped); catching up, every sample is still published"
            )
        self._lagging = lagging

    def _finish(self) -> None:
        assert self.sim is not None
        deploy = self.sim.deployment_time
        deployed = (
            f"{deploy:.4f} s" if deploy is not None else f"not within {self.options.duration:g} s"
        )
        summary = (
            f"prediction complete: {self.next_index} samples over {self.options.duration:g} s, "
            f"first deployment {deployed}"
        )
        self.get_logger().info(summary)
        self.exit_code = EXIT_OK

    def linger(self, timeout_s: float = 2.0) -> None:
        """Give reliable subscribers time to acknowledge the last samples before exiting."""
        for publisher in self.publishers_by_topic.values():
            if self.context.ok():
                publisher.wait_for_all_acked(Duration(seconds=timeout_s))

    def _fail(self, code: int, message: str) -> None:
        self.get_logger().error(message)
        self.exit_code = code


def main(args: list[str] | None = None) -> int:
    """Console entry: ``origami_sim [--ros-args -p name:=value ...]``; returns the exit code.

    SIGINT / SIGTERM only set a flag (a Python exception raised inside a compiled integration
    call would corrupt it); the loop then ends after the current tick.
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        stop.append(signum)

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    code = EXIT_OK
    node: SimNode | None = None
    try:
        node = SimNode()
        while not stop and node.exit_code is None:
            rclpy.spin_once(node, timeout_sec=0.1)
        if node.exit_code is not None:
            code = node.exit_code
            node.linger()
        else:
            node.get_logger().info(
                f"stopped by {signal.Signals(stop[0]).name} after {node.next_index} samples"
            )
    except ConfigError as exc:
        print(f"{NODE_NAME}: error: {exc}", file=sys.stderr)
        code = EXIT_BAD_CONFIG
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == "__main__":
    sys.exit(main())
