"""ROS-free: one sample of a simulated trajectory as the contract's predicted-topic samples.

:func:`predicted_messages` turns row ``k`` of a :class:`origami_sim.simulate.Trajectory` into
``(topic, msgtype, CDR bytes)`` triples for every predicted topic of
:mod:`origami_msgs_py.contract`: the four panel poses, the hinge states (position, velocity,
effort), the closure error and its rate, the root twist and the energy budget. The node only
publishes those bytes; a bag writer could store them unchanged.

Units and frames are the contract's: panel poses in ``world`` (m, unit quaternion x y z w),
hinge states in rad or m (rates rad/s or m/s, loads N·m or N), closure error in ``world``
(m, rad), root twist in the P4 body frame (m/s, rad/s), energies in J.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.convert import serialize
from origami_msgs_py.samples import Energy, HingeStates, PanelPose, Pose, Twist

from origami_sim.simulate import Trajectory


class NonFinitePredictionError(ValueError):
    """A predicted sample holds NaN or infinity: it must never be published."""


@dataclass(frozen=True)
class Encoded:
    """One serialized message ready to publish."""

    topic: str
    msgtype: str
    data: bytes


def sample_stamp_ns(t0_ns: int, index: int, rate_hz: float) -> int:
    """Stamp (ns) of output sample ``index``: ``t0 + index / rate``, rounded to the nanosecond."""
    return int(t0_ns) + round(index * 1e9 / rate_hz)


def hinge_strain_energy(traj: Trajectory, work_at_start: float) -> np.ndarray:
    """Hinge strain energy (J) per sample: the laws' potential, else minus the work done so far.

    ``work_at_start`` (J) is the hinge work of the run's initial state, so that a trajectory that
    is only a later slice of a run still reports energy relative to the run's start.
    """
    pot = traj.samples.hinge_potential
    if np.all(np.isfinite(pot)):
        return pot
    return work_at_start - traj.samples.hinge_work


def predicted_messages(
    traj: Trajectory,
    k: int,
    stamp_ns: int,
    work_at_start: float = 0.0,
    subject: str = contract.SUBJECT,
) -> list[Encoded]:
    """Every predicted-topic message of row ``k`` of ``traj``, stamped ``stamp_ns``.

    Raises:
        NonFinitePredictionError: any value of the row is not finite (the message names the
            stamp and the offending quantity).
    """
    s = traj.samples
    names = contract.HINGE_STATES
    q, qd, load = traj.hinge_states(), traj.hinge_rates(), traj.hinge_loads()
    nv = (traj.states.shape[1] - 1) // 2
    strain = float(hinge_strain_energy(traj, work_at_start)[k])
    checks = {
        "hinge states": [q[n][k] for n in names],
        "hinge rates": [qd[n][k] for n in names],
        "hinge loads": [load[n][k] for n in names],
        "panel poses": [s.position[k], s.rotation[k]],
        "closure error": [s.closure_pos[k], s.closure_vel[k]],
        "root twist": [traj.states[k, nv : nv + 6]],
        "energy": [s.kinetic[k], strain],
    }
    for what, values in checks.items():
        if not all(np.all(np.isfinite(v)) for v in values):
            raise NonFinitePredictionError(
                f"predicted {what} at stamp {stamp_ns} ns (t = {traj.t[k]:.6f} s) are not finite"
            )
    out: list[Encoded] = []
    for panel in contract.PANELS:
        position, quaternion = traj.panel_pose(panel)
        pose = PanelPose(
            stamp_ns, panel, Pose(position[k], quaternion[k]), subject, contract.PREDICTED_SOURCE
        )
        out.append(
            _encode(contract.panel_pose_topic(panel, subject, contract.PREDICTED_SOURCE), pose)
        )
    hinge = HingeStates(
        stamp_ns,
        position=[q[n][k] for n in names],
        velocity=[qd[n][k] for n in names],
        effort=[load[n][k] for n in names],
    )
    out.append(_encode(contract.PREDICTED_HINGE_STATES, hinge))
    closure = Twist(stamp_ns, s.closure_pos[k, :3], s.closure_pos[k, 3:])
    out.append(_encode(contract.PREDICTED_CONSTRAINT_VIOLATION, closure))
    closure_rate = Twist(stamp_ns, s.closure_vel[k, :3], s.closure_vel[k, 3:])
    out.append(_encode(contract.PREDICTED_CONSTRAINT_VIOLATION_RATE, closure_rate))
    # Root spatial velocity [omega, v] in root-body (P4) coordinates.
    root = Twist(
        stamp_ns,
        traj.states[k, nv + 3 : nv + 6],
        traj.states[k, nv : nv + 3],
        frame_id=contract.panel_child_frame("P4", subject, contract.PREDICTED_SOURCE),
    )
    out.append(_encode(contract.PREDICTED_ROOT_TWIST, root))
    out.append(_encode(contract.PREDICTED_ENERGY, Energy(stamp_ns, float(s.kinetic[k]), strain)))
    return out


def _encode(spec: contract.TopicSpec, sample: PanelPose | HingeStates | Twist | Energy) -> Encoded:
    return Encoded(spec.name, spec.msgtype, serialize(sample))
