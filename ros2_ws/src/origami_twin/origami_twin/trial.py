"""One trial compared in one process, without DDS: what the three nodes do, as function calls.

For a recorded trial bag: read the measured streams with the contract's bag helpers; derive the
measured hinge states from the panel poses with the model's hinge frames (as ``vicon_replay``
does when the bag holds none) and find the clamp release with the replay's detector; simulate
from the measured state at release with the simulator's ROS-free API, starting at the release
stamp with P4's measured pose (as ``origami_sim`` does with ``initial_state:=measured``), and
encode each output sample exactly as the simulator node publishes it; then feed both streams
through a :class:`~origami_sim.compare.session.ComparisonSession`.

A diverging prediction is kept up to the divergence and reported in :attr:`TrialResult.error`.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import read_samples
from origami_msgs_py.convert import Sample, deserialize, from_message
from origami_msgs_py.provenance import Provenance
from origami_msgs_py.samples import HingeStates, PanelPose, Pose
from origami_sim.compare.geometry import geometry_from_model
from origami_sim.compare.rerun_log import RerunLog
from origami_sim.compare.session import ComparisonSession, SessionSettings, in_contract_order
from origami_sim.hinges.registry import default_hinge_set
from origami_sim.measured.release import ReleaseDetector, relative_coordinates
from origami_sim.model.hinge_states import hinge_states_from_panel_poses
from origami_sim.model.prototype import PrototypeModel, load_model
from origami_sim.predicted_streams import predicted_messages, sample_stamp_ns
from origami_sim.simulate import DivergenceError, SimOptions, Simulation
from scipy.spatial.transform import Rotation

ORIENTATIONS = ("cup_up", "cup_down")


class TrialError(ValueError):
    """A bag that cannot be compared (no panel poses, no release); the text names the bag."""


@dataclass
class TrialResult:
    """The comparison of one trial."""

    name: str
    orientation: str
    metrics: dict[str, float]
    release_state: dict[str, float] = field(default_factory=dict)
    synthetic: bool = False
    error: str | None = None
    provenance: dict[str, str] = field(default_factory=dict)
    """:class:`~origami_msgs_py.provenance.Provenance` fields of the comparison."""


@dataclass
class MeasuredTrial:
    """A bag's measured streams in stamp order, with the hinge states and the release."""

    samples: list[tuple[str, Sample]]
    release_ns: int
    release_state: HingeStates
    root_pose: Pose
    end_ns: int


def orientation_of(bag: Path) -> str:
    """``cup_up`` / ``cup_down`` from the bag's custom_data or its name, else ``unknown``."""
    meta = bag / "metadata.yaml"
    if meta.is_file():
        info = (yaml.safe_load(meta.read_text()) or {}).get("rosbag2_bagfile_information", {})
        custom = dict(info.get("custom_data") or {})
        truth = json.loads(custom.get("truth_json", "{}") or "{}")
        value = custom.get("orientation") or truth.get("parameters", {}).get("orientation")
        if value:
            return str(value).replace("-", "_")
    name = bag.name.replace("-", "_")
    return next((o for o in ORIENTATIONS if o in name), "unknown")


def is_synthetic(bag: Path) -> bool:
    """Whether the bag's metadata labels it as synthetic (custom_data ``synthetic: "true"``)."""
    meta = bag / "metadata.yaml"
    if not meta.is_file():
        return False
    info = (yaml.safe_load(meta.read_text()) or {}).get("rosbag2_bagfile_information", {})
    return str((info.get("custom_data") or {}).get("synthetic", "")).lower() == "true"


def _frames(
    samples: list[tuple[str, Sample]], subject: str
) -> Iterator[tuple[int, dict[str, Pose]]]:
    """Complete capture frames: every panel's pose at one stamp."""
    panels = {contract.panel_pose_topic(p, subject).name: p for p in contract.PANELS}
    pending: dict[int, dict[str, Pose]] = {}
    for topic, sample in samples:
        if topic in panels and isinstance(sample, PanelPose) and sample.pose.is_valid:
            frame = pending.setdefault(sample.stamp_ns, {})
            frame[panels[topic]] = sample.pose
            if len(frame) == len(contract.PANELS):
                yield sample.stamp_ns, pending.pop(sample.stamp_ns)


