"""Test-article description: which labelled markers sit on which panel, in the panel's frame.

The description is a YAML file (metres)::

    format: vicon_replay/article
    version: 1
    subject: origami            # Vicon subject: poses go to /vicon/<subject>/<panel>
    units: m                    # or mm (converted on load)
    panels:
      P1:
        axes: principal         # how the panel frame was built (for the reader)
        markers:                # label as in the recording -> [x, y, z] in the panel frame
          origami:P1_a: [0.1021, -0.0034, 0.0]
          ...
    created_from:               # optional provenance (file, frame, pose then)
      file: trial.c3d
      frame: 1

Panel frames made by :func:`article_from_frame` from one static frame of a recording:

* origin at the centroid of the panel's markers;
* ``axes: principal``: x along the direction of largest spread of the markers, z along the
  smallest (the normal of a flat panel), y = z x x. Signs: the first listed marker has x >= 0,
  and z points to lab +Z (to +X, then +Y, when z is horizontal);
* ``axes: m1,m2,m3`` (named markers): x from m1 to m2, z normal to the plane m1 m2 m3
  (x cross m1->m3), y = z x x;
* positions optionally averaged over a static stretch of frames (less noise in the shape).

Such frames are the markers' own, not the model's panel body frames. Where the poses feed the
measured hinge states (which use the model's hinge frames), write the coordinates in the
model's panel frames instead (from CAD or a survey) and keep the same YAML layout.

A panel needs at least 3 markers that are not collinear; a marker sits on one panel only.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray
from origami_msgs_py import contract
from origami_sim.model.rigid_fit import MIN_MARKERS, MIN_SPREAD_M

from vicon_replay.importers.marker_recording import MarkerRecording, metres_per_unit

FloatArray = NDArray[np.float64]

FORMAT = "vicon_replay/article"
VERSION = 1
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class ArticleError(ValueError):
    """An invalid test-article description; names the file (or 'description') and the reason."""

    def __init__(self, where: str | Path, reason: str) -> None:
        self.where = str(where)
        self.reason = reason
        super().__init__(f"{where}: {reason}")


@dataclass
class Panel:
    """One rigid panel: its marker labels and their coordinates in the panel frame (m).

    Attributes:
        name: Panel (Vicon segment) name, used in the topic ``/vicon/<subject>/<name>``.
        labels: Marker labels, as in the recording.
        coordinates_m: ``(N, 3)`` marker coordinates in the panel frame (m).
        axes: How the panel frame was built (``"principal"``, ``"m1,m2,m3"`` or free text).
    """

    name: str
    labels: tuple[str, ...]
    coordinates_m: FloatArray
    axes: str = "given"

    def __post_init__(self) -> None:
        self.labels = tuple(self.labels)
        self.coordinates_m = np.asarray(self.coordinates_m, dtype=np.float64).reshape(-1, 3)


@dataclass
class TestArticle:
    """The panels of a test article and the Vicon subject they belong to."""

    __test__ = False  # not a pytest test class, despite the name

    subject: str
    panels: dict[str, Panel]
    created_from: dict[str, Any] = field(default_factory=dict)

    def validate(self, where: str | Path = "description") -> None:
        """Raise :class:`ArticleError` unless every panel can be fitted."""
        if not _NAME.match(self.subject):
            raise ArticleError(where, f"subject {self.subject!r} is not a valid ROS name token")
        if not self.panels:
            raise ArticleError(where, "no panels")
        owner: dict[str, str] = {}
        for name, panel in self.panels.items():
            if not _NAME.match(name):
                raise ArticleError(where, f"panel name {name!r} is not a valid ROS name token")
            if len(panel.labels) != len(panel.coordinates_m):
                raise ArticleError(where, f"panel {name}: labels and coordinates differ in count")
            if len(panel.labels) < MIN_MARKERS:
                raise ArticleError(
                    where, f"panel {name} has {len(panel.labels)} markers, a rigid fit needs 3"
                )
            if not np.all(np.isfinite(panel.coordinates_m)):
                raise ArticleError(where, f"panel {name}: coordinates must be finite numbers")
            centred = panel.coordinates_m - panel.coordinates_m.mean(axis=0)
            spread = np.linalg.svd(centred, compute_uv=False)[1] / np.sqrt(len(centred))
            if spread < MIN_SPREAD_M:
                raise ArticleError(where, f"panel {name}: its markers are collinear")
            for label in panel.labels:
                if label in owner:
                    raise ArticleError(
                        where, f"marker {label!r} is on panels {owner[label]} and {name}"
                    )
                owner[label] = name

    def topic(self, panel: str) -> str:
        """Contract topic of a panel's measured pose."""
        return contract.panel_pose_topic(panel, self.subject).name


