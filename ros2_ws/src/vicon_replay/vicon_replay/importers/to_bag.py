"""A :class:`MarkerRecording` to a rosbag2 bag (mcap, metadata v9) in the topic contract.

* Markers: one ``visualization_msgs/MarkerArray`` per frame on
  :data:`~origami_msgs_py.contract.MARKERS` (``/vicon/markers``), one SPHERE per visible
  labelled marker (ns = subject, text = marker name, id = column in the file). A frame in which
  no marker is visible has no message (an empty array carries no stamp).
* Panel poses (with a test-article description): one ``geometry_msgs/TransformStamped`` per
  panel per frame on ``/vicon/<subject>/<panel>``, from :func:`~origami_sim.model.rigid_fit.fit_rigid`. Frames
  with too few markers, collinear markers or an RMS residual above the bound get no message
  and are counted.
* Time: frame ``f`` is stamped ``start + (f - first_frame) / rate`` (header stamp and bag log
  time alike), so gaps in the frame numbering stay gaps in time. ``timing="time-column"`` uses
  the file's own Time column instead (TRC), for files whose DataRate is wrong.
* Segment poses (Nexus CSV exports with RX..TZ channels, Vicon's own solution): one
  ``TransformStamped`` per segment per frame on ``/vicon/<subject>/<segment>`` (from the
  ``Subject:Segment`` label), frames without a pose left out.
* Provenance: ``vicon_import.yaml`` beside the bag's ``metadata.yaml`` records the source file
  (SHA-256), start time, units, axes, defects and per-panel fit statistics. rosbag2 readers
  ignore it.
"""

from __future__ import annotations

import hashlib
import heapq
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.convert import Sample
from origami_msgs_py.samples import MarkerFrame, PanelPose
from origami_sim.model.rigid_fit import Refusal, TrackFit, fit_track

from vicon_replay.importers.article import TestArticle, resolve_label
from vicon_replay.importers.marker_recording import Capture, MarkerRecording, MocapImportError
from vicon_replay.importers.segments import SegmentRecording

DEFAULT_MAX_RESIDUAL_M = 3e-3
"""Largest RMS rigid-fit residual published as a pose (m); a rigid panel fits to ~1 mm."""

PROVENANCE_FILE = "vicon_import.yaml"
TIMINGS = ("frames", "time-column")


@dataclass
class PanelReport:
    """Fit outcome of one panel over the recording (residuals in mm for printing)."""

    panel: str
    topic: str
    published: int
    refused: dict[str, int]
    rms_mm: dict[str, float]


@dataclass
class ImportSummary:
    """What an import read and wrote (markers, segment poses, or both)."""

    bag: Path
    start_time_ns: int
    duration_s: float
    markers: MarkerRecording | None
    segments: SegmentRecording | None = None
    marker_messages: int = 0
    segment_messages: int = 0
    panels: list[PanelReport] = field(default_factory=list)

    @property
    def captures(self) -> list[Capture]:
        """The markers and the segments, whichever were imported."""
        return [c for c in (self.markers, self.segments) if c is not None]

    def lines(self) -> list[str]:
        """A human-readable summary, one fact per line."""
        first = self.captures[0]
        lines = [
            f"source:   {first.source} ({first.format})",
            f"frames:   {first.n_frames} (frame numbers {first.first_frame}.."
            f"{int(first.frames[-1])}) at {first.rate_hz:g} Hz, {self.duration_s:.3f} s",
        ]
        if (m := self.markers) is not None:
            total = m.n_frames * m.n_markers
            lines += [
                f"markers:  {m.n_markers}"
                + (f" (subjects {', '.join(m.subjects)})" if m.subjects else ""),
                f"missing:  {m.missing_samples} of {total} marker samples "
                f"({100.0 * m.missing_samples / max(total, 1):.1f} %)",
                *_gap_lines(m),
                f"units:    {m.units}, converted to m",
                f"bag:      {self.bag} ({self.marker_messages} MarkerArray on "
                f"{contract.MARKERS.name}; "
                f"{int(np.count_nonzero(~m.visible.any(axis=1)))} frames with no visible marker "
                "skipped)",
            ]
        if (g := self.segments) is not None:
            lines += [
                f"segments: {len(g.labels)} ({', '.join(g.labels[:4])}"
                + (" ..." if len(g.labels) > 4 else "")
                + f"): {self.segment_messages} poses on /vicon/<subject>/<segment>, "
                f"{g.missing_samples} segment-frames without a pose",
                f"units:    {g.units}, converted to rad and m",
            ]
            if self.markers is None:
                lines.append(f"bag:      {self.bag}")
        lines += [
            f"axes:     {first.axes}",
            f"start:    {self.start_time_ns / 1e9:.9f} s since the Unix epoch "
            f"({datetime.fromtimestamp(self.start_time_ns / 1e9, UTC).isoformat()})",
        ]
        defects = [d for c in self.captures for d in dict.fromkeys(c.defects)]
        lines += [f"defect:   {d}" for d in dict.fromkeys(defects)] or ["defects:  none"]
        lines += [f"note:     {n}" for c in self.captures for n in c.notes]
        for p in self.panels:
            refused = ", ".join(f"{k} {v}" for k, v in p.refused.items() if v) or "none"
            rms = ", ".join(f"{k} {v:.3f}" for k, v in p.rms_mm.items())
            lines.append(
                f"panel {p.panel}: {p.published} poses on {p.topic}, refused {refused}; "
                f"RMS residual mm {rms}"
            )
        return lines