def _body_pose(pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    return Rotation.from_quat(pose.quaternion).as_matrix(), pose.translation


def read_measured(
    bag: Path, model: PrototypeModel, variant: str, subject: str = contract.SUBJECT
) -> MeasuredTrial:
    """The measured side of a trial, as ``vicon_replay`` would publish it."""
    try:
        samples = [(topic, sample) for topic, _, sample in read_samples(bag)]
    except Exception as exc:  # rosbags raises several types; name the bag
        raise TrialError(f"{bag}: cannot read the bag ({exc})") from exc
    samples.sort(key=lambda item: item[1].stamp_ns)
    recorded = any(t == contract.MEASURED_HINGE_STATES.name for t, _ in samples)
    detector = ReleaseDetector()
    derived: list[tuple[str, Sample]] = []
    frames: dict[int, dict[str, Pose]] = {}
    release = None
    for stamp, frame in _frames(samples, subject):
        frames[stamp] = frame
        if not recorded:
            states = hinge_states_from_panel_poses(
                model, {p: _body_pose(pose) for p, pose in frame.items()}, variant
            )
            derived.append(
                (contract.MEASURED_HINGE_STATES.name, HingeStates(stamp, list(states.values())))
            )
        if release is None:
            release = detector.update(stamp, relative_coordinates(frame, "P4"))
    if not frames:
        raise TrialError(f"{bag}: no complete frame of the four panel poses")
    recorded_release = [s for t, s in samples if t == contract.RELEASE.name]
    if recorded_release:
        release_ns = recorded_release[0].stamp_ns
    elif release is not None:
        release_ns = release.stamp_ns
    else:
        raise TrialError(f"{bag}: no clamp release detected (the structure never moves)")
    merged = sorted(samples + derived, key=lambda item: item[1].stamp_ns)
    hinge = [s for t, s in merged if t == contract.MEASURED_HINGE_STATES.name]
    nearest = min(hinge, key=lambda s: abs(s.stamp_ns - release_ns))
    assert isinstance(nearest, HingeStates)
    root_stamp = min(frames, key=lambda stamp: abs(stamp - release_ns))
    return MeasuredTrial(
        samples=merged,
        release_ns=release_ns,
        release_state=HingeStates(release_ns, in_contract_order(nearest)),
        root_pose=frames[root_stamp]["P4"],
        end_ns=max(s.stamp_ns for _, s in merged),
    )


def predict(
    measured: MeasuredTrial,
    model: PrototypeModel,
    variant: str,
    hinge_set: str | None,
    options: SimOptions,
) -> tuple[list[tuple[str, Sample]], str | None]:
    """Predicted samples from the release to the end of the bag, and the divergence if any."""
    state = dict(zip(contract.HINGE_STATES, measured.release_state.position, strict=True))
    options.duration = (measured.end_ns - measured.release_ns) * 1e-9
    sim = Simulation.from_hinge_states(
        state,
        variant=variant,
        hinge_set=hinge_set,
        options=options,
        model=model,
        root_pose=_body_pose(measured.root_pose),
    )
    error = None
    try:
        sim.run()
    except DivergenceError as exc:
        error = str(exc)
    trajectory = sim.trajectory()
    out: list[tuple[str, Sample]] = []
    work_at_start = float(trajectory.samples.hinge_work[0]) if len(trajectory) else 0.0
    for k in range(len(trajectory)):
        stamp = sample_stamp_ns(measured.release_ns, k, options.output_rate)
        for encoded in predicted_messages(trajectory, k, stamp, work_at_start):
            message = deserialize(encoded.data, encoded.msgtype)
            pose = encoded.msgtype.endswith("TransformStamped")
            panel = encoded.topic.rsplit("/", 1)[-1] if pose else None
            out.append((encoded.topic, from_message(message, encoded.msgtype, panel=panel)))
    return out, error


def compare_trial(
    bag: str | Path,
    *,
    model: PrototypeModel | None = None,
    variant: str = "4dof",
    hinge_set: str | None = None,
    options: SimOptions | None = None,
    settings: SessionSettings | None = None,
    rrd: Path | None = None,
) -> TrialResult:
    """Compare one trial bag against the model (see the module docstring)."""
    bag = Path(bag)
    model = model or load_model()
    provenance = Provenance.of_trial(
        bag, model=model.source, hinge_set=hinge_set or f"{default_hinge_set()} (default)"
    )
    measured = read_measured(bag, model, variant)
    predicted, error = predict(measured, model, variant, hinge_set, options or SimOptions())
    log = None
    if rrd:
        log = RerunLog(
            rrd,
            geometry=geometry_from_model(model, variant),
            recording_name=bag.name,
            provenance=provenance,
        )
    session = ComparisonSession(settings, log)
    session.on_sample(contract.RELEASE.name, measured.release_state)
    for topic, sample in sorted(measured.samples + predicted, key=lambda item: item[1].stamp_ns):
        session.on_sample(topic, sample)
    session.finish()
    if log:
        log.close()
    return TrialResult(
        name=bag.name,
        orientation=orientation_of(bag),
        metrics=session.values(),
        release_state=dict(
            zip(contract.HINGE_STATES, measured.release_state.position.tolist(), strict=True)
        ),
        synthetic=is_synthetic(bag),
        error=error,
        provenance=provenance.as_dict(),
    )
