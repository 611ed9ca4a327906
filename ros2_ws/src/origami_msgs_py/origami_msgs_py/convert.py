"""Converters between the contract's data classes and ROS 2 messages.

One path serves bags and live topics alike: a sample becomes a ``rosbags`` message object
(:func:`to_message`), which serializes to the CDR bytes a rosbag2 bag stores and rclpy publishes
(:func:`serialize`); :func:`to_rclpy` turns those bytes into the rclpy message class. Reading is
duck-typed: :func:`from_message` accepts a rosbags or an rclpy message, since both expose the
same field names.

Never published: a NaN or non-unit pose (:class:`InvalidSampleError`), or an occluded marker
(left out of the ``MarkerArray``). Every marker carries
:data:`~origami_msgs_py.contract.MARKER_LIFETIME_NS`, so what is no longer sent vanishes.
"""

from __future__ import annotations

import importlib
import importlib.util
import re
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore

from origami_msgs_py import contract
from origami_msgs_py.samples import (
    Energy,
    HingeStates,
    MarkerFrame,
    Metrics,
    PanelMeshes,
    PanelPose,
    Pose,
    Twist,
)

Sample = PanelPose | MarkerFrame | HingeStates | Twist | Energy | Metrics | PanelMeshes

MARKER_DIAMETER_M = 0.014
"""Diameter of the retro-reflective targets (14 mm), used as the marker sphere scale."""
SPHERE, TRIANGLE_LIST, ADD = 2, 11, 0
"""``visualization_msgs/Marker`` type and action constants used here."""


class InvalidSampleError(ValueError):
    """A sample that must not be published (NaN, non-unit quaternion, wrong shape)."""


@cache
def typestore() -> Typestore:
    """The ROS 2 Jazzy type store shared by every converter and bag helper."""
    return get_typestore(Stores.ROS2_JAZZY)


def new_message(msgtype: str, **fields: Any) -> Any:
    """A rosbags message of ``msgtype`` with every field defaulted (0, "", empty) except ``fields``."""
    cls, makers = _field_makers(msgtype)
    for name, make in makers:
        if name not in fields:
            fields[name] = make()
    return cls(**fields)


@cache
def _field_makers(msgtype: str) -> tuple[type, tuple[tuple[str, Callable[[], Any]], ...]]:
    """The class of ``msgtype`` and a default-value factory per field (cached: hot path)."""
    store = typestore()
    _, defs = store.fielddefs[msgtype]
    return store.types[msgtype], tuple((name, _default_factory(desc)) for name, desc in defs)


def _default_factory(desc: tuple[Any, Any]) -> Callable[[], Any]:
    kind, detail = int(desc[0]), desc[1]
    if kind == 1:  # base type: immutable default
        value: Any = "" if detail[0] == "string" else (False if detail[0] == "bool" else 0)
        return lambda: value
    if kind == 2:  # nested message
        return lambda: new_message(detail)
    (sub_kind, sub_detail), length = detail
    numeric = int(sub_kind) == 1 and sub_detail[0] not in ("string", "bool")
    if kind == 3:  # fixed-size array
        if numeric:
            return lambda: np.zeros(length, dtype=_NUMPY[sub_detail[0]])
        element = _default_factory((sub_kind, sub_detail))
        return lambda: [element() for _ in range(length)]
    if numeric:  # sequence
        return lambda: np.zeros(0, dtype=_NUMPY[sub_detail[0]])
    return list


_NUMPY = {
    "float64": np.float64,
    "float32": np.float32,
    "int8": np.int8,
    "uint8": np.uint8,
    "int16": np.int16,
    "uint16": np.uint16,
    "int32": np.int32,
    "uint32": np.uint32,
    "int64": np.int64,
    "uint64": np.uint64,
    "byte": np.uint8,
    "char": np.uint8,
    "octet": np.uint8,
}