def _gap_lines(recording: MarkerRecording) -> list[str]:
    """The marker with the longest gap, when any marker has one."""
    gaps = recording.longest_gap()
    if not gaps.any():
        return []
    worst = int(np.argmax(gaps))
    missing = int(np.count_nonzero(~recording.visible[:, worst]))
    return [
        f"gaps:     {int(np.count_nonzero(gaps))} markers have gaps; longest: "
        f"{recording.labels[worst]} {int(gaps[worst])} frames ({missing} missing in all)"
    ]


def stamps_ns(capture: Capture, start_time_ns: int, timing: str = "frames") -> np.ndarray:
    """Stamp (ns since the epoch) of every row of ``capture``; see the module docstring."""
    if timing == "frames":
        offsets = capture.time_s()
    elif timing == "time-column":
        times = capture.times_s
        if times is None or not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
            raise MocapImportError(
                capture.source, "no strictly increasing Time column to stamp from"
            )
        offsets = times - times[0]
    else:
        raise ValueError(f"timing must be one of {TIMINGS}, got {timing!r}")
    return int(start_time_ns) + np.round(offsets * 1e9).astype(np.int64)


def fit_panels(
    recording: MarkerRecording, article: TestArticle, max_residual_m: float
) -> dict[str, TrackFit]:
    """Rigid fit of every panel of ``article`` over every frame of ``recording``."""
    tracks = {}
    for name, panel in article.panels.items():
        try:
            columns = [resolve_label(recording, label, article.subject) for label in panel.labels]
        except KeyError as error:
            raise MocapImportError(
                recording.source, f"panel {name} of the description: {error.args[0]}"
            ) from None
        tracks[name] = fit_track(
            panel.coordinates_m, recording.positions[:, columns], max_residual_m
        )
    return tracks


def _panel_report(name: str, topic: str, track: TrackFit) -> PanelReport:
    rms = track.rms_residual_m[np.isfinite(track.rms_residual_m)] * 1e3
    stats = (
        {
            "median": float(np.median(rms)),
            "p95": float(np.percentile(rms, 95)),
            "max": float(rms.max()),
        }
        if rms.size
        else {}
    )
    return PanelReport(
        panel=name,
        topic=topic,
        published=track.n_published,
        refused={reason.value: track.refused(reason) for reason in Refusal},
        rms_mm=stats,
    )


def _ros_token(name: str) -> str:
    """``name`` as a ROS name token: other characters become ``_``, no leading digit."""
    token = re.sub(r"[^A-Za-z0-9_]", "_", name)
    return token if token and not token[0].isdigit() else f"_{token}"


def segment_names(label: str, default_subject: str) -> tuple[str, str]:
    """``(subject, segment)`` of a segment label ``Subject:Segment`` (or a bare name)."""
    subject, _, segment = label.rpartition(":")
    return _ros_token(subject or default_subject), _ros_token(segment)


Record = tuple[int, str, str, Sample]
"""(stamp ns, kind: "markers" / "panel" / "segment", topic, sample) of one message to write."""


def _marker_records(
    recording: MarkerRecording, stamps: np.ndarray, tracks: dict[str, TrackFit], subject: str
) -> Iterator[Record]:
    visible = recording.visible.any(axis=1)
    for row, stamp in enumerate(stamps.tolist()):
        if visible[row]:
            frame = MarkerFrame(stamp, recording.labels, recording.positions[row])
            yield stamp, "markers", contract.MARKERS.name, frame
        for name, track in tracks.items():
            fit = track.fits[row]
            if fit is not None:
                pose = PanelPose(stamp, name, fit.pose(), subject=subject)
                yield stamp, "panel", contract.panel_pose_topic(name, subject).name, pose


def _segment_topics(segments: SegmentRecording) -> list[tuple[str, str, str]]:
    """``(subject, segment, topic)`` of every segment of ``segments``."""
    out = []
    for label in segments.labels:
        subject, segment = segment_names(label, contract.SUBJECT)
        out.append((subject, segment, contract.panel_pose_topic(segment, subject).name))
    return out


