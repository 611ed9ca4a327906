"""Truth parameters of the synthetic trials, sampled from seeded generators.

A campaign is ``n`` cup-up and ``n`` cup-down trials made from one integer campaign seed. Each
trial gets its own seed, derived from ``(campaign seed, orientation, trial index)`` with
``numpy.random.SeedSequence`` spawn keys, so trial ``cup_up_02`` is the same whether 3 or 15
trials are generated, and one trial can be regenerated alone from its recorded seed. Inside a
trial two independent streams are drawn from the trial seed: ``[seed, 0]`` for the physics and
placement below, ``[seed, 1]`` for the recording artefacts (:mod:`.recording`), so a change to
the recording emulator never moves the physics.

Every distribution is a field of :class:`CampaignDesign` with its reason; ``bags/README.md`` is
rendered from it. Angles here are fold magnitudes: ``pi`` is flat-folded, ``0`` is deployed
(the sign convention of each joint is the model's business, see :mod:`.truth`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np

ORIENTATIONS: tuple[str, ...] = ("cup_up", "cup_down")
"""Test orientations relative to gravity (MODEL.md section 4)."""

GENERATOR = "origami_sim.synthetic (console script origami_synth)"
"""What made the data, written into every bag and truth file."""

DEG = math.pi / 180.0


@dataclass(frozen=True)
class Scatter:
    """A normal distribution ``N(mean, sd)`` clipped to ``[low, high]`` (units of the field)."""

    mean: float
    sd: float
    low: float
    high: float

    def draw(self, rng: np.random.Generator) -> float:
        """One sample."""
        return float(np.clip(rng.normal(self.mean, self.sd), self.low, self.high))


@dataclass(frozen=True)
class CampaignDesign:
    """The choices behind the synthetic campaign, SI units; each has its reason in ``doc``."""

    frame_rate_hz: float = 100.0
    static_duration_s: tuple[float, float] = (0.45, 0.60)
    deployment_duration_s: float = 2.5
    initial_fold_rad: dict[str, Scatter] = field(
        default_factory=lambda: {
            "cup_up": Scatter(177.0 * DEG, 0.4 * DEG, 176.0 * DEG, 178.0 * DEG),
            "cup_down": Scatter(179.0 * DEG, 0.2 * DEG, 178.5 * DEG, 179.5 * DEG),
        }
    )
    tape_stiffness_scale: Scatter = Scatter(1.0, 0.06, 0.85, 1.15)
    tape_peak_to_steady: float = 2.5
    closure_preload_from_rad: float = 175.0 * DEG
    closure_preload_stiffness_n_m_per_rad: float = 30.0
    fold_4_3_damping_n_m_s_per_rad: Scatter = Scatter(4.0e-3, 0.6e-3, 2.5e-3, 5.5e-3)
    kapton_damping_n_m_s_per_rad: Scatter = Scatter(1.0e-3, 0.2e-3, 0.5e-3, 1.5e-3)
    stop_angle_rad: float = 1.0 * DEG
    stop_stiffness_n_m_per_rad: float = 2000.0
    stop_damping_n_m_s_per_rad: float = 1.5
    offload_line_length_m: Scatter = Scatter(1.83, 0.01, 1.80, 1.86)
    gravity_m_per_s2: float = 9.81
    rig_position_m: tuple[float, float, float] = (0.15, -0.40, 1.25)
    rig_position_sd_m: float = 0.02
    rig_yaw_sd_rad: float = 10.0 * DEG
    session_start_utc_s: dict[str, int] = field(
        default_factory=lambda: {
            "cup_up": 1581413400,  # 2020-02-11T09:30:00Z
            "cup_down": 1581427800,  # 2020-02-11T13:30:00Z
        }
    )
    trial_spacing_s: float = 420.0

    doc: dict[str, str] = field(
        default_factory=lambda: {
            "frame_rate_hz": "Vicon MX T-series at 100 frames per second (MODEL.md section 4).",
            "static_duration_s": (
                "Clamped, static pre-release segment drawn uniformly from this range (s) and "
                "rounded to the truth integrator's 1 ms grid: the operator pulls the pin at no "
                "particular camera frame."
            ),
            "deployment_duration_s": (
                "Recorded time after the release (s): the deployment (about 1 s) and its "
                "settling on the deployed stop."
            ),
            "initial_fold_rad": (
                "Initial fold-4-3 fold angle (pi = flat folded): cup-up trials start more open "
                "(~177 deg) than cup-down (~179 deg), as in the published campaign."
            ),
            "tape_stiffness_scale": (
                "Trial-to-trial scatter of the tape springs' stiffness: scales the tapes' Young's "
                "modulus, hence the linear stiffness, the steady and the peak moments of the "
                "Seffen-Pellegrino tape law."
            ),
            "tape_peak_to_steady": (
                "Snap-through peak moment of the truth tapes as a multiple of their steady "
                "propagation moment (not given by the theory; a truth choice)."
            ),
            "closure_preload_from_rad": (
                "Fold-closure preload: in the last degrees before flat-folded the tapes' fold "
                "tightens and the hinge plates press together, a stiff spring engaged beyond "
                "this fold angle. It makes the more closed cup-down starts store more energy "
                "and deploy faster, as observed in the published campaign."
            ),
            "closure_preload_stiffness_n_m_per_rad": "Stiffness of the fold-closure preload.",
            "fold_4_3_damping_n_m_s_per_rad": (
                "Viscous damping of the tape-spring hinge (absent from the paper's model), so the "
                "structure settles after deployment."
            ),
            "kapton_damping_n_m_s_per_rad": (
                "Viscous damping of each Kapton fold (2-1, 3-2, 1-4); the paper's folds are ideal."
            ),
            "stop_angle_rad": (
                "Deployment lockout: the chamfered panel edges of fold 4-3 meet this far before "
                "flat, so the real structure comes to rest slightly short of the flat sheet."
            ),
            "stop_stiffness_n_m_per_rad": (
                "Stiffness of the one-sided penalty contact at the lockout (stiff: the edges "
                "barely penetrate)."
            ),
            "stop_damping_n_m_s_per_rad": "Damping of the deployed-stop contact (impact losses).",
            "offload_line_length_m": (
                "Gravity-offload lines (one length per trial, all four panels): each panel hangs "
                "at its centre of mass from an anchor straight above its release position, "
                "counterweighted to the panel's weight (a ~1.83 m pendulum each, with gravity)."
            ),
            "gravity_m_per_s2": "Gravity in the laboratory, along -z of the Vicon world frame.",
            "rig_position_m": (
                "Nominal world position of the centre of mass at release (m); the Vicon origin "
                "is on the floor, z up."
            ),
            "rig_position_sd_m": "Scatter of the rig position per trial (m, per axis).",
            "rig_yaw_sd_rad": "Scatter of the structure's heading about world z per trial (rad).",
            "session_start_utc_s": (
                "Start of each orientation's test session (UNIX time, s): the bags carry "
                "realistic stamps, not zero-based ones."
            ),
            "trial_spacing_s": "Time between consecutive trials of a session (s), plus jitter.",
        }
    )


@dataclass(frozen=True)
class TrialTruth:
    """The truth parameters of one trial (SI units, names carry them)."""

    trial_id: str
    orientation: str
    index: int
    campaign_seed: int
    trial_seed: int
    initial_fold_rad: float
    tape_stiffness_scale: float
    tape_peak_to_steady: float
    closure_preload_from_rad: float
    closure_preload_stiffness_n_m_per_rad: float
    fold_4_3_damping_n_m_s_per_rad: float
    kapton_damping_n_m_s_per_rad: float
    stop_angle_rad: float
    stop_stiffness_n_m_per_rad: float
    stop_damping_n_m_s_per_rad: float
    offload_line_length_m: float
    gravity_m_per_s2: float
    rig_position_m: tuple[float, float, float]
    rig_yaw_rad: float
    release_time_s: float
    duration_s: float
    start_stamp_ns: int
    frame_rate_hz: float

    @property
    def n_frames(self) -> int:
        """Number of capture frames in the recording (before dropped frames are removed)."""
        return round(self.duration_s * self.frame_rate_hz)

    def to_dict(self) -> dict[str, Any]:
        """Plain YAML/JSON-able values (tuples become lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}

    @classmethod
    def from_dict(cls, values: dict[str, Any], source: str = "truth") -> TrialTruth:
        """Inverse of :meth:`to_dict`; ``source`` names the file in error messages."""
        names = {f.name for f in fields(cls)}
        missing = names - set(values)
        if missing:
            raise ValueError(f"{source}: missing truth parameters {sorted(missing)}")
        kwargs = {
            k: tuple(v) if isinstance(v, list) else v for k, v in values.items() if k in names
        }
        return cls(**kwargs)


