"""Rerun logging of a comparison: an ``.rrd`` file (and optionally a live viewer) with a default
blueprint, written with columnar ``send_columns`` calls in chunks.

Two timelines: ``bag_time`` (a timestamp: the header stamps of the bag, in ns) and, once the
clamp release is known, ``time_since_release`` (a duration, s; negative before the release).
The release and each deployment instant are marked with points on the hinge-state plots and
listed in the Events view. Values are SI in
the code and converted at this edge to the units engineers read plots in (the paper's): angles
in degrees, lengths in millimetres, rates in deg/s, energy in J. Each view's title names its
unit. Entity layout (``<source>`` is ``measured`` or ``predicted``):

==========================================  ===========================================
``/world/<source>/<panel>``                 Transform3D of each panel in ``world`` (m)
``/world/<source>/<panel>/mesh``            Mesh3D of the panel outline, from the panel's first pose
``/world/<source>/<panel>/<hinge frame>``   Transform3D + axes of a hinge frame (same)
``/world/markers``                          Points3D of the labelled markers (m)
``/hinge_states/<fold>/<state>/<source>``   Scalars, deg or mm
``/residuals/<fold>/<state>``               measured minus predicted, deg or mm
``/pose_errors/<panel>/{position,orientation}``  mm, deg
``/constraint_violation{,_rate}/<axis>``    closure error x, y, z (mm[/s]), rx, ry, rz (deg[/s])
``/root/mrp/<k>/<source>``                  root body (P4) attitude, modified Rodrigues parameters
``/root/rate/<axis>/<source>``              root body angular rate in its body frame (deg/s)
``/energy/{kinetic,strain,total}``          predicted energy budget (J)
``/hinge_states/<fold>/<state>/<instant>``  SeriesPoints: release, deployment marks
``/events``                                 TextLog: release, deployments
``/summary``                                TextDocument: trial, provenance, headline metrics
``/metrics``                                TextDocument: the end-of-run metrics table
==========================================  ===========================================

Colours are the suite's palette (:mod:`origami_msgs_py.palette`): measured blue, a-priori
prediction orange, calibrated prediction green, residuals purple. A panel's mesh and hinge axes
are logged at its first pose, so a prediction that starts at the release is not drawn (at the
world origin) before it. At :meth:`RerunLog.close` the blueprint is sent again with the 3D eye
framing every panel pose seen, so the whole deployment stays in view. The recording carries
the :class:`~origami_msgs_py.provenance.Provenance` as its ``provenance`` property.

The measured root rate is the finite difference of consecutive measured P4 orientations.
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from numpy.typing import NDArray
from origami_msgs_py import palette
from origami_msgs_py.contract import HINGE_STATE_UNITS, HINGE_STATES, PANELS
from origami_msgs_py.provenance import Provenance, escape_markdown

from origami_sim.compare import quaternion

FloatArray = NDArray[np.float64]

TIMELINE = "bag_time"
RELEASE_TIMELINE = "time_since_release"
APPLICATION_ID = "origami_twin"
SOURCES = ("measured", "predicted")
PREDICTION_COLORS = {"a_priori": palette.A_PRIORI, "calibrated": palette.CALIBRATED}
"""The predicted streams' colour by what predicted them."""
COLORS = {"measured": palette.MEASURED, "predicted": palette.A_PRIORI}
"""Measured blue, (a-priori) predicted orange, in the 3D view and every plot."""
RESIDUAL_COLOR = palette.RESIDUAL
MARKER_COLOR = palette.MARKER
MARKER_RADIUS_M = 0.007
AXES = ("x", "y", "z")
ROT_AXES = ("rx", "ry", "rz")
INSTANTS = {
    "release": "release",
    "deployed_measured": "measured",
    "deployed_predicted": "predicted",
}
"""Instant marks on the hinge-state plots: entity leaf -> the source whose colour it takes."""
PANEL_RADIUS_M = 0.25
"""Margin around the panel origins when framing the 3D view (about a panel's extent)."""
TABS = (
    "Summary",
    "Hinge states",
    "Residuals",
    "Pose errors",
    "Root body",
    "Constraint & energy",
    "Metrics",
)
"""Names of the blueprint's tabs, in order (see :func:`blueprint`)."""


