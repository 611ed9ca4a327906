"""A rig's recordings as bags: segment tracks for the registration, conversion to the contract.

- :func:`read_segment_tracks`: every segment pose of a bag the rig description maps (any of
  ``TransformStamped``, ``PoseStamped``, ``/tf`` child frames, labelled markers), per model
  panel, for :func:`vicon_replay.registration.register_segments`.
- :func:`contract_poses`: one recorded message (CDR bytes) -> the contract's ``PanelPose``
  samples of the model panels it carries (what a replay node publishes and derives from);
- :func:`read_contract_samples`: a whole trial's model panel poses as contract samples (what
  ``origami_campaign --rig`` measures);
- :func:`convert_to_contract`: a new bag in the contract's layout: the MODEL panel frames
  (stored registration applied) as ``TransformStamped`` on ``/vicon/<subject>/P1..P4``, which
  every tool of the suite (``vicon_replay``, ``origami_campaign``, the demo) accepts unchanged.
  Offline, with rosbags, which decodes ``tf2_msgs`` although rclpy cannot publish it here.
- :func:`register_rig` / :func:`registered_rig`: the rig with a registration from a trial's own
  motion (``vicon_register``; the replay, campaign and demo when the rig stores none), its sector
  angle compared with the model's and the registered first frame checked plausible
  (:mod:`vicon_replay.plausibility`).

Bags are opened with :class:`origami_msgs_py.bagio.Bag` (rosbag2 sqlite3/mcap, ROS 1); its typed
errors pass through. A bag whose topics do not match the rig raises
:class:`~vicon_replay.rig.TopicMapError` naming what was expected and what was found.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.bagio import Bag
from origami_msgs_py.convert import deserialize
from origami_msgs_py.samples import PanelPose
from origami_sim.model.hinge_states import hinge_states_from_panel_poses
from origami_sim.synthetic.trial_files import label_bag

from vicon_replay.plausibility import check_frame, check_release_state
from vicon_replay.registration import (
    Registration,
    RegistrationError,
    SegmentTrack,
    apply,
    register_segments,
)
from vicon_replay.rig import Rig, TopicMapError

SECTOR_ANGLE_TOLERANCE_DEG = 0.5
"""Largest accepted |measured - model| sector angle (deg) before a registration is refused."""
REGISTRATION_METHOD = "SARA fold axes, SCoRE vertex, Miura rest (Ehrig 2006/2007)"

CONVERTED_KEY = "converted_from"
"""custom_data key of a converted bag: the source bag and the rig description."""


def _check(rig: Rig, bag: Bag) -> None:
    found = {name: info.msgtype for name, info in bag.topics.items()}
    rig.check_topics(found, str(bag.path))


def read_segment_tracks(path: str | Path, rig: Rig) -> dict[str, SegmentTrack]:
    """Per model panel, its recorded segment poses (stamps ns, R, p in world).

    A stamp recorded twice for a panel keeps the first pose. Raises
    :class:`~vicon_replay.rig.TopicMapError` when a mapped topic, type or ``/tf`` child frame
    is absent, or a mapped panel has no valid pose at all.
    """
    stamps: dict[str, list[int]] = defaultdict(list)
    rotations: dict[str, list[np.ndarray]] = defaultdict(list)
    translations: dict[str, list[np.ndarray]] = defaultdict(list)
    child_frames: set[str] = set()
    with Bag(path) as bag:
        _check(rig, bag)
        types = rig.topics()
        for message in bag.messages(topics=set(types)):
            msgtype = types[message.topic]
            decoded = deserialize(message.data, msgtype)
            if msgtype == "tf2_msgs/msg/TFMessage":
                child_frames.update(t.child_frame_id.lstrip("/") for t in decoded.transforms)
            for panel, stamp, R, p in rig.segment_poses(message.topic, msgtype, decoded):
                stamps[panel].append(stamp)
                rotations[panel].append(R)
                translations[panel].append(p)
    if any(s.kind == "tf" for s in rig.panels.values()):
        rig.check_child_frames(child_frames, str(path))
    empty = [f"{p} ({rig.panels[p].describe()})" for p in rig.panels if not stamps[p]]
    if empty:
        raise TopicMapError(f"{path}: no valid pose recorded for {', '.join(empty)}")
    tracks = {}
    for panel in rig.panels:
        order = np.argsort(np.asarray(stamps[panel]), kind="stable")
        s = np.asarray(stamps[panel], dtype=np.int64)[order]
        keep = np.r_[True, np.diff(s) > 0]
        tracks[panel] = SegmentTrack(
            stamps_ns=s[keep],
            rotations=np.asarray(rotations[panel])[order][keep],
            translations=np.asarray(translations[panel])[order][keep],
        )
    return tracks


def read_contract_samples(
    path: str | Path, rig: Rig, subject: str = contract.SUBJECT
) -> list[tuple[str, PanelPose]]:
    """A trial's MODEL panel poses, ``(contract topic, sample)`` in log-time order.

    Only the rig's topics are read (a lab's other topics are not the contract's).

    Raises:
        TopicMapError: the bag lacks a mapped topic or type (naming expected and found).
        NotRegisteredError: the rig maps segment poses and holds no registration.
    """
    out = []
    with Bag(path) as bag:
        _check(rig, bag)
        types = rig.topics()
        for message in bag.messages(topics=set(types)):
            msgtype = types[message.topic]
            for sample in contract_poses(rig, message.topic, msgtype, message.data, subject):
                out.append((contract.panel_pose_topic(sample.panel, subject).name, sample))
    return out


def contract_poses(
    rig: Rig, topic: str, msgtype: str, data: bytes, subject: str = contract.SUBJECT
) -> list[PanelPose]:
    """The model panel poses one recorded message carries, as contract samples.

    ``PanelPose.panel`` is the model panel (P1..P4), ``subject`` that of the contract topics
    ``/vicon/<subject>/<panel>``; the stamps are the recorded header stamps. A topic the rig
    does not map gives nothing.

    Raises:
        NotRegisteredError: the rig maps segment poses and holds no registration.
    """
    if rig.topics().get(topic) != msgtype:
        return []
    decoded = deserialize(data, msgtype)
    return [
        PanelPose(stamp, panel, pose, subject=subject)
        for panel, stamp, pose in rig.map_message(topic, msgtype, decoded)
    ]


def convert_to_contract(
    source: str | Path, rig: Rig, target: str | Path, subject: str = contract.SUBJECT
) -> dict[str, int]:
    """Write ``target``: the model panel poses of ``source`` on ``/vicon/<subject>/P1..P4``.

    Each pose is logged at its recorded log time. The bag's ``custom_data`` says what it was
    converted from. Returns the per-topic message counts.

    Raises:
        TopicMapError: the source does not match the rig (see :func:`read_segment_tracks`).
        NotRegisteredError: the rig maps segment poses and holds no registration.
        FileExistsError: ``target`` exists.
    """
    target = Path(target)
    if target.exists():
        raise FileExistsError(f"{target} exists; choose a new directory for the converted bag")
    for panel in rig.panels:
        rig.transform(panel)  # fail before writing anything when not registered
    with Bag(source) as bag:
        _check(rig, bag)
        types = rig.topics()
        with ContractBagWriter(target, subject=subject) as writer:
            for spec in contract.measured_topics(subject):
                if spec.msgtype == "geometry_msgs/msg/TransformStamped":
                    writer.connection(spec.name, spec.msgtype, spec.qos)
            for message in bag.messages(topics=set(types)):
                msgtype = types[message.topic]
                for sample in contract_poses(rig, message.topic, msgtype, message.data, subject):
                    writer.write(sample, log_time_ns=message.stamp_ns)
            counts = dict(writer.counts)
    label_bag(target, {CONVERTED_KEY: str(Path(source).resolve()),
                    "rig": str(rig.source) if rig.source else rig.name})
    missing = [t for t, n in counts.items() if n == 0]
    if missing:
        raise TopicMapError(
            f"{source}: converted bag {target} has no pose on {missing}: the rig's topics "
            f"{sorted(types)} carried nothing for those panels"
        )
    return counts



class SectorAngleMismatchError(RegistrationError):
    """The measured sector angle differs from the model's by more than the tolerance."""


