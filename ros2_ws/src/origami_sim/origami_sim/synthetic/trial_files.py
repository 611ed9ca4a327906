"""One synthetic trial on disk: the rosbag2 bag, its SYNTHETIC label and its truth file.

Layout of a trial directory (itself the rosbag2 bag)::

    <trial_id>/metadata.yaml      rosbag2 metadata v9; custom_data carries the SYNTHETIC label
    <trial_id>/<trial_id>_0.mcap  the recorded topics, exactly the contract's measured topics
    <trial_id>/truth.yaml         machine-readable truth: parameters, artefacts, derived values

The label lives in the bag's ``custom_data`` (not on an extra topic) so that every consumer of
the contract's topics sees exactly what a Vicon recording holds.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.convert import new_message, to_message, typestore
from origami_msgs_py.samples import PanelPose, Pose

from origami_sim.synthetic.recording import CaptureFrame
from origami_sim.synthetic.rigs import MSGTYPES, RigVariant

TRUTH_FILE = "truth.yaml"
LABEL_KEY = "synthetic"
"""custom_data key whose value is ``"true"`` in every synthetic bag."""
MESSAGE_SPACING_NS = 20_000
"""Log-time spacing of the messages of one frame (ns): the driver publishes them in turn."""


def write_bag(
    path: Path, frames: list[CaptureFrame], subject: str = contract.SUBJECT
) -> dict[str, int]:
    """Write the captured frames to a new mcap bag at ``path``; return per-topic counts."""
    with ContractBagWriter(path, subject=subject) as writer:
        # Connections in contract order, so every bag lists its topics the same way.
        for spec in contract.measured_topics(subject):
            writer.connection(spec.name, spec.msgtype, spec.qos)
        for frame in frames:
            for n, pose in enumerate(frame.poses):
                writer.write(pose, log_time_ns=frame.log_time_ns + n * MESSAGE_SPACING_NS)
            if frame.markers.visible.any():
                writer.write(
                    frame.markers,
                    log_time_ns=frame.log_time_ns + len(frame.poses) * MESSAGE_SPACING_NS,
                )
        counts = dict(writer.counts)
    return counts


def label_bag(path: Path, custom_data: dict[str, str]) -> None:
    """Put ``custom_data`` (strings) into the bag's metadata.yaml (rosbag2 >= v6 field)."""
    meta_path = path / "metadata.yaml"
    meta = yaml.safe_load(meta_path.read_text())
    info = meta["rosbag2_bagfile_information"]
    info["custom_data"] = {str(k): str(v) for k, v in custom_data.items()}
    meta_path.write_text(yaml.safe_dump(meta, sort_keys=False))


def write_truth(path: Path, truth: dict[str, Any]) -> Path:
    """Write the truth file into the trial directory; return its path."""
    target = path / TRUTH_FILE
    target.write_text(
        "# SYNTHETIC trial: machine-readable truth written by origami_sim.synthetic.\n"
        + yaml.safe_dump(truth, sort_keys=False)
    )
    return target


def read_truth(path: Path) -> dict[str, Any]:
    """The truth file of a trial directory (clear error if absent or malformed)."""
    target = Path(path) / TRUTH_FILE
    if not target.is_file():
        raise FileNotFoundError(f"{target}: no truth file (is {path} a synthetic trial?)")
    data = yaml.safe_load(target.read_text())
    if not isinstance(data, dict) or "parameters" not in data:
        raise ValueError(f"{target}: not a synthetic truth file (no 'parameters' mapping)")
    return data


def read_label(path: Path) -> dict[str, str]:
    """The bag's ``custom_data`` (empty when it has none); rosbags has no public accessor."""
    meta_path = Path(path) / "metadata.yaml"
    if not meta_path.is_file():
        raise FileNotFoundError(f"{meta_path}: no rosbag2 metadata (is {path} a bag?)")
    info = (yaml.safe_load(meta_path.read_text()) or {}).get("rosbag2_bagfile_information", {})
    return dict(info.get("custom_data") or {})


def label_for(truth: dict[str, Any]) -> dict[str, str]:
    """The custom_data label of a trial: SYNTHETIC, generator, seeds and the truth as JSON."""
    params = truth["parameters"]
    return {
        LABEL_KEY: "true",
        "synthetic_notice": truth["notice"],
        "generator": truth["generator"],
        "regenerate": truth["regenerate"],
        "trial_id": params["trial_id"],
        "campaign_seed": str(params["campaign_seed"]),
        "trial_seed": str(params["trial_seed"]),
        "truth_model": truth["truth_model"]["name"],
        "truth_json": json.dumps(truth, sort_keys=True, separators=(",", ":")),
    }


def write_variant_bag(path: Path, frames: list[CaptureFrame], variant: RigVariant) -> dict[str, int]:
    """Write the captured frames as another rig records them (:mod:`.rigs`); per-topic counts.

    ``transform``: one ``TransformStamped`` per panel on ``/vicon/<subject>/<segment>`` (child
    frame ``vicon/<subject>/<segment>``) plus the labelled markers; ``tf``: one ``TFMessage`` per
    frame on ``/tf`` with every panel seen (child frames ``<subject>/<segment>``, parent
    ``world``); ``pose``: one ``PoseStamped`` per panel on ``/vrpn_mocap/<tracker>/pose``.
    """
    msgtype = MSGTYPES[variant.message]
    with ContractBagWriter(path) as writer:
        for panel in contract.PANELS:
            writer.connection(variant.topic(panel), msgtype, contract.STREAM_QOS)
        if variant.message == "transform":
            writer.connection(contract.MARKERS.name, contract.MARKERS.msgtype, contract.MARKERS.qos)
        for frame in frames:
            log_ns = frame.log_time_ns
            if variant.message == "tf":
                transforms = [
                    _stamped(pose.stamp_ns, variant.child_frame(pose.panel), pose.pose)
                    for pose in frame.poses
                ]
                if transforms:
                    message = new_message("tf2_msgs/msg/TFMessage", transforms=transforms)
                    writer.write_raw("/tf", msgtype, log_ns, _cdr(message, msgtype))
            for n, pose in enumerate(frame.poses if variant.message != "tf" else ()):
                topic = variant.topic(pose.panel)
                if variant.message == "pose":
                    message = new_message(
                        msgtype,
                        header=_stamped(pose.stamp_ns, "", pose.pose).header,
                        pose=new_message(
                            "geometry_msgs/msg/Pose",
                            position=new_message(
                                "geometry_msgs/msg/Point",
                                **dict(zip("xyz", map(float, pose.pose.translation), strict=True)),
                            ),
                            orientation=_stamped(pose.stamp_ns, "", pose.pose).transform.rotation,
                        ),
                    )
                else:
                    subject, segment = variant.subject_segment(pose.panel)
                    message = _stamped(pose.stamp_ns, f"vicon/{subject}/{segment}", pose.pose)
                writer.write_raw(
                    topic, msgtype, log_ns + n * MESSAGE_SPACING_NS, _cdr(message, msgtype)
                )
            if variant.message == "transform" and frame.markers.visible.any():
                writer.write(frame.markers, log_time_ns=log_ns + 4 * MESSAGE_SPACING_NS)
        counts = dict(writer.counts)
    return counts


def _stamped(stamp_ns: int, child: str, pose: Pose) -> Any:
    """A ``TransformStamped`` in ``world`` (the contract's converter, another child frame)."""
    message = to_message(PanelPose(stamp_ns, "P1", pose))
    message.child_frame_id = child
    return message


def _cdr(message: Any, msgtype: str) -> bytes:
    return bytes(typestore().serialize_cdr(message, msgtype))