@dataclass(frozen=True)
class PanelMesh:
    """A panel's outline as a triangle mesh in its own frame (vertices in m)."""

    vertices: FloatArray
    triangles: NDArray[np.int64]


@dataclass(frozen=True)
class HingeFrame:
    """A hinge frame (e.g. ``fold_4_3/A0``) fixed in a panel: pose in the panel frame (m)."""

    name: str
    panel: str
    translation: FloatArray
    quaternion: FloatArray


@dataclass(frozen=True)
class SceneGeometry:
    """What the 3D view draws besides the streams: panel meshes and hinge frames."""

    meshes: dict[str, PanelMesh] = field(default_factory=dict)
    hinge_frames: tuple[HingeFrame, ...] = ()
    axis_length_m: float = 0.05


@dataclass(frozen=True)
class Eye:
    """A 3D view camera: ``position`` looking at ``look_target`` (m, ``world``)."""

    position: tuple[float, float, float]
    look_target: tuple[float, float, float]


def display_unit(si_unit: str) -> tuple[str, float]:
    """The plot unit of an SI unit and the factor that converts to it (rad -> deg, m -> mm)."""
    return {"rad": ("deg", 180.0 / math.pi), "m": ("mm", 1000.0)}.get(si_unit, (si_unit, 1.0))


def framing_eye(lower: FloatArray, upper: FloatArray, margin_m: float = PANEL_RADIUS_M) -> Eye:
    """A camera that sees the box ``[lower, upper]`` (m) grown by ``margin_m``: from above,
    at 45 deg azimuth, far enough for the box's bounding sphere to fill a 60 deg field of view."""
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    center = 0.5 * (lower + upper)
    radius = 0.5 * float(np.linalg.norm(upper - lower)) + margin_m
    distance = radius / math.sin(math.radians(30.0))
    direction = np.array([1.0, -1.0, 0.8]) / np.linalg.norm([1.0, -1.0, 0.8])
    position = center + distance * direction
    return Eye(tuple(position.tolist()), tuple(center.tolist()))


@dataclass
class _Columns:
    """Rows waiting to be sent for one entity: stamps and per-component values."""

    kind: str  # "scalar", "transform" or "points"
    stamps: list[int] = field(default_factory=list)
    values: list[FloatArray] = field(default_factory=list)
    labels: list[tuple[str, ...]] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.stamps)


