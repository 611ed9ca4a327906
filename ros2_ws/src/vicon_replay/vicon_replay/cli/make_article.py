"""``vicon_article``: make a test-article description from a static frame of a recording.

Example (the 8-marker box of the Vicon Nexus sample as one panel)::

    vicon_article Vicon.c3d --frame 1 --panel 'box=boite:*' -o box.yaml

Each ``--panel NAME=m1,m2,...`` lists the markers of one panel (labels, ``SUBJECT:`` optional
with ``--subject``, shell-style wildcards allowed). The panel frame has its origin at the
markers' centroid and principal axes, or named axes with ``--axes NAME=m1,m2,m3`` (x from m1 to
m2, z normal to m1 m2 m3); see :mod:`vicon_replay.importers.article`. The command then fits
every frame of the recording to the description and prints the residuals, as a check.
"""

from __future__ import annotations

import argparse
import fnmatch
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from origami_msgs_py.output_files import OutputError, check_writable, replacing
from origami_sim.model.rigid_fit import Refusal

from vicon_replay.cli.import_mocap import ros_args_to_options
from vicon_replay.importers import READERS, MarkerRecording, MocapImportError, read_recording
from vicon_replay.importers.article import ArticleError, article_from_frame, save_article
from vicon_replay.importers.to_bag import DEFAULT_MAX_RESIDUAL_M, fit_panels


def _assignment(text: str) -> tuple[str, list[str]]:
    name, sep, items = text.partition("=")
    markers = [m.strip() for m in items.split(",") if m.strip()]
    if not sep or not name.strip() or not markers:
        raise argparse.ArgumentTypeError(f"expected NAME=marker1,marker2,..., got {text!r}")
    return name.strip(), markers


def _expand(recording: MarkerRecording, patterns: list[str], subject: str | None) -> list[str]:
    """Marker names with wildcards expanded against the recording's labels (order kept)."""
    out: list[str] = []
    for pattern in patterns:
        if any(ch in pattern for ch in "*?["):
            hits = [lab for lab in recording.labels if fnmatch.fnmatchcase(lab, pattern)]
            if subject and not hits:
                hits = [
                    lab
                    for lab in recording.labels
                    if fnmatch.fnmatchcase(lab, f"{subject}:{pattern}")
                ]
            if not hits:
                raise KeyError(f"{recording.source.name}: no marker matches {pattern!r}")
            out += [h for h in hits if h not in out]
        elif pattern not in out:
            out.append(pattern)
    return out


def build_parser() -> argparse.ArgumentParser:
    """The ``vicon_article`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="vicon_article",
        description="Create a test-article description (YAML, panel-frame marker coordinates "
        "in m) from one static frame of a C3D, Nexus CSV or TRC recording.",
    )
    parser.add_argument("file", type=Path, help="C3D, Nexus CSV or TRC recording")
    parser.add_argument("--frame", type=int, required=True, help="file frame number (as in Nexus)")
    parser.add_argument(
        "--panel",
        type=_assignment,
        action="append",
        required=True,
        metavar="NAME=m1,m2,m3[,...]",
        help="a panel and its markers (repeat per panel; wildcards such as 'boite:*' allowed)",
    )
    parser.add_argument(
        "--axes",
        type=_assignment,
        action="append",
        default=[],
        metavar="NAME=m1,m2,m3",
        help="named axes for a panel: x from m1 to m2, z normal to m1 m2 m3 (default principal)",
    )
    parser.add_argument(
        "--average",
        type=int,
        default=1,
        metavar="K",
        help="average the K frames from --frame (they must be static to 2 mm; default 1)",
    )
    parser.add_argument("--subject", help="Vicon subject of the poses (and of bare labels)")
    parser.add_argument("--format", choices=["auto", *READERS], default="auto")
    parser.add_argument("-o", "--output", type=Path, required=True, help="description to write")
    parser.add_argument("--force", action="store_true", help="overwrite an existing description")
    parser.add_argument(
        "--max-residual-mm",
        type=float,
        default=DEFAULT_MAX_RESIDUAL_M * 1e3,
        help="residual bound of the check fit over all frames, mm (default %(default)g)",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``vicon_article``."""
    args = build_parser().parse_args(ros_args_to_options(sys.argv[1:] if argv is None else argv))
    try:
        check_writable([args.output], args.force)  # before reading the recording
        recording = read_recording(args.file, args.format)
        panels = {name: _expand(recording, markers, args.subject) for name, markers in args.panel}
        axes: dict[str, tuple[str, str, str]] = {}
        for name, markers in args.axes:
            if name not in panels or len(markers) != 3:
                raise ValueError(f"--axes {name}: needs a panel given by --panel and 3 markers")
            axes[name] = (markers[0], markers[1], markers[2])
        article = article_from_frame(
            recording, args.frame, panels, axes=axes, subject=args.subject, average=args.average
        )
        with replacing(args.output, args.force) as tmp:
            save_article(article, tmp)
        tracks = fit_panels(recording, article, args.max_residual_mm * 1e-3)
    except (MocapImportError, ArticleError, ValueError, KeyError, OutputError) as error:
        message = error.args[0] if isinstance(error, KeyError) else error
        print(f"vicon_article: error: {message}", file=sys.stderr)
        return 1
    print(f"wrote {args.output}: subject {article.subject}, frame {args.frame} of {args.file.name}")
    for name, panel in article.panels.items():
        track = tracks[name]
        rms = track.rms_residual_m[np.isfinite(track.rms_residual_m)] * 1e3
        refused = ", ".join(
            f"{reason.value} {track.refused(reason)}" for reason in Refusal if track.refused(reason)
        )
        print(
            f"panel {name}: {len(panel.labels)} markers, axes {panel.axes}; check fit over "
            f"{recording.n_frames} frames: {track.n_published} poses"
            + (f", refused {refused}" if refused else "")
            + (
                f"; RMS residual median {np.median(rms):.3f} mm, max {rms.max():.3f} mm"
                if rms.size
                else ""
            )
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