def stamp_to_ns(stamp: Any) -> int:
    """``builtin_interfaces/Time`` (rosbags or rclpy) to integer nanoseconds."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def ns_to_stamp(stamp_ns: int) -> Any:
    """Integer nanoseconds to a rosbags ``builtin_interfaces/msg/Time``."""
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    return new_message("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)


def _header(stamp_ns: int, frame_id: str) -> Any:
    return new_message("std_msgs/msg/Header", stamp=ns_to_stamp(stamp_ns), frame_id=frame_id)


def _vector3(msgtype: str, values: np.ndarray) -> Any:
    x, y, z = (float(v) for v in values)
    return new_message(msgtype, x=x, y=y, z=z)


def _quaternion(q: np.ndarray) -> Any:
    x, y, z, w = (float(v) for v in q)
    return new_message("geometry_msgs/msg/Quaternion", x=x, y=y, z=z, w=w)


def _checked_pose(pose: Pose, what: str) -> Pose:
    if not pose.is_valid:
        raise InvalidSampleError(
            f"{what}: not a valid pose (translation {pose.translation}, quaternion "
            f"{pose.quaternion}); invalid samples are dropped, never published"
        )
    return pose


def _transform_stamped(stamp_ns: int, child: str, pose: Pose) -> Any:
    return new_message(
        "geometry_msgs/msg/TransformStamped",
        header=_header(stamp_ns, contract.WORLD_FRAME),
        child_frame_id=child,
        transform=new_message(
            "geometry_msgs/msg/Transform",
            translation=_vector3("geometry_msgs/msg/Vector3", pose.translation),
            rotation=_quaternion(pose.quaternion),
        ),
    )


def _pose_from_transform(transform: Any) -> Pose:
    t, r = transform.translation, transform.rotation
    return Pose(translation=[t.x, t.y, t.z], quaternion=[r.x, r.y, r.z, r.w])


def _joint_state(states: HingeStates, frame_id: str) -> Any:
    return new_message(
        "sensor_msgs/msg/JointState",
        header=_header(states.stamp_ns, frame_id),
        name=list(states.names),
        position=np.asarray(states.position, dtype=np.float64),
        velocity=np.asarray(states.velocity, dtype=np.float64),
        effort=np.asarray(states.effort, dtype=np.float64),
    )


def to_message(sample: Sample) -> Any:
    """The rosbags message of ``sample``'s topic type (see :func:`msgtype_of`)."""
    match sample:
        case PanelPose():
            pose = _checked_pose(sample.pose, f"panel {sample.panel}")
            child = contract.panel_child_frame(sample.panel, sample.subject, sample.source)
            return _transform_stamped(sample.stamp_ns, child, pose)
        case MarkerFrame():
            return _marker_array(sample)
        case PanelMeshes():
            return _mesh_array(sample)
        case HingeStates():
            if not np.all(np.isfinite(sample.position)):
                raise InvalidSampleError(f"hinge states at {sample.stamp_ns} ns hold NaN")
            return _joint_state(sample, contract.WORLD_FRAME)
        case Twist():
            return new_message(
                "geometry_msgs/msg/TwistStamped",
                header=_header(sample.stamp_ns, sample.frame_id),
                twist=new_message(
                    "geometry_msgs/msg/Twist",
                    linear=_vector3("geometry_msgs/msg/Vector3", sample.linear),
                    angular=_vector3("geometry_msgs/msg/Vector3", sample.angular),
                ),
            )
        case Energy():
            return new_message(
                "geometry_msgs/msg/Vector3Stamped",
                header=_header(sample.stamp_ns, contract.WORLD_FRAME),
                vector=_vector3(
                    "geometry_msgs/msg/Vector3",
                    np.array([sample.kinetic, sample.strain, sample.total]),
                ),
            )
        case Metrics():
            values = [
                new_message("diagnostic_msgs/msg/KeyValue", key=key, value=repr(float(value)))
                for key, value in sample.values.items()
            ]
            status = new_message(
                "diagnostic_msgs/msg/DiagnosticStatus", name=sample.name, values=values
            )
            return new_message(
                "diagnostic_msgs/msg/DiagnosticArray",
                header=_header(sample.stamp_ns, contract.WORLD_FRAME),
                status=[status],
            )
    raise TypeError(f"no contract message for {type(sample).__name__}")


def _marker_array(frame: MarkerFrame) -> Any:
    # Fields every marker of the frame shares are built once and referenced by each marker.
    header = _header(frame.stamp_ns, contract.WORLD_FRAME)
    orientation = _quaternion(np.array([0.0, 0.0, 0.0, 1.0]))
    scale = _vector3("geometry_msgs/msg/Vector3", np.full(3, MARKER_DIAMETER_M))
    color = new_message("std_msgs/msg/ColorRGBA", r=0.9, g=0.9, b=0.9, a=1.0)
    lifetime = _lifetime()
    markers = []
    for index in np.flatnonzero(frame.visible):  # occluded: absent from the array, never a zero
        subject, _, name = frame.labels[index].rpartition(":")
        position = _vector3("geometry_msgs/msg/Point", frame.positions[index])
        markers.append(
            new_message(
                "visualization_msgs/msg/Marker",
                header=header,
                ns=subject,
                id=int(index),
                type=SPHERE,
                action=ADD,
                pose=new_message("geometry_msgs/msg/Pose", position=position, orientation=orientation),
                scale=scale,
                color=color,
                lifetime=lifetime,
                text=name,
            )
        )
    # An all-occluded frame gives an empty array (no stamp): publishers skip it.
    return new_message("visualization_msgs/msg/MarkerArray", markers=markers)