def first_frame(tracks: Mapping[str, SegmentTrack]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The segment poses ``(R, p)`` of the first stamp every panel has.

    Raises:
        RegistrationError: no stamp holds all four panels.
    """
    common = None
    for track in tracks.values():
        common = track.stamps_ns if common is None else np.intersect1d(common, track.stamps_ns)
    if common is None or common.size == 0:
        raise RegistrationError("no frame holds all four panels")
    out = {}
    for panel, track in tracks.items():
        k = int(np.searchsorted(track.stamps_ns, common[0]))
        out[panel] = (track.rotations[k], track.translations[k])
    return out


def check_registered_start(
    rig: Rig, registration: Registration, tracks: Mapping[str, SegmentTrack]
) -> dict[str, float]:
    """Hinge states (rad, m) of the first complete frame through ``registration``, checked
    plausible for the rig's model.

    Raises:
        ImplausibleStateError: panels not adjacent, offsets off the model, not folded.
    """
    model = rig.load_model()
    poses = {
        p: apply(registration.transforms[p], registration.mirrored, R, t)
        for p, (R, t) in first_frame(tracks).items()
    }
    check_frame(model, poses, rig.variant)
    states = hinge_states_from_panel_poses(model, poses, rig.variant)
    check_release_state(model, states, rig.variant)
    return states


def register_rig(
    path: str | Path,
    rig: Rig,
    *,
    tool: str,
    adopt_sector_angle: bool = False,
    sector_angle_tolerance_deg: float = SECTOR_ANGLE_TOLERANCE_DEG,
) -> tuple[Rig, dict[str, float]]:
    """The rig with a registration from the deployment recorded in ``path`` (not saved), and
    the registered first frame's hinge states (rad, m).

    Args:
        tool: Who registered (stored in the registration's provenance).
        adopt_sector_angle: A measured sector angle off the model's becomes the rig's model
            override instead of a refusal.
        sector_angle_tolerance_deg: Largest accepted |measured - model| (deg).

    Raises:
        TopicMapError: the bag does not match the rig.
        RegistrationError: the motion does not determine the transforms (a trial that never
            deployed); :class:`SectorAngleMismatchError` for a sector angle off the model's.
        ImplausibleStateError: the registered first frame is no folded stack of the model.
    """
    tracks = read_segment_tracks(path, rig)
    model = rig.load_model()
    registration = register_segments(tracks, model, reference_points=rig.reference_points())
    registration = replace(
        registration,
        provenance={
            "bag": str(Path(path).resolve()),
            "tool": tool,
            "created_utc": datetime.now(UTC).isoformat(timespec="seconds"),
            "method": REGISTRATION_METHOD,
        },
    )
    measured = float(np.degrees(registration.sector_angle_rad))
    nominal = float(np.degrees(model.alpha))
    if abs(measured - nominal) > sector_angle_tolerance_deg:
        if not adopt_sector_angle:
            raise SectorAngleMismatchError(
                f"{path}: sector angle measured {measured:.3f} deg, model {nominal:.3f} deg "
                f"(tolerance {sector_angle_tolerance_deg} deg): store the measured one in the "
                "rig (vicon_register --adopt-sector-angle) or fix the model file"
            )
        rig = replace(rig, sector_angle_deg=round(measured, 4))
    rig = rig.with_registration(registration)
    return rig, check_registered_start(rig, registration, tracks)


def registered_rig(path: str | Path, rig: Rig, tool: str) -> tuple[Rig, bool]:
    """``rig`` itself when it needs no registration or stores one, else :func:`register_rig`
    on ``path``; the flag says whether it was registered now (same errors)."""
    if not rig.needs_registration or rig.registration is not None:
        return rig, False
    return register_rig(path, rig, tool=tool)[0], True