def load_article(path: str | Path) -> TestArticle:
    """Read and validate a description (coordinates converted to metres)."""
    path = Path(path)
    try:
        document = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ArticleError(path, "no such file") from None
    except yaml.YAMLError as error:
        raise ArticleError(path, f"not valid YAML ({error})") from None
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise ArticleError(path, f"not a test-article description (format: {FORMAT} expected)")
    if document.get("version") != VERSION:
        raise ArticleError(path, f"version {document.get('version')!r} (this tool reads {VERSION})")
    try:
        scale = metres_per_unit(str(document.get("units", "m")), path)
    except ValueError as error:
        raise ArticleError(path, str(error)) from None
    panels_doc = document.get("panels")
    if not isinstance(panels_doc, dict):
        raise ArticleError(path, "'panels' must map panel names to their markers")
    panels = {}
    for name, entry in panels_doc.items():
        markers = entry.get("markers") if isinstance(entry, dict) else None
        if not isinstance(markers, dict):
            raise ArticleError(path, f"panel {name}: 'markers' must map labels to [x, y, z]")
        try:
            coordinates = np.array([list(map(float, xyz)) for xyz in markers.values()])
        except (TypeError, ValueError):
            raise ArticleError(
                path, f"panel {name}: every marker needs [x, y, z] numbers"
            ) from None
        if coordinates.shape != (len(markers), 3):
            raise ArticleError(path, f"panel {name}: every marker needs exactly 3 coordinates")
        panels[str(name)] = Panel(
            str(name),
            tuple(map(str, markers)),
            coordinates * scale,
            str(entry.get("axes", "given")),
        )
    article = TestArticle(
        subject=str(document.get("subject", contract.SUBJECT)),
        panels=panels,
        created_from=dict(document.get("created_from") or {}),
    )
    article.validate(path)
    return article


def save_article(article: TestArticle, path: str | Path) -> None:
    """Write a description (metres, rounded to 0.1 micrometre)."""
    article.validate(path)
    document = {
        "format": FORMAT,
        "version": VERSION,
        "subject": article.subject,
        "units": "m",
        "panels": {
            name: {
                "axes": panel.axes,
                "markers": {
                    label: [round(float(v), 7) for v in xyz]
                    for label, xyz in zip(panel.labels, panel.coordinates_m, strict=True)
                },
            }
            for name, panel in article.panels.items()
        },
    }
    if article.created_from:
        document["created_from"] = article.created_from
    header = "# Test-article description: marker coordinates in each panel's frame (m).\n"
    Path(path).write_text(
        header + yaml.safe_dump(document, sort_keys=False, default_flow_style=None)
    )


def resolve_label(recording: MarkerRecording, label: str, subject: str | None = None) -> int:
    """Column of ``label`` in ``recording``: exact, as ``subject:label``, without its prefix,
    or the one label ``<any subject>:label`` when that is unambiguous."""
    candidates = [label]
    if subject and ":" not in label:
        candidates.append(f"{subject}:{label}")
    if ":" in label:
        candidates.append(label.split(":", 1)[1])
    for candidate in candidates:
        if candidate in recording.labels:
            return recording.labels.index(candidate)
    suffixed = [i for i, lab in enumerate(recording.labels) if lab.endswith(f":{label}")]
    if len(suffixed) == 1:
        return suffixed[0]
    return recording.index(label)  # raises KeyError naming the file and some labels


def principal_axes(points_m: FloatArray) -> FloatArray:
    """world_R_panel (3x3, columns x, y, z) from the principal directions of ``points_m``."""
    centred = points_m - points_m.mean(axis=0)
    _, _, vt = np.linalg.svd(centred)
    x, z = vt[0], vt[2]
    for coordinate in centred @ x:
        if abs(coordinate) > 1e-9:
            x = x if coordinate > 0 else -x
            break
    for reference in np.array([[0, 0, 1.0], [1.0, 0, 0], [0, 1.0, 0]]):
        if abs(z @ reference) > 1e-6:
            z = z if z @ reference > 0 else -z
            break
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def named_axes(p1: FloatArray, p2: FloatArray, p3: FloatArray) -> FloatArray:
    """world_R_panel with x from p1 to p2 and z normal to the plane p1 p2 p3."""
    x = p2 - p1
    z = np.cross(x, p3 - p1)
    if np.linalg.norm(x) < MIN_SPREAD_M or np.linalg.norm(z) < MIN_SPREAD_M * np.linalg.norm(x):
        raise ValueError("the three axis markers are coincident or collinear")
    x, z = x / np.linalg.norm(x), z / np.linalg.norm(z)
    return np.column_stack([x, np.cross(z, x), z])


