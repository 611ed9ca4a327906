"""The Vicon recording emulator: truth panel motion in, what vicon_bridge would have recorded out.

Per capture frame ``k`` (stamp ``start + k / rate``, exact camera clock):

1. each target's world position is the truth panel pose applied to its panel-frame position,
   plus white reconstruction noise (isotropic normal, :attr:`RecordingDesign.marker_noise_sd_m`);
2. occluded targets (a few intervals of consecutive frames per trial) are left out;
3. each panel's segment pose is the least-squares fit of its visible targets
   (:func:`~origami_sim.model.rigid_fit.fit_rigid`), as Tracker computes it, and
   is not published when fewer than three targets are seen;
4. a dropped frame (the driver missed it) is absent from every topic;
5. the recorder logs each message a small, jittered transport latency after its stamp.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py import contract
from origami_msgs_py.samples import MarkerFrame, PanelPose, Pose
from scipy.spatial.transform import Rotation

from origami_sim.model.rigid_fit import FitRefusedError, fit_rigid
from origami_sim.synthetic.markers import MarkerLayout

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RecordingDesign:
    """Recording artefacts, SI units; each has its reason in ``doc``."""

    marker_noise_sd_m: float = 5.0e-5
    occlusions: tuple[int, float] = (2, 2.0)
    occlusion_frames: tuple[int, int] = (3, 30)
    dropped_frames: tuple[int, float] = (1, 1.0)
    edge_guard_frames: int = 5
    log_latency_s: tuple[float, float] = (0.4e-3, 1.6e-3)
    doc: dict[str, str] = field(
        default_factory=lambda: {
            "marker_noise_sd_m": (
                "Per-axis standard deviation of a target's reconstructed position (m): 0.05 mm, "
                "below the 60 um per-camera error since 10 cameras see each target."
            ),
            "occlusions": (
                "Occlusion events per trial: the first number plus a Poisson draw with the "
                "second as mean; each hides one target."
            ),
            "occlusion_frames": "Length of one occlusion event, uniform in frames (inclusive).",
            "dropped_frames": (
                "Frames the driver drops per trial (the first number plus a Poisson draw with "
                "the second as mean): absent from every topic."
            ),
            "edge_guard_frames": "No frame is dropped within this many frames of either end.",
            "log_latency_s": (
                "Recorder log time minus header stamp, uniform in this range (s): transport "
                "latency of the driver's messages."
            ),
        }
    )


@dataclass(frozen=True)
class Occlusion:
    """One target hidden over frames ``first..last`` (inclusive)."""

    label: str
    first: int
    last: int


@dataclass(frozen=True)
class RecordingPlan:
    """The artefacts of one trial, drawn before the recording is made."""

    occlusions: tuple[Occlusion, ...]
    dropped_frames: tuple[int, ...]

    def to_dict(self) -> dict[str, list]:
        """Plain YAML-able values."""
        return {
            "occlusions": [[o.label, o.first, o.last] for o in self.occlusions],
            "dropped_frames": list(self.dropped_frames),
        }


def draw_plan(
    rng: np.random.Generator, layout: MarkerLayout, n_frames: int, design: RecordingDesign
) -> RecordingPlan:
    """Draw the occlusion intervals and dropped frames of one trial."""
    n_occ = design.occlusions[0] + int(rng.poisson(design.occlusions[1]))
    occlusions = []
    for _ in range(n_occ):
        label = layout.labels[int(rng.integers(len(layout.labels)))]
        length = int(rng.integers(design.occlusion_frames[0], design.occlusion_frames[1] + 1))
        first = int(rng.integers(0, max(1, n_frames - length)))
        occlusions.append(Occlusion(label, first, min(first + length - 1, n_frames - 1)))
    n_drop = design.dropped_frames[0] + int(rng.poisson(design.dropped_frames[1]))
    guard = design.edge_guard_frames
    candidates = np.arange(guard, n_frames - guard)
    dropped = rng.choice(candidates, size=min(n_drop, candidates.size), replace=False)
    return RecordingPlan(tuple(occlusions), tuple(sorted(int(k) for k in dropped)))


@dataclass
class CaptureFrame:
    """What the driver published for one camera frame."""

    index: int
    log_time_ns: int
    markers: MarkerFrame
    poses: list[PanelPose]


def frame_stamps_ns(start_stamp_ns: int, n_frames: int, frame_rate_hz: float) -> NDArray[np.int64]:
    """Header stamps (ns) of frames ``0..n-1`` on the exact camera clock."""
    period_ns = round(1e9 / frame_rate_hz)
    return start_stamp_ns + period_ns * np.arange(n_frames, dtype=np.int64)


def record(
    rotations: FloatArray,
    translations: FloatArray,
    stamps_ns: NDArray[np.int64],
    layout: MarkerLayout,
    plan: RecordingPlan,
    rng: np.random.Generator,
    design: RecordingDesign,
    subject: str = contract.SUBJECT,
) -> list[CaptureFrame]:
    """Emulate the Vicon recording of a truth trajectory.

    Args:
        rotations: (n_frames, 4, 3, 3) truth panel-to-world rotations, panels in contract order.
        translations: (n_frames, 4, 3) truth panel origins in world (m).
        stamps_ns: (n_frames,) header stamps (ns).
        layout: the targets on the panels.
        plan: occlusions and dropped frames.
        rng: the trial's recording stream (noise and latency are drawn from it).
        design: noise and latency levels.
        subject: Vicon subject name.

    Returns:
        The published frames in stamp order (dropped frames left out).
    """
    n_frames = stamps_ns.shape[0]
    if rotations.shape != (n_frames, len(contract.PANELS), 3, 3) or translations.shape != (
        n_frames,
        len(contract.PANELS),
        3,
    ):
        raise ValueError(
            f"truth poses must be ({n_frames}, 4, 3, 3) and ({n_frames}, 4, 3), got "
            f"{rotations.shape} and {translations.shape}"
        )
    panel_of = np.array([contract.PANELS.index(p) for p in layout.panels])
    # Truth target positions in world, then noise: drawn for every frame (also dropped ones) so
    # the noise of a frame does not depend on the plan.
    world = (
        np.einsum("fmij,mj->fmi", rotations[:, panel_of], layout.positions)
        + translations[:, panel_of]
    )
    world = world + rng.normal(0.0, design.marker_noise_sd_m, world.shape)
    latency_ns = (rng.uniform(*design.log_latency_s, n_frames) * 1e9).astype(np.int64)
    for occ in plan.occlusions:
        world[occ.first : occ.last + 1, layout.labels.index(occ.label)] = np.nan
    dropped = set(plan.dropped_frames)
    frames: list[CaptureFrame] = []
    for k in range(n_frames):
        if k in dropped:
            continue
        stamp = int(stamps_ns[k])
        poses = []
        for p_index, panel in enumerate(contract.PANELS):
            mask = panel_of == p_index
            try:
                fit = fit_rigid(layout.positions[mask], world[k, mask])
            except FitRefusedError:
                continue  # too few or collinear markers: no pose this frame, as Tracker does
            quaternion = Rotation.from_matrix(fit.rotation).as_quat(canonical=True)
            poses.append(PanelPose(stamp, panel, Pose(fit.translation, quaternion), subject=subject))
        frames.append(
            CaptureFrame(
                index=k,
                log_time_ns=stamp + int(latency_ns[k]),
                markers=MarkerFrame(stamp, layout.labels, world[k]),
                poses=poses,
            )
        )
    return frames
