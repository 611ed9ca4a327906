"""A rig's recordings as bags: segment tracks for the registration, conversion to the contract.

- :func:`read_segment_tracks`: every segment pose of a bag the rig description maps (any of
  ``TransformStamped``, ``PoseStamped``, ``/tf`` child frames, labelled markers), per model
  panel, for :func:`vicon_replay.registration.register_segments`.
- :func:`contract_poses`: one recorded message (CDR bytes) -> the contract's ``PanelPose``
  samples of the model panels it carries (what a replay node publishes and derives from);
- :func:`convert_to_contract`: a new bag in the contract's layout: the MODEL panel frames
  (stored registration applied) as ``TransformStamped`` on ``/vicon/<subject>/P1..P4``, which
  every tool of the suite (``vicon_replay``, ``origami_campaign``, the demo) accepts unchanged.
  Offline, with rosbags, which decodes ``tf2_msgs`` although rclpy cannot publish it here.

Bags are opened with :class:`origami_msgs_py.bagio.Bag` (rosbag2 sqlite3/mcap, ROS 1); its typed
errors pass through. A bag whose topics do not match the rig raises
:class:`~vicon_replay.rig.TopicMapError` naming what was expected and what was found.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.bagio import Bag
from origami_msgs_py.convert import deserialize
from origami_msgs_py.samples import PanelPose
from origami_sim.synthetic.trial_files import label_bag

from vicon_replay.registration import SegmentTrack
from vicon_replay.rig import Rig, TopicMapError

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

