"""Rerun logging of a comparison: an ``.rrd`` file (and optionally a live viewer) with a default
blueprint, written with columnar ``send_columns`` calls in chunks.

One timeline, ``bag_time`` (a timestamp: the header stamps of the bag, in ns). Values are SI in
the code and converted at this edge to the units engineers read plots in (the paper's): angles
in degrees, lengths in millimetres, rates in deg/s, energy in J. Each view's title names its
unit. Entity layout (``<source>`` is ``measured`` or ``predicted``):

==========================================  ===========================================
``/world/<source>/<panel>``                 Transform3D of each panel in ``world`` (m)
``/world/<source>/<panel>/mesh``            static Mesh3D of the panel outline
``/world/<source>/<panel>/<hinge frame>``   static Transform3D + axes of a hinge frame
``/world/markers``                          Points3D of the labelled markers (m)
``/hinge_states/<fold>/<state>/<source>``   Scalars, deg or mm
``/residuals/<fold>/<state>``               measured minus predicted, deg or mm
``/pose_errors/<panel>/{position,orientation}``  mm, deg
``/constraint_violation{,_rate}/<axis>``    closure error x, y, z (mm[/s]), rx, ry, rz (deg[/s])
``/root/mrp/<k>/<source>``                  root body (P4) attitude, modified Rodrigues parameters
``/root/rate/<axis>/<source>``              root body angular rate in its body frame (deg/s)
``/energy/{kinetic,strain,total}``          predicted energy budget (J)
``/events``                                 TextLog: release, deployments
``/metrics``                                TextDocument: the end-of-run metrics table
==========================================  ===========================================

The measured root rate is the finite difference of consecutive measured P4 orientations.
"""

from __future__ import annotations

import math
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from numpy.typing import NDArray
from origami_msgs_py.contract import HINGE_STATE_UNITS, HINGE_STATES, PANELS

from origami_sim.compare import quaternion

FloatArray = NDArray[np.float64]

TIMELINE = "bag_time"
APPLICATION_ID = "origami_twin"
SOURCES = ("measured", "predicted")
COLORS = {"measured": (31, 119, 180), "predicted": (255, 127, 14)}
"""Measured blue, predicted orange, in the 3D view and every plot."""
MARKER_COLOR = (230, 230, 230)
MARKER_RADIUS_M = 0.007
AXES = ("x", "y", "z")
ROT_AXES = ("rx", "ry", "rz")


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


