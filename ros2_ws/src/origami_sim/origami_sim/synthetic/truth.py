"""The truth model of the synthetic trials: what "really" happened in each test.

A truth model turns one trial's :class:`~origami_sim.synthetic.trials.TrialTruth` into the
panel motion at the capture frames. It is deliberately NOT the twin's default configuration:
see :class:`EngineTruth` for what it adds (hinge damping, the deployed-stop lockout, gravity
with the offload lines, per-trial stiffness and initial-angle scatter).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py import contract
from scipy.spatial.transform import Rotation

from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.loader import COEFFICIENT_DIR, model_from_laws
from origami_sim.hinges.tape_spring import TapeGeometry
from origami_sim.model.prototype import BODIES, PrototypeModel, load_model
from origami_sim.simulate import SimOptions, Simulation
from origami_sim.synthetic.trials import TrialTruth

FloatArray = NDArray[np.float64]


@dataclass
class TruthMotion:
    """Truth panel motion at the capture frames (panels in contract order).

    Attributes:
        rotations: (n, 4, 3, 3) panel-to-world rotations.
        translations: (n, 4, 3) panel origins in world (m).
        fold_4_3_rad: (n,) fold-4-3 fold magnitude (rad; pi flat-folded, 0 deployed).
        initial_state: contract hinge-state name -> value at release (rad or m).
    """

    rotations: FloatArray
    translations: FloatArray
    fold_4_3_rad: FloatArray
    initial_state: dict[str, float]


class TruthModel(Protocol):
    """What the campaign needs from a truth model."""

    panel_thickness_m: float

    def panel_outlines(self) -> dict[str, FloatArray]:
        """Per panel, its outline vertices in the panel frame (m)."""
        ...

    def motion(self, truth: TrialTruth, times_s: FloatArray) -> TruthMotion:
        """Panel motion at ``times_s`` (s since the first frame; the release is at
        ``truth.release_time_s``, the structure is clamped still before it)."""
        ...

    def describe(self, truth: TrialTruth) -> dict[str, Any]:
        """``{"name", "description", "settings": {label: text}}`` for the truth file/README."""
        ...


TRUTH_VARIANT = "4dof"
"""Multibody variant of the truth (fold 4-3 with theta1, theta2, delta2, delta3)."""
TRUTH_OUTPUT_RATE_HZ = 1000.0
"""Output grid of the truth integration; the release instant is a multiple of its period."""
TRUTH_RTOL = 1e-10
"""Relative tolerance of the truth integration (adaptive Dormand-Prince; its atol is the
simulator's default / 100). The truth must be the model's converged solution: fixed-step RK4
at 0.1 ms (the earlier truth) was 1.1 deg of fold 4-3 off it during the rebound on the
deployed stop (cup_down_01; RK4 at 0.025 ms and Dormand-Prince at 1e-10 agree within 0.06 deg),
25 times the measurement noise, which biased every calibrated estimate against its truth."""
KAPTON_FOLDS = ("fold_1_4", "fold_2_1", "fold_3_2")


def _q(value: float, unit: str) -> str:
    """A quantity string of the hinge coefficient-file format, exact (repr) value."""
    return f"{float(value)!r} {unit}"


def hinge_law_specs(truth: TrialTruth) -> dict[str, list[dict[str, Any]]]:
    """The truth hinge laws per fold, in the hinge coefficient-file format (loadable with
    :func:`origami_sim.hinges.loader.model_from_laws`)."""
    base = TapeGeometry()
    tape = replace(base, youngs_modulus=base.youngs_modulus * truth.tape_stiffness_scale)
    peak = truth.tape_peak_to_steady
    fold_4_3 = [
        {
            "law": "tape_spring",
            "sign_map": {"theta1": -1},
            "n_tapes": 2,
            "youngs_modulus": _q(tape.youngs_modulus, "Pa"),
            "poisson_ratio": tape.poisson_ratio,
            "thickness": _q(tape.thickness, "m"),
            "radius": _q(tape.radius, "m"),
            "arc_length": _q(tape.arc_length, "m"),
            "length": _q(tape.length, "m"),
            "peak_moment_equal": _q(peak * tape.steady_moment(equal_sense=True), "N*m"),
            "peak_moment_opposite": _q(peak * tape.steady_moment(equal_sense=False), "N*m"),
        },
        {
            "law": "contact_stop",
            "component": "theta1",
            "sign_map": {"theta1": -1},
            "stop": _q(truth.stop_angle_rad, "rad"),
            "stiffness": _q(truth.stop_stiffness_n_m_per_rad, "N*m/rad"),
            "damping": _q(truth.stop_damping_n_m_s_per_rad, "N*m*s/rad"),
        },
        {
            # theta1 is negative when folded: engaged for theta1 < -preload angle.
            "law": "contact_stop",
            "component": "theta1",
            "sign_map": {"theta1": 1},
            "stop": _q(-truth.closure_preload_from_rad, "rad"),
            "stiffness": _q(truth.closure_preload_stiffness_n_m_per_rad, "N*m/rad"),
            "damping": "0 N*m*s/rad",
        },
        {
            "law": "spring_damper",
            "damping": {"theta1": _q(truth.fold_4_3_damping_n_m_s_per_rad, "N*m*s/rad")},
        },
    ]
    kapton = [
        {
            "law": "spring_damper",
            "damping": {"theta1": _q(truth.kapton_damping_n_m_s_per_rad, "N*m*s/rad")},
        }
    ]
    return {"fold_4_3": fold_4_3, **{fold: kapton for fold in KAPTON_FOLDS}}


def _hinge_models(truth: TrialTruth) -> dict[str, HingeModel]:
    return {
        fold: model_from_laws(specs, COEFFICIENT_DIR, f"truth {truth.trial_id}: {fold}", fold)
        for fold, specs in hinge_law_specs(truth).items()
    }


class EngineTruth:
    """The truth: the multibody engine with a configuration the twin does not use by default.

    Differences from the twin's default run (``origami_sim.simulate`` with the ``physical``
    hinge set, free-floating, no gravity): per-trial tape stiffness and a lower snap-through
    peak; viscous damping on fold 4-3 and on every Kapton fold; a stiffer, differently damped
    deployed stop; a fold-closure preload near flat-folded; gravity with the counterweighted
    offload lines; and the structure placed and oriented in the Vicon world (cup-up: the
    structure's concave side, where its panels' centres of mass lie relative to P4's plane,
    faces up; cup-down: it faces down).

    Args:
        model: the prototype model (default: the shipped ``prototype.yaml``); its panel body
            frames are the Vicon segment frames.
    """

    def __init__(self, model: PrototypeModel | None = None) -> None:
        self.model = model or load_model()
        self.panel_thickness_m = self.model.thickness

    def panel_outlines(self) -> dict[str, FloatArray]:
        """Panel outlines in their body frames (the pattern frame, z = 0), m."""
        return {p: np.column_stack([o, np.zeros(len(o))]) for p, o in self.model.outlines.items()}

    def _simulation(
        self, truth: TrialTruth, duration_s: float, root_pose: tuple[FloatArray, FloatArray]
    ) -> Simulation:
        laws = _hinge_models(truth)
        options = SimOptions(
            integrator="adaptive",
            rtol=TRUTH_RTOL,
            atol=SimOptions().atol / 100,
            gravity=(0.0, 0.0, -truth.gravity_m_per_s2),
            offload_line_length=truth.offload_line_length_m,
            duration=duration_s,
            output_rate=TRUTH_OUTPUT_RATE_HZ,
        )
        return Simulation.from_hinge_states(
            {"fold_4_3/theta1": -truth.initial_fold_rad},
            variant=TRUTH_VARIANT,
            hinge_set=laws.pop("fold_4_3"),
            options=options,
            kapton_laws=laws,
            model=self.model,
            root_pose=root_pose,
        )

    def root_pose(self, truth: TrialTruth) -> tuple[FloatArray, FloatArray]:
        """P4's body-frame axes and origin (m) in world at release."""
        first = self._simulation(truth, 0.0, (np.eye(3), np.zeros(3))).current().samples
        R, p = first.rotation[0], first.position[0]  # root at the origin, identity attitude
        masses = [self.model.masses[b] for b in BODIES]
        coms = np.array([p[i] + R[i] @ m.com for i, m in enumerate(masses)])
        mass = np.array([m.mass for m in masses])
        centre = mass @ coms / mass.sum()
        concave_up = float(np.mean(coms[1:, 2])) > 0.0  # P1..P3 relative to P4's plane
        flip = concave_up != (truth.orientation == "cup_up")
        R_cup = Rotation.from_euler("x", np.pi if flip else 0.0).as_matrix()
        R_root = Rotation.from_euler("z", truth.rig_yaw_rad).as_matrix() @ R_cup
        return R_root, np.asarray(truth.rig_position_m) - R_root @ centre

    def motion(self, truth: TrialTruth, times_s: FloatArray) -> TruthMotion:
        """Clamped still before the release, then the engine's deployment (see class doc)."""
        period = 1.0 / TRUTH_OUTPUT_RATE_HZ
        after = np.clip(times_s - truth.release_time_s, 0.0, None)
        index = np.rint(after / period).astype(int)
        sim = self._simulation(
            truth, float(index.max()) * period + 0.5 * period, self.root_pose(truth)
        )
        trajectory = sim.run()
        if len(trajectory) <= index.max():
            raise RuntimeError(
                f"truth {truth.trial_id}: simulation stopped at {trajectory.t[-1]:.3f} s, "
                f"before the end of the recording ({index.max() * period:.3f} s)"
            )
        order = [BODIES.index(p) for p in contract.PANELS]
        states = trajectory.hinge_states()
        return TruthMotion(
            rotations=trajectory.samples.rotation[index][:, order],
            translations=trajectory.samples.position[index][:, order],
            fold_4_3_rad=np.abs(states["fold_4_3/theta1"][index]),
            initial_state={name: float(values[0]) for name, values in states.items()},
        )

    def describe(self, truth: TrialTruth) -> dict[str, Any]:
        """Name, description, human-readable settings and the machine-readable hinge laws."""
        return {
            "name": "origami_sim engine, truth configuration",
            "description": (
                "The suite's own multibody engine (origami_sim.simulate, variant "
                f"{TRUTH_VARIANT}, drift-free closure projection, adaptive Dormand-Prince at "
                f"rtol {TRUTH_RTOL:g}, output every {1e3 / TRUTH_OUTPUT_RATE_HZ:g} ms) "
                "run in a configuration that is NOT the twin's default."
            ),
            "settings": {
                "fold 4-3": (
                    "Seffen-Pellegrino tape law of two tapes (modulus scaled per trial, peak "
                    f"{truth.tape_peak_to_steady:g} x steady) + deployed stop + fold-closure "
                    "preload + viscous damping"
                ),
                "Kapton folds 1-4, 2-1, 3-2": "viscous damping (the twin's folds are ideal)",
                "gravity": f"{truth.gravity_m_per_s2:g} m/s^2 along -z of world",
                "offload lines": (
                    "one per panel at its centre of mass, anchor above the release position, "
                    "constant tension = panel weight (counterweight inertia neglected)"
                ),
                "initial state": (
                    "fold 4-3 theta1 = -initial_fold_rad, assembled onto the closed loop "
                    "(the other folds follow from the closure), all rates zero, clamped still "
                    "until the release"
                ),
                "Vicon segment frames": "the model's panel body frames (origin at the vertex)",
                "orientation": (
                    "cup-up: the concave side (where the centres of mass of P1..P3 lie relative "
                    "to P4's plane at release) faces world +z; cup-down: it faces -z; the "
                    "heading about z and the rig position scatter per trial"
                ),
            },
            "variant": TRUTH_VARIANT,
            "hinge_laws": hinge_law_specs(truth),
        }


def default_truth_model() -> TruthModel:
    """The truth model of the shipped campaign."""
    return EngineTruth()
