"""Topic contract: every name, type, frame, unit, rate and QoS that crosses a process boundary.

Only standard interfaces from ``common_interfaces`` are used (no custom ``.msg``), so any ROS 2
tool can record, replay and plot the twin's streams. Measured panel poses follow the vicon_bridge
convention: one ``geometry_msgs/TransformStamped`` per tracked segment on
``/vicon/<subject>/<segment>``, metres, parent frame ``world``, child frame
``vicon/<subject>/<segment>``.

Units are SI (REP 103): metres, radians, seconds, newtons, newton-metres, joules. Where a
``sensor_msgs/JointState`` mixes angles and lengths, :data:`HINGE_STATE_UNITS` names the unit of
each entry.

This module is pure Python; :meth:`QosSpec.to_rclpy` imports rclpy lazily.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rosbags.interfaces import Qos

SUBJECT = "origami"
"""Default Vicon subject name of the test article."""

PANELS: tuple[str, ...] = ("P1", "P2", "P3", "P4")
"""Panel (Vicon segment) names; P4 is the model's root body."""

WORLD_FRAME = "world"
"""Inertial frame of the motion-capture volume (and of the simulation)."""

MEASURED_SOURCE = "vicon"
PREDICTED_SOURCE = "predicted"
"""Panel poses live on ``/<source>/<subject>/<panel>`` with child frame ``<source>/<subject>/<panel>``."""

HINGE_STATES: tuple[str, ...] = (
    "fold_4_3/theta1",
    "fold_4_3/theta2",
    "fold_4_3/delta2",
    "fold_4_3/delta3",
    "fold_2_1/angle",
    "fold_3_2/angle",
    "fold_1_4/angle",
)
"""Hinge-state names, in this order, on every hinge-state topic.

``fold_4_3/*`` is the tape-spring hinge state (theta: 1-2-3 Euler angles of A1 relative to A0;
delta: displacement of A1's origin from its deployed position, expressed in A0). The other three
are the Kapton fold angles (rotation of the outbound panel about the fold axis).
"""

HINGE_STATE_UNITS: dict[str, str] = {
    "fold_4_3/theta1": "rad",
    "fold_4_3/theta2": "rad",
    "fold_4_3/delta2": "m",
    "fold_4_3/delta3": "m",
    "fold_2_1/angle": "rad",
    "fold_3_2/angle": "rad",
    "fold_1_4/angle": "rad",
}

HINGE_LOAD_UNITS: dict[str, str] = {
    name: ("N" if unit == "m" else "N*m") for name, unit in HINGE_STATE_UNITS.items()
}
"""Unit of ``JointState.effort`` per hinge state (generalized load conjugate to the state)."""

CLOSURE_COMPONENTS: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")
"""Cut-joint closure error at fold 3-2: translation (m) then rotation (rad), in ``world``."""