def display_unit(si_unit: str) -> tuple[str, float]:
    """The plot unit of an SI unit and the factor that converts to it (rad -> deg, m -> mm)."""
    return {"rad": ("deg", 180.0 / math.pi), "m": ("mm", 1000.0)}.get(si_unit, (si_unit, 1.0))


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
    """

    def __init__(
        self,
        rrd_path: str | Path,
        viewer_url: str | None = None,
        geometry: SceneGeometry | None = None,
        recording_name: str = "comparison",
        chunk_rows: int = 100,
    ) -> None:
        self.rrd_path = Path(rrd_path)
        self.rrd_path.parent.mkdir(parents=True, exist_ok=True)
        self.chunk_rows = max(1, int(chunk_rows))
        self.geometry = geometry or SceneGeometry()
        self.rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
        # One timeline: bag time. No log_time / log_tick on the few row-wise log calls.
        rr.set_log_time_enabled(False, recording=self.rec)
        rr.set_log_tick_enabled(False, recording=self.rec)
        sinks: list[rr.FileSink | rr.GrpcSink] = [rr.FileSink(str(self.rrd_path))]
        if viewer_url:
            sinks.append(rr.GrpcSink(viewer_url))
        self.rec.set_sinks(*sinks, default_blueprint=blueprint())
        self.rec.send_recording_name(recording_name)
        self._buffers: dict[str, _Columns] = {}
        self._last_root: dict[str, tuple[int, FloatArray]] = {}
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
        self._push(f"/world/{source}/{panel}", "transform", stamp_ns, np.asarray(pose))
        if panel != "P4":
            return
        q = np.asarray(pose[3:], dtype=np.float64)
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

    def event(self, stamp_ns: int, text: str) -> None:
        """A one-off event on the timeline (release, deployment)."""
        self.rec.set_time(TIMELINE, timestamp=np.datetime64(int(stamp_ns), "ns"))
        self.rec.log("/events", rr.TextLog(text, level="INFO"))

    def metrics_document(self, markdown: str) -> None:
        """The metrics table, shown in the Metrics tab (static: it describes the whole run)."""
        self.rec.log("/metrics", rr.TextDocument(markdown, media_type="text/markdown"), static=True)

    # -- buffering -----------------------------------------------------------------------

    def _scalar(self, entity: str, stamp_ns: int, value: float) -> None:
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
        times = [
            rr.TimeColumn(TIMELINE, timestamp=np.array(columns.stamps, dtype="datetime64[ns]"))
        ]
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

    def close(self, timeout_s: float = 10.0) -> None:
        """Send everything, flush to disk and finalize the file (idempotent; signal-safe)."""
        if self._closed:
            return
        self._closed = True
        for entity, columns in self._buffers.items():
            self._send(entity, columns)
        self.rec.flush(timeout_sec=timeout_s)
        self.rec.disconnect()

    # -- static content ------------------------------------------------------------------

    def _log_static(self) -> None:
        log = self.rec.log
        log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        for source in SOURCES:
            for panel, mesh in self.geometry.meshes.items():
                log(
                    f"/world/{source}/{panel}/mesh",
                    rr.Mesh3D(
                        vertex_positions=mesh.vertices,
                        triangle_indices=mesh.triangles,
                        albedo_factor=(*COLORS[source], 160),
                        face_rendering=rr.components.MeshFaceRendering.DoubleSided,
                    ),
                    static=True,
                )
            for frame in self.geometry.hinge_frames:
                log(
                    f"/world/{source}/{frame.panel}/{frame.name}",
                    rr.Transform3D(translation=frame.translation, quaternion=frame.quaternion),
                    rr.TransformAxes3D(self.geometry.axis_length_m),
                    static=True,
                )
        log(
            "/world/markers",
            rr.Points3D.from_fields(radii=MARKER_RADIUS_M, colors=MARKER_COLOR, show_labels=False),
            static=True,
        )
        for name in HINGE_STATES:
            for source in SOURCES:
                self._series(f"/hinge_states/{name}/{source}", source, COLORS[source])
            self._series(f"/residuals/{name}", name, None)
        for panel in PANELS:
            self._series(f"/pose_errors/{panel}/position", f"{panel} position", None)
            self._series(f"/pose_errors/{panel}/orientation", f"{panel} orientation", None)
        for source in SOURCES:
            for k in range(3):
                self._series(f"/root/mrp/{k + 1}/{source}", f"sigma{k + 1} {source}", None)
            for axis in AXES:
                self._series(f"/root/rate/{axis}/{source}", f"omega_{axis} {source}", None)

    def _series(self, entity: str, name: str, color: tuple[int, int, int] | None) -> None:
        lines = (
            rr.SeriesLines(names=name)
            if color is None
            else rr.SeriesLines(names=name, colors=color)
        )
        self.rec.log(entity, lines, static=True)


def _state_view(name: str) -> rrb.TimeSeriesView:
    unit, _ = display_unit(HINGE_STATE_UNITS[name])
    fold, state = name.split("/")
    label = f"fold {fold.removeprefix('fold_').replace('_', '-')} {state} ({unit})"
    return rrb.TimeSeriesView(origin=f"/hinge_states/{name}", name=label)


def blueprint() -> rrb.Blueprint:
    """The default layout: the 3D scene beside tabs of time-series views."""
    angles = [n for n in HINGE_STATES if HINGE_STATE_UNITS[n] == "rad"]
    lengths = [n for n in HINGE_STATES if HINGE_STATE_UNITS[n] == "m"]
    scene = rrb.Spatial3DView(origin="/world", name="Panels: measured (blue) vs predicted (orange)")
    tabs = rrb.Tabs(
        rrb.Grid(*(_state_view(n) for n in HINGE_STATES), name="Hinge states"),
        rrb.Grid(
            rrb.TimeSeriesView(
                origin="/residuals",
                contents=[f"/residuals/{n}" for n in angles],
                name="Residual angles, measured - predicted (deg)",
            ),
            rrb.TimeSeriesView(
                origin="/residuals",
                contents=[f"/residuals/{n}" for n in lengths],
                name="Residual displacements (mm)",
            ),
            rrb.TimeSeriesView(
                origin="/pose_errors",
                contents="/pose_errors/*/position",
                name="Panel position error (mm)",
            ),
            rrb.TimeSeriesView(
                origin="/pose_errors",
                contents="/pose_errors/*/orientation",
                name="Panel orientation error (deg)",
            ),
            name="Residuals",
        ),
        rrb.Grid(
            rrb.TimeSeriesView(origin="/root/mrp", name="Root (P4) attitude, MRP (-)"),
            rrb.TimeSeriesView(origin="/root/rate", name="Root (P4) body rates (deg/s)"),
            name="Root body",
        ),
        rrb.Grid(
            rrb.TimeSeriesView(
                origin="/constraint_violation", name="Closure error at fold 3-2 (mm, deg)"
            ),
            rrb.TimeSeriesView(
                origin="/constraint_violation_rate", name="Closure error rate (mm/s, deg/s)"
            ),
            rrb.TimeSeriesView(origin="/energy", name="Predicted energy (J)"),
            name="Constraint & energy",
        ),
        rrb.Vertical(
            rrb.TextDocumentView(origin="/metrics", name="Metrics"),
            rrb.TextLogView(origin="/events", name="Events"),
            name="Metrics",
        ),
    )
    return rrb.Blueprint(
        rrb.Horizontal(scene, tabs, column_shares=[2, 3]),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE),
        collapse_panels=True,
    )