STATIC_TOLERANCE_M = 2e-3
"""Largest distance of a marker from its mean over an averaging window of a static frame (m)."""


def _static_points(
    recording: MarkerRecording, frame: int, average: int, columns: list[int], panel: str
) -> FloatArray:
    """Mean marker positions (N, 3) over ``average`` frames from ``frame``, all seen and still."""
    first = recording.row(frame)
    if average < 1 or first + average > recording.n_frames:
        raise ValueError(
            f"{recording.source.name}: cannot average {average} frames from frame {frame} "
            f"(the recording ends at frame {int(recording.frames[-1])})"
        )
    window = recording.positions[first : first + average][:, columns]
    unseen = [recording.labels[c] for j, c in enumerate(columns) if np.isnan(window[:, j]).any()]
    if unseen:
        raise ValueError(
            f"{recording.source.name} frame {frame}: panel {panel} markers not seen: "
            f"{', '.join(unseen)}; pick a frame where all of them are visible"
        )
    mean = window.mean(axis=0)
    moved = float(np.max(np.linalg.norm(window - mean, axis=2)))
    if moved > STATIC_TOLERANCE_M:
        raise ValueError(
            f"{recording.source.name}: panel {panel} moves {moved * 1e3:.2f} mm within the "
            f"{average} frames from frame {frame}; average over a static stretch"
        )
    return mean


def article_from_frame(
    recording: MarkerRecording,
    frame: int,
    panels: dict[str, list[str]],
    *,
    axes: dict[str, tuple[str, str, str]] | None = None,
    subject: str | None = None,
    average: int = 1,
) -> TestArticle:
    """Describe the panels from the marker positions of one static frame.

    Args:
        recording: The recording (lab axes, m).
        frame: File frame number of the static frame.
        panels: Panel name -> marker labels (as in the recording; ``subject:`` may be omitted).
        axes: Panel name -> three of its marker labels (m1, m2, m3) for named axes; other
            panels get principal axes.
        subject: Vicon subject of the poses; default: the common prefix of the labels, else
            the contract's default subject.
        average: Average the positions over this many frames from ``frame`` (less noise); the
            markers must stay within :data:`STATIC_TOLERANCE_M` of their mean.
    """
    axes = axes or {}
    described: dict[str, Panel] = {}
    world_poses: dict[str, Any] = {}
    for name, wanted in panels.items():
        columns = [resolve_label(recording, label, subject) for label in wanted]
        labels = [recording.labels[c] for c in columns]
        points = _static_points(recording, frame, average, columns, name)
        if name in axes:
            axis_columns = [resolve_label(recording, m, subject) for m in axes[name]]
            if not set(axis_columns) <= set(columns):
                raise ValueError(f"axes of panel {name}: {axes[name]} are not all on the panel")
            rotation = named_axes(*(points[columns.index(c)] for c in axis_columns))
            how = ",".join(axes[name])
        else:
            rotation = principal_axes(points)
            how = "principal"
        origin = points.mean(axis=0)
        described[name] = Panel(name, tuple(labels), (points - origin) @ rotation, how)
        world_poses[name] = {
            "origin_m": [round(float(v), 7) for v in origin],
            "rotation": [[round(float(v), 9) for v in r] for r in rotation],
        }
    if subject is None:
        prefixes = {
            lab.split(":", 1)[0] for p in described.values() for lab in p.labels if ":" in lab
        }
        subject = prefixes.pop() if len(prefixes) == 1 else contract.SUBJECT
    article = TestArticle(
        subject=subject,
        panels=described,
        created_from={
            "file": recording.source.name,
            "frame": int(frame),
            "frames_averaged": int(average),
            "axes": recording.axes,
            "panel_frames_in_world": world_poses,
        },
    )
    article.validate(recording.source)
    return article
