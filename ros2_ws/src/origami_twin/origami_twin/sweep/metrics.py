"""Per-run deployment metrics of a sweep row, from one simulated trajectory (SI).

Definitions (every name ends with its unit; NaN when undefined, e.g. a run that never deploys):

- ``deployment_time_s``: the engine's first-deployment event, ``|theta1| <= deploy_threshold``
  of fold 4-3 (:attr:`origami_sim.simulate.Trajectory.deployment_time`).
- ``peak_theta1_rad``, ``overshoot_rad``: fold 4-3 theta1 at the sample furthest in the
  deploying direction over the deployment window, and how far past deployed it went (>= 0),
  by :class:`origami_sim.compare.metrics.DeploymentTracker` (the comparator's definitions).
- ``peak_rate_rad_per_s``: the largest ``|d theta1 / dt|`` of fold 4-3.
- ``peak_kinetic_energy_J``: the largest kinetic energy of the four panels.
- ``energy_released_J``: the largest drop of the hinge strain energy from its value at release
  (the tapes' energy handed to the panels; a deployed stop's contact energy only adds).
- ``closure_gap_max_m``, ``closure_rotation_max_rad``: the largest loop-closure position gap
  and rotation misalignment at fold 3-2 (numerical health: ~0 with projection).
- ``final_theta1_rad``: fold 4-3 theta1 at the last sample.
"""

from __future__ import annotations

import math

import numpy as np
from origami_sim.compare.metrics import DeploymentTracker, MetricSettings
from origami_sim.simulate import Trajectory

METRICS = (
    "deployment_time_s",
    "peak_theta1_rad",
    "overshoot_rad",
    "peak_rate_rad_per_s",
    "peak_kinetic_energy_J",
    "energy_released_J",
    "closure_gap_max_m",
    "closure_rotation_max_rad",
    "final_theta1_rad",
)
"""Every metric a sweep can keep, in column order."""


def nan_metrics() -> dict[str, float]:
    """Every metric NaN (a run that produced no trajectory)."""
    return dict.fromkeys(METRICS, math.nan)


def deployment_metrics(traj: Trajectory, deploy_threshold_rad: float) -> dict[str, float]:
    """The metrics of one trajectory (see the module docstring)."""
    out = nan_metrics()
    if not len(traj):
        return out
    theta1 = traj.hinge_states()["fold_4_3/theta1"]
    rate = traj.hinge_rates()["fold_4_3/theta1"]
    tracker = DeploymentTracker(MetricSettings(deployment_threshold_rad=deploy_threshold_rad))
    for t, th in zip(traj.t, theta1, strict=True):
        tracker.add(round(float(t) * 1e9), float(th))
    energy = traj.hinge_energy
    dep = traj.deployment_time
    closure = traj.closure_summary()
    out.update(
        deployment_time_s=math.nan if dep is None else float(dep),
        peak_theta1_rad=float(tracker.peak_theta1_rad),
        overshoot_rad=float(tracker.overshoot_rad),
        peak_rate_rad_per_s=float(np.max(np.abs(rate))),
        peak_kinetic_energy_J=float(np.max(traj.samples.kinetic)),
        energy_released_J=float(energy[0] - np.min(energy)),
        closure_gap_max_m=closure["max_gap_m"],
        closure_rotation_max_rad=closure["max_rotation_rad"],
        final_theta1_rad=float(theta1[-1]),
    )
    return out