def _segment_records(segments: SegmentRecording, stamps: np.ndarray) -> Iterator[Record]:
    topics = _segment_topics(segments)
    visible = segments.visible
    for row, stamp in enumerate(stamps.tolist()):
        for s, (subject, segment, topic) in enumerate(topics):
            if visible[row, s]:
                pose = PanelPose(stamp, segment, segments.pose(row, s), subject=subject)
                yield stamp, "segment", topic, pose


def recording_to_bag(
    recording: MarkerRecording | None,
    bag: str | Path,
    *,
    start_time_ns: int,
    article: TestArticle | None = None,
    segments: SegmentRecording | None = None,
    max_residual_m: float = DEFAULT_MAX_RESIDUAL_M,
    timing: str = "frames",
    progress: Callable[[float, float], None] | None = None,
) -> ImportSummary:
    """Write markers (with ``article``: their panel poses) and/or segment poses to a new bag.

    Each capture is stamped from ``start_time_ns`` at its own first frame; messages are written
    in stamp order. ``progress(written_s, duration_s)`` is called after each message with the
    recording time written so far and the whole recording's (s).
    """
    bag = Path(bag)
    if recording is None and segments is None:
        raise ValueError("nothing to import: neither markers nor segment poses")
    if recording is None and article is not None:
        raise ValueError("a test-article description needs markers; this file has none")
    if bag.exists():
        raise MocapImportError(bag, "the output bag already exists (choose another path)")
    streams: list[Iterator[Record]] = []
    tracks: dict[str, TrackFit] = {}
    subject = article.subject if article is not None else contract.SUBJECT
    ends: list[int] = []
    if recording is not None:
        stamps = stamps_ns(recording, start_time_ns, timing)
        tracks = fit_panels(recording, article, max_residual_m) if article is not None else {}
        streams.append(_marker_records(recording, stamps, tracks, subject))
        ends += [int(stamps[0]), int(stamps[-1])]
    if segments is not None:
        segment_stamps = stamps_ns(segments, start_time_ns)
        streams.append(_segment_records(segments, segment_stamps))
        ends += [int(segment_stamps[0]), int(segment_stamps[-1])]
    summary = ImportSummary(
        bag=bag,
        start_time_ns=min(ends),
        duration_s=(max(ends) - min(ends)) / 1e9,
        markers=recording,
        segments=segments,
        panels=[
            _panel_report(name, contract.panel_pose_topic(name, subject).name, track)
            for name, track in tracks.items()
        ],
    )
    # The writer closes the bag on any exit (Ctrl-C included): frames written so far stay readable.
    with ContractBagWriter(bag, subject=subject) as writer:
        # Every topic is declared up front, so a panel refused in every frame still shows (0).
        if recording is not None:
            writer.connection(contract.MARKERS.name, contract.MARKERS.msgtype)
        pose_topics = [p.topic for p in summary.panels]
        if segments is not None:
            pose_topics += [topic for _, _, topic in _segment_topics(segments)]
        for topic in pose_topics:
            writer.connection(topic, "geometry_msgs/msg/TransformStamped")
        for stamp, kind, topic, sample in heapq.merge(*streams, key=lambda record: record[0]):
            writer.write(sample, topic=topic, log_time_ns=stamp)
            if kind == "markers":
                summary.marker_messages += 1
            elif kind == "segment":
                summary.segment_messages += 1
            if progress is not None:
                progress((stamp - summary.start_time_ns) * 1e-9, summary.duration_s)
    _write_provenance(summary, article, max_residual_m, timing)
    return summary


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _capture_document(capture: Capture) -> dict[str, Any]:
    return {
        "labels": len(capture.labels),
        "frames": capture.n_frames,
        "first_frame": capture.first_frame,
        "rate_hz": capture.rate_hz,
        "missing_samples": capture.missing_samples,
        "units": capture.units,
        "axes": capture.axes,
        "defects": list(capture.defects),
        "notes": list(capture.notes),
    }


def _write_provenance(
    summary: ImportSummary, article: TestArticle | None, max_residual_m: float, timing: str
) -> None:
    source = summary.captures[0]
    document: dict[str, Any] = {
        "source": {
            "file": str(source.source),
            "format": source.format,
            "sha256": _sha256(source.source),
        },
        "start_time_ns": summary.start_time_ns,
        "timing": timing,
    }
    if summary.markers is not None:
        document["markers"] = _capture_document(summary.markers)
    if summary.segments is not None:
        document["segments"] = _capture_document(summary.segments)
    if article is not None:
        document["article"] = {
            "subject": article.subject,
            "max_residual_mm": max_residual_m * 1e3,
            "panels": {
                p.panel: {"published": p.published, "refused": p.refused, "rms_mm": p.rms_mm}
                for p in summary.panels
            },
        }
    (summary.bag / PROVENANCE_FILE).write_text(yaml.safe_dump(document, sort_keys=False))