class RerunLog:
    """Buffers comparison streams and sends them to an ``.rrd`` file (and a viewer) in chunks.

    Args:
        rrd_path: File to write (parent directories are created).
        viewer_url: ``rerun+http://host:port/proxy`` of a running viewer, or None.
        geometry: Panel meshes and hinge frames for the 3D view.
        recording_name: Shown in the viewer (e.g. the trial's bag name).
        chunk_rows: Rows per entity buffered before a columnar send (100 = 1 s at 100 Hz).
        provenance: What the comparison is made from (default: this process's version and
            command line, source unknown).
        prediction: ``a_priori`` or ``calibrated``: the predicted streams' palette colour.
    """

    def __init__(
        self,
        rrd_path: str | Path,
        viewer_url: str | None = None,
        geometry: SceneGeometry | None = None,
        recording_name: str = "comparison",
        chunk_rows: int = 100,
        provenance: Provenance | None = None,
        prediction: str = "a_priori",
    ) -> None:
        self.rrd_path = Path(rrd_path)
        self.rrd_path.parent.mkdir(parents=True, exist_ok=True)
        self.chunk_rows = max(1, int(chunk_rows))
        self.geometry = geometry or SceneGeometry()
        self.provenance = provenance or Provenance.of_process()
        self.recording_name = recording_name
        if prediction not in PREDICTION_COLORS:
            raise ValueError(f"prediction must be one of {sorted(PREDICTION_COLORS)}")
        self.colors = {"measured": palette.MEASURED, "predicted": PREDICTION_COLORS[prediction]}
        self.rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
        # Bag time (and time since release): no log_time / log_tick on the row-wise log calls.
        rr.set_log_time_enabled(False, recording=self.rec)
        rr.set_log_tick_enabled(False, recording=self.rec)
        sinks: list[rr.FileSink | rr.GrpcSink] = [rr.FileSink(str(self.rrd_path))]
        if viewer_url:
            sinks.append(rr.GrpcSink(viewer_url))
        self.rec.set_sinks(*sinks, default_blueprint=blueprint(self.colors))
        self.rec.send_recording_name(recording_name)
        self.rec.send_property("provenance", rr.AnyValues(**self.provenance.as_dict()))
        self._buffers: dict[str, _Columns] = {}
        self._last_root: dict[str, tuple[int, FloatArray]] = {}
        self._last_value: dict[str, float] = {}
        self._drawn: set[tuple[str, str]] = set()
        self._lower = np.full(3, np.inf)
        self._upper = np.full(3, -np.inf)
        self.release_ns: int | None = None
        self.rows_logged: dict[str, int] = {}
        self.column_sends = 0
        """``send_columns`` calls so far (each carries up to ``chunk_rows`` rows)."""
        self._closed = False
        self.flush_error = ""
        """Why the last periodic :meth:`flush` failed (empty when it did not)."""
        self._log_static()

    # -- streams -------------------------------------------------------------------------

    def panel_pose(self, source: str, panel: str, stamp_ns: int, pose: FloatArray) -> None:
        """A panel pose ``[x, y, z (m), qx, qy, qz, qw]`` in ``world``."""
        pose = np.asarray(pose, dtype=np.float64)
        if (source, panel) not in self._drawn:
            self._drawn.add((source, panel))
            self._draw_panel(source, panel, stamp_ns)
        self._lower = np.minimum(self._lower, pose[:3])
        self._upper = np.maximum(self._upper, pose[:3])
        self._push(f"/world/{source}/{panel}", "transform", stamp_ns, pose)
        if panel != "P4":
            return
        q = pose[3:]
        mrp = quaternion.to_mrp(q)
        for k in range(3):
            self._scalar(f"/root/mrp/{k + 1}/{source}", stamp_ns, mrp[k])
        if source == "measured":
            previous = self._last_root.get(source)
            if previous is not None and stamp_ns > previous[0]:
                dt = (stamp_ns - previous[0]) * 1e-9
                omega = quaternion.rotvec(quaternion.relative(previous[1], q)) / dt  # body, rad/s
                for axis, value in zip(AXES, omega, strict=True):
                    self._scalar(f"/root/rate/{axis}/{source}", stamp_ns, math.degrees(value))
            self._last_root[source] = (stamp_ns, q)

    def root_twist(self, stamp_ns: int, angular_rad_s: FloatArray) -> None:
        """Predicted root angular rate in the P4 body frame (rad/s)."""
        for axis, value in zip(AXES, angular_rad_s, strict=True):
            self._scalar(f"/root/rate/{axis}/predicted", stamp_ns, math.degrees(value))

    def markers(self, stamp_ns: int, labels: tuple[str, ...], positions: FloatArray) -> None:
        """One frame of labelled markers in ``world`` (m); NaN rows (occluded) are left out."""
        visible = np.all(np.isfinite(positions), axis=1)
        columns = self._buffer("/world/markers", "points")
        columns.stamps.append(int(stamp_ns))
        columns.values.append(np.asarray(positions)[visible])
        columns.labels.append(tuple(lab for lab, v in zip(labels, visible, strict=True) if v))
        self._maybe_flush("/world/markers", columns)

    def hinge_states(
        self, source: str, stamp_ns: int, names: tuple[str, ...], position: FloatArray
    ) -> None:
        """Hinge states of one stream (rad or m per ``HINGE_STATE_UNITS``)."""
        for name, value in zip(names, position, strict=True):
            _, factor = display_unit(HINGE_STATE_UNITS.get(name, ""))
            self._scalar(f"/hinge_states/{name}/{source}", stamp_ns, value * factor)

    def residuals(self, stamp_ns: int, names: tuple[str, ...], residual: FloatArray) -> None:
        """Measured minus predicted hinge states (rad or m)."""
        for name, value in zip(names, residual, strict=True):
            _, factor = display_unit(HINGE_STATE_UNITS.get(name, ""))
            self._scalar(f"/residuals/{name}", stamp_ns, value * factor)

    def pose_error(self, stamp_ns: int, panel: str, position_m: float, angle_rad: float) -> None:
        """A panel's pose error: origin distance (m) and rotation angle (rad)."""
        self._scalar(f"/pose_errors/{panel}/position", stamp_ns, position_m * 1000.0)
        self._scalar(f"/pose_errors/{panel}/orientation", stamp_ns, math.degrees(angle_rad))

    def constraint_violation(
        self, stamp_ns: int, linear: FloatArray, angular: FloatArray, rate: bool = False
    ) -> None:
        """Closure error (m, rad) or its rate (m/s, rad/s) of the cut joint at fold 3-2."""
        root = "/constraint_violation_rate" if rate else "/constraint_violation"
        for axis, value in zip(AXES, linear, strict=True):
            self._scalar(f"{root}/{axis}", stamp_ns, value * 1000.0)
        for axis, value in zip(ROT_AXES, angular, strict=True):
            self._scalar(f"{root}/{axis}", stamp_ns, math.degrees(value))

    def energy(self, stamp_ns: int, kinetic_j: float, strain_j: float, total_j: float) -> None:
        """Predicted energy budget (J)."""
        for part, value in (("kinetic", kinetic_j), ("strain", strain_j), ("total", total_j)):
            self._scalar(f"/energy/{part}", stamp_ns, value)

    def release(self, stamp_ns: int, names: tuple[str, ...], position: FloatArray) -> None:
        """The clamp release: starts ``time_since_release``, marks the measured state then
        (rad or m) on each hinge-state plot and lists the instant in the Events view."""
        self.release_ns = int(stamp_ns)
        self._set_time(stamp_ns)
        for name, value in zip(names, position, strict=True):
            if math.isfinite(value):
                _, factor = display_unit(HINGE_STATE_UNITS.get(name, ""))
                self.rec.log(f"/hinge_states/{name}/release", rr.Scalars(value * factor))
        self.rec.log("/events", rr.TextLog("clamp release (measured): t = 0", level="INFO"))

    def deployment(self, source: str, stamp_ns: int) -> None:
        """A stream's deployment instant: a mark on each hinge-state plot (at the stream's
        latest value) and a line in the Events view."""
        self._set_time(stamp_ns)
        for name in HINGE_STATES:
            value = self._last_value.get(f"/hinge_states/{name}/{source}")
            if value is not None:
                self.rec.log(f"/hinge_states/{name}/deployed_{source}", rr.Scalars(value))
        since = (
            "" if self.release_ns is None else f" at {(stamp_ns - self.release_ns) * 1e-9:.3f} s"
        )
        text = f"{source} deployment (theta1 within threshold){since}"
        self.rec.log("/events", rr.TextLog(text, level="INFO"))

    def event(self, stamp_ns: int, text: str) -> None:
        """A one-off event on the timeline."""
        self._set_time(stamp_ns)
        self.rec.log("/events", rr.TextLog(text, level="INFO"))

    def metrics_document(self, markdown: str) -> None:
        """The metrics table, shown in the Metrics tab (static: it describes the whole run)."""
        self.rec.log("/metrics", rr.TextDocument(markdown, media_type="text/markdown"), static=True)

    def summary_document(self, metrics: Mapping[str, float]) -> None:
        """The Summary tab: the trial, its provenance and the headline metrics (SI in)."""
        self.rec.log(
            "/summary",
            rr.TextDocument(
                summary_markdown(self.recording_name, self.provenance, metrics, self.colors),
                media_type="text/markdown",
            ),
            static=True,
        )

    # -- buffering -----------------------------------------------------------------------

    def _set_time(self, stamp_ns: int) -> None:
        self.rec.set_time(TIMELINE, timestamp=np.datetime64(int(stamp_ns), "ns"))
        if self.release_ns is not None:
            self.rec.set_time(
                RELEASE_TIMELINE, duration=np.timedelta64(int(stamp_ns) - self.release_ns, "ns")
            )

    def _scalar(self, entity: str, stamp_ns: int, value: float) -> None:
        self._last_value[entity] = float(value)
        self._push(entity, "scalar", stamp_ns, np.array([value], dtype=np.float64))

    def _buffer(self, entity: str, kind: str) -> _Columns:
        columns = self._buffers.get(entity)
        if columns is None:
            columns = self._buffers[entity] = _Columns(kind)
        return columns

    def _push(self, entity: str, kind: str, stamp_ns: int, value: FloatArray) -> None:
        columns = self._buffer(entity, kind)
        columns.stamps.append(int(stamp_ns))
        columns.values.append(value)
        self._maybe_flush(entity, columns)

    def _maybe_flush(self, entity: str, columns: _Columns) -> None:
        if len(columns) >= self.chunk_rows:
            self._send(entity, columns)

    def _send(self, entity: str, columns: _Columns) -> None:
        if not columns.stamps:
            return
        stamps = np.array(columns.stamps, dtype=np.int64)
        times = [rr.TimeColumn(TIMELINE, timestamp=stamps.astype("datetime64[ns]"))]
        if self.release_ns is not None:
            since = (stamps - self.release_ns).astype("timedelta64[ns]")
            times.append(rr.TimeColumn(RELEASE_TIMELINE, duration=since))
        if columns.kind == "scalar":
            data = rr.Scalars.columns(scalars=np.concatenate(columns.values))
        elif columns.kind == "transform":
            poses = np.vstack(columns.values)
            data = rr.Transform3D.columns(translation=poses[:, :3], quaternion=poses[:, 3:])
        else:
            lengths = [len(v) for v in columns.values]
            labels = [label for frame in columns.labels for label in frame]
            positions = np.vstack(columns.values) if sum(lengths) else np.zeros((0, 3))
            data = rr.Points3D.columns(positions=positions, labels=labels).partition(lengths)
        self.rec.send_columns(entity, indexes=times, columns=data)
        self.rows_logged[entity] = self.rows_logged.get(entity, 0) + len(columns)
        self.column_sends += 1
        columns.stamps.clear()
        columns.values.clear()
        columns.labels.clear()

    def flush(self, timeout_s: float = 0.05) -> None:
        """Send every buffered row now (keeps a live viewer current) and push it to the file,
        waiting at most ``timeout_s``: a SIGKILL loses only what came after. A flush that
        fails (a slow viewer, a full disk) is kept in :attr:`flush_error`, not raised."""
        for entity, columns in self._buffers.items():
            self._send(entity, columns)
        try:
            self.rec.flush(timeout_sec=timeout_s)
        except Exception as exc:
            self.flush_error = str(exc)

    def eye(self) -> Eye | None:
        """The camera framing every panel pose logged so far (None before the first)."""
        if not np.all(np.isfinite(self._lower)):
            return None
        return framing_eye(self._lower, self._upper)

    def close(self, timeout_s: float = 10.0) -> None:
        """Send everything, frame the 3D view on the whole deployment, flush to disk and
        finalize the file (idempotent; signal-safe)."""
        if self._closed:
            return
        self._closed = True
        for entity, columns in self._buffers.items():
            self._send(entity, columns)
        eye = self.eye()
        if eye is not None:
            self.rec.send_blueprint(blueprint(self.colors, eye=eye))
        self.rec.flush(timeout_sec=timeout_s)
        self.rec.disconnect()

    # -- static content ------------------------------------------------------------------

    def _draw_panel(self, source: str, panel: str, stamp_ns: int) -> None:
        """The panel's mesh and hinge axes, from its first pose on (hidden before it)."""
        self._set_time(stamp_ns)
        mesh = self.geometry.meshes.get(panel)
        if mesh is not None:
            self.rec.log(
                f"/world/{source}/{panel}/mesh",
                rr.Mesh3D(
                    vertex_positions=mesh.vertices,
                    triangle_indices=mesh.triangles,
                    albedo_factor=(*self.colors[source], 160),
                    face_rendering=rr.components.MeshFaceRendering.DoubleSided,
                ),
            )
        for frame in self.geometry.hinge_frames:
            if frame.panel == panel:
                self.rec.log(
                    f"/world/{source}/{panel}/{frame.name}",
                    rr.Transform3D(translation=frame.translation, quaternion=frame.quaternion),
                    rr.TransformAxes3D(self.geometry.axis_length_m),
                )

    def _log_static(self) -> None:
        log = self.rec.log
        log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        log(
            "/world/markers",
            rr.Points3D.from_fields(radii=MARKER_RADIUS_M, colors=MARKER_COLOR, show_labels=False),
            static=True,
        )
        for name in HINGE_STATES:
            for source in SOURCES:
                self._series(f"/hinge_states/{name}/{source}", source, self.colors[source])
            for leaf, source in INSTANTS.items():
                color = self.colors["measured" if source == "release" else source]
                log(
                    f"/hinge_states/{name}/{leaf}",
                    rr.SeriesPoints(
                        names=leaf.replace("_", " "),
                        colors=color,
                        markers="diamond" if source == "release" else "cross",
                        marker_sizes=8.0,
                    ),
                    static=True,
                )
            self._series(f"/residuals/{name}", f"{name} residual", RESIDUAL_COLOR)
        for panel in PANELS:
            self._series(f"/pose_errors/{panel}/position", f"{panel} position", RESIDUAL_COLOR)
            self._series(
                f"/pose_errors/{panel}/orientation", f"{panel} orientation", RESIDUAL_COLOR
            )
        for source in SOURCES:
            for k in range(3):
                self._series(f"/root/mrp/{k + 1}/{source}", source, self.colors[source])
            for axis in AXES:
                self._series(f"/root/rate/{axis}/{source}", source, self.colors[source])
        for part in ("kinetic", "strain", "total"):
            self._series(f"/energy/{part}", f"{part} (predicted)", self.colors["predicted"])

    def _series(self, entity: str, name: str, color: tuple[int, int, int]) -> None:
        self.rec.log(entity, rr.SeriesLines(names=name, colors=color), static=True)


