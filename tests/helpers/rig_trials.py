"""Recordings from other rigs with known answers, for the rig tests (SYNTHETIC, origami_synth).

Each variant is one trial of the synthetic campaign (seed 20200211, cup_down_01, shortened to
1.2 s after the release) recorded with the shipped recording artefacts (marker noise,
occlusions, dropped frames, transport latency) as another lab would; together they cover every
variant of issue #13: one subject per panel (Tracker), segment frames at the markers' centroid
with world-aligned axes (not the model's), the mirror layout, another sector angle (55 deg where
the model file says 60), ``/tf`` and ``PoseStamped``:

- ``tracker``: per-panel subjects, centroid frames, ``TransformStamped``;
- ``mirror_tf``: the mirror-image build, per-panel subjects, centroid frames, ``/tf`` only;
- ``sector_pose``: a 55 deg sector angle, centroid frames, ``PoseStamped`` (vrpn_mocap).

The rig descriptions written here hold the topic map (and the 55 deg build's measured sector
angle) but no registration: every tool must register from the motion.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.bagio import Bag
from origami_sim.model.prototype import PANELS
from origami_sim.synthetic.generator import generate_trial
from origami_sim.synthetic.rigs import RigVariant
from origami_sim.synthetic.trials import CampaignDesign, sample_trial
from scipy.spatial.transform import Rotation

VARIANTS = {
    "tracker": RigVariant(subjects="per_panel", segment_frames="centroid"),
    "mirror_tf": RigVariant(subjects="per_panel", segment_frames="centroid", mirror=True,
                            message="tf"),
    "sector_pose": RigVariant(segment_frames="centroid", sector_angle_deg=55.0, message="pose"),
}
KIND = {"transform": "TransformStamped", "tf": "tf", "pose": "PoseStamped"}
SEED = 20200211
DEPLOYMENT_S = 1.2

SEGMENT_TOLERANCE_M = 0.5e-3
SEGMENT_TOLERANCE_RAD = math.radians(0.2)
THETA1_TOLERANCE_RAD = math.radians(0.3)
INSTANT_TOLERANCE_S = 2e-3
"""Issue #13's Done-when tolerances."""


def make_trial(name: str, folder: Path) -> tuple[Path, dict[str, Any], Path]:
    """Trial ``name`` of :data:`VARIANTS` in ``folder/trials/``, its truth and its rig file
    (``folder/<name>.yaml``, unregistered)."""
    variant = VARIANTS[name]
    design = replace(CampaignDesign(), deployment_duration_s=DEPLOYMENT_S)
    truth = sample_trial("cup_down", 1, SEED, design)
    path = generate_trial(truth, folder / "trials", variant=variant)
    doc = yaml.safe_load((path / "truth.yaml").read_text())
    rig_doc = {
        "rig": name,
        "description": f"SYNTHETIC rig variant {name} (tests/helpers/rig_trials.py)",
        "model": {"sector_angle_deg": variant.sector_angle_deg},
        "panels": {
            p: {"type": KIND[variant.message], "topic": doc["rig_variant"]["topics"][p],
                **({"child_frame": doc["rig_variant"]["child_frames"][p]}
                   if variant.message == "tf" else {})}
            for p in PANELS
        },
    }
    rig_path = folder / f"{name}.yaml"
    rig_path.write_text(yaml.safe_dump(rig_doc, sort_keys=False))
    return path, doc, rig_path


def cut_trial(path: Path, target: Path, stop_ns: int) -> Path:
    """A copy of trial ``path`` holding only the messages logged before ``stop_ns``."""
    with Bag(path) as bag, ContractBagWriter(target) as writer:
        for message in bag.messages(stop_ns=stop_ns):
            writer.write_raw(message.topic, bag.topics[message.topic].msgtype, message.stamp_ns,
                             message.data)
    return target


def segment_errors(stored: dict[str, Any], doc: dict[str, Any]) -> dict[str, tuple[float, float]]:
    """Per panel, (translation m, rotation rad) between a stored registration
    (:meth:`Registration.to_dict`) and the truth's segment transforms."""
    assert stored["layout"] == ("mirror" if doc["rig_variant"]["mirror"] else "model")
    errors = {}
    for panel in PANELS:
        true = doc["rig_variant"]["segment_transforms"][panel]
        got = stored["segments"][panel]
        dt = float(np.linalg.norm(np.subtract(got["translation_m"], true["translation_m"])))
        dr = (Rotation.from_quat(true["quaternion_xyzw"]).inv()
              * Rotation.from_quat(got["quaternion_xyzw"])).magnitude()
        errors[panel] = (dt, float(dr))
    return errors


def assert_segments_match(stored: dict[str, Any], doc: dict[str, Any]) -> None:
    """The stored registration is within the Done-when tolerances of the truth."""
    for panel, (dt, dr) in segment_errors(stored, doc).items():
        assert dt < SEGMENT_TOLERANCE_M and dr < SEGMENT_TOLERANCE_RAD, (
            panel, dt * 1e3, math.degrees(dr)
        )