@dataclass(frozen=True)
class QosSpec:
    """A QoS profile stated once and converted for rclpy or for a rosbag2 bag.

    Attributes:
        reliable: RELIABLE if true, else BEST_EFFORT.
        transient_local: TRANSIENT_LOCAL (latched) if true, else VOLATILE.
        depth: KEEP_LAST history depth.
    """

    reliable: bool
    transient_local: bool
    depth: int

    def for_reader(self) -> QosSpec:
        """This QoS with the history of a reader that must not lose the stream
        (:data:`BACKLOG_DEPTH`; matching is unchanged)."""
        return self._with_backlog()

    def for_writer(self) -> QosSpec:
        """This QoS with the history of a writer whose stream must reach a slow reader whole:
        a reliable KEEP_LAST writer overwrites what a reader has not yet acknowledged once its
        history is full, so a stream's writer keeps :data:`BACKLOG_DEPTH` too. A latched topic
        keeps its depth: a late joiner gets what it latches, not a backlog."""
        return self if self.transient_local else self._with_backlog()

    def _with_backlog(self) -> QosSpec:
        return QosSpec(self.reliable, self.transient_local, max(self.depth, BACKLOG_DEPTH))

    def to_rclpy(self) -> Any:
        """The equivalent ``rclpy.qos.QoSProfile``."""
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=self.depth,
            reliability=ReliabilityPolicy.RELIABLE
            if self.reliable
            else ReliabilityPolicy.BEST_EFFORT,
            durability=(
                DurabilityPolicy.TRANSIENT_LOCAL
                if self.transient_local
                else DurabilityPolicy.VOLATILE
            ),
        )

    def to_rosbags(self) -> Qos:
        """The equivalent ``rosbags.interfaces.Qos``, as recorded in a bag's offered profiles."""
        from rosbags.interfaces import (
            Qos,
            QosDurability,
            QosHistory,
            QosLiveliness,
            QosReliability,
            QosTime,
        )

        infinite = QosTime(sec=9223372036, nsec=854775807)
        return Qos(
            history=QosHistory.KEEP_LAST,
            depth=self.depth,
            reliability=QosReliability.RELIABLE if self.reliable else QosReliability.BEST_EFFORT,
            durability=(
                QosDurability.TRANSIENT_LOCAL if self.transient_local else QosDurability.VOLATILE
            ),
            deadline=infinite,
            lifespan=infinite,
            liveliness=QosLiveliness.AUTOMATIC,
            liveliness_lease_duration=infinite,
            avoid_ros_namespace_conventions=False,
        )


BACKLOG_DEPTH = 5000
"""History of both ends of a stream that must not be lost (the replay's and the simulator's
writers, the comparator's and a test probe's readers): a burst (fast replay, a busy CPU) or a
stalled reader waits here instead of overwriting unread or unacknowledged samples (50 s of a
100 Hz stream; with depth 100 a comparator starved at load 8 lost 38 of 301 hinge states).
Depth does not affect QoS matching."""


STREAM_QOS = QosSpec(reliable=True, transient_local=False, depth=100)
"""100 Hz data streams: reliable so that recorders and the comparator lose nothing."""

LATCHED_QOS = QosSpec(reliable=True, transient_local=True, depth=1)
"""One-off announcements (release instant, final metrics) that late joiners must still get."""

CLOCK_QOS = QosSpec(reliable=True, transient_local=False, depth=10)
"""``/clock``: reliable publishers also match rclpy's best-effort time-source subscription."""


@dataclass(frozen=True)
class TopicSpec:
    """One row of the topic table.

    Attributes:
        name: Topic name (absolute; remappable at run time).
        msgtype: ROS 2 interface name, e.g. ``geometry_msgs/msg/TransformStamped``.
        frame_id: ``header.frame_id`` the publisher sets ("" where the message has no header).
        units: Units of the payload.
        rate_hz: Nominal publish rate, or ``None`` for event-driven topics.
        qos: QoS profile publishers and subscribers use.
        description: What the topic carries.
    """

    name: str
    msgtype: str
    frame_id: str
    units: str
    rate_hz: float | None
    qos: QosSpec
    description: str


def panel_pose_topic(
    panel: str, subject: str = SUBJECT, source: str = MEASURED_SOURCE
) -> TopicSpec:
    """The topic of one panel pose: measured (vicon_bridge layout) or predicted."""
    what = "Measured" if source == MEASURED_SOURCE else "Predicted"
    return TopicSpec(
        name=f"/{source}/{subject}/{panel}",
        msgtype="geometry_msgs/msg/TransformStamped",
        frame_id=WORLD_FRAME,
        units="m; unit quaternion",
        rate_hz=100.0,
        qos=STREAM_QOS,
        description=(
            f"{what} pose of panel {panel} (child frame {panel_child_frame(panel, subject, source)}) "
            "in world. Invalid samples are not published."
        ),
    )


def panel_child_frame(panel: str, subject: str = SUBJECT, source: str = MEASURED_SOURCE) -> str:
    """Child frame id of a panel pose, as vicon_bridge names it (``vicon/<subject>/<panel>``)."""
    return f"{source}/{subject}/{panel}"


MARKER_LIFETIME_NS = 20_000_000
"""Lifetime of every ``visualization_msgs/Marker`` the suite publishes: two frames at 100 Hz
(in the viewer's clock, bag time under ``use_sim_time``), so a marker that is occluded, or a
panel that is no longer known, vanishes at the next frame but one instead of freezing."""