def _fmt(value: float | None, factor: float = 1.0, digits: int = 3) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value * factor:.{digits}f}"


def summary_markdown(
    trial: str,
    provenance: Provenance,
    metrics: Mapping[str, float],
    colors: Mapping[str, tuple[int, int, int]] = COLORS,
) -> str:
    """The Summary tab's Markdown: trial, headline metrics, palette and provenance (escaped)."""
    g = metrics.get
    deg = 180.0 / math.pi
    kind = provenance.data.upper() if provenance.data else "UNKNOWN"
    lines = [
        f"# Trial {escape_markdown(trial)} ({escape_markdown(kind)})",
        "",
        "## Headline",
        "",
        "| | measured | predicted | pred \\- meas |",
        "|---|---|---|---|",
        "| deployment time (s) | "
        + " | ".join(
            _fmt(g(k))
            for k in (
                "measured/deployment_time_s",
                "predicted/deployment_time_s",
                "deployment_time_error_s",
            )
        )
        + " |",
        "| overshoot (deg) | "
        + " | ".join(
            _fmt(g(k), deg, 2)
            for k in ("measured/overshoot_rad", "predicted/overshoot_rad", "overshoot_error_rad")
        )
        + " |",
        f"| fold 4\\-3 theta1 RMSE (deg) | | | {_fmt(g('fold_4_3/theta1/rmse_rad'), deg, 2)} |",
        "",
        "## Colours",
        "",
        f"measured {palette.COLOR_NAMES.get(tuple(colors['measured']), '')}, "
        f"predicted {palette.COLOR_NAMES.get(tuple(colors['predicted']), '')}, "
        f"residuals {palette.COLOR_NAMES[RESIDUAL_COLOR]} (suite palette: {palette.legend()})",
        "",
        "## Provenance",
        "",
        provenance.markdown(),
    ]
    return "\n".join(lines) + "\n"