def _lifetime() -> Any:
    sec, nanosec = divmod(contract.MARKER_LIFETIME_NS, 1_000_000_000)
    return new_message("builtin_interfaces/msg/Duration", sec=sec, nanosec=nanosec)


def _mesh_array(meshes: PanelMeshes) -> Any:
    """One TRIANGLE_LIST marker per panel: vertices in the panel frame, pose = panel pose."""
    header = _header(meshes.stamp_ns, contract.WORLD_FRAME)
    r, g, b, a = (c / 255.0 for c in meshes.color)
    color = new_message("std_msgs/msg/ColorRGBA", r=r, g=g, b=b, a=a)
    unit = _vector3("geometry_msgs/msg/Vector3", np.ones(3))
    lifetime = _lifetime()
    markers = []
    for panel, triangles in meshes.triangles.items():
        pose = _checked_pose(meshes.poses[panel], f"panel {panel} mesh")
        points = [_vector3("geometry_msgs/msg/Point", v) for v in triangles.reshape(-1, 3)]
        markers.append(
            new_message(
                "visualization_msgs/msg/Marker",
                header=header,
                ns=contract.panel_child_frame(panel, meshes.subject, meshes.source),
                id=contract.PANELS.index(panel) if panel in contract.PANELS else 0,
                type=TRIANGLE_LIST,
                action=ADD,
                pose=new_message(
                    "geometry_msgs/msg/Pose",
                    position=_vector3("geometry_msgs/msg/Point", pose.translation),
                    orientation=_quaternion(pose.quaternion),
                ),
                scale=unit,
                color=color,
                lifetime=lifetime,
                points=points,
            )
        )
    return new_message("visualization_msgs/msg/MarkerArray", markers=markers)


def _panel_meshes(msg: Any) -> PanelMeshes:
    first = msg.markers[0]
    source, subject, _ = first.ns.split("/")
    c = first.color
    poses, triangles = {}, {}
    for m in msg.markers:
        panel = m.ns.rsplit("/", 1)[-1]
        p, q = m.pose.position, m.pose.orientation
        poses[panel] = Pose([p.x, p.y, p.z], [q.x, q.y, q.z, q.w])
        triangles[panel] = np.array([[v.x, v.y, v.z] for v in m.points]).reshape(-1, 3, 3)
    return PanelMeshes(
        stamp_ns=stamp_to_ns(first.header.stamp),
        poses=poses,
        triangles=triangles,
        color=tuple(round(float(v) * 255.0) for v in (c.r, c.g, c.b, c.a)),  # type: ignore[arg-type]
        source=source,
        subject=subject,
    )


def msgtype_of(sample: Sample) -> str:
    """ROS 2 type name of the message a sample converts to."""
    return {
        PanelPose: "geometry_msgs/msg/TransformStamped",
        MarkerFrame: "visualization_msgs/msg/MarkerArray",
        PanelMeshes: "visualization_msgs/msg/MarkerArray",
        HingeStates: "sensor_msgs/msg/JointState",
        Twist: "geometry_msgs/msg/TwistStamped",
        Energy: "geometry_msgs/msg/Vector3Stamped",
        Metrics: "diagnostic_msgs/msg/DiagnosticArray",
    }[type(sample)]


def serialize(sample: Sample) -> bytes:
    """CDR bytes of ``sample``, as stored in rosbag2 and accepted by ``Publisher.publish``."""
    return bytes(typestore().serialize_cdr(to_message(sample), msgtype_of(sample)))


def deserialize(data: bytes, msgtype: str) -> Any:
    """A rosbags message from CDR bytes (a bag record or a raw subscription)."""
    return typestore().deserialize_cdr(data, msgtype)


def to_rclpy(sample: Sample) -> Any:
    """The rclpy message of ``sample`` (imports rclpy and the interface package)."""
    from rclpy.serialization import deserialize_message

    return deserialize_message(serialize(sample), rclpy_class(msgtype_of(sample)))


INTERFACE_PACKAGES = frozenset(
    {
        "action_msgs",
        "actionlib_msgs",
        "builtin_interfaces",
        "diagnostic_msgs",
        "geometry_msgs",
        "lifecycle_msgs",
        "nav_msgs",
        "rcl_interfaces",
        "rosgraph_msgs",
        "sensor_msgs",
        "service_msgs",
        "shape_msgs",
        "std_msgs",
        "std_srvs",
        "stereo_msgs",
        "test_msgs",
        "trajectory_msgs",
        "type_description_interfaces",
        "unique_identifier_msgs",
        "visualization_msgs",
    }
)
"""Interface packages whose rclpy classes a type name (from a bag, a contract) may resolve to.

A name read from a file is never imported as such: only these packages, and only when found
installed (under a ``site-packages``/``dist-packages`` directory, not beside the working
directory or a script), are imported."""

