"""The rig description: how one test rig's Vicon recordings map onto the model (ROS-free).

One YAML file per rig, written once and reused for every trial of that rig (see
``vicon_replay/rigs/example_tracker_rig.yaml``, shipped as package data, for every key):

- ``model``: the model file (``null``: origami_sim's shipped ``prototype.yaml``; a relative
  path is relative to the rig file), its ``variant`` and an optional ``sector_angle_deg``
  override (the measured sector angle of this build);
- ``orientation`` (optional): ``cup_up`` or ``cup_down``;
- ``panels``: for each model panel P1..P4, the recorded ``topic`` and its ``type``:
  ``TransformStamped`` (vicon_bridge), ``PoseStamped`` (vrpn_mocap), ``tf`` (a child frame of
  ``tf2_msgs/TFMessage`` on ``/tf``: give ``child_frame``) or ``markers`` (labelled markers of
  a ``visualization_msgs/MarkerArray``: give ``markers``, label -> position in the MODEL panel
  frame, m; the pose is their rigid fit, already the model's frame); optionally
  ``reference_point_m``, a point on the panel in the segment frame (default the segment origin,
  Tracker's markers' centroid) that tells the registration on which side of the vertex the
  panel lies;
- ``registration`` (written by ``vicon_register``): the segment -> model panel transforms with
  their residuals, conditioning and provenance
  (:class:`vicon_replay.registration.Registration`).

:meth:`Rig.map_message` turns one recorded message into ``(panel, stamp_ns, pose)`` tuples of
the MODEL panel frames in world (the stored transforms applied); :meth:`Rig.check_topics`
refuses a recording whose topics do not match, naming what it expected and what it found;
:meth:`Rig.marker_article` gives ``vicon_import`` the marker panels to fit in a C3D/CSV/TRC file.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml
from numpy.typing import NDArray
from origami_msgs_py.convert import stamp_to_ns
from origami_msgs_py.samples import Pose
from origami_sim.model.prototype import (
    DEFAULT_MODEL,
    PANELS,
    ModelFileError,
    PrototypeModel,
    load_model,
)
from origami_sim.model.rigid_fit import FitRefusedError, fit_rigid
from scipy.spatial.transform import Rotation

from vicon_replay.registration import Registration, SegmentTransform, apply

if TYPE_CHECKING:
    from vicon_replay.importers.article import TestArticle

FloatArray = NDArray[np.float64]

EXAMPLE_RIG = Path(__file__).with_name("rigs") / "example_tracker_rig.yaml"
"""The documented example rig description (package data)."""

MSGTYPES: dict[str, str] = {
    "TransformStamped": "geometry_msgs/msg/TransformStamped",
    "PoseStamped": "geometry_msgs/msg/PoseStamped",
    "tf": "tf2_msgs/msg/TFMessage",
    "markers": "visualization_msgs/msg/MarkerArray",
}
"""Panel source ``type`` -> the recorded message type (full names are accepted too)."""

ORIENTATIONS = ("cup_up", "cup_down")
IDENTITY = SegmentTransform(np.eye(3), np.zeros(3))


class RigError(ValueError):
    """Base class of rig-description errors; the message is one line with the reason."""


class RigFileError(RigError):
    """The rig description cannot be read or holds a missing or invalid value."""


class TopicMapError(RigError):
    """A recording does not hold the topics (or child frames) the rig description maps."""


class NotRegisteredError(RigError):
    """The rig maps segment poses but holds no registration (run ``vicon_register``)."""


@dataclass(frozen=True)
class PanelSource:
    """Where one model panel's pose is recorded.

    Attributes:
        panel: Model panel name (P1..P4).
        kind: ``TransformStamped``, ``PoseStamped``, ``tf`` or ``markers``.
        topic: The recorded topic.
        child_frame: For ``tf``: the child frame id (``<subject>/<segment>``).
        marker_labels: For ``markers``: the labels (``subject:name`` as recorded).
        marker_positions: For ``markers``: (k, 3) positions in the model panel frame (m).
        reference_point_m: A point on the panel in the segment frame (m), or ``None``.
    """

    panel: str
    kind: str
    topic: str
    child_frame: str | None = None
    marker_labels: tuple[str, ...] = ()
    marker_positions: FloatArray | None = None
    reference_point_m: FloatArray | None = None

    @property
    def msgtype(self) -> str:
        """The recorded message type."""
        return MSGTYPES[self.kind]

    def describe(self) -> str:
        """``/tf child panel2/panel2`` style, for messages."""
        if self.kind == "tf":
            return f"{self.topic} child frame {self.child_frame!r}"
        return f"{self.topic} ({self.kind})"


@dataclass(frozen=True)
class Rig:
    """A loaded rig description (see the module docstring)."""

    name: str
    source: Path | None
    description: str
    model_file: Path | None
    variant: str
    sector_angle_deg: float | None
    orientation: str | None
    panels: dict[str, PanelSource]
    registration: Registration | None = None

    def load_model(self) -> PrototypeModel:
        """The model the rig names, with the sector-angle override applied."""
        overrides = {}
        if self.sector_angle_deg is not None:
            overrides["alpha"] = float(np.radians(self.sector_angle_deg))
        try:
            return load_model(self.model_file, **overrides)
        except ModelFileError as exc:
            raise RigFileError(f"{self._where()}: model: {exc}") from None

    def model_file_for_nodes(self, target: str | Path) -> Path | None:
        """The model file the other nodes (simulator, comparator) should load for this rig:
        ``None`` (the shipped model), the rig's model file, or, with a sector-angle override,
        ``target``, written as that file with ``geometry.sector_angle_alpha_deg`` replaced.

        Raises:
            RigFileError: the model file cannot be read or ``target`` written.
        """
        if self.sector_angle_deg is None:
            return self.model_file
        self.load_model()  # the override makes a valid model (else the one-line reason)
        source = self.model_file or DEFAULT_MODEL
        try:
            doc = yaml.safe_load(source.read_text(encoding="utf-8"))
            doc["geometry"]["sector_angle_alpha_deg"] = float(self.sector_angle_deg)
            out = Path(target)
            out.write_text(
                f"# {source} with the sector angle of rig {self.name!r} "
                f"({self.sector_angle_deg} deg, {self._where()}).\n"
                + yaml.safe_dump(doc, sort_keys=False)
            )
        except (OSError, yaml.YAMLError, TypeError, KeyError) as exc:
            raise RigFileError(f"{self._where()}: cannot write the rig's model to {target}: "
                               f"{exc}") from None
        return out

    def marker_article(self, subject: str) -> TestArticle | None:
        """The rig's marker panels as a test-article description, for ``vicon_import``: their
        marker positions are in the MODEL panel frames, so the poses fitted to a file's labelled
        markers are the contract's panel poses. ``None`` when no panel is given by markers (a
        file's segments are imported as recorded and read through the rig at replay).

        Raises:
            ArticleError: the marker panels cannot be fitted (fewer than 3 markers, collinear).
        """
        from vicon_replay.importers.article import Panel, TestArticle  # lazily: not every replay

        panels = {
            name: Panel(name, s.marker_labels, s.marker_positions, axes="model panel frame")
            for name, s in self.panels.items()
            if s.kind == "markers" and s.marker_positions is not None
        }
        if not panels:
            return None
        article = TestArticle(subject, panels, created_from={"rig": self._where()})
        article.validate(self._where())
        return article

    @property
    def needs_registration(self) -> bool:
        """Some panel is recorded as a segment pose (not as markers)."""
        return any(s.kind != "markers" for s in self.panels.values())

    def topics(self) -> dict[str, str]:
        """Recorded topic -> message type the rig reads."""
        return {s.topic: s.msgtype for s in self.panels.values()}

    def check_topics(self, found: Mapping[str, str], bag: str = "recording") -> None:
        """Refuse a recording (topic -> msgtype) that lacks a mapped topic or has another type.

        Raises:
            TopicMapError: naming the expected topics and types and the ones found.
        """
        problems = []
        for topic, msgtype in self.topics().items():
            if topic not in found:
                problems.append(f"no {topic}")
            elif found[topic] != msgtype:
                problems.append(f"{topic} is {found[topic]}, expected {msgtype}")
        if problems:
            expected = ", ".join(f"{t} ({m})" for t, m in sorted(self.topics().items()))
            have = ", ".join(f"{t} ({m})" for t, m in sorted(found.items())) or "nothing"
            raise TopicMapError(
                f"{bag} does not match rig {self.name!r}: {'; '.join(problems)}; expected "
                f"{expected}; found {have}"
            )

    def check_child_frames(self, found: set[str], bag: str = "recording") -> None:
        """Refuse a recording whose ``/tf`` lacks a mapped child frame (names what it has)."""
        wanted = {s.child_frame for s in self.panels.values() if s.kind == "tf"}
        missing = sorted(str(c) for c in wanted - found)
        if missing:
            raise TopicMapError(
                f"{bag} does not match rig {self.name!r}: /tf has no child frame(s) {missing}; "
                f"found child frames {sorted(found) or 'none'}"
            )

    def with_registration(self, registration: Registration) -> Rig:
        """A copy holding ``registration``."""
        return replace(self, registration=registration)

    def transform(self, panel: str) -> tuple[SegmentTransform, bool]:
        """Panel's stored segment -> model transform and the mirror flag.

        Raises:
            NotRegisteredError: a segment-pose panel and no stored registration.
        """
        source = self.panels[panel]
        if source.kind == "markers":
            return IDENTITY, False
        if self.registration is None:
            raise NotRegisteredError(
                f"{self._where()}: panel {panel} is recorded as segment poses on "
                f"{source.describe()} but the rig holds no registration; run vicon_register "
                "on a deployment trial of this rig first"
            )
        return self.registration.transforms[panel], self.registration.mirrored

    def segment_poses(
        self, topic: str, msgtype: str, message: Any
    ) -> list[tuple[str, int, FloatArray, FloatArray]]:
        """The segment poses one recorded message carries: ``(panel, stamp_ns, R, p)``.

        ``message`` is a decoded rosbags (or rclpy) message of ``msgtype``; topics and child
        frames the rig does not map give nothing. Marker panels give their rigid fit (already
        the model's frame); a refused fit (too few markers) gives nothing for that panel.
        """
        out = []
        for source in self.panels.values():
            if source.topic != topic or source.msgtype != msgtype:
                continue
            if source.kind == "TransformStamped":
                t = message.transform
                out.append(_pose_tuple(source.panel, message.header.stamp, t.translation, t.rotation))
            elif source.kind == "PoseStamped":
                p = message.pose
                out.append(_pose_tuple(source.panel, message.header.stamp, p.position, p.orientation))
            elif source.kind == "tf":
                for tr in message.transforms:
                    if tr.child_frame_id.lstrip("/") == str(source.child_frame).lstrip("/"):
                        t = tr.transform
                        out.append(
                            _pose_tuple(source.panel, tr.header.stamp, t.translation, t.rotation)
                        )
            else:
                fitted = _marker_fit(source, message)
                if fitted is not None:
                    out.append(fitted)
        return [entry for entry in out if entry is not None]

    def map_message(self, topic: str, msgtype: str, message: Any) -> list[tuple[str, int, Pose]]:
        """The MODEL panel poses in world one recorded message carries: ``(panel, stamp, pose)``.

        The stored registration is applied (:func:`vicon_replay.registration.apply`); an
        invalid (NaN, non-unit) recorded pose is left out, never turned into a pose.

        Raises:
            NotRegisteredError: see :meth:`transform`.
        """
        out = []
        for panel, stamp, R, p in self.segment_poses(topic, msgtype, message):
            out.append((panel, stamp, self.map_pose(panel, R, p)))
        return out

    def map_pose(self, panel: str, rotation: FloatArray, translation: FloatArray) -> Pose:
        """The model panel frame's pose in world from its segment's (R, p) (see :meth:`transform`)."""
        transform, mirrored = self.transform(panel)
        R, p = apply(transform, mirrored, rotation, translation)
        return Pose(p, Rotation.from_matrix(R).as_quat(canonical=True))

    def reference_points(self) -> dict[str, FloatArray]:
        """Panel -> reference point in its segment frame (m), where the rig gives one."""
        return {
            p: s.reference_point_m for p, s in self.panels.items() if s.reference_point_m is not None
        }

    def to_dict(self) -> dict[str, Any]:
        """YAML-able, the layout :func:`load_rig` reads."""
        panels: dict[str, Any] = {}
        for panel, s in self.panels.items():
            entry: dict[str, Any] = {"type": s.kind, "topic": s.topic}
            if s.child_frame is not None:
                entry["child_frame"] = s.child_frame
            if s.kind == "markers" and s.marker_positions is not None:
                entry["markers"] = {
                    label: [float(v) for v in pos]
                    for label, pos in zip(s.marker_labels, s.marker_positions, strict=True)
                }
            if s.reference_point_m is not None:
                entry["reference_point_m"] = [float(v) for v in s.reference_point_m]
            panels[panel] = entry
        model_file = None
        if self.model_file is not None:
            model_file = str(self.model_file)
        return {
            "rig": self.name,
            "description": self.description,
            "model": {
                "file": model_file,
                "variant": self.variant,
                "sector_angle_deg": self.sector_angle_deg,
            },
            "orientation": self.orientation,
            "panels": panels,
            "registration": None if self.registration is None else self.registration.to_dict(),
        }

    def save(self, path: str | Path) -> Path:
        """Write the rig description to ``path`` (YAML with a header comment)."""
        target = Path(path)
        header = (
            f"# Rig description {self.name!r} (vicon_replay.rig; keys documented in "
            "vicon_replay/rigs/example_tracker_rig.yaml).\n"
        )
        target.write_text(header + yaml.safe_dump(self.to_dict(), sort_keys=False))
        return target

    def _where(self) -> str:
        return str(self.source) if self.source is not None else f"rig {self.name!r}"


def _pose_tuple(
    panel: str, stamp: Any, position: Any, orientation: Any
) -> tuple[str, int, FloatArray, FloatArray] | None:
    p = np.array([position.x, position.y, position.z], dtype=np.float64)
    q = np.array([orientation.x, orientation.y, orientation.z, orientation.w], dtype=np.float64)
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))) or abs(np.linalg.norm(q) - 1) > 1e-6:
        return None  # an invalid pose (NaN quaternion of a lost track) is no measurement
    return panel, stamp_to_ns(stamp), Rotation.from_quat(q).as_matrix(), p


def _marker_fit(source: PanelSource, message: Any) -> tuple[str, int, FloatArray, FloatArray] | None:
    if not message.markers:
        return None
    seen = {
        (f"{m.ns}:{m.text}" if m.ns else m.text): (m.pose.position.x, m.pose.position.y,
                                                  m.pose.position.z)
        for m in message.markers
    }
    measured = np.array([seen.get(label, (np.nan,) * 3) for label in source.marker_labels])
    assert source.marker_positions is not None
    try:
        fit = fit_rigid(source.marker_positions, measured)
    except FitRefusedError:
        return None
    return source.panel, stamp_to_ns(message.markers[0].header.stamp), fit.rotation, fit.translation


def _vector(value: Any, n: int, where: str) -> FloatArray:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        array = np.empty(0)
    if array.shape != (n,) or not np.all(np.isfinite(array)):
        raise RigFileError(f"{where}: expected {n} finite numbers, got {value!r}")
    return array


def _panel_source(panel: str, entry: Any, where: str) -> PanelSource:
    if not isinstance(entry, dict):
        raise RigFileError(f"{where}: expected a mapping with type and topic, got {entry!r}")
    kind = entry.get("type")
    by_full = {v: k for k, v in MSGTYPES.items()}
    kind = by_full.get(kind, kind)
    if kind not in MSGTYPES:
        raise RigFileError(
            f"{where}.type: expected one of {list(MSGTYPES)} (or {list(MSGTYPES.values())}), "
            f"got {entry.get('type')!r}"
        )
    topic = entry.get("topic", "/tf" if kind == "tf" else None)
    if not isinstance(topic, str) or not topic.startswith("/"):
        raise RigFileError(f"{where}.topic: expected an absolute topic name, got {topic!r}")
    child = entry.get("child_frame")
    if kind == "tf" and not (isinstance(child, str) and child):
        raise RigFileError(f"{where}.child_frame: a tf source needs the child frame id")
    labels: tuple[str, ...] = ()
    positions = None
    if kind == "markers":
        markers = entry.get("markers")
        if not isinstance(markers, dict) or len(markers) < 3:
            raise RigFileError(
                f"{where}.markers: expected >= 3 'label: [x, y, z]' (model panel frame, m)"
            )
        labels = tuple(str(k) for k in markers)
        positions = np.array(
            [_vector(v, 3, f"{where}.markers.{k}") for k, v in markers.items()]
        )
    reference = entry.get("reference_point_m")
    return PanelSource(
        panel=panel,
        kind=kind,
        topic=topic,
        child_frame=child if kind == "tf" else None,
        marker_labels=labels,
        marker_positions=positions,
        reference_point_m=None
        if reference is None
        else _vector(reference, 3, f"{where}.reference_point_m"),
    )


def rig_from_dict(doc: Any, source: Path | None = None) -> Rig:
    """A :class:`Rig` from parsed YAML (``source`` names the file in errors, roots paths)."""
    where = str(source) if source is not None else "rig"
    if not isinstance(doc, dict):
        raise RigFileError(f"{where}: expected a mapping at the top level")
    model = doc.get("model") or {}
    if not isinstance(model, dict):
        raise RigFileError(f"{where}: model: expected a mapping (file, variant, sector_angle_deg)")
    model_file = model.get("file")
    path = None
    if model_file is not None:
        path = Path(str(model_file))
        if not path.is_absolute() and source is not None:
            path = source.parent / path
        if not path.is_file():
            raise RigFileError(f"{where}: model.file: no model file at {path}")
    sector = model.get("sector_angle_deg")
    if sector is not None:
        sector = float(_vector([sector], 1, f"{where}: model.sector_angle_deg")[0])
        if not 0.0 < sector <= 90.0:
            raise RigFileError(f"{where}: model.sector_angle_deg: expected (0, 90], got {sector}")
    orientation = doc.get("orientation")
    if orientation is not None and orientation not in ORIENTATIONS:
        raise RigFileError(f"{where}: orientation: expected one of {ORIENTATIONS}, got {orientation!r}")
    panels_doc = doc.get("panels")
    if not isinstance(panels_doc, dict):
        raise RigFileError(f"{where}: panels: expected a mapping of {list(PANELS)} to sources")
    unknown = sorted(set(map(str, panels_doc)) - set(PANELS))
    missing = [p for p in PANELS if p not in panels_doc]
    if unknown or missing:
        raise RigFileError(
            f"{where}: panels: expected exactly {list(PANELS)}; missing {missing}, unknown {unknown}"
        )
    panels = {p: _panel_source(p, panels_doc[p], f"{where}: panels.{p}") for p in PANELS}
    seen: dict[tuple[str, str | None], str] = {}
    for p, s in panels.items():
        key = (s.topic, s.child_frame)
        if s.kind != "markers" and key in seen:
            raise RigFileError(f"{where}: panels {seen[key]} and {p} map the same {s.describe()}")
        seen[key] = p
    registration = None
    if doc.get("registration") is not None:
        try:
            registration = Registration.from_dict(doc["registration"], f"{where}: registration")
        except ValueError as exc:
            raise RigFileError(str(exc)) from None
    return Rig(
        name=str(doc.get("rig") or (source.stem if source is not None else "rig")),
        source=source,
        description=str(doc.get("description") or ""),
        model_file=path,
        variant=str(model.get("variant", "4dof")),
        sector_angle_deg=sector,
        orientation=orientation,
        panels=panels,
        registration=registration,
    )


def load_rig(path: str | Path) -> Rig:
    """Load a rig description.

    Raises:
        RigFileError: unreadable file, bad YAML, or a missing or invalid value (one line,
            naming the key and what was expected).
    """
    source = Path(path)
    try:
        doc = yaml.safe_load(source.read_text())
    except OSError as exc:
        raise RigFileError(f"{source}: cannot read rig description ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0]
        raise RigFileError(f"{source}: not valid YAML ({first})") from None
    return rig_from_dict(doc, source)
