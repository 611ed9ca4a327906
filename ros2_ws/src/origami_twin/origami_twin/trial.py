"""One trial compared in one process, without DDS: what the three nodes do, as function calls.

For a recorded trial bag: read the measured streams through the suite's one bag reader
(:func:`origami_msgs_py.bag.read_samples` over :class:`origami_msgs_py.bagio.Bag`: split bags,
bags without ``metadata.yaml``); run the one measured path over them
(:func:`origami_sim.measured.measurement.measure_trial`: the hinge states derived from the
panel poses with the model's hinge frames when the bag holds none, the clamp release and the
state then, exactly as ``vicon_replay`` does while it replays); simulate from the measured state
at release with the simulator's ROS-free API, starting at the release stamp with P4's measured
pose (as ``origami_sim`` does with ``initial_state:=measured``), and encode each output sample
exactly as the simulator node publishes it; then feed both streams through a
:class:`~origami_sim.compare.session.ComparisonSession`.

A diverging prediction is kept up to the divergence and reported in :attr:`TrialResult.error`.

With a rig description (:mod:`vicon_replay.rig`) the trial is read through it: the lab's
topics (TransformStamped, PoseStamped, ``/tf``, markers) become the MODEL panel frames
(:func:`vicon_replay.rig_bag.read_contract_samples`), registered with the rig's stored
registration or, when it stores none, one from the trial's own motion
(:func:`vicon_replay.rig_bag.registered_rig`); the rig names the model (sector angle override),
the variant and, when the bag does not say, the orientation. A measured state at release that
the model cannot start from is refused with the numbers
(:func:`vicon_replay.plausibility.check_release_state`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from origami_msgs_py import contract
from origami_msgs_py.bag import read_samples
from origami_msgs_py.bagio import Bag, BagError
from origami_msgs_py.convert import Sample, deserialize, from_message
from origami_msgs_py.provenance import Provenance
from origami_msgs_py.samples import HingeStates
from origami_sim.compare.geometry import geometry_from_model
from origami_sim.compare.rerun_log import RerunLog
from origami_sim.compare.session import ComparisonSession, SessionSettings
from origami_sim.hinges.registry import default_hinge_set
from origami_sim.measured.deriver import HingeStateDeriver
from origami_sim.measured.measurement import (
    MeasuredTrial,
    TrialMeasurementError,
    measure_trial,
)
from origami_sim.model.prototype import PrototypeModel, load_model
from origami_sim.predicted_streams import predicted_messages, sample_stamp_ns
from origami_sim.simulate import DivergenceError, SimOptions, Simulation
from vicon_replay.plausibility import ImplausibleStateError, check_release_state
from vicon_replay.registration import RegistrationError
from vicon_replay.rig import Rig, RigError
from vicon_replay.rig_bag import read_contract_samples, registered_rig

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
    registration: dict[str, Any] | None = None
    """The rig's segment registration used (:meth:`Registration.to_dict
    <vicon_replay.registration.Registration.to_dict>`, plus ``made_from_this_trial``)."""


def custom_data(bag: Path) -> dict[str, str]:
    """The bag's recorded ``custom_data`` (empty without ``metadata.yaml``), via the bag reader."""
    try:
        with Bag(bag) as opened:
            return dict(opened.metadata.custom_data) if opened.metadata else {}
    except BagError as exc:
        raise TrialError(f"{bag}: cannot read the bag ({exc})") from exc


def orientation_of(bag: Path, custom: dict[str, str] | None = None) -> str:
    """``cup_up`` / ``cup_down`` from the bag's custom_data or its name, else ``unknown``."""
    custom = custom_data(bag) if custom is None else custom
    truth = json.loads(custom.get("truth_json", "{}") or "{}")
    value = custom.get("orientation") or truth.get("parameters", {}).get("orientation")
    if value:
        return str(value).replace("-", "_")
    name = bag.name.replace("-", "_")
    return next((o for o in ORIENTATIONS if o in name), "unknown")


def is_synthetic(bag: Path, custom: dict[str, str] | None = None) -> bool:
    """Whether the bag's metadata labels it as synthetic (custom_data ``synthetic: "true"``)."""
    custom = custom_data(bag) if custom is None else custom
    return custom.get("synthetic", "").lower() == "true"


def read_measured(
    bag: Path,
    model: PrototypeModel,
    variant: str,
    subject: str = contract.SUBJECT,
    rig: Rig | None = None,
) -> MeasuredTrial:
    """The measured side of a trial, as ``vicon_replay`` would publish it (through ``rig``,
    registered, when given), its state at release checked plausible for ``model``."""
    try:
        if rig is None:
            samples = [(topic, sample) for topic, _, sample in read_samples(bag)]
        else:
            samples = read_contract_samples(bag, rig, subject)
    except RigError as exc:  # names the bag, the expected and the found topics
        raise TrialError(str(exc)) from exc
    except Exception as exc:  # rosbags raises several types; name the bag
        raise TrialError(f"{bag}: cannot read the bag ({exc})") from exc
    try:
        measured = measure_trial(samples, HingeStateDeriver(model, variant), subject)
    except TrialMeasurementError as exc:
        read = f" (read through rig {rig.name!r}: {_sources(rig)})" if rig is not None else ""
        raise TrialError(f"{bag}: {exc}{read}") from exc
    states = measured.start.states
    if all(name in states for name in PLAUSIBILITY_STATES):
        try:
            check_release_state(model, states, variant)
        except ImplausibleStateError as exc:
            raise TrialError(f"{bag}: {exc}") from exc
    return measured


PLAUSIBILITY_STATES = ("fold_4_3/theta1", "fold_4_3/delta2", "fold_4_3/delta3")
"""The hinge states :func:`~vicon_replay.plausibility.check_release_state` reads."""


def _sources(rig: Rig) -> str:
    return ", ".join(f"{p} {s.describe()}" for p, s in rig.panels.items())


def trial_rig(bag: Path, rig: Rig) -> tuple[Rig, bool]:
    """``rig`` registered for ``bag`` (stored, else from the trial's motion) and whether the
    registration was made now.

    Raises:
        TrialError: the bag does not match the rig, or its motion does not register it.
    """
    try:
        return registered_rig(bag, rig, "origami_campaign")
    except RigError as exc:
        raise TrialError(str(exc)) from exc
    except (RegistrationError, ImplausibleStateError) as exc:
        raise TrialError(f"{bag}: cannot register rig {rig.name!r}: {exc}") from exc


def predict(
    measured: MeasuredTrial,
    model: PrototypeModel,
    variant: str,
    hinge_set: str | None,
    options: SimOptions,
) -> tuple[list[tuple[str, Sample]], str | None]:
    """Predicted samples from the release to the end of the bag, and the divergence if any."""
    start = measured.start
    options.duration = (measured.end_ns - start.stamp_ns) * 1e-9
    sim = Simulation.from_hinge_states(
        start.states,
        variant=variant,
        hinge_set=hinge_set,
        options=options,
        model=model,
        rates=start.rates,
        root_pose=start.root_body_pose(),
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
        stamp = sample_stamp_ns(start.stamp_ns, k, options.output_rate)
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
    rig: Rig | None = None,
) -> TrialResult:
    """Compare one trial bag against the model (see the module docstring); with ``rig`` the
    model defaults to the rig's."""
    bag = Path(bag)
    registration = None
    if rig is not None:
        rig, made_now = trial_rig(bag, rig)
        if rig.registration is not None:
            registration = {**rig.registration.to_dict(), "made_from_this_trial": made_now}
        try:
            model = model or rig.load_model()
        except RigError as exc:
            raise TrialError(str(exc)) from exc
    model = model or load_model()
    provenance = Provenance.of_trial(
        bag, model=model.source, hinge_set=hinge_set or f"{default_hinge_set()} (default)"
    )
    measured = read_measured(bag, model, variant, rig=rig)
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
    release_state = release_sample(measured)
    session.on_sample(contract.RELEASE.name, release_state)
    for topic, sample in sorted(measured.samples + predicted, key=lambda item: item[1].stamp_ns):
        session.on_sample(topic, sample)
    session.finish()
    if log:
        log.close()
    custom = custom_data(bag)
    orientation = orientation_of(bag, custom)
    if orientation == "unknown" and rig is not None and rig.orientation:
        orientation = rig.orientation
    return TrialResult(
        name=bag.name,
        orientation=orientation,
        metrics=session.values(),
        release_state=dict(
            zip(contract.HINGE_STATES, release_state.position.tolist(), strict=True)
        ),
        synthetic=is_synthetic(bag, custom),
        error=error,
        provenance={
            **provenance.as_dict(),
            **({"rig": str(rig.source or rig.name)} if rig is not None else {}),
        },
        registration=registration,
    )


def release_sample(measured: MeasuredTrial) -> HingeStates:
    """The ``/measured/release`` sample of a trial: its stamp and the state then (contract
    order, NaN where not measured), as ``vicon_replay`` announces it."""
    states = measured.start.states
    return HingeStates(
        measured.start.stamp_ns, [states.get(name, math.nan) for name in contract.HINGE_STATES]
    )
