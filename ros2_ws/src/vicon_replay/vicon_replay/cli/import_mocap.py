"""``vicon_import``: a C3D, Vicon Nexus CSV or TRC file to a rosbag2 bag in the topic contract.

Example::

    vicon_import trial.c3d -o bags/trial --article article.yaml --max-residual-mm 2

writes labelled markers on ``/vicon/markers`` and, with a test-article description (or a rig
description's marker panels, ``--rig``: positions in the model panel frames), the panel poses
on ``/vicon/<subject>/<panel>``; a Nexus CSV export's segment channels (RX..TZ, Vicon's
own segment poses) go to ``/vicon/<subject>/<segment>``. It then prints what it read and wrote.
While writing, a progress bar (recording seconds written) goes to stderr when it is a terminal
(``--no-progress``: none).
Exit status 0 on success, 1 when the file is refused (the message names the file and the
reason), 2 for bad arguments, 130 when interrupted (the frames written so far stay in the bag).
No ROS graph is needed; ``--ros-args -p name:=value`` is accepted as an alias of
``--name value``.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import TypeVar

from origami_msgs_py import contract
from origami_msgs_py.output_files import OutputError, check_writable, output_error, remove_bag
from tqdm import tqdm

from vicon_replay.importers import (
    READERS,
    MarkerRecording,
    MocapImportError,
    SegmentRecording,
    read_capture,
)
from vicon_replay.importers.article import ArticleError, load_article
from vicon_replay.importers.to_bag import DEFAULT_MAX_RESIDUAL_M, TIMINGS, recording_to_bag
from vicon_replay.rig import RigError, load_rig

C = TypeVar("C", MarkerRecording, SegmentRecording)


def ros_args_to_options(argv: Sequence[str]) -> list[str]:
    """Turn ``--ros-args -p some_name:=value`` into ``--some-name value`` (other ROS args dropped)."""
    out: list[str] = []
    in_ros = False
    items = iter(argv)
    for item in items:
        if item == "--ros-args":
            in_ros = True
        elif item == "--":
            in_ros = False
        elif in_ros and item in ("-p", "--param"):
            name, sep, value = next(items, "").partition(":=")
            if not sep:
                raise SystemExit(f"--ros-args -p expects name:=value, got {name!r}")
            flag = "--" + name.replace("_", "-")
            out += [flag] if value.lower() == "true" else [flag, value]
        elif in_ros and item in ("-r", "--remap", "--log-level", "-e", "--enclave"):
            next(items, None)
        elif not in_ros:
            out.append(item)
    return out


def parse_start_time(text: str) -> int:
    """``--start-time``: seconds since the Unix epoch, or ISO 8601 (UTC unless a zone is given)."""
    try:
        return round(float(text) * 1e9)
    except ValueError:
        pass
    try:
        when = datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is neither seconds since the epoch nor an ISO 8601 date-time"
        ) from None
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    return round(when.timestamp() * 1e9)


def build_parser() -> argparse.ArgumentParser:
    """The ``vicon_import`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="vicon_import",
        description=(
            "Import a C3D, Vicon Nexus CSV (Trajectories) or TRC file to a rosbag2 bag (mcap, "
            "metadata v9): labelled markers on /vicon/markers and, with --article, panel poses "
            "on /vicon/<subject>/<panel> from a least-squares rigid fit."
        ),
        epilog=(
            "Time: frame f is stamped START + (f - first_frame) / rate. Units come from the "
            "file (mm -> m); lab axes are kept unless --z-up. Missing samples stay missing."
        ),
    )
    parser.add_argument("file", type=Path, help="C3D, Nexus CSV or TRC file")
    parser.add_argument("-o", "--output", type=Path, required=True, help="bag directory to create")
    parser.add_argument(
        "--format", choices=["auto", *READERS], default="auto", help="file format (default auto)"
    )
    described = parser.add_mutually_exclusive_group()
    described.add_argument(
        "--article", type=Path, help="test-article description (YAML); adds panel poses"
    )
    described.add_argument(
        "--rig", type=Path,
        help="rig description (YAML): its marker panels give the model panel poses; its "
        "segment panels are read through it at replay (vicon_replay rig:=, --rig)",
    )
    parser.add_argument(
        "--markers",
        help="import only the markers matching these comma-separated labels or wildcards "
        "(e.g. 'boite:*')",
    )
    parser.add_argument(
        "--segments",
        help="import only the segment poses (Nexus CSV RX..TZ channels) matching these "
        "comma-separated labels or wildcards (e.g. 'Test:PEL,Test:*FE')",
    )
    parser.add_argument(
        "--subject",
        help="Vicon subject: prefixes bare marker labels (SUBJECT:label) and names the pose "
        "topics (default: the description's subject)",
    )
    parser.add_argument(
        "--max-residual-mm",
        type=float,
        default=DEFAULT_MAX_RESIDUAL_M * 1e3,
        help="largest RMS rigid-fit residual published as a pose, mm (default %(default)g)",
    )
    parser.add_argument(
        "--start-time",
        type=parse_start_time,
        help="stamp of the first frame: seconds since the Unix epoch or ISO 8601 "
        "(default: the file's modification time)",
    )
    parser.add_argument(
        "--timing",
        choices=TIMINGS,
        default="frames",
        help="stamp from the frame numbers and rate (default) or from the file's Time column",
    )
    parser.add_argument(
        "--z-up",
        action="store_true",
        help="rotate so that the lab's vertical axis (stated by a C3D, or --up-axis) becomes +Z",
    )
    parser.add_argument(
        "--up-axis",
        choices=["+X", "-X", "+Y", "-Y", "+Z", "-Z"],
        help="the lab's vertical axis, for files that do not state it (implies --z-up)",
    )
    parser.add_argument(
        "--strict",
        action="store_true",
        help="refuse a file with any defect instead of reporting it",
    )
    parser.add_argument("--force", action="store_true", help="replace an existing output bag")
    parser.add_argument(
        "--no-progress", action="store_true", help="no progress bar (default: on a terminal)"
    )
    return parser


def _patterns(text: str | None) -> list[str]:
    """The comma-separated label patterns of --markers / --segments."""
    return [item.strip() for item in (text or "").split(",") if item.strip()]


def _adjusted(capture: C, args: argparse.Namespace) -> C:
    """``capture`` with the --subject and --z-up / --up-axis options applied."""
    if args.subject:
        capture = capture.with_subject(args.subject)
    if args.z_up or args.up_axis:
        capture = capture.rotated_to_z_up(args.up_axis)
    return capture


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``vicon_import``."""
    args = build_parser().parse_args(ros_args_to_options(sys.argv[1:] if argv is None else argv))
    try:
        check_writable([], args.force, directories=(args.output,))  # before reading the file
        markers, segments = read_capture(args.file, args.format)
        captures = [c for c in (markers, segments) if c is not None]
        defects = [d for c in captures for d in c.defects]
        if args.strict and defects:
            raise MocapImportError(args.file, "refused (--strict): " + "; ".join(defects))
        if markers is not None:
            wanted = _patterns(args.markers)
            markers = _adjusted(markers.select(wanted) if wanted else markers, args)
        if segments is not None:
            wanted = _patterns(args.segments)
            segments = _adjusted(segments.select(wanted) if wanted else segments, args)
        article = None
        if args.article:
            article = load_article(args.article)
            if args.subject:
                article.subject = args.subject
                article.validate(args.article)
        elif args.rig:
            article = load_rig(args.rig).marker_article(args.subject or contract.SUBJECT)
            if article is None:
                print(f"vicon_import: rig {args.rig} gives no panel by markers: the file's "
                      "segments are imported as recorded; replay the bag through the rig",
                      file=sys.stderr)
        start = args.start_time
        if start is None:
            start = os.stat(args.file).st_mtime_ns
        if args.output.exists():  # --force was given (checked above)
            remove_bag(args.output)
        with tqdm(
            desc="vicon_import",
            unit="rec s",
            file=sys.stderr,
            disable=True if args.no_progress else None,  # None: only on a terminal
            bar_format="{l_bar}{bar}| {n:.2f}/{total_fmt} rec s [{elapsed}<{remaining}]",
        ) as bar:

            def progress(written_s: float, duration_s: float) -> None:
                if bar.total is None:
                    bar.total = round(duration_s, 6)
                bar.update(min(written_s, bar.total) - bar.n)

            summary = recording_to_bag(
                markers,
                args.output,
                start_time_ns=start,
                article=article,
                segments=segments,
                max_residual_m=args.max_residual_mm * 1e-3,
                timing=args.timing,
                progress=progress,
            )
    except (MocapImportError, ArticleError, RigError, ValueError, OutputError) as error:
        print(f"vicon_import: error: {error}", file=sys.stderr)
        return 1
    except OSError as error:  # a full disk while writing the bag: one line
        print(f"vicon_import: error: {output_error(args.output, error)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        kept = " holds the frames written so far" if args.output.exists() else " was not started"
        print(f"vicon_import: interrupted; the bag {args.output}{kept}", file=sys.stderr)
        return 130
    print("\n".join(summary.lines()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