_MSGTYPE = re.compile(r"(?P<package>[a-z][a-z0-9_]*)/(?P<kind>msg|srv)/(?P<name>[A-Z][A-Za-z0-9]*)")


class MessageTypeError(ValueError):
    """A type name that does not resolve to an installed, allow-listed interface class."""


def rclpy_class(msgtype: str) -> Any:
    """The rclpy class of ``pkg/msg/Name`` or of a service event ``pkg/srv/Name_Event``.

    Resolves only against :data:`INTERFACE_PACKAGES` installed in site-packages, so a bag (or
    any input) cannot name a module to import.

    Raises:
        MessageTypeError: A malformed name, a package off the allow-list or not installed, or a
            name the package does not define (the message says which).
    """
    match = _MSGTYPE.fullmatch(msgtype.removesuffix("_Event"))
    if match is None:
        raise MessageTypeError(f"{msgtype!r} is not a ROS 2 interface name (pkg/msg/Name)")
    package, kind, name = match["package"], match["kind"], match["name"]
    if package not in INTERFACE_PACKAGES:
        raise MessageTypeError(
            f"{msgtype}: package {package!r} is not an allowed interface package "
            f"({', '.join(sorted(INTERFACE_PACKAGES))})"
        )
    spec = importlib.util.find_spec(package)
    origin = Path(spec.origin) if spec is not None and spec.origin else None
    if origin is None or not {"site-packages", "dist-packages"} & set(origin.parts):
        raise MessageTypeError(f"{msgtype}: interface package {package!r} is not installed")
    module = importlib.import_module(f"{package}.{kind}")
    event = kind == "srv" and msgtype.endswith("_Event")
    cls = getattr(module, name, None)
    if event and cls is not None:
        cls = getattr(cls, "Event", None)
    if cls is None:
        raise MessageTypeError(f"{msgtype}: {package}.{kind} defines no {name}")
    return cls


def from_message(msg: Any, msgtype: str, *, panel: str | None = None) -> Sample:
    """The data class of a rosbags or rclpy message of type ``msgtype``.

    ``panel`` names the panel of a ``TransformStamped`` (from its topic); when omitted it is
    taken from the child frame id (``<source>/<subject>/<panel>``, as vicon_bridge writes it).
    """
    if msgtype == "geometry_msgs/msg/TransformStamped":
        parts = msg.child_frame_id.split("/")
        source, subject = (parts[0], parts[1]) if len(parts) == 3 else ("vicon", contract.SUBJECT)
        return PanelPose(
            stamp_ns=stamp_to_ns(msg.header.stamp),
            panel=panel or parts[-1],
            pose=_pose_from_transform(msg.transform),
            subject=subject,
            source=source,
        )
    if msgtype == "visualization_msgs/msg/MarkerArray":
        if msg.markers and int(msg.markers[0].type) == TRIANGLE_LIST:
            return _panel_meshes(msg)
        return _marker_frame(msg)
    if msgtype == "sensor_msgs/msg/JointState":
        return HingeStates(
            stamp_ns=stamp_to_ns(msg.header.stamp),
            names=tuple(msg.name),
            position=np.asarray(msg.position, dtype=np.float64),
            velocity=np.asarray(msg.velocity, dtype=np.float64),
            effort=np.asarray(msg.effort, dtype=np.float64),
        )
    if msgtype == "geometry_msgs/msg/TwistStamped":
        lin, ang = msg.twist.linear, msg.twist.angular
        return Twist(
            stamp_ns=stamp_to_ns(msg.header.stamp),
            linear=[lin.x, lin.y, lin.z],
            angular=[ang.x, ang.y, ang.z],
            frame_id=msg.header.frame_id,
        )
    if msgtype == "geometry_msgs/msg/Vector3Stamped":
        return Energy(
            stamp_ns=stamp_to_ns(msg.header.stamp), kinetic=msg.vector.x, strain=msg.vector.y
        )
    if msgtype == "diagnostic_msgs/msg/DiagnosticArray":
        status = msg.status[0]
        return Metrics(
            stamp_ns=stamp_to_ns(msg.header.stamp),
            values={kv.key: float(kv.value) for kv in status.values},
            name=status.name,
        )
    raise TypeError(f"{msgtype} is not a message type of the origami twin contract")


def _marker_frame(msg: Any) -> MarkerFrame:
    if not msg.markers:
        raise InvalidSampleError("empty MarkerArray: no visible marker, no stamp")
    labels = tuple(f"{m.ns}:{m.text}" if m.ns else m.text for m in msg.markers)
    positions = np.array(
        [[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in msg.markers]
    )
    return MarkerFrame(
        stamp_ns=stamp_to_ns(msg.markers[0].header.stamp), labels=labels, positions=positions
    )