MARKERS = TopicSpec(
    name="/vicon/markers",
    msgtype="visualization_msgs/msg/MarkerArray",
    frame_id=WORLD_FRAME,
    units="m",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description=(
        "Labelled markers of one frame: one SPHERE marker each, ns = subject, text = label, "
        "id = index of the label in the frame's label list, lifetime 20 ms (two frames); "
        "occluded markers are left out and so vanish."
    ),
)


def panel_mesh_topic(source: str = MEASURED_SOURCE) -> TopicSpec:
    """The ``MarkerArray`` of the measured (``vicon``) or predicted panels as meshes."""
    what, name = (
        ("Measured", "/measured/panel_meshes")
        if source == MEASURED_SOURCE
        else ("Predicted", "/predicted/panel_meshes")
    )
    return TopicSpec(
        name=name,
        msgtype="visualization_msgs/msg/MarkerArray",
        frame_id=WORLD_FRAME,
        units="m",
        rate_hz=100.0,
        qos=STREAM_QOS,
        description=(
            f"{what} panels for RViz / Foxglove (panel_markers node): one TRIANGLE_LIST marker "
            "per panel, the model file's outline in the panel frame, pose = the panel pose, "
            "ns = the panel's child frame, colour of the suite palette, lifetime 20 ms."
        ),
    )


MEASURED_PANEL_MESHES = panel_mesh_topic(MEASURED_SOURCE)
PREDICTED_PANEL_MESHES = panel_mesh_topic(PREDICTED_SOURCE)

MEASURED_HINGE_STATES = TopicSpec(
    name="/measured/hinge_states",
    msgtype="sensor_msgs/msg/JointState",
    frame_id=WORLD_FRAME,
    units="position: theta1, theta2, fold angles rad; delta2, delta3 m. velocity: rad/s, m/s",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="Hinge states derived from the measured panel poses with the model's hinge frames.",
)

RELEASE = TopicSpec(
    name="/measured/release",
    msgtype="sensor_msgs/msg/JointState",
    frame_id=WORLD_FRAME,
    units="theta1, theta2, fold angles rad; delta2, delta3 m",
    rate_hz=None,
    qos=LATCHED_QOS,
    description="Latched: the clamp-release instant (header.stamp) and the measured state then.",
)

PREDICTED_HINGE_STATES = TopicSpec(
    name="/predicted/hinge_states",
    msgtype="sensor_msgs/msg/JointState",
    frame_id=WORLD_FRAME,
    units="position rad or m, velocity rad/s or m/s, effort N·m (angles) or N (deltas)",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="Predicted hinge states, rates and hinge loads.",
)

PREDICTED_CONSTRAINT_VIOLATION = TopicSpec(
    name="/predicted/constraint_violation",
    msgtype="geometry_msgs/msg/TwistStamped",
    frame_id=WORLD_FRAME,
    units="linear m, angular rad",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="Position-level closure error of the cut joint at fold 3-2.",
)

PREDICTED_CONSTRAINT_VIOLATION_RATE = TopicSpec(
    name="/predicted/constraint_violation_rate",
    msgtype="geometry_msgs/msg/TwistStamped",
    frame_id=WORLD_FRAME,
    units="linear m/s, angular rad/s",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="Velocity-level closure error of the cut joint at fold 3-2.",
)

PREDICTED_ROOT_TWIST = TopicSpec(
    name="/predicted/root_twist",
    msgtype="geometry_msgs/msg/TwistStamped",
    frame_id=panel_child_frame("P4", SUBJECT, PREDICTED_SOURCE),
    units="linear m/s, angular rad/s",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="Root body (P4) velocity expressed in the P4 body frame.",
)

PREDICTED_ENERGY = TopicSpec(
    name="/predicted/energy",
    msgtype="geometry_msgs/msg/Vector3Stamped",
    frame_id=WORLD_FRAME,
    units="J",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="x = kinetic energy, y = hinge strain energy (or work of hinge loads), z = total.",
)

