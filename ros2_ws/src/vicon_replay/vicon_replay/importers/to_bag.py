"""A :class:`MarkerRecording` to a rosbag2 bag (mcap, metadata v9) in the topic contract.

* Markers: one ``visualization_msgs/MarkerArray`` per frame on
  :data:`~origami_msgs_py.contract.MARKERS` (``/vicon/markers``), one SPHERE per visible
  labelled marker (ns = subject, text = marker name, id = column in the file). A frame in which
  no marker is visible has no message (an empty array carries no stamp).
* Panel poses (with a test-article description): one ``geometry_msgs/TransformStamped`` per
  panel per frame on ``/vicon/<subject>/<panel>``, from :func:`~.rigid_fit.fit_rigid`. Frames
  with too few markers, collinear markers or an RMS residual above the bound get no message
  and are counted.
* Time: frame ``f`` is stamped ``start + (f - first_frame) / rate`` (header stamp and bag log
  time alike), so gaps in the frame numbering stay gaps in time. ``timing="time-column"`` uses
  the file's own Time column instead (TRC), for files whose DataRate is wrong.
* Provenance: ``vicon_import.yaml`` beside the bag's ``metadata.yaml`` records the source file
  (SHA-256), start time, units, axes, defects and per-panel fit statistics. rosbag2 readers
  ignore it.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.samples import MarkerFrame, PanelPose

from vicon_replay.importers.article import TestArticle, resolve_label
from vicon_replay.importers.recording import MarkerRecording, MocapImportError
from vicon_replay.importers.rigid_fit import Refusal, TrackFit, fit_track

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
    """What an import read and wrote."""

    recording: MarkerRecording
    bag: Path
    start_time_ns: int
    duration_s: float
    marker_messages: int
    empty_frames: int
    panels: list[PanelReport] = field(default_factory=list)

    def lines(self) -> list[str]:
        """A human-readable summary, one fact per line."""
        r = self.recording
        total = r.n_frames * r.n_markers
        lines = [
            f"source:   {r.source} ({r.format})",
            f"markers:  {r.n_markers}"
            + (f" (subjects {', '.join(r.subjects)})" if r.subjects else ""),
            f"frames:   {r.n_frames} (frame numbers {r.first_frame}..{int(r.frames[-1])}) "
            f"at {r.rate_hz:g} Hz, {self.duration_s:.3f} s",
            f"missing:  {r.missing_samples} of {total} marker samples "
            f"({100.0 * r.missing_samples / max(total, 1):.1f} %)",
            *_gap_lines(r),
            f"units:    {r.units}, converted to m",
            f"axes:     {r.axes}",
            f"bag:      {self.bag} ({self.marker_messages} MarkerArray on "
            f"{contract.MARKERS.name}; {self.empty_frames} frames with no visible marker skipped)",
            f"start:    {self.start_time_ns / 1e9:.9f} s since the Unix epoch "
            f"({datetime.fromtimestamp(self.start_time_ns / 1e9, UTC).isoformat()})",
        ]
        lines += [f"defect:   {d}" for d in r.defects] or ["defects:  none"]
        lines += [f"note:     {n}" for n in r.notes]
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


def stamps_ns(recording: MarkerRecording, start_time_ns: int, timing: str = "frames") -> np.ndarray:
    """Stamp (ns since the epoch) of every row of ``recording``; see the module docstring."""
    if timing == "frames":
        offsets = recording.time_s()
    elif timing == "time-column":
        times = recording.times_s
        if times is None or not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
            raise MocapImportError(
                recording.source, "no strictly increasing Time column to stamp from"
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


def recording_to_bag(
    recording: MarkerRecording,
    bag: str | Path,
    *,
    start_time_ns: int,
    article: TestArticle | None = None,
    max_residual_m: float = DEFAULT_MAX_RESIDUAL_M,
    timing: str = "frames",
) -> ImportSummary:
    """Write ``recording`` (and, with ``article``, its panel poses) to a new bag directory."""
    bag = Path(bag)
    if bag.exists():
        raise MocapImportError(bag, "the output bag already exists (choose another path)")
    stamps = stamps_ns(recording, start_time_ns, timing)
    tracks = fit_panels(recording, article, max_residual_m) if article is not None else {}
    subject = article.subject if article is not None else contract.SUBJECT
    topics = {name: article.topic(name) for name in tracks} if article is not None else {}
    visible = recording.visible
    summary = ImportSummary(
        recording=recording,
        bag=bag,
        start_time_ns=int(stamps[0]),
        duration_s=float(stamps[-1] - stamps[0]) / 1e9,
        marker_messages=0,
        empty_frames=int(np.count_nonzero(~visible.any(axis=1))),
        panels=[_panel_report(name, topics[name], track) for name, track in tracks.items()],
    )
    # The writer closes the bag on any exit (Ctrl-C included): frames written so far stay readable.
    with ContractBagWriter(bag, subject=subject) as writer:
        writer.connection(contract.MARKERS.name, contract.MARKERS.msgtype)
        for topic in topics.values():
            writer.connection(topic, "geometry_msgs/msg/TransformStamped")
        for row, stamp in enumerate(stamps.tolist()):
            if visible[row].any():
                writer.write(MarkerFrame(stamp, recording.labels, recording.positions[row]))
                summary.marker_messages += 1
            for name, track in tracks.items():
                fit = track.fits[row]
                if fit is not None:
                    writer.write(PanelPose(stamp, name, fit.pose(), subject=subject))
    _write_provenance(summary, article, max_residual_m, timing)
    return summary


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _write_provenance(
    summary: ImportSummary, article: TestArticle | None, max_residual_m: float, timing: str
) -> None:
    r = summary.recording
    document: dict[str, Any] = {
        "source": {"file": str(r.source), "format": r.format, "sha256": _sha256(r.source)},
        "markers": r.n_markers,
        "frames": r.n_frames,
        "first_frame": r.first_frame,
        "rate_hz": r.rate_hz,
        "missing_samples": r.missing_samples,
        "start_time_ns": summary.start_time_ns,
        "timing": timing,
        "units": r.units,
        "axes": r.axes,
        "defects": list(r.defects),
        "notes": list(r.notes),
    }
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