def trial_id(orientation: str, index: int) -> str:
    """``cup_up_01`` style identifier (1-based index)."""
    return f"{orientation}_{index:02d}"


def trial_seed(campaign_seed: int, orientation: str, index: int) -> int:
    """The 64-bit seed of trial ``index`` (1-based) of ``orientation`` in a campaign."""
    if orientation not in ORIENTATIONS:
        raise ValueError(f"unknown orientation {orientation!r}; expected one of {ORIENTATIONS}")
    if index < 1:
        raise ValueError(f"trial index must be >= 1, got {index}")
    sequence = np.random.SeedSequence(
        entropy=campaign_seed, spawn_key=(ORIENTATIONS.index(orientation), index)
    )
    return int(sequence.generate_state(1, dtype=np.uint64)[0])


def physics_rng(seed: int) -> np.random.Generator:
    """The trial's physics and placement stream."""
    return np.random.default_rng([seed, 0])


def recording_rng(seed: int) -> np.random.Generator:
    """The trial's recording-artefact stream (noise, occlusions, dropped frames)."""
    return np.random.default_rng([seed, 1])


def sample_trial(
    orientation: str, index: int, campaign_seed: int, design: CampaignDesign | None = None
) -> TrialTruth:
    """Draw the truth parameters of one trial (deterministic in its arguments)."""
    design = design or CampaignDesign()
    seed = trial_seed(campaign_seed, orientation, index)
    rng = physics_rng(seed)
    fold = design.initial_fold_rad[orientation].draw(rng)
    stiffness = design.tape_stiffness_scale.draw(rng)
    damping = design.fold_4_3_damping_n_m_s_per_rad.draw(rng)
    kapton = design.kapton_damping_n_m_s_per_rad.draw(rng)
    line = design.offload_line_length_m.draw(rng)
    position = np.asarray(design.rig_position_m) + rng.normal(0.0, design.rig_position_sd_m, 3)
    yaw = float(rng.normal(0.0, design.rig_yaw_sd_rad))
    # The release falls on the truth integrator's 1 ms output grid, not on a camera frame.
    static = round(float(rng.uniform(*design.static_duration_s)), 3)
    # Stamps: the session start, the trial's slot and a jitter with a sub-frame part, so the
    # 100 Hz grid of one trial is not aligned with whole seconds.
    start_s = design.session_start_utc_s[orientation] + (index - 1) * design.trial_spacing_s
    start_ns = int(start_s * 1e9) + int(rng.integers(0, 60_000_000_000))
    return TrialTruth(
        trial_id=trial_id(orientation, index),
        orientation=orientation,
        index=index,
        campaign_seed=int(campaign_seed),
        trial_seed=seed,
        initial_fold_rad=fold,
        tape_stiffness_scale=stiffness,
        tape_peak_to_steady=design.tape_peak_to_steady,
        closure_preload_from_rad=design.closure_preload_from_rad,
        closure_preload_stiffness_n_m_per_rad=design.closure_preload_stiffness_n_m_per_rad,
        fold_4_3_damping_n_m_s_per_rad=damping,
        kapton_damping_n_m_s_per_rad=kapton,
        stop_angle_rad=design.stop_angle_rad,
        stop_stiffness_n_m_per_rad=design.stop_stiffness_n_m_per_rad,
        stop_damping_n_m_s_per_rad=design.stop_damping_n_m_s_per_rad,
        offload_line_length_m=line,
        gravity_m_per_s2=design.gravity_m_per_s2,
        rig_position_m=tuple(float(v) for v in position),  # type: ignore[arg-type]
        rig_yaw_rad=yaw,
        release_time_s=static,
        duration_s=static + design.deployment_duration_s,
        start_stamp_ns=start_ns,
        frame_rate_hz=design.frame_rate_hz,
    )


def sample_campaign(
    campaign_seed: int, trials_per_orientation: int, design: CampaignDesign | None = None
) -> list[TrialTruth]:
    """Cup-up trials 1..n, then cup-down trials 1..n."""
    if trials_per_orientation < 1:
        raise ValueError(f"need at least one trial per orientation, got {trials_per_orientation}")
    return [
        sample_trial(orientation, index, campaign_seed, design)
        for orientation in ORIENTATIONS
        for index in range(1, trials_per_orientation + 1)
    ]