RESIDUALS = TopicSpec(
    name="/comparison/residuals",
    msgtype="sensor_msgs/msg/JointState",
    frame_id=WORLD_FRAME,
    units="theta1, theta2, fold angles rad; delta2, delta3 m",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="Measured minus predicted hinge state, per paired sample (position field).",
)

POSE_ERRORS = TopicSpec(
    name="/comparison/pose_errors",
    msgtype="sensor_msgs/msg/JointState",
    frame_id=WORLD_FRAME,
    units="<panel>/position m, <panel>/orientation rad",
    rate_hz=100.0,
    qos=STREAM_QOS,
    description="Per panel: distance between measured and predicted origins, and rotation angle.",
)

METRICS = TopicSpec(
    name="/comparison/metrics",
    msgtype="diagnostic_msgs/msg/DiagnosticArray",
    frame_id=WORLD_FRAME,
    units="unit in each key's name (e.g. deployment_time_s)",
    rate_hz=None,
    qos=LATCHED_QOS,
    description="Online metrics: deployment times, peaks, overshoot, RMSE and max error per state.",
)

CLOCK = TopicSpec(
    name="/clock",
    msgtype="rosgraph_msgs/msg/Clock",
    frame_id="",
    units="s, ns",
    rate_hz=100.0,
    qos=CLOCK_QOS,
    description="Bag time published by vicon_replay (configurable rate).",
)

READINESS = TopicSpec(
    name="/origami/readiness",
    msgtype="diagnostic_msgs/msg/DiagnosticStatus",
    frame_id="",
    units="counts of matched endpoints",
    rate_hz=None,
    qos=QosSpec(reliable=True, transient_local=True, depth=1),
    description=(
        "Latched, one per node: the DDS-matched count of each of its publishers and subscriptions"
        " (values `pub <topic>` / `sub <topic>`), so a paused replay is resumed only once both"
        " sides of every stream have matched."
    ),
)
GRAPH_TOPICS: tuple[TopicSpec, ...] = (CLOCK, READINESS)
"""Topics of the graph's machinery, carrying no measured or predicted sample."""


def measured_topics(subject: str = SUBJECT) -> tuple[TopicSpec, ...]:
    """Topics a Vicon recording of the test article holds (panel poses and markers)."""
    return (*(panel_pose_topic(p, subject) for p in PANELS), MARKERS)


def predicted_panel_topics(subject: str = SUBJECT) -> tuple[TopicSpec, ...]:
    """Predicted panel-pose topics, one per panel."""
    return tuple(panel_pose_topic(p, subject, PREDICTED_SOURCE) for p in PANELS)


PREDICTED_TOPICS: tuple[TopicSpec, ...] = (
    PREDICTED_HINGE_STATES,
    PREDICTED_CONSTRAINT_VIOLATION,
    PREDICTED_CONSTRAINT_VIOLATION_RATE,
    PREDICTED_ROOT_TWIST,
    PREDICTED_ENERGY,
)

COMPARISON_TOPICS: tuple[TopicSpec, ...] = (RESIDUALS, POSE_ERRORS, METRICS)

VIEWER_TOPICS: tuple[TopicSpec, ...] = (MEASURED_PANEL_MESHES, PREDICTED_PANEL_MESHES)
"""What the ``panel_markers`` node publishes for RViz and Foxglove."""


def all_topics(subject: str = SUBJECT) -> tuple[TopicSpec, ...]:
    """Every topic of the contract, in the order of the README's table."""
    return (
        *measured_topics(subject),
        MEASURED_HINGE_STATES,
        RELEASE,
        *predicted_panel_topics(subject),
        *PREDICTED_TOPICS,
        *COMPARISON_TOPICS,
        *VIEWER_TOPICS,
        *GRAPH_TOPICS,
    )


def topic_by_name(name: str, subject: str = SUBJECT) -> TopicSpec:
    """Look a topic up by name; ``KeyError`` names the unknown topic."""
    for spec in all_topics(subject):
        if spec.name == name:
            return spec
    raise KeyError(f"{name!r} is not a topic of the origami twin contract")