def _state_label(name: str) -> str:
    unit, _ = display_unit(HINGE_STATE_UNITS[name])
    fold, state = name.split("/")
    return f"fold {fold.removeprefix('fold_').replace('_', '-')} {state} ({unit})"


def blueprint(
    colors: Mapping[str, tuple[int, int, int]] = COLORS,
    eye: Eye | None = None,
    active_tab: str | None = None,
) -> rrb.Blueprint:
    """The default layout: the 3D scene beside tabs of time-series views (:data:`TABS`).

    ``eye`` frames the 3D view (see :func:`framing_eye`); ``active_tab`` selects a tab.
    """
    names = {k: palette.COLOR_NAMES.get(tuple(v), "") for k, v in colors.items()}
    legend = f"measured ({names['measured']}) vs predicted ({names['predicted']})"
    eye_controls = (
        rrb.EyeControls3D(position=eye.position, look_target=eye.look_target, eye_up=(0, 0, 1))
        if eye
        else None
    )
    scene = rrb.Spatial3DView(origin="/world", name=f"Panels: {legend}", eye_controls=eye_controls)
    residual = f"measured - predicted ({palette.COLOR_NAMES[RESIDUAL_COLOR]})"
    tabs = rrb.Tabs(
        rrb.TextDocumentView(origin="/summary", name="Summary"),
        rrb.Grid(
            *(
                rrb.TimeSeriesView(origin=f"/hinge_states/{n}", name=f"{_state_label(n)}: {legend}")
                for n in HINGE_STATES
            ),
            name="Hinge states",
        ),
        rrb.Grid(
            *(
                rrb.TimeSeriesView(origin=f"/residuals/{n}", name=f"{_state_label(n)}, {residual}")
                for n in HINGE_STATES
            ),
            name="Residuals",
        ),
        rrb.Grid(
            *(
                rrb.TimeSeriesView(
                    origin=f"/pose_errors/{panel}/{what}",
                    name=f"{panel} {what} error ({unit})",
                )
                for panel in PANELS
                for what, unit in (("position", "mm"), ("orientation", "deg"))
            ),
            grid_columns=2,
            name="Pose errors",
        ),
        rrb.Grid(
            *(
                rrb.TimeSeriesView(
                    origin=f"/root/mrp/{k}", name=f"Root (P4) MRP sigma{k} (-): {legend}"
                )
                for k in (1, 2, 3)
            ),
            *(
                rrb.TimeSeriesView(
                    origin=f"/root/rate/{axis}", name=f"Root (P4) omega_{axis} (deg/s): {legend}"
                )
                for axis in AXES
            ),
            grid_columns=3,
            name="Root body",
        ),
        rrb.Grid(
            *(
                rrb.TimeSeriesView(
                    origin=root,
                    contents=[f"{root}/{axis}" for axis in axes],
                    name=f"{title} ({unit})",
                )
                for root, title, per in (
                    ("/constraint_violation", "Closure error at fold 3-2", ""),
                    ("/constraint_violation_rate", "Closure error rate at fold 3-2", "/s"),
                )
                for axes, unit in ((AXES, "mm" + per), (ROT_AXES, "deg" + per))
            ),
            *(
                rrb.TimeSeriesView(origin=f"/energy/{part}", name=f"Predicted {part} energy (J)")
                for part in ("kinetic", "strain", "total")
            ),
            name="Constraint & energy",
        ),
        rrb.Vertical(
            rrb.TextDocumentView(origin="/metrics", name="Metrics"),
            rrb.TextLogView(origin="/events", name="Events"),
            name="Metrics",
        ),
        active_tab=None if active_tab is None else TABS.index(active_tab),
    )
    return rrb.Blueprint(
        rrb.Horizontal(scene, tabs, column_shares=[2, 3]),
        rrb.TimePanel(state="collapsed", timeline=RELEASE_TIMELINE),
        collapse_panels=True,
    )
