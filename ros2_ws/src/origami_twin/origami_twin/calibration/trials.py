"""A recorded trial as the calibration sees it: measured hinge states on the capture grid.

:func:`load_trial` reads a bag with the batch comparison's measured side
(:func:`origami_twin.trial.read_measured`: hinge states derived from the panel poses,
the clamp release), puts the states on the bag's own 100 Hz stamps (s since the detected
release; a dropped frame is a NaN row, never interpolated), estimates the measurement noise of
every state from the clamped segment before the release, and reads the rig description (gravity,
offload lines) from the bag's ``truth.yaml`` when there is one. A trial that never deploys or a
bag with no release is refused with a :class:`TrialRefusedError` naming the reason.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_msgs_py import contract
from origami_msgs_py.samples import HingeStates, PanelPose
from origami_sim.compare.metrics import MetricSettings
from origami_sim.model.prototype import PrototypeModel, load_model
from scipy.spatial.transform import Rotation

from origami_twin.trial import TrialError, orientation_of, read_measured

DEPLOY_THRESHOLD_RAD = MetricSettings().deployment_threshold_rad
"""Fold 4-3 within this of deployed counts as deployed (the comparator's definition, rad)."""
NOISE_FLOOR = {"angle": np.radians(0.02), "length": 2e-5}
"""Smallest accepted noise sigma (rad, m): a quiet pre-release segment does not make a state
infinitely trusted (model error at that scale is always present)."""


class TrialRefusedError(ValueError):
    """A trial the calibration cannot use; the message names the bag and the reason."""


@dataclass
class CalibrationTrial:
    """One trial's measured data on its capture grid (SI).

    Attributes:
        name: trial name (the bag directory's name).
        orientation: ``cup_up``, ``cup_down`` or ``unknown``.
        bag: the bag directory.
        sha256: checksum of the bag's files (name-sorted), for provenance.
        t: (n,) capture stamps in s since the detected release (negative before it).
        measured: (n, 7) contract hinge states (rad, m); NaN rows for dropped frames.
        sigma: (7,) noise standard deviation per state (rad, m), from the clamped segment.
        release_s: detected release, s since the first stamp (for the record).
        release_state: contract hinge state -> value at the detected release (rad, m).
        root_pose: P4's measured (axes 3x3, origin m) in world at the release.
        gravity_m_per_s2: the rig's gravity along world -z, or None (free-floating, no rig file).
        offload_line_length_m: the rig's offload lines (m), None when unknown or absent.
        truth: the synthetic truth parameters when the bag carries them (to score a fit).
        deploy_threshold_rad: the deployment definition (rad).
        panel_positions: (n, 4, 3) measured origins of the panels
            :data:`origami_msgs_py.contract.PANELS` in world (m) on ``t``; NaN where a panel has
            no pose (occluded, dropped frame); None when not read.
    """

    name: str
    orientation: str
    bag: Path
    sha256: str
    t: np.ndarray
    measured: np.ndarray
    sigma: np.ndarray
    release_s: float
    release_state: dict[str, float]
    root_pose: tuple[np.ndarray, np.ndarray]
    gravity_m_per_s2: float | None
    offload_line_length_m: float | None
    truth: dict[str, Any] = field(default_factory=dict)
    deploy_threshold_rad: float = DEPLOY_THRESHOLD_RAD
    panel_positions: np.ndarray | None = None

    @property
    def deployment_time(self) -> float:
        """Measured deployment time (s after the detected release); NaN if the data end first
        (never for a loaded bag: :func:`load_trial` refuses trials that never deploy)."""
        value = deployment_time(self.t, self.measured[:, 0], self.deploy_threshold_rad)
        return float("nan") if value is None else value

    @property
    def initial_fold(self) -> float:
        """Measured fold 4-3 angle at the release (rad, pi flat-folded)."""
        return abs(self.release_state["fold_4_3/theta1"])


def deployment_time(t: np.ndarray, theta1: np.ndarray, threshold_rad: float) -> float | None:
    """First time (s) after 0 at which ``|theta1|`` comes within ``threshold_rad`` of deployed,
    linearly interpolated between samples (NaN samples skipped), or None."""
    ok = np.isfinite(theta1) & (t >= 0)
    t, y = t[ok], np.abs(theta1[ok])
    hit = np.nonzero(y <= threshold_rad)[0]
    if not hit.size:
        return None
    k = int(hit[0])
    if k == 0:
        return float(t[0])
    y0, y1 = y[k - 1], y[k]
    return float(t[k - 1] + (t[k] - t[k - 1]) * (y0 - threshold_rad) / (y0 - y1))


def bag_checksum(bag: Path) -> str:
    """sha256 over the bag directory's files in name order (name and content)."""
    digest = hashlib.sha256()
    files = sorted(p for p in bag.rglob("*") if p.is_file()) if bag.is_dir() else [bag]
    for path in files:
        digest.update(path.name.encode())
        with path.open("rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                digest.update(block)
    return digest.hexdigest()


def _rig(bag: Path) -> tuple[float | None, float | None, dict[str, Any]]:
    """(gravity m/s², offload line length m, truth parameters) from ``truth.yaml``, if any."""
    path = bag / "truth.yaml"
    if not path.is_file():
        return None, None, {}
    try:
        doc = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as err:
        raise TrialRefusedError(f"{path}: not valid YAML: {err}") from err
    params = dict(doc.get("parameters") or {})
    derived = dict(doc.get("derived") or {})
    truth = {**params, **{k: derived[k] for k in ("deployment_time_s", "release_stamp_ns")
                          if k in derived}}
    gravity = params.get("gravity_m_per_s2")
    line = params.get("offload_line_length_m")
    return (None if gravity is None else float(gravity),
            None if line is None else float(line), truth)


def load_trial(bag: str | Path, model: PrototypeModel | None = None) -> CalibrationTrial:
    """Read one trial bag for calibration (see the module docstring).

    Raises:
        TrialRefusedError: unreadable bag, no panel poses, no release, or no deployment.
    """
    bag = Path(bag)
    model = model or load_model()
    try:
        measured = read_measured(bag, model, "4dof")
    except TrialError as err:
        raise TrialRefusedError(f"refused: {err}") from err
    states = [s for topic, s in measured.samples if topic == contract.MEASURED_HINGE_STATES.name]
    states = [s for s in states if isinstance(s, HingeStates)]
    stamps = np.array(sorted({s.stamp_ns for s in states}), dtype=np.int64)
    period = np.median(np.diff(stamps)) if stamps.size > 1 else 1e7
    grid = np.arange(stamps[0], stamps[-1] + period / 2, period).astype(np.int64)
    values = np.full((grid.size, len(contract.HINGE_STATES)), np.nan)
    for s in states:
        k = int(np.rint((s.stamp_ns - grid[0]) / period))
        values[k] = np.asarray(s.position, float)
    positions = np.full((grid.size, len(contract.PANELS), 3), np.nan)
    for _, s in measured.samples:
        if isinstance(s, PanelPose) and s.panel in contract.PANELS:
            k = int(np.rint((s.stamp_ns - grid[0]) / period))
            if 0 <= k < grid.size:
                positions[k, contract.PANELS.index(s.panel)] = s.pose.translation
    release_ns = measured.start.stamp_ns
    t = (grid - release_ns) * 1e-9
    quiet = (t < -0.02) & np.all(np.isfinite(values), axis=1)
    if quiet.sum() < 5:
        raise TrialRefusedError(f"refused: {bag}: fewer than 5 clamped frames before the release "
                           "to estimate the measurement noise")
    before = values[quiet]
    mad = 1.4826 * np.median(np.abs(before - np.median(before, axis=0)), axis=0)
    floor = np.array([NOISE_FLOOR["length" if "delta" in n else "angle"]
                      for n in contract.HINGE_STATES])
    sigma = np.maximum(mad, floor)
    if deployment_time(t, values[:, 0], DEPLOY_THRESHOLD_RAD) is None:
        raise TrialRefusedError(
            f"refused: {bag}: the trial never deploys (fold 4-3 never comes within "
            f"{np.degrees(DEPLOY_THRESHOLD_RAD):g} deg of deployed after the release), so its "
            "deployment cannot calibrate the hinge")
    gravity, line, truth = _rig(bag)
    pose = measured.start.root_pose
    if pose is None:
        raise TrialRefusedError(f"refused: {bag}: no pose of the root panel P4 at the release")
    release_state = {name: float(measured.start.states[name]) for name in contract.HINGE_STATES}
    return CalibrationTrial(
        name=bag.name, orientation=orientation_of(bag), bag=bag, sha256=bag_checksum(bag),
        t=t, measured=values, sigma=sigma, release_s=float((release_ns - grid[0]) * 1e-9),
        release_state=release_state,
        root_pose=(Rotation.from_quat(pose.quaternion).as_matrix(), np.asarray(pose.translation)),
        gravity_m_per_s2=gravity, offload_line_length_m=line, truth=truth,
        panel_positions=positions,
    )
